// The pressure search's logic (protocol/pressure_target.hpp) on a model of minima
// (harness/fake_minimizer.hpp): p = K (phi - phi_J) per branch, and a softer branch after a large
// decompression, as measured near jamming. Independent of FIRE: every target of a ladder is
// reached within the tolerance and within a few minimisations, also where the model's path
// dependence made the search repeat one trial until it gave up (the base of the next trial was
// an older minimum whose state had been dropped).
#include "catch_compat.hpp"

#include <cmath>
#include <utility>

#include "harness/fake_minimizer.hpp"
#include "scpack/protocol/pressure_target.hpp"

using namespace scpack;

namespace
{
// the model's pressure of the packing the fake holds (its one contact's virial / 3V)
double held_p(FakeMinimizer const& m)
{
    auto const c = m.contacts();
    return c.empty() ? 0.0 : c[0].force.x * c[0].com_sep.x / (3 * m.pk.box.volume());
}
} // namespace

TEST_CASE("pressure search on a linear model: every rung in few minimisations", "[pressure_search]")
{
    FakeMinimizer m(0.7, 0.6);
    protocol::PressureTargetParams pp;
    protocol::PressureTarget<FakeMinimizer> s(m, pp);
    for (double t : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7})
    {
        int const before = m.minimisations;
        auto const r = s.reach(t);
        INFO("target " << t << ": " << r.message);
        REQUIRE(r.reached);
        CHECK(std::abs(held_p(m) - t) <= pp.rel_tol * t);
        // the exact p of the model at the phi reached
        CHECK(std::abs(m.K * (m.phi() - 0.6) - t) <= pp.rel_tol * t);
        CHECK(m.minimisations - before <= (t == 1e-2 ? 8 : 2)); // a line is hit by its secant
    }
}

TEST_CASE("pressure search with collapsing decompressions: every rung reached, no trial repeated",
          "[pressure_search]")
{
    // (collapse in ln phi, shift of phi_J): each made the search without the fix repeat a trial
    for (auto [collapse, shift] : {std::pair{2e-3, 1e-3}, std::pair{5e-4, 3e-4}, std::pair{1e-3, 5e-4},
                                   std::pair{3e-3, 2e-3}, std::pair{2e-4, 1e-4}})
    {
        FakeMinimizer m(0.7, 0.6);
        m.collapse = collapse, m.shift = shift;
        protocol::PressureTargetParams pp;
        protocol::PressureTarget<FakeMinimizer> s(m, pp);
        for (double t : {1e-2, 1e-3, 1e-4, 1e-5})
        {
            auto const r = s.reach(t);
            INFO("collapse " << collapse << " shift " << shift << ", target " << t << ": " << r.message << ", "
                             << r.trials.size() << " trials");
            REQUIRE(r.reached);
            CHECK(std::abs(held_p(m) - t) <= pp.rel_tol * t);
            CHECK(r.trials.size() <= 12);
        }
    }
}

TEST_CASE("pressure search across a jump of p: the rung ends as a jump holding the minimum above, the ladder goes on",
          "[pressure_search]")
{
    // K = 1, phi_J = 0.6; below phi 0.6002 the minimum falls onto phi_J = 0.60019: p jumps from
    // 2e-4 to 1e-5 there, so no minimum has p = 5e-5
    FakeMinimizer m(0.7, 0.6);
    m.jump_at = 0.6002, m.jump_to = 0.60019;
    protocol::PressureTargetParams pp;
    protocol::PressureTarget<FakeMinimizer> s(m, pp);
    REQUIRE(s.reach(1e-3).reached);
    auto const r = s.reach(5e-5);
    INFO(r.message << ", " << r.trials.size() << " trials");
    CHECK(!r.reached);
    CHECK(r.jump);
    CHECK(r.message.find("jumps") != std::string::npos);
    // held: the minimum just above the target, within min_bracket of the jump in phi
    CHECK(m.phi() >= 0.6002);
    CHECK(m.phi() <= 0.6002 * (1 + 2 * pp.min_bracket));
    CHECK(held_p(m) == Approx(m.K * (m.phi() - 0.6)).epsilon(1e-9));
    CHECK(r.trials.back().p == Approx(held_p(m)).epsilon(1e-9));
    // bounds count per base (path dependence), but the states below found from hi's own base
    // guide the next trial: measured 21 records (36 without that hint, 40 and no end before
    // min_bracket)
    CHECK(r.trials.size() <= 24);
    // and the next rung, below the gap, is reached from there
    auto const next = s.reach(5e-6);
    INFO(next.message);
    CHECK(next.reached);
    CHECK(std::abs(held_p(m) - 5e-6) <= pp.rel_tol * 5e-6);
}

TEST_CASE("pressure search from an unjammed start compresses to the target", "[pressure_search]")
{
    FakeMinimizer m(0.55, 0.6); // below phi_J: the start unjams
    protocol::PressureTargetParams pp;
    protocol::PressureTarget<FakeMinimizer> s(m, pp);
    auto const r = s.reach(1e-3);
    INFO(r.message);
    REQUIRE(r.reached);
    CHECK(r.trials.front().verdict == protocol::TrialVerdict::unjammed);
    CHECK(m.phi() > 0.6);
    CHECK(std::abs(held_p(m) - 1e-3) <= pp.rel_tol * 1e-3);
}
