#pragma once
// Shape properties of one spherocylinder (SC): a cylinder of length l and diameter d capped by
// two hemispheres of diameter d (docs/conventions.md, "Particles"). All functions are host/device.

#include "scpack/core/macros.hpp"

namespace scpack::geometry
{

inline constexpr double pi = 3.14159265358979323846;

// V_sc = pi/6 d^3 + pi/4 d^2 l  (paper eq. 1)
template <class Real> SCPACK_INLINE Real sc_volume(Real d, Real l)
{
    return Real(pi) / Real(6) * d * d * d + Real(pi) / Real(4) * d * d * l;
}

// Orientation-averaged excluded volume of two equal SCs (Onsager):
// V_excl = pi/2 l^2 d + 2 pi d^2 l + 4/3 pi d^3.
template <class Real> SCPACK_INLINE Real sc_excluded_volume(Real d, Real l)
{
    return Real(pi) / Real(2) * l * l * d + Real(2) * Real(pi) * d * d * l +
           Real(4) / Real(3) * Real(pi) * d * d * d;
}

// Principal moments of inertia of a homogeneous SC of mass m.
struct Inertia
{
    double parallel;      // about the symmetry axis
    double perpendicular; // about any axis through the centre, normal to the symmetry axis
};

// Cylinder (radius a, length l) plus two hemispheres (radius a) whose centres of mass sit
// 3a/8 beyond the cylinder's end faces; parallel-axis theorem for the caps.
inline Inertia sc_inertia(double mass, double d, double l)
{
    double const a = 0.5 * d;
    double const v_cyl = pi * a * a * l;
    double const v_hemi = 2.0 / 3.0 * pi * a * a * a;
    double const rho = mass / (v_cyl + 2.0 * v_hemi);
    double const m_cyl = rho * v_cyl;
    double const m_hemi = rho * v_hemi;
    double const i_par = 0.5 * m_cyl * a * a + 2.0 * (0.4 * m_hemi * a * a);
    double const offset = 0.5 * l + 3.0 * a / 8.0; // hemisphere CM to SC centre
    double const i_hemi_cm = 83.0 / 320.0 * m_hemi * a * a;
    double const i_perp = m_cyl * (a * a / 4.0 + l * l / 12.0) + 2.0 * (i_hemi_cm + m_hemi * offset * offset);
    return {i_par, i_perp};
}

} // namespace scpack::geometry
