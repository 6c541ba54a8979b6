#pragma once
// The step's scalar state in device memory, and the per-step reduction over particles: what
// the step kernels read (dt, the velocity mixing) and write (the sums). A minimiser's policy
// (minimize/) decides the state from the sums; the kernels know no policy.

#include "scpack/core/macros.hpp"

namespace scpack::kernels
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

} // namespace scpack::kernels
