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
using test_harness::bit_identical;
using test_harness::random_scene;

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

namespace
{
double max_position_difference(Packing<double> const& a, Packing<double> const& b)
{
    double dmax = 0;
    for (std::size_t i = 0; i < a.pos.size(); ++i)
        dmax = std::max(dmax, norm(a.pos[i] - b.pos[i]));
    return dmax;
}

// `steps` steps of one scene on two backends that differ in one launch switch: the same
// rebuilds (more than 10: the guarded launches ran) and the same trajectory bit for bit.
void require_same_trajectory(Packing<double> const& p, TestBackend const& be_on, TestBackend const& be_off,
                             long long steps)
{
    minimize::MinimizeParams<double> prm;
    minimize::Minimizer<TestBackend> on(be_on, p, prm), off(be_off, p, prm);
    on.run_steps(steps);
    off.run_steps(steps);
    auto const a = on.packing(), b = off.packing();
    INFO("rebuilds " << on.rebuilds() << " / " << off.rebuilds() << ", max |dr| " << max_position_difference(a, b)
                     << ", E " << on.fire_state().energy << " / " << off.fire_state().energy);
    REQUIRE(on.rebuilds() > 10);
    REQUIRE(on.rebuilds() == off.rebuilds());
    REQUIRE(bit_identical(a, b));
    REQUIRE(on.fire_state().energy == off.fire_state().energy);
}
} // namespace

TEST_CASE("conditional neighbour launches change nothing: the same trajectory bit for bit", "[cross-backend]")
{
    // On CUDA the rebuild kernels of a captured batch go into a conditional graph node, skipped
    // when no rod has moved half the skin; the same kernels run in the same order otherwise.
    // 3000 steps of an early relaxation (many rebuilds) with it on and off: equal bit for bit.
    // (On the OpenMP device system run_if always launches, and this checks the harness only.)
    auto be_on = make_test_backend(), be_off = make_test_backend();
    be_on.set_conditional_launches(true);
    be_off.set_conditional_launches(false);
    be_on.set_persistent_steps(false); // graphs on both sides
    be_off.set_persistent_steps(false);
    require_same_trajectory(random_scene(1024, 10, 0.4, 5), be_on, be_off, 3000);
}

TEST_CASE("forces, reductions and FIRE decision in one kernel: the step of separate launches", "[cross-backend]")
{
    // On CUDA, with fused forces on, the undamped step's force pass, its reductions and the
    // FIRE decision are one kernel (for_each_grouped_reduce_then), against a force kernel and
    // a reduction kernel. Forces are summed the same way in both, so the first step moves every
    // rod bit for bit the same; the step sums are added in another order (per force block
    // instead of per chunk), so the FIRE state agrees to round-off, and a few steps later the
    // rods still agree to round-off. A lost or doubled block partial would change the energy,
    // power and largest force at once. (Over thousands of steps the two part: FIRE's P <= 0
    // restarts turn round-off into different trajectories, 0.17 d after 2000 steps on an H100.)
    // On the OpenMP device system both are the same launches, and this checks the harness.
    auto const p = random_scene(1024, 10, 0.4, 7);
    minimize::MinimizeParams<double> prm;
    auto be_fused = make_test_backend(), be_split = make_test_backend();
    be_fused.set_fuse_forces(true);
    be_split.set_fuse_forces(false);
    be_split.set_persistent_steps(false); // separate launches, not the persistent kernel
    minimize::Minimizer<TestBackend> fused(be_fused, p, prm), split(be_split, p, prm);
    fused.run_steps(1);
    split.run_steps(1);
    REQUIRE(bit_identical(fused.packing(), split.packing()));
    auto const fa = fused.fire_state(), fb = split.fire_state();
    REQUIRE(fa.energy > 0);
    REQUIRE(fb.energy == Approx(fa.energy).epsilon(1e-13));
    REQUIRE(fb.power == Approx(fa.power).epsilon(1e-12).margin(1e-12 * fa.energy));
    REQUIRE(fb.max_force2 == fa.max_force2); // a maximum does not depend on the order
    REQUIRE(fb.dt == Approx(fa.dt).epsilon(1e-13));
    REQUIRE(fb.mix_f == Approx(fa.mix_f).epsilon(1e-12).margin(1e-300));
    fused.run_steps(10);
    split.run_steps(10);
    double const dmax = max_position_difference(fused.packing(), split.packing());
    INFO("after 11 steps: max |dr| " << dmax << ", E " << fused.fire_state().energy << " / "
                                     << split.fire_state().energy);
    REQUIRE(dmax < 1e-10);
    REQUIRE(split.fire_state().energy == Approx(fused.fire_state().energy).epsilon(1e-10));
}

TEST_CASE("persistent steps (one kernel for a batch): the trajectory of separate launches, bit for bit",
          "[cross-backend]")
{
    // On CUDA, at this size, a batch of undamped steps runs as one cooperative kernel with
    // grid-wide syncs between the passes (Thrust::run_program_steps). Each pass walks the
    // blocks of its own launch, so 3000 steps of an early relaxation (many rebuilds) must give
    // the graph of separate launches bit for bit. On the OpenMP device system both sides are
    // the same launches, and this checks the harness only.
    auto be_on = make_test_backend(), be_off = make_test_backend();
    be_on.set_persistent_steps(true);
    be_off.set_persistent_steps(false);
    require_same_trajectory(random_scene(1024, 10, 0.4, 9), be_on, be_off, 3000);
    INFO("persistent launches " << be_on.persistent_launches());
    if (TestBackend::name() == "cuda")
    {
        REQUIRE(be_on.persistent_launches() > 0);
        REQUIRE(be_off.persistent_launches() == 0);
    }
}
