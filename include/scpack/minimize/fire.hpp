#pragma once
// FIRE (Bitzek, Koskinen, Gaehler, Moseler, Gumbsch, PRL 97, 170201 (2006)) with rotations.
//
// After each velocity-Verlet step the power P = sum F.v + tau.w decides:
//   P > 0:  v <- (1 - a) v + a |v| F/|F|     (translations)
//           L <- (1 - a) L + a |L| tau/|tau| (rotations, on the lab-frame angular momentum)
//           after N_min such steps in a row: dt <- min(f_inc dt, dt_max), a <- f_alpha a
//   P <= 0: v <- 0, L <- 0, dt <- f_dec dt, a <- alpha_start
// NOTE: translations and rotations are mixed separately, each with its own norms (as HOOMD's
// FIRE minimiser does), while one combined power decides; mixing one 5N-vector would weigh
// linear and angular velocities, which have different units, against each other.
// The decision is a single-thread functor on the device: the host reads its results only
// when it checks convergence.

#include <cmath>

#include "scpack/core/macros.hpp"
#include "scpack/minimize/policy.hpp"

namespace scpack::minimize
{

// fire.* in sc_jam's config; f_inc, f_dec, f_alpha, dt_max: FireSchedule (policy.hpp).
template <class Real> struct FireParams : FireSchedule<Real>
{
    int n_min = 5;                 // N_min: steps with P > 0 before dt grows (>= 0)
    Real alpha_start = Real(0.1);  // initial mixing alpha, in [0, 1)

    void validate_knobs() const
    {
        require_param(n_min >= 0, "fire.n_min", n_min, "must be >= 0");
        this->validate_schedule("fire", alpha_start);
    }
    void validate(Real run_dt) const
    {
        validate_knobs();
        this->validate_dt_max("fire", run_dt);
    }
};

// The minimiser policy (policy.hpp): FIRE's rule after each step.
template <class Real> struct Fire
{
    using Params = FireParams<Real>;
    static constexpr char const* name = "fire";

    struct Rule
    {
        SCPACK_HD static void apply(FireState<Real>& f, StepSums<Real> const& s, Params const& p)
        {
            if (s.power > Real(0))
            {
                Real const a = f.alpha;
                set_fire_mixing(f, s, a);
                if (f.n_positive > p.n_min)
                {
                    Real const dt = f.dt * p.f_inc;
                    f.dt = dt < p.dt_max ? dt : p.dt_max;
                    f.alpha = a * p.f_alpha;
                }
                f.n_positive += 1;
            }
            else
            {
                f.mix_v = f.mix_f = f.mix_l = f.mix_t = Real(0);
                f.dt *= p.f_dec;
                f.alpha = p.alpha_start;
                f.n_positive = 0;
                f.resets += 1;
            }
        }
    };
    using Decide = PolicyDecide<Real, Params, Rule>;

    static FireState<Real> initial_state(Params const& p, Real dt) { return start_state(dt, p.alpha_start); }
};

} // namespace scpack::minimize
