#pragma once
// The per-particle parts of one FIRE step around the force evaluation:
//   Drift: apply the FIRE velocity decision of the last step, half kick, full drift and
//          rotation, wrap into the box, flag a neighbour rebuild if the rod moved > skin/2.
//   Kick:  the second half kick (fused into the force kernel unless damping is on).
//   StepSumsOf: the per-particle terms of the fused reduction.

#include "scpack/box/periodic_box.hpp"
#include "scpack/core/atomic.hpp"
#include "scpack/core/error.hpp"
#include "scpack/core/views.hpp"
#include "scpack/kernels/rigid_body.hpp"
#include "scpack/kernels/step_state.hpp"

namespace scpack::kernels
{

template <class Real> struct Drift
{
    ParticleView<Real> p;
    FireState<Real> const* fire;
    box::PeriodicBox<Real> box;
    Real inv_mass;
    Vec3<Real> const* ref_pos;
    Vec3<Real> const* ref_axis;
    Real half_skin;
    int* flags;

    SCPACK_HD void operator()(int i) const
    {
        FireState<Real> const& f = *fire;
        Real const dt = f.dt;
        Vec3<Real> const F = p.force[i], T = p.torque[i];
        Vec3<Real> const x_start = p.pos[i] + f.backtrack * p.vel[i];
        Vec3<Real> v = f.mix_v * p.vel[i] + f.mix_f * F;
        Vec3<Real> const L_old = f.mix_l * p.angmom[i] + f.mix_t * T;
        v += (Real(0.5) * dt * inv_mass) * F;
        Vec3<Real> L = L_old + (Real(0.5) * dt) * T;
        Vec3<Real> const x = box.wrap(x_start + dt * v);
        Quat<Real> const q = rotate_step(p.quat[i], L_old, L, p.inv_inertia[i], dt);
        Vec3<Real> const u = body_axis(q);
        L = remove_axial(L, u); // no spin about the own axis
        p.pos[i] = x;
        p.quat[i] = q;
        p.axis[i] = u;
        p.vel[i] = v;
        p.angmom[i] = L;
        // any backbone point moved at most |dR| + h |du|
        Real const moved = norm(box.min_image(x - ref_pos[i])) + p.half_len[i] * norm(u - ref_axis[i]);
        if (moved > half_skin)
            atomic_fetch_or(flags, int(REBUILD_NEEDED));
    }
};

template <class Real> struct Kick
{
    ParticleView<Real> p;
    FireState<Real> const* fire;
    Real inv_mass;

    SCPACK_HD void operator()(int i) const
    {
        Real const h = Real(0.5) * fire->dt;
        p.vel[i] += (h * inv_mass) * p.force[i];
        p.angmom[i] += h * p.torque[i];
    }
};

template <class Real> struct StepSumsOf
{
    ParticleView<Real> p;
    Real mass;
    FireState<Real> const* fire; // dt of the step just taken

    SCPACK_HD StepSums<Real> operator()(int i) const
    {
        Vec3<Real> const v = p.vel[i], F = p.force[i], L = p.angmom[i], T = p.torque[i];
        Vec3<Real> const w = p.inv_inertia[i] * L;
        StepSums<Real> s;
        s.power = dot(F, v) + dot(T, w);
        s.v2 = norm2(v);
        s.f2 = norm2(F);
        s.l2 = norm2(L);
        s.t2 = norm2(T);
        s.energy = p.energy[i];
        s.ekin = Real(0.5) * (mass * s.v2 + dot(L, w));
        s.max_force2 = s.f2;
        s.max_torque2 = s.t2;
        s.max_move = fire->dt * (std::sqrt(s.v2) + p.half_len[i] * norm(w));
        return s;
    }
};

} // namespace scpack::kernels
