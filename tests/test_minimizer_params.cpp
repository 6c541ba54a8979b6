// MinimizeParams::validate and the policies' Params::validate: every field refuses a value out
// of its range with scpack::Error naming the field as sc_jam's config does and the value, and
// the defaults pass. The expected messages are written out here by hand.
#include "catch_compat.hpp"

#include <functional>
#include <string>
#include <vector>

#include "scpack/minimize/fire2.hpp"
#include "scpack/minimize/minimizer_params.hpp"
#include "scpack/minimize/plain_dynamics.hpp"

using namespace scpack;
using geometry::NearParallelRule;

namespace
{

template <class P> std::string refusal(P const& p)
{
    try
    {
        p.validate();
    }
    catch (Error const& e)
    {
        return e.what();
    }
    return "(accepted)";
}

template <class Policy> struct Case
{
    std::function<void(minimize::MinimizeParams<double, Policy>&)> set;
    std::string message;
};

} // namespace

TEST_CASE("minimiser parameters: the defaults pass in both precisions and for every policy", "[params]")
{
    REQUIRE(refusal(minimize::MinimizeParams<double>{}) == "(accepted)");
    REQUIRE(refusal(minimize::MinimizeParams<float>{}) == "(accepted)");
    REQUIRE(refusal(minimize::MinimizeParams<double, minimize::Fire2<double>>{}) == "(accepted)");
    REQUIRE(refusal(minimize::MinimizeParams<double, minimize::PlainDynamics<double>>{}) == "(accepted)");
}

TEST_CASE("minimiser parameters: each bad field is refused by its config name and value", "[params]")
{
    using P = minimize::MinimizeParams<double>;
    std::vector<Case<minimize::Fire<double>>> const cases = {
        {[](P& p) { p.contact.k_n = 0; }, "contact.k_n = 0: must be > 0"},
        {[](P& p) { p.contact.c_n = -0.5; }, "contact.c_n = -0.5: must be >= 0"},
        {[](P& p) { p.contact.near_parallel.theta_thres = 2; }, "contact.theta_thres = 2: must be in (0, pi/2] radians for this rule"},
        {[](P& p) {
             p.contact.near_parallel.rule = NearParallelRule::lateral_miss;
             p.contact.near_parallel.theta_thres = 0;
         },
         "contact.theta_thres = 0: must be > 0 (a length) for lateral_miss"},
        {[](P& p) {
             p.contact.near_parallel.rule = NearParallelRule::exact;
             p.contact.near_parallel.theta_thres = -1;
         },
         "contact.theta_thres = -1: must be >= 0"},
        {[](P& p) {
             p.contact.near_parallel.rule = NearParallelRule::two_point;
             p.contact.near_parallel.two_point_angle = 0;
         },
         "contact.two_point_angle = 0: must be in (0, pi/2] radians"},
        {[](P& p) {
             p.contact.near_parallel.rule = NearParallelRule::two_point;
             p.contact.c_n = 0.1;
         },
         "contact.c_n = 0.1: must be 0 with near_parallel_rule two_point (no single contact point to damp)"},
        {[](P& p) { p.contact.near_parallel.two_point_angle = -0.1; }, "contact.two_point_angle = -0.1: must be >= 0"},
        {[](P& p) { p.policy.n_min = -1; }, "fire.n_min = -1: must be >= 0"},
        {[](P& p) { p.policy.f_inc = 0.9; }, "fire.f_inc = 0.9: must be >= 1"},
        {[](P& p) { p.policy.f_dec = 1; }, "fire.f_dec = 1: must be in (0, 1)"},
        {[](P& p) { p.policy.alpha_start = 1; }, "fire.alpha_start = 1: must be in [0, 1)"},
        {[](P& p) { p.policy.f_alpha = 0; }, "fire.f_alpha = 0: must be in (0, 1]"},
        {[](P& p) { p.policy.dt_max = 0.01; }, "fire.dt_max = 0.01: must be >= run.dt = 0.02"},
        {[](P& p) { p.dt = -1; }, "run.dt = -1: must be > 0"},
        {[](P& p) { p.mass = 0; }, "run.mass = 0: must be > 0"},
        {[](P& p) { p.skin = -0.1; }, "run.skin = -0.1: must be >= 0 (0: automatic)"},
        {[](P& p) { p.max_steps = 0; }, "run.max_steps = 0: must be >= 1"},
        {[](P& p) { p.check_interval = 0; }, "run.check_interval = 0: must be >= 1"},
        {[](P& p) { p.energy_rel_tol = 0; }, "run.energy_rel_tol = 0: must be > 0"},
        {[](P& p) { p.energy_rel_tol = 1e-16; }, "run.energy_rel_tol = 1e-16: below what this precision resolves (8 epsilon)"},
        {[](P& p) { p.ekin_tol = 0; }, "run.ekin_tol = 0: must be > 0"},
        {[](P& p) { p.residual_tol = -1e-3; }, "run.residual_tol = -0.001: must be > 0"},
        {[](P& p) { p.residual_tol = 1e-9; }, "run.residual_tol = 1e-09: below what this precision resolves (sqrt(epsilon))"},
        {[](P& p) { p.energy_floor = -1; }, "run.energy_floor = -1: must be >= 0"},
        {[](P& p) { p.stall_checks = 0; }, "run.stall_checks = 0: must be >= 1"},
        {[](P& p) { p.dt_stall = 1; }, "run.dt_stall = 1: must be in (0, 1)"},
        {[](P& p) { p.blowup_factor = 1; }, "run.blowup_factor = 1: must be > 1"},
        {[](P& p) { p.max_move = 0; }, "run.max_move = 0: must be > 0"},
    };
    for (auto const& c : cases)
    {
        P p;
        c.set(p);
        CHECK(refusal(p) == c.message);
    }
}

