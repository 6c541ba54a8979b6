#pragma once
// One contact as participant i sees it: what a pair rule's evaluate() gives every user of
// contacts (the force pass, the tallies, the contact records).

#include "scpack/core/vec.hpp"

namespace scpack::contact
{

template <class Real> struct PairContact
{
    // evaluate(): the force pass reads these
    Vec3<Real> force;   // on i: elastic, plus damping where the pass has velocities
    Vec3<Real> torque;  // on i, about its centre
    Real energy;        // the pair's energy
    Real energy_share;  // i's half of it: both participants of the full list add theirs
    Real s_i, s_j;      // contact location on each backbone (force-weighted for two_point)
    Vec3<Real> com_sep; // R_ij of the interacting images
    Vec3<int> image;    // R_ij = R_i - R_j - H image
    // describe(): what the records and tallies read besides (free for a single harmonic
    // contact, computed only on request for the energy-blending rules)
    Real overlap;       // delta_ij (two_point: that of one harmonic contact of the same energy)
    Real magnitude;     // |elastic force|
    Vec3<Real> normal;  // n_ij, from j to i, along the elastic force
};

} // namespace scpack::contact
