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
#include "scpack/minimize/fire_state.hpp"

namespace scpack::minimize
{

template <class Real> struct Fire2Params
{
    int n_delay = 20;
    Real f_inc = Real(1.1);
    Real f_dec = Real(0.5);
    Real alpha_start = Real(0.25);
    Real f_alpha = Real(0.99);
    Real dt_max = Real(0.2);
    Real dt_min = Real(0.0004); // 0.02 dt of the default initial dt
};

template <class Real> struct Fire2
{
    using Params = Fire2Params<Real>;
    static constexpr char const* name = "fire2";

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

    static FireState<Real> initial_state(Params const& p, Real dt)
    {
        FireState<Real> s;
        s.dt = dt;
        s.alpha = p.alpha_start;
        return s;
    }
};

} // namespace scpack::minimize
