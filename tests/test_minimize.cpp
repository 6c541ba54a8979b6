// End-to-end minimisation on the test backend: small jammed and unjammed packings,
// determinism. Scenes are the smallest that show the behaviour.
#include "catch_compat.hpp"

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
    auto const a = run(), b = run();
    REQUIRE(a.size() == b.size());
    bool same = true;
    for (std::size_t i = 0; i < a.size(); ++i)
        same = same && a.pos[i].x == b.pos[i].x && a.pos[i].y == b.pos[i].y && a.pos[i].z == b.pos[i].z &&
               a.quat[i].w == b.quat[i].w && a.quat[i].x == b.quat[i].x && a.quat[i].y == b.quat[i].y &&
               a.quat[i].z == b.quat[i].z;
    REQUIRE(same);
}
