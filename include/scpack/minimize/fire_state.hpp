#pragma once
// What every policy's Decide shares: counting the step, FIRE mixing (the state itself: kernels/step_state.hpp).

#include <cmath>

#include "scpack/core/macros.hpp"
#include "scpack/kernels/step_state.hpp"

namespace scpack::minimize
{

// The state and the sums live with the kernels that read and write them (kernels/step_state.hpp).
using kernels::CombineStepSums;
using kernels::FireState;
using kernels::StepSums;

// Every policy's Decide starts here: count the step and keep its reductions.
template <class Real> SCPACK_INLINE void record_step(FireState<Real>& f, StepSums<Real> const& s)
{
    f.step += 1;
    f.energy = s.energy;
    f.ekin = s.ekin;
    f.power = s.power;
    f.max_force2 = s.max_force2;
    f.max_torque2 = s.max_torque2;
    f.max_move = s.max_move > f.max_move ? s.max_move : f.max_move;
}

// FIRE mixing with parameter a, for translations and rotations separately:
//   v <- (1 - a) v + a |v| F/|F|,   L <- (1 - a) L + a |L| tau/|tau|
template <class Real> SCPACK_INLINE void set_fire_mixing(FireState<Real>& f, StepSums<Real> const& s, Real a)
{
    f.mix_v = Real(1) - a;
    f.mix_f = s.f2 > Real(0) ? a * std::sqrt(s.v2 / s.f2) : Real(0);
    f.mix_l = Real(1) - a;
    f.mix_t = s.t2 > Real(0) ? a * std::sqrt(s.l2 / s.t2) : Real(0);
}

} // namespace scpack::minimize
