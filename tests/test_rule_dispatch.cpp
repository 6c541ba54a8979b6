// Every registered pair rule reaches every pass that evaluates contacts. The force pass (with
// and without the fused kick), the contact tally behind the residuals and the contact records
// pick their rule through contact::with_pair_rule; here each named near-parallel rule is run
// through the engine on a scene of nearly aligned rods, where the rules give different forces,
// and compared with a plain all-pairs sum of that rule's own evaluate (harness/pair_sum.hpp).
// A rule added to the registry but not to a pass would run another rule's physics there and
// fail the comparison.
#include "catch_compat.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "harness/pair_sum.hpp"
#include "harness/scenes.hpp"
#include "harness/test_backend.hpp"
#include "scpack/geometry/near_parallel_rule_name.hpp"
#include "scpack/scpack.hpp"

using namespace scpack;
using geometry::NearParallelRule;

namespace
{
// 100 rods of aspect ratio 2 at phi 0.45, their axes within about 0.2 rad of z: most contacts
// are side contacts below every rule's threshold.
Packing<double> aligned_scene()
{
    Packing<double> p = test_harness::random_scene(100, 2.0, 0.45, 7);
    init::SplitMix64 g(77);
    for (auto& q : p.quat)
    {
        Vec3<double> a{0.2 * (g.uniform() - 0.5), 0.2 * (g.uniform() - 0.5), g.uniform() < 0.5 ? 1.0 : -1.0};
        q = quat_from_axis((1 / norm(a)) * a);
    }
    return p;
}

minimize::MinimizeParams<double> params_of(NearParallelRule r)
{
    minimize::MinimizeParams<double> prm;
    prm.contact.near_parallel.rule = r;
    prm.contact.near_parallel.theta_thres = r == NearParallelRule::lateral_miss ? 0.4 : 0.3;
    prm.contact.near_parallel.two_point_angle = 0.25;
    prm.max_steps = 1;
    return prm;
}

double max_diff(std::vector<Vec3<double>> const& a, std::vector<Vec3<double>> const& b)
{
    double d = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        d = std::max(d, norm(a[i] - b[i]));
    return d;
}
} // namespace

TEST_CASE("every registered pair rule runs in the force pass, the tally and the records", "[forces][rules]")
{
    Packing<double> const pk = aligned_scene();
    auto const axes = test_harness::axes_of(pk);
    auto const exact = test_harness::pair_sum(pk, axes, params_of(NearParallelRule::exact).contact);
    REQUIRE(exact.records.size() > pk.size());
    for (NearParallelRule r : geometry::kNearParallelRules)
    {
        INFO(geometry::to_string(r));
        auto const prm = params_of(r);
        auto const ref = test_harness::pair_sum(pk, axes, prm.contact);
        double fscale = 0, energy = 0;
        for (auto const& c : ref.records)
        {
            fscale = std::max(fscale, norm(c.force));
            energy += 0.5 * prm.contact.k_n * c.overlap * c.overlap;
        }
        // the rules differ on this scene, so running the wrong one is seen
        if (r != NearParallelRule::exact)
            CHECK(max_diff(ref.force, exact.force) > 1e-3 * fscale);

        minimize::Minimizer<TestBackend> m(make_test_backend(), pk, prm);
        std::vector<Vec3<double>> F, T;
        m.forces(F, T); // the force pass without the kick
        CHECK(max_diff(F, ref.force) < 1e-12 * fscale);
        CHECK(max_diff(T, ref.torque) < 1e-11 * fscale);
        CHECK(m.fire_state().energy == Approx(energy).epsilon(1e-12));

        auto const rec = m.contacts();
        REQUIRE(rec.size() == ref.records.size());
        double sum_ref = 0, sum_rec = 0;
        for (std::size_t k = 0; k < rec.size(); ++k)
        {
            sum_rec += norm(rec[k].force);
            sum_ref += norm(ref.records[k].force);
        }
        CHECK(sum_rec == Approx(sum_ref).epsilon(1e-12));

        // one step: the fused force-and-kick pass moves the rods, the tally measures the end
        // state, and the mean contact force it reports is that of the records there
        auto const res = m.minimize();
        REQUIRE(res.steps == 1);
        auto const after = m.contacts();
        REQUIRE(!after.empty());
        double sum_after = 0;
        for (auto const& c : after)
            sum_after += norm(c.force);
        CHECK(res.mean_contact_force == Approx(sum_after / double(after.size())).epsilon(1e-12));
        std::vector<Vec3<double>> F1, T1;
        m.forces(F1, T1);
        auto const moved = m.packing();
        auto const ref1 = test_harness::pair_sum(moved, test_harness::axes_of(moved), prm.contact);
        CHECK(max_diff(F1, ref1.force) < 1e-12 * fscale);
        CHECK(max_diff(F1, F) > 0); // the step did move the rods
    }
}
