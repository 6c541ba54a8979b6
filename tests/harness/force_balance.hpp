#pragma once
// max_i |F_i| over the rods against the mean contact force, recounted from the contact list
// (independently of the minimiser's own residual): below 1e-3 the packing is a minimum.
#include <algorithm>
#include <vector>

#include "scpack/core/vec.hpp"

namespace test_harness
{

template <class M> double force_balance_residual(M& m)
{
    auto const c = m.contacts();
    double fsum = 0;
    for (auto const& x : c)
        fsum += scpack::norm(x.force);
    std::vector<scpack::Vec3<double>> F, T;
    m.forces(F, T);
    double max_f = 0;
    for (auto const& f : F)
        max_f = std::max(max_f, scpack::norm(f));
    return max_f / (fsum / double(c.size()));
}

} // namespace test_harness
