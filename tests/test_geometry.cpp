// Segment-segment closest points against brute-force sampling of both segments.
#include "catch_compat.hpp"

#include <cmath>

#include "scpack/geometry/segment_distance.hpp"
#include "scpack/init/random_packing.hpp"

#include "harness/random_geometry.hpp"

using scpack::Vec3;
using namespace scpack::geometry;

using test_harness::random_unit;
using test_harness::rodrigues;

namespace
{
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

// ---------------------------------------------------------------------------------------------
// Float, degenerate cases, symmetry, near-parallel blend.

#include "scpack/contact/pair_geometry.hpp"

namespace
{
template <class Real> Vec3<Real> to(Vec3<double> v) { return {Real(v.x), Real(v.y), Real(v.z)}; }

// Random pairs in precision Real against the double brute force of the same (rounded) input.
template <class Real> void random_pairs_in(double tol, std::uint64_t seed)
{
    scpack::init::SplitMix64 g(seed);
    for (int k = 0; k < 1000; ++k)
    {
        Vec3<Real> const ui = to<Real>(random_unit(g)), uj = to<Real>(random_unit(g));
        Real const hi = Real(3 * g.uniform()), hj = Real(3 * g.uniform());
        Vec3<Real> const r0 = to<Real>(Vec3<double>{4 * g.uniform() - 2, 4 * g.uniform() - 2, 4 * g.uniform() - 2});
        auto const c = closest_points_exact(r0, ui, hi, uj, hj);
        Vec3<double> const di{double(ui.x), double(ui.y), double(ui.z)}, dj{double(uj.x), double(uj.y), double(uj.z)};
        Vec3<double> const dr{double(r0.x), double(r0.y), double(r0.z)};
        double const bf = brute_force_distance(dr, di, double(hi), dj, double(hj));
        REQUIRE(std::abs(double(c.s)) <= double(hi));
        REQUIRE(std::abs(double(c.t)) <= double(hj));
        // the returned r is the separation at (s, t)
        Vec3<double> const r = dr + double(c.s) * di - double(c.t) * dj;
        REQUIRE(norm(r) == Approx(std::sqrt(double(c.dist2))).margin(tol));
        REQUIRE(std::sqrt(double(c.dist2)) <= bf + tol);
        REQUIRE(std::sqrt(double(c.dist2)) == Approx(bf).margin(2 * double(hi) / 4000 + tol));
    }
}

template <class Real> struct Case
{
    Vec3<double> r0, ui;
    double hi;
    Vec3<double> uj;
    double hj;
    double dist; // analytic
};

template <class Real> void check_case(Case<Real> const& k, double tol)
{
    auto const c = closest_points_exact(to<Real>(k.r0), to<Real>(k.ui), Real(k.hi), to<Real>(k.uj), Real(k.hj));
    INFO("r0 = " << k.r0.x << " " << k.r0.y << " " << k.r0.z << "  analytic " << k.dist << "  got "
                 << std::sqrt(double(c.dist2)) << " at s " << double(c.s) << " t " << double(c.t));
    CHECK(std::sqrt(double(c.dist2)) == Approx(k.dist).margin(tol));
    CHECK(std::abs(double(c.s)) <= k.hi);
    CHECK(std::abs(double(c.t)) <= k.hj);
    // (s, t) is a pair of points realising the distance
    Vec3<double> const r = k.r0 + double(c.s) * k.ui - double(c.t) * k.uj;
    CHECK(norm(r) == Approx(k.dist).margin(tol));
}

template <class Real> void degenerate_cases(double tol)
{
    Vec3<double> const X{1, 0, 0}, Y{0, 1, 0}, Z{0, 0, 1};
    Vec3<double> const mX{-1, 0, 0};
    std::vector<Case<Real>> const cases = {
        // exactly parallel, projections overlapping: lateral distance
        {{0.5, 0.3, 0}, X, 1, X, 1, 0.3},
        {{0.5, 0.3, 0}, X, 1, mX, 1, 0.3},  // anti-parallel
        {{0.0, 0.0, 0.7}, X, 2, X, 1, 0.7}, // one inside the other's span
        // parallel, projections disjoint: end to end
        {{3, 0.3, 0}, X, 1, X, 1, std::sqrt(1 + 0.09)},
        {{-3, 0.3, 0}, X, 1, mX, 1, std::sqrt(1 + 0.09)},
        // collinear end to end, gap and touching
        {{2.5, 0, 0}, X, 1, X, 1, 0.5},
        {{2.0, 0, 0}, X, 1, X, 1, 0.0},
        {{-2.5, 0, 0}, X, 1, mX, 1.0, 0.5},
        // crossing backbones: distance 0
        {{0, 0, 0}, X, 1, Y, 1, 0.0},
        {{0.3, -0.2, 0}, X, 1, Y, 1, 0.0},
        // skew lines, interior closest points: the line distance
        {{0.3, -0.2, 0.4}, X, 1, Y, 1, 0.4},
        // T configurations: j's end against i's side, i's end against j's side
        {{0, 1.5, 0}, X, 1, Y, 1, 0.5},
        {{1.5, 0, 0}, X, 1, Y, 1, 0.5},
        {{0.2, 0, 1.6}, Z, 0.5, X, 1, 1.1},
        // zero-length segments: sphere-rod and sphere-sphere
        {{0.4, 0.6, 0}, X, 0, X, 1, 0.6},
        {{1.4, 0.3, 0}, Y, 0, X, 1, 0.5},
        {{0.4, 0.6, 0}, X, 1, Y, 0, 0.6},
        {{0.3, -0.4, 1.2}, X, 0, Y, 0, 1.3},
        {{0, 0, 0}, X, 0, Y, 0, 0.0},
    };
    for (auto const& k : cases)
        check_case(k, tol);
    // the parallel case with the lines nearly (not exactly) parallel stays right
    for (double eps : {1e-9, 1e-7, 1e-5, 1e-3})
    {
        Vec3<double> const uj = rodrigues(X, Z, eps);
        double const bf = brute_force_distance({0.5, 0.3, 0}, X, 1, uj, 1);
        check_case(Case<Real>{{0.5, 0.3, 0}, X, 1, uj, 1, bf}, tol + 2.0 / 4000);
    }
}

template <class Real> void symmetry_in(double tol, std::uint64_t seed)
{
    scpack::init::SplitMix64 g(seed);
    for (int k = 0; k < 1000; ++k)
    {
        Vec3<Real> const ui = to<Real>(random_unit(g)), uj = to<Real>(random_unit(g));
        Real const hi = Real(3 * g.uniform()), hj = Real(3 * g.uniform());
        Vec3<Real> const r0 = to<Real>(Vec3<double>{4 * g.uniform() - 2, 4 * g.uniform() - 2, 4 * g.uniform() - 2});
        auto const a = closest_points_exact(r0, ui, hi, uj, hj);
        auto const b = closest_points_exact(-r0, uj, hj, ui, hi);
        REQUIRE(double(a.dist2) == Approx(double(b.dist2)).margin(tol));
        // the minimiser is unique away from parallel axes: mirrored parameters
        if (norm(cross(ui, uj)) > Real(0.05))
        {
            REQUIRE(double(a.s) == Approx(double(b.t)).margin(10 * tol));
            REQUIRE(double(a.t) == Approx(double(b.s)).margin(10 * tol));
        }
    }
}
} // namespace

TEST_CASE("closest points in float match the double brute force", "[geometry]")
{
    random_pairs_in<float>(2e-5, 7);
    random_pairs_in<double>(1e-12, 8);
}

TEST_CASE("closest points: degenerate configurations (analytic)", "[geometry]")
{
    SECTION("double") { degenerate_cases<double>(1e-12); }
    SECTION("float") { degenerate_cases<float>(2e-6); }
}

TEST_CASE("closest points are symmetric under exchange of the rods", "[geometry]")
{
    symmetry_in<double>(1e-12, 11);
    symmetry_in<float>(1e-5, 12);
}

// ---------------------------------------------------------------------------------------------
// Near-parallel blend.
//
// Scene: rod j along x at the origin, rod i parallel to it, offset by (1, 0.6, 0), both with
// half-length 2 and diameter 1 (overlap 0.4). Rod j is turned by theta about z. For theta > 0
// the exact minimiser sits at j's +end (s_i ~ +1), for theta < 0 at i's -end (s_i = -2): the
// lever arm, hence the torque, jumps at theta = 0. The blend pulls the location to the centre
// of the projected overlap as theta -> 0, which makes force and torque continuous.
namespace
{
struct ForceTorque
{
    Vec3<double> f, tau;
    double s;
    bool touching;
};

ForceTorque blend_scene(double theta, NearParallelParams<double> const& np)
{
    using scpack::box::PeriodicBox;
    Vec3<double> const pos[2] = {{1.0, 0.6, 0.0}, {0.0, 0.0, 0.0}};
    Vec3<double> const axis[2] = {{1, 0, 0}, {std::cos(theta), std::sin(theta), 0}};
    double const half[2] = {2.0, 2.0};
    PeriodicBox<double> box;
    box.edge = 100;
    scpack::contact::PairGeometry<double> g;
    bool const ok = scpack::contact::pair_geometry(0, 1, pos, axis, half, 1.0, box, np, g);
    ForceTorque r{{0, 0, 0}, {0, 0, 0}, 0, ok};
    if (ok)
    {
        r.f = (1.0 - g.dist) * g.normal;
        r.tau = cross(g.s_i * axis[0], r.f);
        r.s = g.s_i;
    }
    return r;
}

struct Jumps
{
    double force = 0, torque = 0;
};

Jumps max_jumps(NearParallelParams<double> const& np, int samples)
{
    Jumps j;
    ForceTorque prev{};
    for (int k = 0; k < samples; ++k)
    {
        double const theta = -0.05 + 0.1 * k / (samples - 1);
        ForceTorque const cur = blend_scene(theta, np);
        REQUIRE(cur.touching);
        if (k > 0)
        {
            j.force = std::max(j.force, norm(cur.f - prev.f));
            j.torque = std::max(j.torque, norm(cur.tau - prev.tau));
        }
        prev = cur;
    }
    return j;
}
} // namespace

TEST_CASE("near-parallel blend: force and torque continuous through theta = 0", "[geometry][blend]")
{
    struct R
    {
        NearParallelRule rule;
        double thr;
    };
    for (R const r : {R{NearParallelRule::linear_theta, 0.1}, R{NearParallelRule::smooth_theta, 0.1},
                      R{NearParallelRule::lateral_miss, 0.1}})
    {
        NearParallelParams<double> np;
        np.rule = r.rule;
        np.theta_thres = r.thr;
        Jumps const coarse = max_jumps(np, 201), fine = max_jumps(np, 2001);
        INFO("rule " << int(r.rule) << ": torque jump " << coarse.torque << " (201) " << fine.torque << " (2001)");
        // Lipschitz: the force changes by at most (a modest constant) x the step, and the
        // largest jump shrinks in proportion to the step (no discontinuity left)
        double const step_fine = 0.1 / 2000;
        CHECK(fine.torque < 100 * step_fine);
        CHECK(fine.force < 100 * step_fine);
        CHECK(fine.torque < 0.2 * coarse.torque);
        CHECK(fine.force < 0.2 * coarse.force + 1e-14);
    }
    SECTION("the exact rule shows the documented lever-arm jump")
    {
        NearParallelParams<double> np;
        np.rule = NearParallelRule::exact;
        Jumps const fine = max_jumps(np, 2001);
        // the lever arm jumps from -2 to ~ +1 (analytic): tau_z jumps by ~ 3 x 0.4 (through the
        // arbitrary s = 0 chosen at exactly theta = 0, so the largest sampled jump is 0.8)
        CHECK(fine.torque > 0.5);
        ForceTorque const a = blend_scene(-1e-4, np), b = blend_scene(1e-4, np);
        CHECK(norm(a.tau - b.tau) == Approx(1.2).margin(2e-3));
        CHECK(a.s == Approx(-2.0).margin(1e-12));
        CHECK(b.s == Approx(1.0).margin(1e-3));
        // the distance, hence |f|, is continuous (0.6 on both sides up to O(theta))
        CHECK(norm(a.f) == Approx(0.4).margin(1e-3));
        CHECK(norm(b.f) == Approx(0.4).margin(1e-3));
    }
    SECTION("at theta = 0 the blend sits at the centre of the projected overlap")
    {
        NearParallelParams<double> np; // default: linear_theta
        ForceTorque const c = blend_scene(0.0, np);
        // i spans x in [-1, 3], j spans [-2, 2]: overlap [-1, 2], centre x = 0.5, i.e. s_i = -0.5
        CHECK(c.s == Approx(-0.5).margin(1e-12));
        CHECK(norm(c.f) == Approx(0.4).margin(1e-12));
    }
}

TEST_CASE("near-parallel blend: weight and distance bounds", "[geometry][blend]")
{
    Vec3<double> const X{1, 0, 0}, Z{0, 0, 1};
    double const thr = 0.1;
    SECTION("weight vs its analytic form, and w = 1 at and above the threshold")
    {
        for (double theta : {0.0, 0.01, 0.03, 0.05, 0.0999, 0.1 * (1 + 1e-9), 0.11, 0.3, 1.0, 1.5})
        {
            Vec3<double> const uj = rodrigues(X, Z, theta);
            for (Vec3<double> const uu : {uj, -uj}) // theta uses |u_i.u_j|
            {
                NearParallelParams<double> lin{NearParallelRule::linear_theta, thr};
                NearParallelParams<double> smo{NearParallelRule::smooth_theta, thr};
                double const x = std::min(theta / thr, 1.0);
                INFO("theta " << theta);
                CHECK(exact_weight(X, 1.0, uu, 2.0, lin) == Approx(x).margin(1e-9));
                CHECK(exact_weight(X, 1.0, uu, 2.0, smo) == Approx(x * x * (3 - 2 * x)).margin(1e-9));
                // lateral miss: ((h_i + h_j)/2) sin(theta) / threshold
                NearParallelParams<double> lat{NearParallelRule::lateral_miss, 0.1};
                double const xl = std::min(1.5 * std::sin(theta) / 0.1, 1.0);
                CHECK(exact_weight(X, 1.0, uu, 2.0, lat) == Approx(xl).margin(1e-9));
                if (theta > thr)
                {
                    CHECK(exact_weight(X, 1.0, uu, 2.0, lin) == 1.0);
                    CHECK(exact_weight(X, 1.0, uu, 2.0, smo) == 1.0);
                }
            }
        }
        // exactly at the threshold (up to the rounding of the construction)
        Vec3<double> const uj = rodrigues(X, Z, thr);
        CHECK(exact_weight(X, 1.0, uj, 2.0, NearParallelParams<double>{NearParallelRule::linear_theta, thr}) ==
              Approx(1.0).margin(1e-12));
        CHECK(exact_weight(X, 1.0, uj, 2.0, NearParallelParams<double>{NearParallelRule::exact, thr}) == 1.0);
    }
    SECTION("blended distance never below the exact one; identical when w = 1")
    {
        scpack::init::SplitMix64 g(99);
        for (int k = 0; k < 3000; ++k)
        {
            Vec3<double> const ui = random_unit(g);
            Vec3<double> e = cross(ui, random_unit(g));
            e = (1 / norm(e)) * e;
            double const theta = 0.2 * g.uniform(); // both sides of the threshold
            Vec3<double> const uj = (g.uniform() < 0.5 ? 1.0 : -1.0) * rodrigues(ui, e, theta);
            double const hi = 3 * g.uniform(), hj = 3 * g.uniform();
            Vec3<double> const r0{4 * g.uniform() - 2, 4 * g.uniform() - 2, 4 * g.uniform() - 2};
            auto const ex = closest_points_exact(r0, ui, hi, uj, hj);
            for (auto rule : {NearParallelRule::linear_theta, NearParallelRule::smooth_theta, NearParallelRule::lateral_miss})
            {
                NearParallelParams<double> const np{rule, thr};
                auto const bl = closest_approach(r0, ui, hi, uj, hj, np);
                REQUIRE(bl.dist2 >= ex.dist2 * (1 - 1e-12) - 1e-15);
                REQUIRE(std::abs(bl.s) <= hi * (1 + 1e-12));
                REQUIRE(std::abs(bl.t) <= hj * (1 + 1e-12));
                // r and dist2 describe the location (s, t) used
                Vec3<double> const r = r0 + bl.s * ui - bl.t * uj;
                REQUIRE(norm(r - bl.r) < 1e-12);
                if (rule != NearParallelRule::lateral_miss && theta > thr * (1 + 1e-9))
                {
                    REQUIRE(bl.s == ex.s);
                    REQUIRE(bl.t == ex.t);
                    REQUIRE(bl.dist2 == ex.dist2);
                }
            }
        }
    }
}

#include <string>
#include <type_traits>

#include "scpack/contact/pair_rules.hpp"
#include "scpack/geometry/near_parallel_rule_name.hpp"

TEST_CASE("every near-parallel rule is evaluated by a registered pair rule that serves it", "[geometry][rules]")
{
    // A rule added to NearParallelRule (and named) but not to contact::PairRules would fall to
    // the last registered rule, which does not serve it.
    int named = 0;
    for (int v = 0; v < 64; ++v)
    {
        auto const r = static_cast<NearParallelRule>(v);
        if (std::string(to_string(r)) == "?")
            continue;
        ++named;
        bool served = false;
        scpack::contact::with_pair_rule(r, [&](auto rule) { served = decltype(rule)::serves(r); });
        INFO(to_string(r));
        CHECK(served);
    }
    CHECK(named >= 5); // exact, linear_theta, smooth_theta, lateral_miss, two_point at least
    bool two_point = false;
    scpack::contact::with_pair_rule(NearParallelRule::two_point, [&](auto rule) {
        two_point = std::is_same_v<decltype(rule), scpack::contact::TwoPointRule>;
    });
    CHECK(two_point);
}
