#pragma once
// FIRE's scalar state, kept in device memory so that no step needs the host.

#include <cmath>

#include "scpack/core/macros.hpp"

namespace scpack::minimize
{

template <class Real> struct FireState
{
    Real dt = Real(0);
    Real alpha = Real(0);
    int n_positive = 0;   // steps since the last P <= 0
    long long step = 0;   // steps taken
    long long resets = 0; // P <= 0 events

    // Velocity update applied at the start of the next step (FIRE mixing, or zeroing):
    //   v <- mix_v v + mix_f F,   L <- mix_l L + mix_t tau
    Real mix_v = Real(1), mix_f = Real(0), mix_l = Real(1), mix_t = Real(0);
    // Centres are first moved by backtrack * v (FIRE 2.0's half-step back; 0 for FIRE)
    Real backtrack = Real(0);

    // Reductions of the last step (after the full velocity-Verlet step, before mixing)
    Real energy = Real(0);
    Real ekin = Real(0);   // before FIRE zeroes velocities
    Real power = Real(0);
    Real max_force2 = Real(0);
    Real max_torque2 = Real(0);
    // Largest distance any backbone point moved in one step, since the start (sticky): a
    // stable step moves rods by a small fraction of a diameter (divergence test).
    Real max_move = Real(0);
};

// Per-step sums over particles, fused into one reduction pass.
template <class Real> struct StepSums
{
    Real power = Real(0); // sum F.v + tau.w
    Real v2 = Real(0);    // sum |v|^2
    Real f2 = Real(0);    // sum |F|^2
    Real l2 = Real(0);    // sum |L|^2
    Real t2 = Real(0);    // sum |tau|^2
    Real energy = Real(0);
    Real ekin = Real(0);
    Real max_force2 = Real(0);
    Real max_torque2 = Real(0);
    Real max_move = Real(0); // max_i dt (|v_i| + h_i |w_i|)
};

template <class Real> struct CombineStepSums
{
    SCPACK_HD StepSums<Real> operator()(StepSums<Real> const& a, StepSums<Real> const& b) const
    {
        StepSums<Real> c;
        c.power = a.power + b.power;
        c.v2 = a.v2 + b.v2;
        c.f2 = a.f2 + b.f2;
        c.l2 = a.l2 + b.l2;
        c.t2 = a.t2 + b.t2;
        c.energy = a.energy + b.energy;
        c.ekin = a.ekin + b.ekin;
        c.max_force2 = a.max_force2 > b.max_force2 ? a.max_force2 : b.max_force2;
        c.max_torque2 = a.max_torque2 > b.max_torque2 ? a.max_torque2 : b.max_torque2;
        c.max_move = a.max_move > b.max_move ? a.max_move : b.max_move;
        return c;
    }
};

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
