#pragma once
// MinimizeParams: every knob of a minimisation, its default, its meaning and its valid range,
// in one place. validate() refuses a bad value with scpack::Error naming the field as sc_jam's
// JSON config does (run.dt, contact.k_n, fire.dt_max, ...) and the value; the Minimizer calls
// it before it touches the packing, so a library user gets the same message as a config user.
// The policy's own knobs (fire.*, fire2.*) are checked by its Params::validate (fire.hpp,
// fire2.hpp), named by the policy's config section (Policy::name).

#include <cmath>
#include <limits>
#include <string>

#include "scpack/contact/harmonic_contact.hpp"
#include "scpack/contact/pair_rules.hpp"
#include "scpack/geometry/near_parallel_rule_name.hpp"
#include "scpack/geometry/spherocylinder.hpp"
#include "scpack/minimize/fire.hpp"
#include "scpack/core/param_check.hpp"

namespace scpack::minimize
{

// The automatic skin (run.skin = 0). 0.8 takes 1.4-2x fewer seconds per step than 0.3 at
// alpha >= 20 and at N = 1e6 on the GPU (fewer rebuilds; benchmarks/RESULTS.md, "GPU step", "Speed against accuracy"),
// but the minimum-image rule counts the skin, so small boxes keep 0.3.
inline constexpr double kAutoSkin = 0.8;
inline constexpr double kSmallSkin = 0.3;

// The skin that run.skin = 0 stands for: kAutoSkin where the minimum image still holds for
// rods reaching `reach_without_skin` (= l_max + d_max) in `box`, else kSmallSkin.
template <class Real> Real automatic_skin(Real reach_without_skin, box::PeriodicBox<Real> const& box)
{
    return reach_without_skin + Real(kAutoSkin) < box.max_min_image_reach() ? Real(kAutoSkin) : Real(kSmallSkin);
}

template <class Real, class Policy = Fire<Real>> struct MinimizeParams
{
    // contact.k_n (> 0), contact.c_n (>= 0; 0 with the two_point rule), the near-parallel rule
    // (contact.near_parallel_rule) and its parameters: contact.theta_thres (radians in
    // (0, pi/2] for the *_theta rules, a length > 0 for lateral_miss, >= 0 and unused
    // otherwise) and contact.two_point_angle (radians in (0, pi/2] for two_point, >= 0 and
    // unused otherwise).
    contact::ContactParams<Real> contact{};
    typename Policy::Params policy{}; // the policy's section of the config (fire.*, fire2.*)
    Real dt = Real(0.02);             // run.dt: initial time step, units of sqrt(m / k_n) (> 0)
    Real mass = Real(1);              // run.mass: of every rod, the paper's choice (> 0)
    Real skin = Real(0);              // run.skin: Verlet skin, a length (>= 0); 0: automatic
                                      // (automatic_skin), replaced by the choice on upload
    long long max_steps = 2000000;    // run.max_steps: step cap; reaching it ends not_converged (>= 1)
    int check_interval = 500;         // run.check_interval: steps between host checks, which is
                                      // also the stopping rules' window (>= 1)
    Real energy_rel_tol = Real(1e-6); // run.energy_rel_tol: paper's rule, relative change of E
                                      // over a window below this (> 0, >= 8 epsilon of Real)
    Real ekin_tol = Real(1e-12);      // run.ekin_tol: paper's rule, E_kin / N below this (> 0)
    Real residual_tol = Real(1e-3);   // run.residual_tol: max|F| and max|tau| against the mean
                                      // contact force (times the mean half-length) below this
                                      // (> 0, >= sqrt(epsilon) of Real)
    Real energy_floor = Real(1e-16);  // run.energy_floor: E / N below this ends unjammed (>= 0)
    int stall_checks = 40;            // run.stall_checks: windows meeting the paper's rule but not
                                      // the residuals before the run ends stalled (>= 1)
    Real dt_stall = Real(1e-6);       // run.dt_stall: dt below this times run.dt ends stalled, in (0, 1)
    Real blowup_factor = Real(1e3);   // run.blowup_factor: E above this times its start ends
                                      // diverged (> 1)
    Real max_move = Real(1.0);        // run.max_move: a rod moving more than this times d_min in
                                      // one step ends diverged (> 0)

    // Every field, in the order above; throws scpack::Error "<field> = <value>: <why>".
    void validate() const
    {
        validate_contact();
        policy.validate(dt);
        require_param(dt > 0, "run.dt", dt, "must be > 0");
        require_param(mass > 0, "run.mass", mass, "must be > 0");
        require_param(skin >= 0, "run.skin", skin, "must be >= 0 (0: automatic)");
        require_param(max_steps >= 1, "run.max_steps", max_steps, "must be >= 1");
        require_param(check_interval >= 1, "run.check_interval", check_interval, "must be >= 1");
        // Tolerances the working precision cannot resolve are refused, not silently missed:
        // relative energy changes need a few ulps of headroom, force residuals the square
        // root of the precision (cancellation in the per-rod contact sums).
        double const eps = double(std::numeric_limits<Real>::epsilon());
        require_param(energy_rel_tol > 0, "run.energy_rel_tol", energy_rel_tol, "must be > 0");
        require_param(double(energy_rel_tol) >= 8 * eps, "run.energy_rel_tol", energy_rel_tol,
                      "below what this precision resolves (8 epsilon)");
        require_param(ekin_tol > 0, "run.ekin_tol", ekin_tol, "must be > 0");
        require_param(residual_tol > 0, "run.residual_tol", residual_tol, "must be > 0");
        require_param(double(residual_tol) >= std::sqrt(eps), "run.residual_tol", residual_tol,
                      "below what this precision resolves (sqrt(epsilon))");
        require_param(energy_floor >= 0, "run.energy_floor", energy_floor, "must be >= 0");
        require_param(stall_checks >= 1, "run.stall_checks", stall_checks, "must be >= 1");
        require_param(dt_stall > 0 && dt_stall < 1, "run.dt_stall", dt_stall, "must be in (0, 1)");
        require_param(blowup_factor > 1, "run.blowup_factor", blowup_factor, "must be > 1");
        require_param(max_move > 0, "run.max_move", max_move, "must be > 0");
    }

    // A valid request that will likely end not_converged, in words ("" if none). Measured
    // (benchmarks/RESULTS.md): single precision floors at residuals of 2e-3 to 4e-3 near
    // jamming at N ~ 3000, alpha 10-20. The caller decides whether to show it.
    std::string precision_warning() const
    {
        if (sizeof(Real) == 4 && double(residual_tol) < 1e-2)
            return "run.residual_tol = " + param_value(residual_tol) +
                   " in single precision: residuals floor at 2e-3 to 4e-3 near jamming for N ~ 3000 "
                   "(benchmarks/RESULTS.md); expect not_converged";
        return {};
    }

  private:
    void validate_contact() const
    {
        using geometry::NearParallelRule;
        auto const& np = contact.near_parallel;
        double const half_pi = 0.5 * geometry::pi;
        require_param(contact.k_n > 0, "contact.k_n", contact.k_n, "must be > 0");
        require_param(contact.c_n >= 0, "contact.c_n", contact.c_n, "must be >= 0");
        double const th = double(np.theta_thres);
        if (np.rule == NearParallelRule::linear_theta || np.rule == NearParallelRule::smooth_theta)
            require_param(th > 0 && th <= half_pi, "contact.theta_thres", np.theta_thres,
                          "must be in (0, pi/2] radians for this rule");
        else if (np.rule == NearParallelRule::lateral_miss)
            require_param(th > 0, "contact.theta_thres", np.theta_thres, "must be > 0 (a length) for lateral_miss");
        else
            require_param(th >= 0, "contact.theta_thres", np.theta_thres, "must be >= 0");
        double const tp = double(np.two_point_angle);
        if (np.rule == NearParallelRule::two_point)
            require_param(tp > 0 && tp <= half_pi, "contact.two_point_angle", np.two_point_angle,
                          "must be in (0, pi/2] radians");
        else
            require_param(tp >= 0, "contact.two_point_angle", np.two_point_angle, "must be >= 0");
        bool damps = false;
        contact::with_pair_rule(np.rule, [&](auto rule) { damps = decltype(rule)::damps; });
        if (!damps)
            require_param(!(contact.c_n > 0), "contact.c_n", contact.c_n,
                          "must be 0 with near_parallel_rule " + std::string(geometry::to_string(np.rule)) +
                              " (no single contact point to damp)");
    }
};

} // namespace scpack::minimize
