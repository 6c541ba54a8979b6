// Cross-backend agreement (issue 4): the Thrust backend (OpenMP device system, or CUDA)
// against the OpenMP backend on the same initial configuration. Built only into the Thrust
// test executables.
#include "catch_compat.hpp"

#include <cmath>

#include "harness/scenes.hpp"
#include "harness/test_backend.hpp"
#include "scpack/backends/openmp.hpp"
#include "scpack/scpack.hpp"

using namespace scpack;
using test_harness::random_scene;

// The backend contract holds for the Thrust backend of this build (Thrust's OpenMP device
// system, or CUDA under nvcc), checked here as well as at the end of thrust.hpp.
static_assert(SCPACK_HAVE_BACKEND_CONCEPT == 1, "the backend concept must be checked by this compiler");
static_assert(backends::ExecutionBackend<backends::Thrust>);

TEST_CASE("forces, torques and energy agree with the OpenMP backend to round-off", "[cross-backend]")
{
    for (double alpha : {4.0, 10.0})
    {
        auto const p = alpha == 4.0 ? random_scene(512, 4, 0.6, 11) : random_scene(1024, 10, 0.4, 12);
        minimize::MinimizeParams<double> prm;
        minimize::Minimizer<backends::OpenMP> a(backends::OpenMP(), p, prm);
        minimize::Minimizer<TestBackend> b(make_test_backend(), p, prm);
        std::vector<Vec3<double>> fa, ta, fb, tb;
        a.forces(fa, ta);
        b.forces(fb, tb);
        REQUIRE(fa.size() == fb.size());
        double fscale = 0, tscale = 0, df = 0, dt = 0;
        for (std::size_t i = 0; i < fa.size(); ++i)
        {
            fscale = std::max(fscale, norm(fa[i]));
            tscale = std::max(tscale, norm(ta[i]));
            df = std::max(df, norm(fa[i] - fb[i]));
            dt = std::max(dt, norm(ta[i] - tb[i]));
        }
        INFO("alpha " << alpha << ": max |dF| " << df << " of " << fscale << ", max |dtau| " << dt << " of " << tscale);
        REQUIRE(fscale > 0);
        REQUIRE(df <= kCrossBackendRoundoff * fscale);
        REQUIRE(dt <= kCrossBackendRoundoff * tscale);
        double const ea = a.fire_state().energy, eb = b.fire_state().energy;
        REQUIRE(eb == Approx(ea).epsilon(1e-12));
        // and the contact lists: same pairs, same overlaps
        auto const ca = a.contacts(), cb = b.contacts();
        REQUIRE(ca.size() == cb.size());
        for (std::size_t k = 0; k < ca.size(); ++k)
        {
            REQUIRE(ca[k].i == cb[k].i);
            REQUIRE(ca[k].j == cb[k].j);
            REQUIRE(cb[k].overlap == Approx(ca[k].overlap).epsilon(1e-10));
        }
    }
}

TEST_CASE("minimised packings agree in status, z, f and p", "[cross-backend]")
{
    // The backends reduce in different orders, so trajectories part after many steps and the
    // packings are different minima of the same start. The bounds are 4 standard deviations of
    // the difference of two such minima, from the spread over 8 seeds of this scene on the
    // OpenMP backend (bench_fire_omp converge 512 4 0.65 ... seed=1..8, automatic skin 0.8):
    // sd(p)/p = 0.069, sd(z) = 0.10, sd(f) = 0.0043; a difference has sqrt(2) times that.
    auto const p = random_scene(512, 4, 0.65, 1);
    minimize::MinimizeParams<double> prm;
    minimize::Minimizer<backends::OpenMP> a(backends::OpenMP(), p, prm);
    minimize::Minimizer<TestBackend> b(make_test_backend(), p, prm);
    auto const ra = a.minimize(), rb = b.minimize();
    REQUIRE(ra.status == minimize::Status::converged);
    REQUIRE(rb.status == ra.status);
    auto const oa = observables::compute_observables(a.packing(), a.contacts(), 1.0);
    auto const ob = observables::compute_observables(b.packing(), b.contacts(), 1.0);
    INFO("z " << oa.z << " / " << ob.z << ", f " << oa.f << " / " << ob.f << ", p " << oa.p << " / " << ob.p);
    REQUIRE(std::abs(oa.z - ob.z) < 4 * 1.414 * 0.10);
    REQUIRE(std::abs(oa.f - ob.f) < 4 * 1.414 * 0.0043);
    REQUIRE(std::abs(ob.p - oa.p) < 4 * 1.414 * 0.069 * 0.5 * (oa.p + ob.p));
}
