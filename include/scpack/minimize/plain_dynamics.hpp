#pragma once
// A "minimiser" policy that leaves the dynamics alone: constant dt, no mixing, no resets.
// Used by tests to check that the integrator conserves E + E_kin (velocity Verlet and the
// quaternion update), independent of FIRE.

#include "scpack/minimize/fire_state.hpp"

namespace scpack::minimize
{

template <class Real> struct PlainDynamics
{
    struct Params
    {
    };
    static constexpr char const* name = "nve";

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
            f.mix_v = f.mix_l = Real(1);
            f.mix_f = f.mix_t = Real(0);
        }
    };

    static FireState<Real> initial_state(Params const&, Real dt)
    {
        FireState<Real> s;
        s.dt = dt;
        return s;
    }
};

} // namespace scpack::minimize
