#pragma once
// Harmonic (Cundall-Strack normal) contact between spherocylinders: the one contact law.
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

#include "scpack/contact/contact_params.hpp"
#include "scpack/contact/pair_contact.hpp"
#include "scpack/contact/pair_geometry.hpp"
#include "scpack/core/views.hpp"

namespace scpack::contact
{

// v^n_ij of the contact g between rods i and j (the damping term's relative velocity).
template <class Real>
SCPACK_HD inline Real contact_normal_velocity(ParticleView<Real> const& p, int i, int j, PairGeometry<Real> const& g)
{
    Vec3<Real> const wi = p.inv_inertia[i] * p.angmom[i];
    Vec3<Real> const wj = p.inv_inertia[j] * p.angmom[j];
    Vec3<Real> const vc = p.vel[i] + cross(wi, g.s_i * p.axis[i]) - p.vel[j] - cross(wj, g.s_j * p.axis[j]);
    return dot(vc, g.normal);
}

// The law on the touching pair g as i sees it (u_i: i's axis), described in full. v_n is read
// only when Damped; the elastic part alone is what records and tallies report.
template <bool Damped, class Real>
SCPACK_HD inline PairContact<Real> harmonic_contact(ContactParams<Real> const& prm, PairGeometry<Real> const& g,
                                                    Real contact_dist, Vec3<Real> u_i, Real v_n)
{
    PairContact<Real> c;
    Real const overlap = contact_dist - g.dist;
    Real fn = prm.k_n * overlap;
    c.magnitude = fn;
    if constexpr (Damped)
        fn -= prm.c_n * v_n;
    c.force = fn * g.normal;
    c.torque = cross(g.s_i * u_i, c.force);
    c.energy = Real(0.5) * prm.k_n * overlap * overlap;
    // The share is its own product, not 0.5 * energy: where a compiler fuses the force pass's
    // add into the multiply (nvcc), the two round differently.
    c.energy_share = Real(0.25) * prm.k_n * overlap * overlap;
    c.s_i = g.s_i;
    c.s_j = g.s_j;
    c.com_sep = g.com_sep;
    c.image = g.image;
    c.overlap = overlap;
    c.normal = g.normal;
    return c;
}

} // namespace scpack::contact
