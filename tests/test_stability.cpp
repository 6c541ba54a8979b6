// Stability where methods fail (issue 5): minimal scenes on the test backend.
#include "catch_compat.hpp"

#include <cmath>

#include "harness/test_backend.hpp"
#include "scpack/minimize/plain_dynamics.hpp"
#include "harness/scenes.hpp"
#include "scpack/scpack.hpp"

using namespace scpack;

namespace
{
using test_harness::random_scene;

bool all_finite(std::vector<Vec3<double>> const& v)
{
    for (auto const& x : v)
        if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z))
            return false;
    return true;
}

// Two rods, given centres and axes, in a big box.
Packing<double> pair_scene(Vec3<double> ri, Vec3<double> ui, Vec3<double> rj, Vec3<double> uj, double l)
{
    Packing<double> p;
    p.box.edge = 40;
    p.pos = {ri, rj};
    p.quat = {quat_from_axis(ui), quat_from_axis(uj)};
    p.diam = {1, 1};
    p.length = {l, l};
    return p;
}
} // namespace

TEST_CASE("near-parallel contacts: the exact distance stalls, the paper's blend converges", "[stability]")
{
    // The measured failure of the paper's stopping rule (docs/conventions.md, "Stopping rules and statuses"), in the smallest scene that shows it here: a jammed
    // alpha = 4 packing. With the exact distance side contacts are pulled to exactly
    // parallel, where the distance has a kink: FIRE keeps resetting and does not converge
    // within the budget. With the interpolated near-parallel location it converges. The
    // budget is about three times the blend's steps (3,500 here); the exact distance has
    // reset about once every 13 steps by then (782 resets in 10,000 steps, sc_jam on this
    // scene), and still about as often at 20,000 (1,618), so a longer budget shows no more.
    auto const p = random_scene(512, 4, 0.65, 1);
    minimize::MinimizeParams<double> prm;
    prm.max_steps = 10000;
    prm.contact.near_parallel.rule = geometry::NearParallelRule::exact;
    minimize::Minimizer<TestBackend> exact(make_test_backend(), p, prm);
    auto const re = exact.minimize();
    INFO("exact: " << re.message << " after " << re.steps << " steps, resets " << re.resets);
    CHECK(re.status != minimize::Status::converged);
    CHECK(re.resets > 300);

    prm.contact.near_parallel.rule = geometry::NearParallelRule::linear_theta;
    prm.contact.near_parallel.theta_thres = 0.1;
    minimize::Minimizer<TestBackend> blend(make_test_backend(), p, prm);
    auto const rb = blend.minimize();
    INFO("blend: " << rb.message << " after " << rb.steps << " steps");
    REQUIRE(rb.status == minimize::Status::converged);
    REQUIRE(rb.steps < 10000);
}

TEST_CASE("a time step far too large is reported as diverged", "[stability]")
{
    minimize::MinimizeParams<double> prm;
    prm.dt = 1.0;
    prm.policy.dt_max = 10.0;
    prm.max_steps = 20000;
    minimize::Minimizer<TestBackend> m(make_test_backend(), random_scene(256, 2, 0.7, 2), prm);
    auto const r = m.minimize();
    INFO(r.message);
    REQUIRE(r.status == minimize::Status::diverged);
    REQUIRE(r.message.find("time step") != std::string::npos);
}

TEST_CASE("a random start far above jamming ends with a clear status and finite state", "[stability]")
{
    minimize::MinimizeParams<double> prm;
    prm.max_steps = 20000;
    minimize::Minimizer<TestBackend> m(make_test_backend(), random_scene(256, 2, 0.95, 3), prm);
    auto const r = m.minimize();
    INFO(r.message);
    REQUIRE((r.status == minimize::Status::converged || r.status == minimize::Status::not_converged ||
             r.status == minimize::Status::stalled));
    REQUIRE(!r.message.empty());
    REQUIRE(std::isfinite(r.energy));
    std::vector<Vec3<double>> F, T;
    m.forces(F, T);
    REQUIRE(all_finite(F));
    REQUIRE(all_finite(T));
}

