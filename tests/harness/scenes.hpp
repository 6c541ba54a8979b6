#pragma once
// Small helpers shared by the tests: a random start, and the brute-force nearest image that
// the neighbour and pressure tests check the engine against.
#include <cstdint>

#include "scpack/init/random_packing.hpp"
#include "scpack/packing.hpp"

namespace test_harness
{

inline scpack::Packing<double> random_scene(int n, double alpha, double phi, std::uint64_t seed)
{
    scpack::init::RandomPackingSpec s;
    s.n = n;
    s.alpha = alpha;
    s.phi = phi;
    s.seed = seed;
    return scpack::init::random_packing(s);
}

// Nearest image over lattice shifts (-2..2, -1..1, -1..1) of H = L [[1, g, 0], [0, 1, 0],
// [0, 0, 1]] of the separation of two wrapped centres (both in the primary cell: the nearest
// image of their difference is one of these shifts for |gamma| <= 0.5).
inline scpack::Vec3<double> brute_image(double L, double g, scpack::Vec3<double> dr)
{
    scpack::Vec3<double> best = dr;
    double bn = 1e300;
    for (int a = -2; a <= 2; ++a)
        for (int b = -1; b <= 1; ++b)
            for (int c = -1; c <= 1; ++c)
            {
                scpack::Vec3<double> const r = dr - scpack::Vec3<double>{L * (a + g * b), L * b, L * c};
                double const n2 = norm2(r);
                if (n2 < bn)
                {
                    bn = n2;
                    best = r;
                }
            }
    return best;
}

} // namespace test_harness
