// Scaling collapse (analysis/scaling_collapse.hpp): planted exponents come back, the reported
// optimum is a minimum of an independently written collapse measure, and a collapse without
// overlap is refused.
#include "catch_compat.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "scpack/analysis/scaling_collapse.hpp"

using namespace scpack::analysis;

namespace
{

// The master curve: u^2.5 at small u, u at large u (the shape the paper reports for <delta^2>).
double master(double u) { return std::pow(u, 2.5) / (1 + std::pow(u, 1.5)); }

// y = alpha^-b F(x alpha^a) at 14 log-spaced u per alpha over [0.03, 30], each alpha's grid
// shifted so that no two alphas share a u; noise: a factor exp(noise * N(0,1)).
std::vector<CollapsePoint> planted(double a, double b, double noise, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> gauss;
    std::vector<CollapsePoint> pts;
    double const alphas[] = {10, 20, 40};
    for (int g = 0; g < 3; ++g)
        for (int k = 0; k < 14; ++k)
        {
            double const lu = std::log(0.03) + (k + g / 3.0) * std::log(1000.0) / 14;
            double const u = std::exp(lu), al = alphas[g];
            double const x = u * std::pow(al, -a);
            double const y = std::pow(al, -b) * master(u) * std::exp(noise * gauss(rng));
            pts.push_back({al, x, y});
        }
    return pts;
}

// The collapse measure written again from its definition, naively: every point against every
// other alpha's curve, the neighbours found by a linear scan.
double measure_brute(std::vector<CollapsePoint> const& pts, double a, double b, long long& terms)
{
    double sum = 0;
    terms = 0;
    for (auto const& p : pts)
    {
        double const X = std::log(p.x) + a * std::log(p.alpha), Y = std::log(p.y) + b * std::log(p.alpha);
        for (double other : {10.0, 20.0, 40.0, 1.0, 2.0, 4.0, 8.0})
        {
            if (other == p.alpha)
                continue;
            // the other curve's neighbours of X: largest X below, smallest above
            double xl = -INFINITY, yl = 0, xh = INFINITY, yh = 0;
            bool any = false;
            for (auto const& q : pts)
            {
                if (q.alpha != other)
                    continue;
                any = true;
                double const Xq = std::log(q.x) + a * std::log(q.alpha), Yq = std::log(q.y) + b * std::log(q.alpha);
                if (Xq <= X && Xq > xl)
                    xl = Xq, yl = Yq;
                if (Xq >= X && Xq < xh)
                    xh = Xq, yh = Yq;
            }
            if (!any || !std::isfinite(xl) || !std::isfinite(xh))
                continue;
            double const Yo = xh > xl ? yl + (X - xl) / (xh - xl) * (yh - yl) : yl;
            sum += (Y - Yo) * (Y - Yo), ++terms;
        }
    }
    return sum / double(terms);
}

} // namespace

TEST_CASE("collapse: planted a = b = 3 without noise come back", "[collapse]")
{
    CollapseOptions o;
    o.bootstrap = 0;
    CollapseFit const f = fit_collapse(planted(3, 3, 0, 1), o);
    REQUIRE(f.ok);
    CHECK(f.groups == 3);
    CHECK(f.points == 42);
    CHECK(!f.a_at_edge);
    // the residual left is the linear interpolation of a curved master curve: small
    CHECK(f.a == Approx(3).margin(0.02));
    CHECK(f.b == Approx(3).margin(0.05));
    CHECK(f.measure < 1e-3);
}

TEST_CASE("collapse: noisy planted exponents within the bootstrap errors", "[collapse]")
{
    for (auto [a, b] : {std::pair{3.0, 3.0}, std::pair{1.5, 0.9}})
    {
        CollapseOptions o;
        o.bootstrap = 200;
        CollapseFit const f = fit_collapse(planted(a, b, 0.03, 7), o);
        REQUIRE(f.ok);
        REQUIRE(f.a_err);
        REQUIRE(f.b_err);
        INFO("a " << f.a << " +- " << *f.a_err << ", b " << f.b << " +- " << *f.b_err);
        CHECK(f.bootstrap_ok >= 190);
        CHECK(*f.a_err > 0);
        CHECK(*f.a_err < 0.2); // errors small enough that "within" means something
        CHECK(*f.b_err < 0.3);
        CHECK(std::abs(f.a - a) <= 3 * *f.a_err);
        CHECK(std::abs(f.b - b) <= 3 * *f.b_err);
    }
}

