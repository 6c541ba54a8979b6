// Moduli: the least-squares fits (analysis/), and K, mu from the protocols against closed
// forms (fcc crystal) and the properties a disordered packing above jamming must have.
// Host compilers only (Eigen).
#include <cmath>
#include <vector>

#include "catch_compat.hpp"
#include "harness/scenes.hpp"
#include "harness/test_backend.hpp"
#include "scpack/analysis/modulus_fit.hpp"
#include "scpack/init/random_packing.hpp"
#include "scpack/minimize/minimizer.hpp"
#include "scpack/protocol/quasistatic_response.hpp"

using namespace scpack;

TEST_CASE("line fit: slope, intercept, errors and R^2 from the textbook sums", "[fit]")
{
    std::vector<double> x, y;
    double const noise[7] = {0.3, -0.1, 0.2, -0.4, 0.1, 0.05, -0.15};
    for (int k = 0; k < 7; ++k)
    {
        x.push_back(1e-5 * k); // strains as small as the protocol's
        y.push_back(2.0 + 3e4 * x.back() + 1e-2 * noise[k]);
    }
    // independent: the centred sums
    double xm = 0, ym = 0;
    for (int k = 0; k < 7; ++k)
        xm += x[k] / 7, ym += y[k] / 7;
    double sxx = 0, sxy = 0, syy = 0;
    for (int k = 0; k < 7; ++k)
        sxx += (x[k] - xm) * (x[k] - xm), sxy += (x[k] - xm) * (y[k] - ym), syy += (y[k] - ym) * (y[k] - ym);
    double const b = sxy / sxx, a = ym - b * xm;
    double ssr = 0;
    for (int k = 0; k < 7; ++k)
        ssr += (y[k] - a - b * x[k]) * (y[k] - a - b * x[k]);
    auto const f = analysis::fit_line(x, y);
    CHECK(f.slope == Approx(b).epsilon(1e-10));
    CHECK(f.intercept == Approx(a).epsilon(1e-12));
    CHECK(f.slope_err == Approx(std::sqrt(ssr / 5 / sxx)).epsilon(1e-8));
    CHECK(f.r2 == Approx(1 - ssr / syy).epsilon(1e-10));
    CHECK(f.points == 7);
    CHECK_THROWS(analysis::fit_line({1, 1}, {0, 1}));
}

TEST_CASE("modulus fit: the elastic branch ends at the first broken contact or stress drop", "[fit]")
{
    std::vector<analysis::StrainPoint> pts;
    pts.push_back({0, 1.0, 0.5, 0, 0});
    for (int k = 1; k <= 8; ++k)
    {
        double s = 1.0 + 0.1 * k;
        long long broken = 0;
        if (k == 5) // a rearrangement: a contact breaks and the stress drops
            s = 1.2, broken = 2;
        pts.push_back({1e-5 * k, s, 0.5 + 0.05 * k, 1, broken});
    }
    auto const f = analysis::fit_modulus(pts);
    CHECK(f.first_rearranged == 5);
    CHECK(f.n_fit == 5); // the start and steps 1-4
    CHECK(f.modulus == Approx(0.1 / 1e-5).epsilon(1e-9));
    CHECK(f.side == Approx(0.05 / 1e-5).epsilon(1e-9));
    CHECK(f.r2 == Approx(1.0));
    // a stress drop alone, with no broken contact, also ends it
    pts[3].stress = pts[2].stress - 1e-9;
    CHECK(analysis::fit_modulus(pts).first_rearranged == 3);
}

namespace
{

template <class M> analysis::ModulusFit modulus(protocol::QuasistaticResponse<M>& r, box::Deformation kind)
{
    return analysis::fit_modulus(protocol::strain_points(r.run(kind)));
}

} // namespace

