#pragma once
// FIRE 2.0 (Guenole, Noehring, Vaid, Houlle, Xie, Prakash, Bitzek, Comput. Mater. Sci. 175,
// 109584 (2020)), as a policy beside FIRE (minimize/fire.hpp).
//
// Differences from FIRE (their Algorithm 2, on our velocity-Verlet pipeline):
//   * dt grows and alpha shrinks only after N_delay positive steps in a row;
//   * P <= 0: after the initial N_delay steps dt <- max(f_dec dt, dt_min); alpha <- alpha_start;
//     the centres are moved back by half a step, x <- x - dt/2 v, then v <- 0.
// NOTE: the half-step backtrack is applied to centres only; orientations are not moved back
// (their angular momentum is zeroed as in FIRE). Translations and rotations are mixed
// separately, as in our FIRE.

#include <cmath>

#include "scpack/core/macros.hpp"
#include "scpack/minimize/policy.hpp"

namespace scpack::minimize
{

// fire2.* in sc_jam's config (Guenole et al.'s values); f_inc, f_dec, f_alpha, dt_max:
// FireSchedule (policy.hpp).
template <class Real> struct Fire2Params : FireSchedule<Real>
{
    int n_delay = 20;              // N_delay: P > 0 steps before dt grows, and first steps
                                   // without dt cuts (>= 0)
    Real alpha_start = Real(0.25); // initial mixing alpha, in [0, 1)
    Real dt_min = Real(0.0004);    // smallest dt a cut leaves: 0.02 of the default run.dt,
                                   // in (0, run.dt]

    void validate_knobs() const
    {
        require_param(n_delay >= 0, "fire2.n_delay", n_delay, "must be >= 0");
        this->validate_schedule("fire2", alpha_start);
        require_param(dt_min > 0, "fire2.dt_min", dt_min, "must be > 0");
    }
    void validate(Real run_dt) const
    {
        validate_knobs();
        this->validate_dt_max("fire2", run_dt);
        require_param(dt_min <= run_dt, "fire2.dt_min", dt_min, "must be <= run.dt = " + param_value(run_dt));
    }
};

template <class Real> struct Fire2
{
    using Params = Fire2Params<Real>;
    static constexpr char const* name = "fire2";

    struct Rule
    {
        SCPACK_HD static void apply(FireState<Real>& f, StepSums<Real> const& s, Params const& p)
        {
            f.backtrack = Real(0);
            if (s.power > Real(0))
            {
                Real const a = f.alpha;
                set_fire_mixing(f, s, a);
                f.n_positive += 1;
                if (f.n_positive > p.n_delay)
                {
                    Real const dt = f.dt * p.f_inc;
                    f.dt = dt < p.dt_max ? dt : p.dt_max;
                    f.alpha = a * p.f_alpha;
                }
            }
            else
            {
                if (f.step > p.n_delay)
                {
                    Real const dt = f.dt * p.f_dec;
                    f.dt = dt > p.dt_min ? dt : p.dt_min;
                    f.alpha = p.alpha_start;
                }
                f.backtrack = -Real(0.5) * f.dt;
                f.mix_v = f.mix_f = f.mix_l = f.mix_t = Real(0);
                f.n_positive = 0;
                f.resets += 1;
            }
        }
    };
    using Decide = PolicyDecide<Real, Params, Rule>;

    static FireState<Real> initial_state(Params const& p, Real dt) { return start_state(dt, p.alpha_start); }
};

} // namespace scpack::minimize
