#pragma once
// The parameters of the contact law and of the near-parallel rule, shared by every pair rule.

#include "scpack/core/macros.hpp"
#include "scpack/geometry/segment_distance.hpp"

namespace scpack::contact
{

template <class Real> struct ContactParams
{
    Real k_n = Real(1); // spring constant
    Real c_n = Real(0); // normal damping; 0 switches the velocity term off at compile time
    geometry::NearParallelParams<Real> near_parallel{};
};

// d_ij = (d_i + d_j) / 2: the rods touch when their backbones come closer than this.
template <class Real> SCPACK_INLINE Real pair_contact_distance(Real di, Real dj)
{
    return Real(0.5) * (di + dj);
}

} // namespace scpack::contact
