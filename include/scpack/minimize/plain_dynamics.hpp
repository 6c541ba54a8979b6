#pragma once
// A "minimiser" policy that leaves the dynamics alone: constant dt, no mixing, no resets.
// Used by tests to check that the integrator conserves E + E_kin (velocity Verlet and the
// quaternion update), independent of FIRE.

#include "scpack/minimize/policy.hpp"

namespace scpack::minimize
{

template <class Real> struct PlainDynamics
{
    struct Params
    {
        void validate_knobs() const {} // no knobs
        void validate(Real) const {}
    };
    static constexpr char const* name = "nve";

    struct Rule
    {
        SCPACK_HD static void apply(FireState<Real>& f, StepSums<Real> const&, Params const&)
        {
            f.mix_v = f.mix_l = Real(1);
            f.mix_f = f.mix_t = Real(0);
        }
    };
    using Decide = PolicyDecide<Real, Params, Rule>;

    static FireState<Real> initial_state(Params const&, Real dt) { return start_state(dt, Real(0)); }
};

} // namespace scpack::minimize
