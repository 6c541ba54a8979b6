#pragma once
// Rigid-body update of one rod: velocity Verlet for the centre, and the paper's appendix for
// the orientation (quaternion, Richardson-like two-step update, angular momentum in the lab
// frame). Written for an axisymmetric rod without spin about its own axis (5 degrees of
// freedom): the angular momentum is kept normal to the axis, so w = L / I_perp, which is what
// I w = R(q) L gives with a diagonal body-frame inertia when L has no axial part.

#include "scpack/core/vec.hpp"

namespace scpack::kernels
{

// dq/dt = 1/2 (0, w_lab) * q   (equivalently 1/2 W^T(q) (w_body, 0), paper appendix)
template <class Real> SCPACK_INLINE Quat<Real> quat_rate(Quat<Real> q, Vec3<Real> w)
{
    Quat<Real> const wq{Real(0), w.x, w.y, w.z};
    Quat<Real> const d = wq * q;
    return {Real(0.5) * d.w, Real(0.5) * d.x, Real(0.5) * d.y, Real(0.5) * d.z};
}

template <class Real> SCPACK_INLINE Quat<Real> axpy(Real a, Quat<Real> x, Quat<Real> y)
{
    return {y.w + a * x.w, y.x + a * x.x, y.y + a * x.y, y.z + a * x.z};
}

template <class Real> SCPACK_INLINE Vec3<Real> remove_axial(Vec3<Real> L, Vec3<Real> u)
{
    return L - dot(L, u) * u;
}

// Advance the orientation over dt. L_old: angular momentum at the start of the step;
// L_half = L_old + dt/2 tau. Returns the renormalised quaternion.
//   q1 = q + dt qdot(q, w_old);  q_half = q + dt/2 qdot(q, w_old)
//   q2 = q_half + dt/2 qdot(q_half, w_half);  q_new = 2 q2 - q1
template <class Real>
SCPACK_INLINE Quat<Real> rotate_step(Quat<Real> q, Vec3<Real> L_old, Vec3<Real> L_half, Real inv_inertia, Real dt)
{
    Vec3<Real> const w_old = inv_inertia * L_old;
    Quat<Real> const qd_old = quat_rate(q, w_old);
    Quat<Real> const q1 = axpy(dt, qd_old, q);
    Quat<Real> const q_half = axpy(Real(0.5) * dt, qd_old, q);
    Vec3<Real> const u_half = body_axis(normalized(q_half));
    Vec3<Real> const w_half = inv_inertia * remove_axial(L_half, u_half);
    Quat<Real> const q2 = axpy(Real(0.5) * dt, quat_rate(q_half, w_half), q_half);
    Quat<Real> const q_new{Real(2) * q2.w - q1.w, Real(2) * q2.x - q1.x, Real(2) * q2.y - q1.y,
                           Real(2) * q2.z - q1.z};
    return normalized(q_new);
}

} // namespace scpack::kernels
