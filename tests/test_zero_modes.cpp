// The zero modes of minimised packings (linear_response/spectrum.hpp) against the count the
// contact geometry predicts: 3 translations, 5 per rattler, and a sliding mode per rod whose
// contacts are all on its side and at their exact location. The count is an independent
// computation (a walk over the contact records); the spectrum's null space must contain every
// predicted vector and have no other direction. Host compilers only (Eigen).
#include "catch_compat.hpp"
#include "harness/test_backend.hpp"
#include "scpack/init/random_packing.hpp"
#include "scpack/linear_response/spectrum.hpp"
#include "scpack/minimize/minimizer.hpp"
#include "scpack/protocol/quasistatic_response.hpp"

using namespace scpack;

TEST_CASE("zero modes of jammed packings equal the contact geometry's prediction", "[linear_response][spectrum]")
{
    struct Scene
    {
        int n;
        double alpha, phi;
        geometry::NearParallelRule rule;
    };
    // aspect ratios 4 (few rods without an end contact) and 6 (more), each a little above
    // jamming (p ~ 1e-2), both kinds of rule: a location blend and the conservative one
    for (Scene const sc : {Scene{256, 4, 0.66, geometry::NearParallelRule::smooth_theta},
                           Scene{340, 6, 0.57, geometry::NearParallelRule::two_point}})
    {
        INFO("alpha " << sc.alpha << ", N " << sc.n << ", rule " << geometry::to_string(sc.rule));
        init::RandomPackingSpec spec;
        spec.n = sc.n, spec.alpha = sc.alpha, spec.phi = sc.phi, spec.seed = 1, spec.large_fraction = 0;
        minimize::MinimizeParams<double> prm;
        prm.contact.near_parallel.rule = sc.rule;
        prm = protocol::response_minimize_params(prm, 1e-6);
        minimize::Minimizer<TestBackend> m(make_test_backend(), init::random_packing(spec), prm);
        REQUIRE(m.minimize().status == minimize::Status::converged);
        auto const packing = m.packing();
        auto const contacts = m.contacts();
        auto const s = linear_response::spectrum(packing, contacts, prm.contact, prm.mass);
        auto const& z = s.predicted;
        INFO("zero modes " << s.zero_modes << ", predicted " << z.modes() << " (3 + 5 x " << z.rattlers << " + "
                           << z.sliding << " sliding); threshold " << s.zero_threshold << ", softest other "
                           << s.softest_nonzero << ", in null space " << s.predicted_in_null_space);
        CHECK(z.translations == 3);
        CHECK(z.sliding > 0);
        CHECK(s.zero_modes == z.modes());
        CHECK(s.predicted_in_null_space > 0.99);
        CHECK(s.softest_nonzero > 1e4 * s.zero_threshold); // a clear gap
        CHECK(s.negative_modes == 0);                      // a minimum: no unstable mode
        // every mode's weights sum to 1
        for (auto const& w : s.weights)
            REQUIRE(w.sliding + w.transverse + w.rotation == Approx(1).epsilon(1e-10));
    }
}