TEST_CASE("crossing and coincident backbones: finite forces, the rods separate", "[stability]")
{
    double const l = 4;
    SECTION("crossing at one point (|r| = 0)")
    {
        auto p = pair_scene({20, 20, 20}, {1, 0, 0}, {20, 20, 20}, {0, 1, 0}, l);
        minimize::MinimizeParams<double> prm;
        minimize::Minimizer<TestBackend> m(make_test_backend(), p, prm);
        std::vector<Vec3<double>> F, T;
        m.forces(F, T);
        REQUIRE(all_finite(F));
        REQUIRE(all_finite(T));
        // full overlap d = 1: |f| = k_n d, along +-(u_i x u_j) = +-z, opposite on the two rods
        REQUIRE(norm(F[0]) == Approx(1.0).epsilon(1e-12));
        REQUIRE(std::abs(F[0].z) == Approx(1.0).epsilon(1e-12));
        REQUIRE(F[0].z == -F[1].z);
        auto const r = m.minimize();
        REQUIRE(r.status == minimize::Status::unjammed);
    }
    SECTION("exactly parallel and coincident")
    {
        auto p = pair_scene({20, 20, 20}, {0, 0, 1}, {20, 20, 20}, {0, 0, 1}, l);
        minimize::MinimizeParams<double> prm;
        minimize::Minimizer<TestBackend> m(make_test_backend(), p, prm);
        std::vector<Vec3<double>> F, T;
        m.forces(F, T);
        REQUIRE(all_finite(F));
        REQUIRE(all_finite(T));
        REQUIRE(norm(F[0]) == Approx(1.0).epsilon(1e-12));
        REQUIRE(std::abs(F[0].z) < 1e-12); // normal to the common axis
        auto const r = m.minimize();
        REQUIRE(r.status == minimize::Status::unjammed);
    }
}

TEST_CASE("quaternions stay normalised and rods never spin about their axis over 1e6 steps", "[stability]")
{
    // Plain dynamics (no FIRE), four rods in contact with random angular momenta: the
    // integrator alone. Also E + E_kin must be conserved (velocity Verlet), a check of the
    // rotational update that does not rely on our own reductions alone.
    Packing<double> p;
    p.box.edge = 30;
    p.pos = {{10, 10, 10}, {10.6, 10.3, 10.1}, {9.5, 10.7, 10.4}, {10.2, 9.4, 10.6}};
    p.quat = {quat_from_axis(Vec3<double>{1, 0, 0}), quat_from_axis(Vec3<double>{0.6, 0.8, 0}),
              quat_from_axis(Vec3<double>{0, 0.6, 0.8}), quat_from_axis(Vec3<double>{0.48, 0.6, 0.64})};
    p.diam = {1, 1, 1.4, 1.4};
    p.length = {3, 3, 4.2, 4.2};
    p.vel = {{0.01, 0, 0}, {0, -0.01, 0}, {0, 0, 0.01}, {-0.01, 0.01, 0}};
    p.angmom = {{0, 0.05, 0.02}, {0.03, 0, -0.04}, {-0.02, 0.05, 0}, {0.04, -0.01, 0.03}};
    using Policy = minimize::PlainDynamics<double>;
    minimize::MinimizeParams<double, Policy> prm;
    prm.dt = 0.005;
    prm.contact.near_parallel.rule = geometry::NearParallelRule::exact;
    prm.check_interval = 10000;
    minimize::Minimizer<TestBackend, double, Policy> m(make_test_backend(), p, prm);
    m.run_steps(1);
    auto const f0 = m.fire_state();
    double const e0 = double(f0.energy + f0.ekin);
    double max_dev = 0;
    for (int k = 0; k < 100; ++k)
    {
        m.run_steps(10000);
        auto const f = m.fire_state();
        max_dev = std::max(max_dev, std::abs(double(f.energy + f.ekin) - e0));
    }
    auto const q = m.packing();
    for (std::size_t i = 0; i < q.size(); ++i)
    {
        REQUIRE(std::abs(norm(q.quat[i]) - 1.0) < 1e-14);
        Vec3<double> const u = body_axis(q.quat[i]);
        REQUIRE(std::abs(dot(q.angmom[i], u)) < 1e-14 * (1 + norm(q.angmom[i])));
    }
    INFO("E + E_kin = " << e0 << ", max deviation " << max_dev);
    REQUIRE(e0 > 1e-4); // the rods do touch and move
    REQUIRE(max_dev < 1e-3 * e0);
}

TEST_CASE("single precision: converges near jamming with default tolerances, refuses unresolvable ones",
          "[stability][float]")
{
    init::RandomPackingSpec s;
    s.n = 512;
    s.alpha = 4;
    s.phi = 0.65;
    s.seed = 1;
    auto const p = init::random_packing<float>(s);
    minimize::MinimizeParams<float> prm;
    prm.max_steps = 200000;
    minimize::Minimizer<TestBackend, float> m(make_test_backend(), p, prm);
    auto const r = m.minimize();
    INFO(r.message);
    REQUIRE(r.status == minimize::Status::converged);
    auto bad = prm;
    bad.energy_rel_tol = 1e-8f;
    REQUIRE_THROWS_AS((minimize::Minimizer<TestBackend, float>(make_test_backend(), p, bad)), scpack::Error);
    bad = prm;
    bad.residual_tol = 1e-5f;
    REQUIRE_THROWS_AS((minimize::Minimizer<TestBackend, float>(make_test_backend(), p, bad)), scpack::Error);
}
