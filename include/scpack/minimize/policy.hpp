#pragma once
// What Minimizer<Backend, Real, Policy> asks of a minimiser policy (fire.hpp, fire2.hpp,
// plain_dynamics.hpp):
//   Params               its knobs, with validate_knobs() (each knob's own range) and
//                        validate(Real run_dt) (those and the bounds against run.dt;
//                        core/param_check.hpp's messages);
//   name                 its name in configs and files, also the config section of its knobs;
//   Decide               a one-thread device functor, built as Decide{state, sums, params} and
//                        run once per step after the step's reduction;
//   initial_state(p, dt) the FireState a run starts from.
// PolicyDecide is that Decide for every policy: what all of them do with a step's sums, then
// the policy's own rule, so a new policy writes only Rule::apply.

#include "scpack/core/macros.hpp"
#include "scpack/minimize/fire_state.hpp"
#include "scpack/core/param_check.hpp"

namespace scpack::minimize
{

// Rule: a type with static SCPACK_HD void apply(FireState&, StepSums const&, Params const&).
template <class Real, class Params, class Rule> struct PolicyDecide
{
    FireState<Real>* state;
    StepSums<Real> const* sums;
    Params p;

    SCPACK_HD void operator()(int) const
    {
        FireState<Real>& f = *state;
        StepSums<Real> const s = *sums;
        record_step(f, s);
        Rule::apply(f, s, p);
    }
};

template <class Real> FireState<Real> start_state(Real dt, Real alpha)
{
    FireState<Real> s;
    s.dt = dt;
    s.alpha = alpha;
    return s;
}

// The knobs FIRE and FIRE 2.0 share, with the same defaults and ranges; `section` names them
// in messages (the policy's name: fire.f_inc, fire2.f_inc).
template <class Real> struct FireSchedule
{
    Real f_inc = Real(1.1);   // dt growth factor after enough P > 0 steps (>= 1)
    Real f_dec = Real(0.5);   // dt cut on P <= 0, in (0, 1)
    Real f_alpha = Real(0.99); // alpha decay factor, in (0, 1]
    Real dt_max = Real(0.2);  // largest time step (>= run.dt); 10 x the default run.dt, 0.5 is
                              // past stability (docs/README.md, conventions in short)

    // The knobs on their own (validate_knobs of a policy's Params)...
    void validate_schedule(std::string const& section, Real alpha_start) const
    {
        require_param(f_inc >= 1, section + ".f_inc", f_inc, "must be >= 1");
        require_param(f_dec > 0 && f_dec < 1, section + ".f_dec", f_dec, "must be in (0, 1)");
        require_param(alpha_start >= 0 && alpha_start < 1, section + ".alpha_start", alpha_start,
                      "must be in [0, 1)");
        require_param(f_alpha > 0 && f_alpha <= 1, section + ".f_alpha", f_alpha, "must be in (0, 1]");
    }
    // ...and against the run's time step (validate(run_dt)).
    void validate_dt_max(std::string const& section, Real run_dt) const
    {
        require_param(dt_max >= run_dt, section + ".dt_max", dt_max, "must be >= run.dt = " + param_value(run_dt));
    }
};

} // namespace scpack::minimize