TEST_CASE("collapse: the optimum is a minimum of the measure written independently", "[collapse]")
{
    auto const pts = planted(3, 3, 0.03, 11);
    CollapseOptions o;
    o.bootstrap = 0;
    CollapseFit const f = fit_collapse(pts, o);
    REQUIRE(f.ok);
    long long terms = 0;
    double const S = measure_brute(pts, f.a, f.b, terms);
    CHECK(S == Approx(f.measure).epsilon(1e-9));
    CHECK(terms == f.terms);
    for (double da : {-0.05, 0.0, 0.05})
        for (double db : {-0.05, 0.0, 0.05})
        {
            if (da == 0 && db == 0)
                continue;
            long long t = 0;
            CHECK(measure_brute(pts, f.a + da, f.b + db, t) > S);
        }
}

TEST_CASE("collapse: a fixed a fits b alone (mu = alpha^-2 dz)", "[collapse]")
{
    std::vector<CollapsePoint> pts;
    for (double al : {10.0, 20.0, 40.0})
        for (int k = 0; k < 6; ++k)
        {
            double const dz = 0.05 * std::pow(2.0, k + al / 40.0);
            pts.push_back({al, dz, 0.3 * dz / (al * al)});
        }
    CollapseOptions o;
    o.fixed_a = 0.0;
    o.bootstrap = 50;
    CollapseFit const f = fit_collapse(pts, o);
    REQUIRE(f.ok);
    CHECK(f.a == 0);
    CHECK(f.b == Approx(2).margin(1e-9)); // a power law is a straight line in logs: exact
    INFO("measure " << f.measure << " b " << f.b);
    CHECK(f.measure < 1e-24);
    REQUIRE(f.b_err);
    CHECK(*f.b_err < 1e-9);
}

TEST_CASE("collapse: refused without overlap, with one alpha, or with a non-positive value", "[collapse]")
{
    CollapseOptions o;
    o.bootstrap = 0;
    o.fixed_a = 0.0;
    // two alphas whose x ranges are disjoint at a = 0
    std::vector<CollapsePoint> apart = {{10, 1, 1}, {10, 2, 2}, {10, 3, 3}, {20, 10, 1}, {20, 20, 2}, {20, 30, 3}};
    CollapseFit f = fit_collapse(apart, o);
    CHECK(!f.ok);
    CHECK(f.reason.find("overlap") != std::string::npos);
    std::vector<CollapsePoint> one = {{10, 1, 1}, {10, 2, 2}, {10, 3, 3}};
    f = fit_collapse(one, o);
    CHECK(!f.ok);
    CHECK(f.reason.find("2 alphas") != std::string::npos);
    one.push_back({20, 1, -1});
    f = fit_collapse(one, o);
    CHECK(!f.ok);
    CHECK(f.reason.find("positive") != std::string::npos);
}

TEST_CASE("collapse: at fixed a and b the measure is the brute-force one, nothing fitted", "[collapse]")
{
    // planted at a = b = 3 with noise; measured at the paper's exponents and at wrong ones
    auto const pts = planted(3, 3, 0.05, 11);
    for (auto [a, b] : {std::pair{3.0, 3.0}, std::pair{2.5, 2.0}})
    {
        CollapseOptions o;
        o.bootstrap = 0;
        o.fixed_a = a, o.fixed_b = b;
        CollapseFit const f = fit_collapse(pts, o);
        REQUIRE(f.ok);
        CHECK(f.a == a);
        CHECK(f.b == b);
        long long terms = 0;
        double const S = measure_brute(pts, a, b, terms);
        CHECK(f.terms == terms);
        CHECK(f.measure == Approx(S).epsilon(1e-12));
    }
    // the planted exponents collapse better than wrong ones
    CollapseOptions o;
    o.bootstrap = 0;
    o.fixed_a = 3.0, o.fixed_b = 3.0;
    double const right = fit_collapse(pts, o).measure;
    o.fixed_a = 2.5, o.fixed_b = 2.0;
    CHECK(fit_collapse(pts, o).measure > 10 * right);
}

TEST_CASE("collapse: groups that barely overlap are refused with the reason", "[collapse]")
{
    // at a = 0: alpha 10 and 20 overlap by 3 and 2 points, alpha 40 reaches into the others'
    // x ranges with one point only
    std::vector<CollapsePoint> touching = {{10, 1, 1},     {10, 2, 2},     {10, 3, 3},   {10, 4, 4},
                                           {10, 5, 5},     {10, 6, 6},     {20, 3.5, 3.5}, {20, 4.5, 4.5},
                                           {20, 10, 10},   {20, 20, 20},   {40, 5.5, 5.5}, {40, 50, 50},
                                           {40, 60, 60},   {40, 70, 70}};
    CollapseOptions o;
    o.bootstrap = 0;
    o.fixed_a = 0.0;
    o.min_overlap_fraction = 0.1;
    CollapseFit f = fit_collapse(touching, o);
    CHECK(!f.ok);
    CHECK(f.reason.find("barely overlap") != std::string::npos);
    CHECK(f.reason.find("alpha 40 has 1 point") != std::string::npos);
    o.min_group_overlap = 1; // what the fit accepted before
    f = fit_collapse(touching, o);
    CHECK(f.ok);
}
