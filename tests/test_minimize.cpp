// End-to-end minimisation on the test backend: small jammed and unjammed packings,
// determinism. Scenes are the smallest that show the behaviour.
#include "catch_compat.hpp"

#include "harness/scenes.hpp"
#include "harness/test_backend.hpp"
#include "scpack/scpack.hpp"

using namespace scpack;

namespace
{
Packing<double> small_scene(double phi, std::uint64_t seed = 1, int n = 512)
{
    init::RandomPackingSpec s;
    s.n = n;
    s.alpha = 4;
    s.phi = phi;
    s.seed = seed;
    return init::random_packing(s);
}
} // namespace

TEST_CASE("a packing above jamming converges to the paper's criterion", "[minimize]")
{
    minimize::MinimizeParams<double> prm;
    minimize::Minimizer<TestBackend> m(make_test_backend(), small_scene(0.65), prm);
    auto const r = m.minimize();
    INFO(r.message);
    REQUIRE(r.status == minimize::Status::converged);
    auto const c = m.contacts();
    auto const o = observables::compute_observables(m.packing(), c, 1.0);
    REQUIRE(o.z > 8.0);
    REQUIRE(o.p > 0);
    // net force on every rod small against the mean contact force (independent recount)
    double fsum = 0;
    for (auto const& x : c)
        fsum += norm(x.force);
    double const mean_f = fsum / double(c.size());
    std::vector<Vec3<double>> F, T;
    m.forces(F, T);
    double max_f = 0;
    for (auto const& f : F)
        max_f = std::max(max_f, norm(f));
    REQUIRE(max_f < 1e-3 * mean_f);
}

TEST_CASE("a packing below jamming ends unjammed with E/N at the floor", "[minimize]")
{
    minimize::MinimizeParams<double> prm;
    minimize::Minimizer<TestBackend> m(make_test_backend(), small_scene(0.40, 3), prm);
    auto const r = m.minimize();
    INFO(r.message);
    REQUIRE(r.status == minimize::Status::unjammed);
    REQUIRE(r.energy / 512 < prm.energy_floor);
}

TEST_CASE("same seed, same threads: bit-identical packing", "[minimize][determinism]")
{
    minimize::MinimizeParams<double> prm;
    prm.max_steps = 3000;
    auto run = [&] {
        minimize::Minimizer<TestBackend> m(make_test_backend(), small_scene(0.65, 7), prm);
        m.minimize();
        return m.packing();
    };
    REQUIRE(test_harness::bit_identical(run(), run()));
}

// Copies of one Thrust backend share its cache of CUDA graphs, keyed by the Verlet list's
// capture generation; a graph holds the arrays of the minimiser it was captured on. With
// generations that restarted at 0 in every list, the second minimiser below replayed the
// first one's graphs (on CUDA; the CPU backends capture nothing, so there it passes anyway).
TEST_CASE("two minimisers on copies of one backend: each ends in its own packing", "[minimize][determinism]")
{
    minimize::MinimizeParams<double> prm;
    prm.max_steps = 300; // a few batches of captured steps; converging is not the point
    auto const a = test_harness::random_scene(256, 2, 0.6, 7), b = test_harness::random_scene(256, 2, 0.6, 8);
    auto alone = [&](Packing<double> const& p) {
        minimize::Minimizer<TestBackend> m(make_test_backend(), p, prm);
        m.minimize();
        return m.packing();
    };
    auto const be = make_test_backend();
    minimize::Minimizer<TestBackend> ma(be, a, prm), mb(be, b, prm);
    ma.minimize();
    mb.minimize();
    REQUIRE(test_harness::bit_identical(ma.packing(), alone(a)));
    REQUIRE(test_harness::bit_identical(mb.packing(), alone(b)));
}

