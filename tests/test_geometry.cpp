// Segment-segment closest points against brute-force sampling of both segments.
#include "catch_compat.hpp"

#include <cmath>

#include "scpack/geometry/segment_distance.hpp"
#include "scpack/init/random_packing.hpp"

using scpack::Vec3;
using namespace scpack::geometry;

namespace
{
Vec3<double> random_unit(scpack::init::SplitMix64& g)
{
    double const z = 2 * g.uniform() - 1, ph = 2 * pi * g.uniform(), s = std::sqrt(1 - z * z);
    return {s * std::cos(ph), s * std::sin(ph), z};
}

// Minimum distance by sampling s on a fine grid and minimising exactly over t for each s.
double brute_force_distance(Vec3<double> r0, Vec3<double> ui, double hi, Vec3<double> uj, double hj)
{
    int const m = 4000;
    double best = 1e300;
    for (int a = 0; a <= m; ++a)
    {
        double const s = hi == 0 ? 0.0 : -hi + 2 * hi * a / m;
        Vec3<double> const p = r0 + s * ui;
        double const t = clamp_to(dot(uj, p), hj);
        best = std::min(best, norm(p - t * uj));
        if (hi == 0)
            break;
    }
    return best;
}
} // namespace

TEST_CASE("exact closest points match brute force on random pairs", "[geometry]")
{
    scpack::init::SplitMix64 g(42);
    for (int k = 0; k < 2000; ++k)
    {
        Vec3<double> const ui = random_unit(g), uj = random_unit(g);
        double const hi = 3 * g.uniform(), hj = 3 * g.uniform();
        Vec3<double> const r0{4 * g.uniform() - 2, 4 * g.uniform() - 2, 4 * g.uniform() - 2};
        auto const c = closest_points_exact(r0, ui, hi, uj, hj);
        double const bf = brute_force_distance(r0, ui, hi, uj, hj);
        REQUIRE(std::abs(c.s) <= hi);
        REQUIRE(std::abs(c.t) <= hj);
        // the returned pair is a valid pair of points, so it can never beat the true minimum
        REQUIRE(std::sqrt(c.dist2) <= bf + 1e-12);
        // sampling step 2h/4000 bounds how far brute force can be above the true minimum
        REQUIRE(std::sqrt(c.dist2) == Approx(bf).margin(2 * hi / 4000 + 1e-9));
    }
}
