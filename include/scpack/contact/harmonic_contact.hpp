#pragma once
// Harmonic (Cundall-Strack normal) contact between spherocylinders.
//
//   delta_ij = d_ij - |r_ij| > 0,  d_ij = (d_i + d_j) / 2
//   f_ij     = (k_n delta_ij - c_n v^n_ij) n_ij        force on i, repulsive (docs/conventions.md, "Force, torque and energy";
//                                                      the paper's printed minus is a slip)
//   E_ij     = k_n delta_ij^2 / 2
//   tau_i    = (s_i u_i) x f_ij                         torque on i about its centre
//
// The lever arm: any point on the line through p_i(s_i) along n_ij gives the same torque
// because f_ij is parallel to n_ij, so the paper's y_ij = s_i u_i +- r_ij/2 reduces to s_i u_i.
// v^n_ij is the normal part of the relative velocity of the two contact points:
//   v^n = (v_i + w_i x (s_i u_i) - v_j - w_j x (s_j u_j)) . n   (the r/2 parts are along n).
// The cutoff test (|r_ij| < d_ij) is done in pair_geometry.

#include "scpack/contact/pair_geometry.hpp"
#include "scpack/geometry/segment_distance.hpp"

namespace scpack::contact
{

template <class Real> struct ContactParams
{
    Real k_n = Real(1); // spring constant
    Real c_n = Real(0); // normal damping; 0 switches the velocity term off at compile time
    geometry::NearParallelParams<Real> near_parallel{};
};

template <class Real> SCPACK_INLINE Real pair_contact_distance(Real di, Real dj)
{
    return Real(0.5) * (di + dj);
}

// Magnitude of the normal force (positive = repulsive) for a touching pair.
template <class Real> SCPACK_INLINE Real normal_force(Real overlap, Real v_n, ContactParams<Real> const& p)
{
    return p.k_n * overlap - p.c_n * v_n;
}

} // namespace scpack::contact