TEST_CASE("minimiser parameters: FIRE 2.0's own knobs, under its section name", "[params]")
{
    using P = minimize::MinimizeParams<double, minimize::Fire2<double>>;
    std::vector<Case<minimize::Fire2<double>>> const cases = {
        {[](P& p) { p.policy.n_delay = -2; }, "fire2.n_delay = -2: must be >= 0"},
        {[](P& p) { p.policy.f_inc = 0.5; }, "fire2.f_inc = 0.5: must be >= 1"},
        {[](P& p) { p.policy.dt_max = 0.001; }, "fire2.dt_max = 0.001: must be >= run.dt = 0.02"},
        {[](P& p) { p.policy.dt_min = 0; }, "fire2.dt_min = 0: must be > 0"},
        {[](P& p) { p.policy.dt_min = 0.05; }, "fire2.dt_min = 0.05: must be <= run.dt = 0.02"},
    };
    for (auto const& c : cases)
    {
        P p;
        c.set(p);
        CHECK(refusal(p) == c.message);
    }
}

TEST_CASE("minimiser parameters: single precision refuses what it cannot resolve, warns on what it rarely meets",
          "[params][float]")
{
    minimize::MinimizeParams<float> p;
    REQUIRE(p.precision_warning().find("run.residual_tol = 0.001 in single precision") == 0);
    p.residual_tol = 2e-2f;
    REQUIRE(p.precision_warning().empty());
    REQUIRE(minimize::MinimizeParams<double>{}.precision_warning().empty());
    p.residual_tol = 1e-4f; // below sqrt(epsilon) = 3.5e-4
    REQUIRE(refusal(p) == "run.residual_tol = 1e-04: below what this precision resolves (sqrt(epsilon))");
    p = {};
    p.energy_rel_tol = 1e-7f; // below 8 epsilon = 9.5e-7
    REQUIRE(refusal(p) == "run.energy_rel_tol = 1e-07: below what this precision resolves (8 epsilon)");
}
