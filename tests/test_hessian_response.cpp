// Moduli from the Hessian (linear_response/hessian_moduli.hpp) against the quasistatic
// protocols on the same packing: two independent methods (a strain step and a minimisation per
// point, fitted; against a linear solve at zero strain). Host compilers only (Eigen).
#include <cmath>

#include "catch_compat.hpp"
#include "harness/test_backend.hpp"
#include "scpack/analysis/modulus_fit.hpp"
#include "scpack/init/random_packing.hpp"
#include "scpack/linear_response/hessian_moduli.hpp"
#include "scpack/minimize/minimizer.hpp"
#include "scpack/observables/contact_stats.hpp"
#include "scpack/protocol/quasistatic_response.hpp"

using namespace scpack;

TEST_CASE("Hessian moduli equal the quasistatic protocols' on a disordered packing above jamming", "[linear_response]")
{
    for (auto rule : {geometry::NearParallelRule::smooth_theta, geometry::NearParallelRule::two_point})
    {
        INFO("rule " << int(rule));
        init::RandomPackingSpec spec;
        spec.n = 128, spec.alpha = 2, spec.large_fraction = 0, spec.phi = 0.75, spec.seed = 1;
        minimize::MinimizeParams<double> prm;
        prm.contact.near_parallel.rule = rule;
        prm = protocol::response_minimize_params(prm, 1e-6);
        minimize::Minimizer<TestBackend> m(make_test_backend(), init::random_packing(spec), prm);
        REQUIRE(m.minimize().status == minimize::Status::converged);
        auto const packing = m.packing();
        auto const contacts = m.contacts();
        auto const o = observables::compute_observables(packing, contacts, prm.contact.k_n);
        auto const h = linear_response::hessian_moduli(packing, contacts, prm.contact);

        protocol::ResponseParams rp;
        rp.both_signs = true; // the central estimate (tests/test_moduli.cpp)
        protocol::QuasistaticResponse<decltype(m)> q(m, rp);
        auto const K = analysis::fit_modulus(protocol::strain_points(q.run(box::Deformation::bulk)));
        auto const mu = analysis::fit_modulus(protocol::strain_points(q.run(box::Deformation::shear)));
        INFO("p " << o.p << " z " << o.z << "; K " << h.K << " (affine " << h.K_affine << ") vs " << K.modulus << " +- "
                  << K.modulus_err << "; mu " << h.mu << " (affine " << h.mu_affine << ") vs " << mu.modulus << " +- "
                  << mu.modulus_err << "; K_s " << h.K_s << " vs " << K.side << "; mu_s " << h.mu_s << " vs " << mu.side
                  << "; residuals " << h.residual_bulk << " " << h.residual_shear << "; asymmetry " << h.asymmetry);
        CHECK(h.p == Approx(o.p).epsilon(1e-12));
        CHECK(h.sigma == Approx(o.sigma).margin(1e-12 * o.p));
        REQUIRE(K.n_fit >= 9); // two_point: a contact breaks at the 6th step of one branch
        REQUIRE(mu.n_fit >= 9);
        // within 1 % and 3 standard errors of the fits
        CHECK(std::abs(h.K - K.modulus) <= 0.01 * K.modulus + 3 * K.modulus_err);
        CHECK(std::abs(h.mu - mu.modulus) <= 0.01 * mu.modulus + 3 * mu.modulus_err);
        CHECK(std::abs(h.K_s - K.side) <= 0.01 * std::abs(K.modulus) + 3 * K.side_err);
        CHECK(std::abs(h.mu_s - mu.side) <= 0.01 * std::abs(mu.modulus) + 3 * mu.side_err);
        CHECK(h.K < h.K_affine); // relaxation only softens
        CHECK(h.mu < h.mu_affine);
        CHECK(h.residual_bulk < 1e-10);
        CHECK(h.residual_shear < 1e-10);
    }
}
