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
#include "scpack/minimize/fire_state.hpp"

namespace scpack::minimize
{

template <class Real> struct FireParams
{
    int n_min = 5;
    Real f_inc = Real(1.1);
    Real f_dec = Real(0.5);
    Real alpha_start = Real(0.1);
    Real f_alpha = Real(0.99);
    Real dt_max = Real(0.2); // 10 x the default initial dt; 0.5 is past stability (README)
};

// The minimiser policy: Minimizer<Backend, Real, Policy> calls Policy::Decide once per step.
template <class Real> struct Fire
{
    using Params = FireParams<Real>;
    static constexpr char const* name = "fire";

    struct Decide
    {
        FireState<Real>* state;
        StepSums<Real> const* sums;
        Params p;

        SCPACK_HD void operator()(int) const
        {
            FireState<Real>& f = *state;
            StepSums<Real> const s = *sums;
            record_step(f, s);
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

    static FireState<Real> initial_state(Params const& p, Real dt)
    {
        FireState<Real> s;
        s.dt = dt;
        s.alpha = p.alpha_start;
        return s;
    }
};

} // namespace scpack::minimize
