#pragma once
// Forces and torques against central differences of an independent energy: the check that a
// contact rule's F and tau are -grad E, on a hand-placed scene of rods.
#include <algorithm>
#include <vector>

#include "catch_compat.hpp"
#include "harness/random_geometry.hpp"
#include "harness/scenes.hpp"

namespace test_harness
{
// F[i] must equal -dE/dx_i and T[i] -dE/dphi_i, where phi_i turns rod i's axis about the lab
// axes (Rodrigues, step h = 1e-6); tolerance 1e-6 (1 + max |F|). energy(Rods) is the
// independent computation (a per-pair sum written for the test, not the engine's).
template <class Energy>
void check_gradients(Rods const& s, std::vector<scpack::Vec3<double>> const& F, std::vector<scpack::Vec3<double>> const& T,
                     Energy const& energy)
{
    using V = scpack::Vec3<double>;
    double const h = 1e-6;
    double fmax = 0;
    for (auto const& f : F)
        fmax = std::max(fmax, norm(f));
    double const tol = 1e-6 * (1 + fmax);
    V const E3[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (std::size_t i = 0; i < s.pos.size(); ++i)
        for (int c = 0; c < 3; ++c)
        {
            INFO("rod " << i << " direction " << c);
            Rods a = s, b = s;
            a.pos[i] += h * E3[c];
            b.pos[i] -= h * E3[c];
            CHECK(F[i][c] == Approx(-(energy(a) - energy(b)) / (2 * h)).margin(tol));
            a = s;
            b = s;
            a.axis[i] = rodrigues(s.axis[i], E3[c], h);
            b.axis[i] = rodrigues(s.axis[i], E3[c], -h);
            CHECK(T[i][c] == Approx(-(energy(a) - energy(b)) / (2 * h)).margin(tol));
        }
}
} // namespace test_harness
