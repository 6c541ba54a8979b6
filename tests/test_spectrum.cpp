// The spectrum of the dynamical matrix (linear_response/spectrum.hpp) against closed forms:
// two spheres in contact (a normal mode at 2k/m, two transverse modes softened by the contact
// force to -2f/(m r), the rest zero), and a rod between two spheres pressed on its end caps,
// where its moment of inertia enters. Packings: tests/test_zero_modes.cpp.
#include <algorithm>
#include <cmath>
#include <vector>

#include "catch_compat.hpp"
#include "harness/pair_sum.hpp"
#include "harness/scenes.hpp"
#include "scpack/geometry/spherocylinder.hpp"
#include "scpack/linear_response/spectrum.hpp"

using namespace scpack;
using test_harness::Rods;

namespace
{
linear_response::Spectrum spectrum_of(Rods const& s, contact::ContactParams<double> const& prm, double mass)
{
    Packing<double> const pk = test_harness::to_packing(s);
    auto const sum = test_harness::pair_sum(pk, test_harness::axes_of(pk), prm);
    return linear_response::spectrum(pk, sum.records, prm, mass);
}
} // namespace

TEST_CASE("spectrum: two spheres in contact, closed forms", "[linear_response][spectrum]")
{
    double const k = 1.7, mass = 2.5, r = 0.9; // overlap 0.1 of unit diameters
    Rods s;
    s.L = 20;
    s.gamma = 0;
    s.pos = {{5, 5, 5}, {5 + r * 0.6, 5 + r * 0.8, 5}};
    s.axis = {{0, 0, 1}, {1, 0, 0}};
    s.diam = {1, 1};
    s.half = {0, 0};
    contact::ContactParams<double> prm;
    prm.k_n = k;
    for (auto rule : {geometry::NearParallelRule::exact, geometry::NearParallelRule::smooth_theta,
                      geometry::NearParallelRule::two_point})
    {
        prm.near_parallel.rule = rule;
        auto const sp = spectrum_of(s, prm, mass);
        REQUIRE(sp.omega2.size() == 10);
        double const f = k * (1 - r);
        // ascending: the two transverse modes, seven zeros, the normal mode
        CHECK(sp.omega2[0] == Approx(-2 * f / (mass * r)).epsilon(1e-12));
        CHECK(sp.omega2[1] == Approx(-2 * f / (mass * r)).epsilon(1e-12));
        for (int m = 2; m < 9; ++m)
            CHECK(std::abs(sp.omega2[m]) < 1e-14);
        CHECK(sp.omega2[9] == Approx(2 * k / mass).epsilon(1e-12));
        CHECK(sp.zero_modes == 7);
        CHECK(sp.negative_modes == 2);
        // 3 translations, and the turns of two spheres
        CHECK(sp.predicted.modes() == 7);
        CHECK(sp.predicted.turning == 2);
        CHECK(sp.predicted_in_null_space > 1 - 1e-12);
        // the normal mode moves the centres only
        CHECK(sp.weights[9].rotation < 1e-20);
        CHECK(sp.weights[9].sliding + sp.weights[9].transverse == Approx(1).epsilon(1e-12));
    }
}

TEST_CASE("spectrum: a rod turning on a sphere at its end, the moment of inertia", "[linear_response][spectrum]")
{
    // A rod along x (half length h) with two spheres pressed on its end caps from +-z: the
    // turn about y moves the cap contacts along z by +-h theta, so with the spheres held (a very
    // heavy pair) its frequency is omega^2 = 2 k h^2 / I_perp to leading order; the spheres'
    // contact forces add pre-stress terms of order f (checked against k/f -> infinity).
    double const h = 1.5, mass = 1.0;
    for (double overlap : {1e-3, 1e-4})
    {
        Rods s;
        s.L = 20;
        s.gamma = 0;
        double const gap = 1 - overlap; // centre distance from the cap's centre
        s.pos = {{5, 5, 5}, {5 + h, 5, 5 + gap}, {5 - h, 5, 5 - gap}};
        s.axis = {{1, 0, 0}, {1, 0, 0}, {1, 0, 0}};
        s.diam = {1, 1, 1};
        s.half = {h, 0, 0};
        contact::ContactParams<double> prm;
        prm.k_n = 1;
        prm.near_parallel.rule = geometry::NearParallelRule::exact;
        Packing<double> const pk = test_harness::to_packing(s);
        auto const sum = test_harness::pair_sum(pk, test_harness::axes_of(pk), prm);
        REQUIRE(sum.records.size() == 2);
        auto const sp = linear_response::spectrum(pk, sum.records, prm, mass);
        double const inertia = geometry::sc_inertia(mass, 1.0, 2 * h).perpendicular;
        // The rod's z translation z_r and turn t about y against the spheres' z_1, z_2: with
        // the cap centres at z_r -+ h t, the contact overlaps change by a_1 = z_1 - z_r + h t
        // and a_2 = z_r + h t - z_2, so U = (k/2)(a_1^2 + a_2^2) and K = v_1 v_1^T + v_2 v_2^T.
        Eigen::Vector4d const v1{-1, h, 1, 0}, v2{1, h, 0, -1};
        Eigen::Matrix4d const K = v1 * v1.transpose() + v2 * v2.transpose();
        Eigen::Vector4d const minv{1 / mass, 1 / inertia, 1 / mass, 1 / mass};
        Eigen::Matrix4d const Dm = minv.cwiseSqrt().asDiagonal() * K * minv.cwiseSqrt().asDiagonal();
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> e(Dm);
        // the contact forces f = k overlap add pre-stress terms O(f h^2 / I): compare to that
        int stiff = 0;
        for (int c = 0; c < 4; ++c)
        {
            double const w2 = e.eigenvalues()[c];
            if (w2 < 0.1)
                continue;
            ++stiff;
            double best = 1e300;
            for (std::size_t m = 0; m < sp.omega2.size(); ++m)
                best = std::min(best, std::abs(sp.omega2[m] - w2));
            INFO("closed form " << w2 << ", overlap " << overlap);
            CHECK(best < 20 * overlap);
        }
        CHECK(stiff == 2); // two contacts: rank 2
        // the rest are pre-stress modes, O(f)
        int soft = 0;
        for (std::size_t m = 0; m < sp.omega2.size(); ++m)
            soft += std::abs(sp.omega2[m]) < 20 * overlap;
        CHECK(soft == 15 - 2);
    }
}