TEST_CASE("fcc crystal: K and mu equal their closed forms in the overlap", "[moduli]")
{
    // Affine response of the cube-aligned fcc crystal, nearest-neighbour distance a, overlap
    // delta = d - a, k_n = 1, number density sqrt(2) / a^3:
    //   p = 2 sqrt(2) delta / a^2,  K = dp/dgamma = (2 sqrt(2) / 3) (a + 2 delta) / a^2,
    //   mu = d sigma / d gamma (x += gamma y) = (sqrt(2) / 2) (d - 4 delta) / a^2.
    double const a = 0.98, delta = 1.0 - a;
    minimize::MinimizeParams<double> prm;
    prm = protocol::response_minimize_params(prm, 1e-6);
    minimize::Minimizer<TestBackend> m(make_test_backend(), test_harness::fcc_crystal(a, 3), prm);
    protocol::QuasistaticResponse<decltype(m)> r(m, {});
    auto const K = modulus(r, box::Deformation::bulk);
    auto const mu = modulus(r, box::Deformation::shear);
    CHECK(r.start().p == Approx(2 * std::sqrt(2.0) * delta / (a * a)).epsilon(1e-9));
    // the fit's slope over 8 steps of 1e-5 differs from the derivative at 0 by O(gamma)
    CHECK(K.modulus == Approx(2 * std::sqrt(2.0) / 3 * (a + 2 * delta) / (a * a)).epsilon(1e-3));
    CHECK(mu.modulus == Approx(std::sqrt(2.0) / 2 * (1.0 - 4 * delta) / (a * a)).epsilon(1e-3));
    CHECK(K.n_fit == 9);
    CHECK(mu.n_fit == 9);
    CHECK(K.first_rearranged == -1);
    CHECK(K.r2 > 0.999999);
    // every fcc contact is at the "end" of a sphere (l = 0): no side contacts, K_s = 0
    CHECK(std::abs(K.side) < 1e-12);
}

TEST_CASE("disordered packing above jamming: K > mu > 0, central estimates independent of dgamma within errors", "[moduli]")
{
    init::RandomPackingSpec spec;
    spec.n = 128, spec.alpha = 2, spec.large_fraction = 0, spec.phi = 0.75, spec.seed = 1;
    // the C1 near-parallel weight: at this scene the paper's linear blend floors at residuals
    // of ~2e-4 (benchmarks/RESULTS_physics.md, moduli), far above what a modulus needs
    minimize::MinimizeParams<double> prm;
    prm.contact.near_parallel.rule = geometry::NearParallelRule::smooth_theta;
    prm = protocol::response_minimize_params(prm, 1e-6);
    minimize::Minimizer<TestBackend> m(make_test_backend(), init::random_packing(spec), prm);
    REQUIRE(m.minimize().status == minimize::Status::converged);
    // Both strain signs (the central estimate): a one-sided fit's slope carries the curvature
    // of p(gamma) over its range (measured here: 2.8e-4 relative between dgamma and dgamma/2,
    // 5 of its standard errors), the central one cancels it.
    protocol::ResponseParams rp;
    rp.both_signs = true;
    protocol::QuasistaticResponse<decltype(m)> r(m, rp);
    auto const K = modulus(r, box::Deformation::bulk);
    auto const mu = modulus(r, box::Deformation::shear);
    rp.dgamma /= 2; // from the same start (r leaves m deformed): the same packing, minimised again
    minimize::Minimizer<TestBackend> m2(make_test_backend(), init::random_packing(spec), prm);
    REQUIRE(m2.minimize().status == minimize::Status::converged);
    protocol::QuasistaticResponse<decltype(m2)> half(m2, rp);
    auto const K2 = modulus(half, box::Deformation::bulk);
    auto const mu2 = modulus(half, box::Deformation::shear);
    INFO("K " << K.modulus << " +- " << K.modulus_err << " (" << K.note << "), half dgamma " << K2.modulus << " +- "
              << K2.modulus_err);
    INFO("mu " << mu.modulus << " +- " << mu.modulus_err << " (" << mu.note << "), half dgamma " << mu2.modulus
               << " +- " << mu2.modulus_err);
    CHECK(K.modulus > 0);
    CHECK(mu.modulus > 0);
    CHECK(mu.modulus < K.modulus);
    CHECK(K.n_fit == 17); // no rearrangement in either direction
    CHECK(mu.n_fit == 17);
    CHECK(std::abs(K.modulus - K2.modulus) <= 3 * std::hypot(K.modulus_err, K2.modulus_err));
    CHECK(std::abs(mu.modulus - mu2.modulus) <= 3 * std::hypot(mu.modulus_err, mu2.modulus_err));
}