TEST_CASE("capture generations are unique in the process (copies included)", "[minimize]")
{
    neighbor::CaptureGeneration g1, g2;
    auto const before = g1.value();
    neighbor::CaptureGeneration g3 = g1; // a copy has arrays of its own: a number of its own
    g2 = g1;
    REQUIRE(g1.value() == before);
    REQUIRE(g1.value() != g2.value());
    REQUIRE(g1.value() != g3.value());
    REQUIRE(g2.value() != g3.value());
    g1.advance();
    REQUIRE(g1.value() != before);
    REQUIRE(g1.value() != g2.value());
    REQUIRE(g1.value() != g3.value());
}

TEST_CASE("a run restored from a checkpoint continues bit for bit, rods as given or in cell order",
          "[minimize][determinism]")
{
    // Large packings keep their rods in cell order on the device, re-sorted at every check
    // boundary; the order must be a function of the positions alone, or a resumed run (which
    // sorts on restore) would part from the uninterrupted one. Forced on for this small scene,
    // and off. On CUDA this also needs the restored axes computed on the device (nvcc's FMAs).
    using M = minimize::Minimizer<TestBackend>;
    for (auto const order : {M::RodOrder::as_given, M::RodOrder::cell_sorted})
    {
        minimize::MinimizeParams<double> prm;
        prm.max_steps = 2000;
        Packing<double> saved_packing;
        minimize::ResumeState<double> saved;
        bool have = false;
        M a(make_test_backend(), small_scene(0.65, 9), prm);
        a.set_rod_order(order);
        REQUIRE(a.cell_sorted_layout() == (order == M::RodOrder::cell_sorted));
        a.minimize({}, [&](M& m) {
            if (have)
                return;
            saved_packing = m.packing();
            saved = m.resume_state();
            have = true;
        });
        REQUIRE(have);
        REQUIRE(saved.fire.step == prm.check_interval);
        M b(make_test_backend(), saved_packing, prm);
        b.set_rod_order(order);
        b.restore(saved_packing, saved);
        b.minimize();
        INFO("cell order " << (order == M::RodOrder::cell_sorted));
        REQUIRE(a.fire_state().step == b.fire_state().step);
        REQUIRE(test_harness::bit_identical(a.packing(), b.packing()));
    }
}

TEST_CASE("rods in cell order: the same packing, forces and contacts in the caller's order", "[minimize]")
{
    // The device layout must not show: against the layout as given, the same packing, per-rod
    // forces to round-off (another summation order) and the same contact pairs.
    using M = minimize::Minimizer<TestBackend>;
    minimize::MinimizeParams<double> prm;
    auto const p0 = small_scene(0.65, 4, 1000);
    M given(make_test_backend(), p0, prm), sorted(make_test_backend(), p0, prm);
    given.set_rod_order(M::RodOrder::as_given);
    sorted.set_rod_order(M::RodOrder::cell_sorted);
    REQUIRE(test_harness::bit_identical(given.packing(), sorted.packing()));
    std::vector<Vec3<double>> fa, ta, fb, tb;
    given.forces(fa, ta);
    sorted.forces(fb, tb);
    double df = 0, fmax = 0;
    for (std::size_t i = 0; i < fa.size(); ++i)
    {
        df = std::max(df, norm(fa[i] - fb[i]) + norm(ta[i] - tb[i]));
        fmax = std::max(fmax, norm(fa[i]));
    }
    REQUIRE(fmax > 0);
    REQUIRE(df < 1e-12 * fmax * (1 + p0.max_length()));
    auto const ca = given.contacts(), cb = sorted.contacts();
    REQUIRE(ca.size() > 1000);
    REQUIRE(ca.size() == cb.size());
    for (std::size_t k = 0; k < ca.size(); ++k)
    {
        REQUIRE(ca[k].i == cb[k].i);
        REQUIRE(ca[k].j == cb[k].j);
        REQUIRE(cb[k].overlap == Approx(ca[k].overlap).margin(1e-12)); // overlaps of 1e-5 d: absolute
        REQUIRE(norm(cb[k].normal - ca[k].normal) < 1e-12);
        REQUIRE(norm(cb[k].force - ca[k].force) < 1e-12 * (1 + norm(ca[k].force)));
    }
}
