// The conservative near-parallel rule `two_point` (contact/two_point_rule.hpp), one pair at a
// time, against the energy written from its definition in harness/two_point_reference.hpp
// (docs/conventions.md, "The two_point rule"). Forces and torques must be central
// finite differences of that energy, over theta in [0, pi/2] with extra density near 0 and at
// exactly parallel, for overlapping, crossing and bidisperse pairs, also through the periodic
// box. Conventions as in test_forces.cpp: F_a = -dU/dR_a; rotating u by eps about the lab
// axis e gives dU/deps = -tau . e.
#include "catch_compat.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "harness/random_geometry.hpp"
#include "harness/two_point_reference.hpp"
#include "scpack/box/periodic_box.hpp"
#include "scpack/contact/two_point_rule.hpp"
#include "scpack/init/random_packing.hpp"

using scpack::Vec3;
using namespace scpack::geometry;
using scpack::contact::two_point_interaction;

using test_harness::random_unit;
using test_harness::rodrigues;

namespace
{
using test_harness::Pair;
using test_harness::kink_distance;
using test_harness::reference_energy;

scpack::contact::TwoPointResult<double> rule(Pair const& p, double angle, double k = 1.0)
{
    auto const ex = closest_points_exact(p.r0, p.ua, p.ha, p.ub, p.hb);
    return two_point_interaction(p.r0, p.ua, p.ha, p.ub, p.hb, ex, p.d, k, angle);
}

// F_a, tau_a, tau_b against central differences of the reference energy.
void check_gradient(Pair const& p, double angle, double k = 1.0)
{
    auto const r = rule(p, angle, k);
    double const U = reference_energy(p, angle, k);
    INFO("r0 " << p.r0.x << " " << p.r0.y << " " << p.r0.z << ", theta "
               << std::atan2(norm(cross(p.ua, p.ub)), std::abs(dot(p.ua, p.ub))) << ", h " << p.ha << " " << p.hb
               << ", d " << p.d << ", U " << U);
    REQUIRE(r.energy == Approx(U).epsilon(1e-12).margin(1e-15));
    double const h = 1e-6;
    double const tol = 2e-7 * (1 + norm(r.force));
    Vec3<double> const E3[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    auto dU = [&](Pair const& a, Pair const& b) {
        return (reference_energy(a, angle, k) - reference_energy(b, angle, k)) / (2 * h);
    };
    for (int c = 0; c < 3; ++c)
    {
        INFO("direction " << c);
        Pair a = p, b = p;
        a.r0 += h * E3[c];
        b.r0 -= h * E3[c];
        CHECK(r.force[c] == Approx(-dU(a, b)).margin(tol));
        a = p;
        b = p;
        a.ua = rodrigues(p.ua, E3[c], h);
        b.ua = rodrigues(p.ua, E3[c], -h);
        CHECK(r.torque_a[c] == Approx(-dU(a, b)).margin(tol));
        a = p;
        b = p;
        a.ub = rodrigues(p.ub, E3[c], h);
        b.ub = rodrigues(p.ub, E3[c], -h);
        CHECK(r.torque_b[c] == Approx(-dU(a, b)).margin(tol));
    }
    // the pair's forces have no net torque about a common origin, and none about a rod's own axis
    CHECK(norm(r.torque_a + r.torque_b + cross(p.r0, r.force)) < 1e-12 * (1 + norm(r.force)) * (1 + norm(p.r0)));
    CHECK(std::abs(dot(r.torque_a, p.ua)) < 1e-13 * (1 + norm(r.torque_a)));
    CHECK(std::abs(dot(r.torque_b, p.ub)) < 1e-13 * (1 + norm(r.torque_b)));
}

// A random touching pair with the angle drawn densely near 0 (see the test).
Pair random_pair(scpack::init::SplitMix64& g, double angle, double theta)
{
    while (true)
    {
        Pair p;
        p.ua = random_unit(g);
        Vec3<double> e = cross(p.ua, random_unit(g));
        e = (1 / norm(e)) * e;
        p.ub = (g.uniform() < 0.5 ? 1.0 : -1.0) * rodrigues(p.ua, e, theta);
        p.ha = g.uniform() < 0.05 ? 0.0 : 0.3 + 2.5 * g.uniform();
        p.hb = g.uniform() < 0.05 ? 0.0 : 0.3 + 2.5 * g.uniform();
        double const da = g.uniform() < 0.5 ? 1.0 : 1.4, db = g.uniform() < 0.5 ? 1.0 : 1.4; // bidisperse
        p.d = 0.5 * (da + db);
        // b's centre along a's axis and sideways, from deep (crossing) to grazing
        double const along = (2 * g.uniform() - 1) * (p.ha + p.hb + p.d);
        Vec3<double> side = cross(p.ua, random_unit(g));
        side = (1 / norm(side)) * side;
        double const lateral = (g.uniform() < 0.2 ? 0.1 : 1.0) * p.d * g.uniform();
        p.r0 = -(along * p.ua + lateral * side);
        auto const ex = closest_points_exact(p.r0, p.ua, p.ha, p.ub, p.hb);
        double const dist = std::sqrt(ex.dist2);
        // the energy has a cone at |r| = 0 (any distance rule does) and kinks where an interval
        // end passes a rod end: keep the finite differences off both
        if (dist < p.d && dist > 0.02 && kink_distance(p) > 1e-4)
            return p;
    }
}
} // namespace

TEST_CASE("two_point: weight C1 in theta, 1 from the angle on, dw/db its derivative", "[geometry][two_point]")
{
    Vec3<double> const X{1, 0, 0}, Z{0, 0, 1};
    double const angle = 0.1;
    for (double theta : {0.0, 1e-9, 1e-4, 0.01, 0.05, 0.0999, 0.1, 0.1001, 0.3, 1.0, pi / 2})
        for (double sgn : {1.0, -1.0})
        {
            INFO("theta " << theta << " sign " << sgn);
            Vec3<double> const ub = sgn * rodrigues(X, Z, theta);
            auto const w = scpack::contact::two_point_weight(X, ub, angle);
            double const x = std::min(1.0, theta / angle);
            CHECK(w.w == Approx(x * x * (3 - 2 * x)).margin(1e-12));
            // derivative with respect to b = u_a . u_b: central differences of w(arccos|b|)
            double const b = dot(X, ub), hb = 1e-7;
            auto wb = [&](double bb) {
                double const th = std::acos(std::min(1.0, std::abs(bb)));
                double const xx = std::min(1.0, th / angle);
                return xx * xx * (3 - 2 * xx);
            };
            if (theta > 1e-3 && std::abs(theta - angle) > 1e-3 && theta < 1.5)
                CHECK(w.dw_db == Approx((wb(b + hb) - wb(b - hb)) / (2 * hb)).epsilon(1e-5).margin(1e-6));
            if (theta > angle * (1 + 1e-9)) // the construction rounds theta = angle either way
            {
                CHECK(w.w == 1.0);
                CHECK(w.dw_db == 0.0);
            }
        }
    // the limit theta -> 0: dw/db -> -sign(b) 6 / angle^2
    CHECK(scpack::contact::two_point_weight(X, X, angle).dw_db == Approx(-600.0));
    CHECK(scpack::contact::two_point_weight(X, -1.0 * X, angle).dw_db == Approx(600.0));
}

TEST_CASE("two_point: forces and torques are -grad U on random pairs over theta in [0, pi/2]",
          "[geometry][two_point]")
{
    scpack::init::SplitMix64 g(1601);
    int near_parallel = 0;
    for (double const angle : {0.1, 0.4})
        for (int k = 0; k < 1200; ++k)
        {
            double const v = g.uniform();
            double theta;
            if (k % 10 == 0)
                theta = 0; // exactly parallel or antiparallel
            else if (v < 0.3)
                theta = 0.5 * pi * g.uniform();
            else if (v < 0.7)
                theta = 2 * angle * g.uniform();
            else
                theta = angle * std::pow(10.0, -8 * g.uniform()); // down to 1e-8 angle
            Pair const p = random_pair(g, angle, theta);
            near_parallel += theta < angle;
            check_gradient(p, angle, k % 2 ? 1.0 : 2.5);
        }
    CHECK(near_parallel > 1200);
}

TEST_CASE("two_point: exactly parallel rods feel the exact overlap (analytic)", "[geometry][two_point]")
{
    // side by side, lateral distance 0.7 along y, offset along x: every distance the rule uses
    // is the lateral one, U = k (d - 0.7)^2 / 2, the force along +y on a, acting at the centre
    // of the overlap of the two projections (where the paper's blend puts the contact)
    Vec3<double> const X{1, 0, 0};
    for (double sgn : {1.0, -1.0})
        for (double offset : {0.0, 0.8, 2.5})
        {
            INFO("sign " << sgn << " offset " << offset);
            Pair p{{offset, 0.7, 0.0}, X, sgn * X, 2.0, 1.5, 1.2};
            auto const r = rule(p, 0.1, 1.0);
            double const delta = 1.2 - 0.7;
            CHECK(r.energy == Approx(0.5 * delta * delta).epsilon(1e-14));
            CHECK(r.force.y == Approx(delta).epsilon(1e-14));
            CHECK(std::abs(r.force.x) + std::abs(r.force.z) < 1e-15);
            double const lo = std::max(-2.0, -offset - 1.5), hi = std::min(2.0, -offset + 1.5);
            double const s_c = 0.5 * (lo + hi), t_c = sgn * (s_c + offset);
            CHECK(r.s_a == Approx(s_c).margin(1e-12));
            CHECK(r.s_b == Approx(t_c).margin(1e-12));
            CHECK(norm(r.torque_a - cross(s_c * X, r.force)) < 1e-14);
            CHECK(norm(r.torque_b - cross(t_c * p.ub, -1.0 * r.force)) < 1e-14);
            check_gradient(p, 0.1);
        }
    // crossing at theta = 0.05 (|r| = 0.01): finite and repulsive; the exact term pushes along
    // u_a x u_b, the end terms (half the energy here) sideways
    Vec3<double> const ub = rodrigues(X, {0, 0, 1}, 0.05);
    Pair p{{0.0, 0.0, 0.01}, X, ub, 2.0, 2.0, 1.0};
    auto const r = rule(p, 0.1);
    CHECK(std::isfinite(norm(r.force)));
    CHECK(r.force.z > 0.4);
    check_gradient(p, 0.1);
}

TEST_CASE("two_point: the energy is continuous as the projected interval empties and at touching",
          "[geometry][two_point]")
{
    // rod b slides along a's axis from side by side to end to end and apart, at several angles;
    // U and the force must change by at most (a modest constant) x the step
    Vec3<double> const X{1, 0, 0}, Z{0, 0, 1};
    for (double theta : {0.0, 0.02, 0.06, 0.12})
        for (double angle : {0.1})
        {
            Vec3<double> const ub = rodrigues(X, Z, theta);
            int const m = 40000;
            double prevU = 0, maxdU = 0, maxdF = 0;
            Vec3<double> prevF{0, 0, 0};
            double const step = 8.0 / m;
            for (int k = 0; k <= m; ++k)
            {
                double const x = -1.0 - step * k; // a at x, b at the origin: from overlapping to apart
                Pair p{{x, 0.6, 0.2}, X, ub, 2.0, 1.5, 1.0};
                auto const ex = closest_points_exact(p.r0, p.ua, p.ha, p.ub, p.hb);
                double U = 0;
                Vec3<double> F{0, 0, 0};
                if (ex.dist2 < 1.0)
                {
                    auto const r = rule(p, angle);
                    U = r.energy;
                    F = r.force;
                    REQUIRE(U == Approx(reference_energy(p, angle)).epsilon(1e-12).margin(1e-15));
                }
                else
                    REQUIRE(reference_energy(p, angle) == 0.0);
                if (k > 0)
                {
                    maxdU = std::max(maxdU, std::abs(U - prevU));
                    maxdF = std::max(maxdF, norm(F - prevF));
                }
                prevU = U;
                prevF = F;
            }
            INFO("theta " << theta << ": max |dU| " << maxdU << ", max |dF| " << maxdF << " per step " << step);
            CHECK(maxdU < 2 * step);
            // the force is continuous up to the small jumps where an interval end passes a rod end
            CHECK(maxdF < 20 * step + 0.25 * theta);
        }
}

TEST_CASE("two_point: force and torque continuous through theta = 0, C1 energy", "[geometry][two_point]")
{
    // the blend test's scene (test_geometry.cpp): rod b turned by theta about z through 0;
    // the exact rule's lever arm jumps there, this rule's force and torque do not
    Vec3<double> const X{1, 0, 0}, Z{0, 0, 1};
    auto at = [&](double theta) {
        Pair p{{1.0, 0.6, 0.0}, X, rodrigues(X, Z, theta), 2.0, 2.0, 1.0};
        return rule(p, 0.1);
    };
    auto jumps = [&](int m, double& jump_f, double& jump_t) {
        jump_f = jump_t = 0;
        auto prev = at(-0.05);
        for (int k = 1; k < m; ++k)
        {
            auto const cur = at(-0.05 + 0.1 * k / (m - 1));
            jump_f = std::max(jump_f, norm(cur.force - prev.force));
            jump_t = std::max(jump_t, norm(cur.torque_a - prev.torque_a) + norm(cur.torque_b - prev.torque_b));
            prev = cur;
        }
    };
    double cf, ct, ff, ft;
    jumps(201, cf, ct);
    jumps(2001, ff, ft);
    INFO("largest force change " << cf << " / " << ff << ", torque change " << ct << " / " << ft
                                 << " at 201 / 2001 samples");
    // no discontinuity left: the largest change shrinks in proportion to the step
    CHECK(ff < 0.2 * cf);
    CHECK(ft < 0.2 * ct);
    CHECK(ft < 100 * 0.1 / 2000);
    // the exact rule's torque jumps by ~1.2 here (test_geometry.cpp); this one's is smooth:
    // the one-sided derivatives of the torque agree at theta = 0
    auto const m1 = at(-1e-4), z = at(0.0), p1 = at(1e-4);
    CHECK(norm((p1.torque_a - z.torque_a) - (z.torque_a - m1.torque_a)) < 1e-5);
}

TEST_CASE("two_point: force continuous where an interval end passes a rod end (the C1 clamp)",
          "[geometry][two_point]")
{
    // rod a along x (h 2), rod b turned by +-0.05 rad about z (h 1), 0.6 to either side, slid
    // along x through the point where the upper end of b's projection onto a's axis passes a's
    // end (r0.x = x_k). A hard clamp puts a jump of (1 - w)/4 k delta (n . u_a) in the force
    // there; the C1 clamp leaves none. The rule's force and torques are also checked against
    // the reference energy's finite differences across the band, the old kink included.
    Vec3<double> const X{1, 0, 0}, Z{0, 0, 1};
    double const ha = 2.0, hb = 1.0;
    double const eps = scpack::contact::end_clamp_width(ha, 1.0);
    for (double theta : {0.05, -0.05})
        for (double side : {0.6, -0.6})
        {
            Vec3<double> const ub = rodrigues(X, Z, theta);
            double const x_k = hb * std::cos(theta) - ha;
            auto pair_at = [&](double x) { return Pair{{x, side, 0.0}, X, ub, ha, hb, 1.0}; };
            auto jump = [&](int m) {
                double j = 0;
                auto prev = rule(pair_at(x_k - 0.3), 0.1);
                for (int k = 1; k < m; ++k)
                {
                    auto const cur = rule(pair_at(x_k - 0.3 + 0.6 * k / (m - 1)), 0.1);
                    j = std::max(j, norm(cur.force - prev.force) + norm(cur.torque_a - prev.torque_a));
                    prev = cur;
                }
                return j;
            };
            double const coarse = jump(201), fine = jump(2001);
            INFO("theta " << theta << ", side " << side << ": largest change of force + torque " << coarse
                          << " at 201 samples, " << fine << " at 2001");
            REQUIRE(rule(pair_at(x_k), 0.1).energy > 0);
            CHECK(fine < 0.2 * coarse);
            for (double off : {-1.5, -1.0, -0.5, 0.0, 0.3, 1.0, 1.5})
                check_gradient(pair_at(x_k + off * eps), 0.1);
        }
}

TEST_CASE("two_point: w = 1 from the angle on gives the exact contact, bit for bit", "[geometry][two_point]")
{
    scpack::init::SplitMix64 g(7);
    for (int k = 0; k < 500; ++k)
    {
        Pair const p = random_pair(g, 0.1, 0.1 + 1.4 * g.uniform());
        auto const ex = closest_points_exact(p.r0, p.ua, p.ha, p.ub, p.hb);
        auto const r = rule(p, 0.1, 1.5);
        double const dist = std::sqrt(ex.dist2);
        Vec3<double> const f = (1.5 * (p.d - dist)) * contact_normal(ex.r, dist, p.ua, p.ub);
        REQUIRE(r.force.x == f.x);
        REQUIRE(r.force.y == f.y);
        REQUIRE(r.force.z == f.z);
        REQUIRE(r.s_a == ex.s);
        REQUIRE(r.s_b == ex.t);
        REQUIRE(r.energy == 0.5 * 1.5 * (p.d - dist) * (p.d - dist));
    }
}

TEST_CASE("two_point: end or side from the force-weighted location", "[geometry][two_point]")
{
    using scpack::contact::end_flag;
    Vec3<double> const X{1, 0, 0}, Z{0, 0, 1};
    for (double theta : {0.0, 0.01, 0.05})
    {
        INFO("theta " << theta);
        // side by side, offset by 1 (a spans [-1, 3], b [-2, 2]): a side contact, as the
        // paper's blend calls it (the exact closest points sit at an end for theta > 0)
        Pair side{{1.0, 0.8, 0.0}, X, rodrigues(X, Z, theta), 2.0, 2.0, 1.0};
        auto const rs = rule(side, 0.1);
        CHECK(end_flag(rs.s_a, 2.0) == 0);
        CHECK(end_flag(rs.s_b, 2.0) == 0);
    }
    for (double theta : {0.12, 0.2, 0.3})
    {
        INFO("theta " << theta);
        // a's -end over b's side, the rest of the overlap interval apart: at a's end, on b's
        // side. b along x at the origin, a turned away so that only its -end reaches b
        Vec3<double> const ua = rodrigues(X, Z, theta);
        Vec3<double> const tip{0.5, 0.85, 0.0};
        Pair end{tip + 2.0 * ua, ua, X, 2.0, 2.0, 1.0};
        auto const re = rule(end, 0.4);
        REQUIRE(re.energy > 0);
        REQUIRE(scpack::contact::two_point_weight(ua, X, 0.4).w < 1);
        CHECK(end_flag(re.s_a, 2.0) == -1);
        CHECK(end_flag(re.s_b, 2.0) == 0);
    }
}

TEST_CASE("two_point: the pair in the periodic box, mirrored for the other rod", "[geometry][two_point]")
{
    // across a Lees-Edwards face: the same result as the bare pair at the minimum image,
    // f_ba = -f_ab bit for bit, each rod gets its own torque
    scpack::box::PeriodicBox<double> box;
    box.edge = 20;
    box.strain = 0.3;
    scpack::init::SplitMix64 g(3);
    for (int k = 0; k < 200; ++k)
    {
        Pair const p = random_pair(g, 0.2, 0.3 * g.uniform());
        Vec3<double> const pb{19.9, 0.05 + 0.1 * g.uniform(), 19.8};
        Vec3<double> pos[2] = {box.wrap(pb + p.r0), pb};
        Vec3<double> const axis[2] = {p.ua, p.ub};
        double const half[2] = {p.ha, p.hb};
        scpack::contact::PairContact<double> cab, cba;
        REQUIRE(scpack::contact::two_point_pair(0, 1, pos, axis, half, p.d, box, 1.0, 0.2, cab));
        REQUIRE(scpack::contact::two_point_pair(1, 0, pos, axis, half, p.d, box, 1.0, 0.2, cba));
        REQUIRE(norm(cab.com_sep - p.r0) < 1e-12);
        auto const r = rule(p, 0.2);
        CHECK(cab.energy == Approx(r.energy).epsilon(1e-9));
        CHECK(norm(cab.force - r.force) < 1e-9 * (1 + norm(r.force)));
        CHECK(norm(cab.torque - r.torque_a) < 1e-9 * (1 + norm(r.torque_a)));
        CHECK(norm(cba.torque - r.torque_b) < 1e-9 * (1 + norm(r.torque_b)));
        REQUIRE(cab.force.x == -cba.force.x);
        REQUIRE(cab.force.y == -cba.force.y);
        REQUIRE(cab.force.z == -cba.force.z);
        REQUIRE(cab.energy == cba.energy);
        REQUIRE(cab.s_i == cba.s_j);
    }
}
