// Packings at a target pressure and pressure ladders (protocol/pressure_target.hpp): the
// targets are reached (p recounted from the contact forces, independently of the observables
// code), the packing at each rung is a force-balanced minimum, p and phi fall monotonically
// along a ladder and z falls towards z_c; a dilute start is called unjammed within a step
// budget; bad targets are refused.
#include "catch_compat.hpp"

#include <cmath>
#include <vector>

#include "harness/force_balance.hpp"
#include "harness/test_backend.hpp"
#include "scpack/protocol/pressure_target.hpp"
#include "scpack/scpack.hpp"

using namespace scpack;
using M = minimize::Minimizer<TestBackend>;

namespace
{
// alpha 4, N 256, one diameter: the smallest box in which the rods keep the minimum image.
Packing<double> scene(double phi, std::uint64_t seed = 1)
{
    init::RandomPackingSpec s;
    s.n = 256;
    s.alpha = 4;
    s.phi = phi;
    s.large_fraction = 0;
    s.seed = seed;
    return init::random_packing(s);
}

// p = tr(sum_c f_c (x) R_c) / (3 V) over the contact records, summed here and not by
// observables::compute_observables.
double virial_pressure(M& m)
{
    double tr = 0;
    for (auto const& c : m.contacts())
        tr += c.force.x * c.com_sep.x + c.force.y * c.com_sep.y + c.force.z * c.com_sep.z;
    double const edge = m.box().edge;
    return tr / (3 * edge * edge * edge);
}

} // namespace

TEST_CASE("a pressure ladder from 1e-3 to 1e-6 reaches every rung", "[pressure_target][ladder]")
{
    // seed 2: seed 1's ladder ends its 1e-5 rung in a rearrangement on the OpenMP backend (p
    // jumps from 0 to 7.3e-5 within 6e-7 of phi, a jump the search reports as such); seed 2
    // reaches every rung on both the OpenMP and the Thrust list orders
    minimize::MinimizeParams<double> prm;
    M m(make_test_backend(), scene(0.64, 2), prm);
    protocol::PressureTargetParams pp;
    protocol::PressureTarget<M> search(m, pp);
    double phi_prev = 1, p_prev = 1, z_prev = 100;
    long long steps = 0;
    for (double target : {1e-3, 1e-4, 1e-5, 1e-6})
    {
        auto const r = search.reach(target);
        INFO("target " << target << ": " << r.message << ", " << r.trials.size() << " trials");
        REQUIRE(r.reached);
        REQUIRE(r.last.status == minimize::Status::converged);
        auto const& t = r.trials.back();
        double const p = virial_pressure(m);
        CHECK(std::abs(p - target) <= pp.rel_tol * target);
        CHECK(p == Approx(t.p).epsilon(1e-9));
        CHECK(m.packing().volume_fraction() == Approx(t.phi).epsilon(1e-12));
        CHECK(test_harness::force_balance_residual(m) < 1e-3);
        CHECK(t.phi < phi_prev);
        CHECK(p < p_prev);
        CHECK(t.z <= z_prev + 0.02); // z falls (up to a rattler joining the contact network)
        phi_prev = t.phi, p_prev = p, z_prev = t.z;
        steps += r.steps;
        if (target == 1e-6)
        {
            // at p = 1e-6 the packing sits at jamming: z is z_c within the few contacts of
            // rods the paper's rattler rule counts (those without contacts only)
            CHECK(std::abs(t.dz) < 0.3);
            CHECK(t.z > 9.0);
        }
    }
    CHECK(steps < 1000000); // the whole ladder, the first jam included (1.5e5 OpenMP, 2.7e5 Thrust-OMP measured)
}

TEST_CASE("a target above the start's pressure is reached by compression", "[pressure_target]")
{
    // the start (phi 0.62, p about 2e-3) is below the target: the search compresses
    minimize::MinimizeParams<double> prm;
    M m(make_test_backend(), scene(0.62, 2), prm);
    protocol::PressureTargetParams pp;
    protocol::PressureTarget<M> search(m, pp);
    auto const r = search.reach(2e-2);
    INFO(r.message);
    REQUIRE(r.reached);
    CHECK(std::abs(virial_pressure(m) - 2e-2) <= pp.rel_tol * 2e-2);
    CHECK(r.trials.back().phi > 0.62);
}

TEST_CASE("a dilute start is called unjammed within the step budget", "[pressure_target]")
{
    minimize::MinimizeParams<double> prm;
    M m(make_test_backend(), scene(0.45, 3), prm);
    auto const r = m.minimize();
    REQUIRE(r.status == minimize::Status::unjammed);
    CHECK(r.steps < 20000);
}

TEST_CASE("bad targets and search parameters are refused", "[pressure_target]")
{
    minimize::MinimizeParams<double> prm;
    M m(make_test_backend(), scene(0.64), prm);
    protocol::PressureTarget<M> search(m, {});
    CHECK_THROWS_AS(search.reach(0.0), Error);
    CHECK_THROWS_AS(search.reach(-1e-3), Error);
    CHECK_THROWS_AS(search.reach(std::nan("")), Error);
    CHECK_THROWS_AS(search.reach(HUGE_VAL), Error);
    protocol::PressureTargetParams bad;
    bad.rel_tol = 0;
    CHECK_THROWS_AS(protocol::PressureTarget<M>(m, bad), Error);
    bad = {};
    bad.max_trials = 0;
    CHECK_THROWS_AS(protocol::PressureTarget<M>(m, bad), Error);
}

TEST_CASE("a target below the phi limit ends unreached with the reason", "[pressure_target]")
{
    minimize::MinimizeParams<double> prm;
    M m(make_test_backend(), scene(0.64, 4), prm);
    protocol::PressureTargetParams pp;
    pp.phi_min = 0.62; // jamming is near 0.60 here
    protocol::PressureTarget<M> search(m, pp);
    auto const r = search.reach(1e-5);
    CHECK_FALSE(r.reached);
    CHECK(r.message.find("phi_min") != std::string::npos);
}

TEST_CASE("the affine bulk modulus matches a finite difference of p", "[pressure_target]")
{
    // a minimum at moderate pressure, then affine compressions of +-h at fixed orientations:
    // the central difference of p against ln phi is K_aff (no contact made or lost for small h)
    minimize::MinimizeParams<double> prm;
    M m(make_test_backend(), scene(0.64, 5), prm);
    REQUIRE(m.minimize().status == minimize::Status::converged);
    auto const p0 = m.packing();
    auto const rs = m.resume_state();
    auto const c0 = m.contacts();
    double const k = observables::affine_bulk_modulus(c0, double(p0.box.volume()), virial_pressure(m), 1.0);
    double const h = 1e-6;
    auto p_at = [&](double dgamma) {
        m.restore(p0, rs);
        m.compress(dgamma); // dV/V = -dgamma: ln phi grows by -ln(1 - dgamma)
        REQUIRE(m.contacts().size() == c0.size());
        return virial_pressure(m);
    };
    double const up = p_at(h), down = p_at(-h);
    double const dlnphi = -std::log(1 - h) + std::log(1 + h);
    // K_aff leaves out the turn of the normals (relative size overlap / d, 0.4 % here); the 2p/3
    // term is 1.7 % of K here, so 1 % tells a wrong formula from that approximation
    CHECK((up - down) / dlnphi == Approx(k).epsilon(1e-2));
}
