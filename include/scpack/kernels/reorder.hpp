#pragma once
// Reorder the per-rod device arrays: new slot k takes old slot from[k]. The minimiser keeps
// rods in cell order at large N (neighbours near each other in memory, so the force and list
// gathers hit cache) and maps every output back to the caller's rod order.

#include "scpack/core/views.hpp"

namespace scpack::kernels
{

template <class Real> struct ReorderRods
{
    ParticleView<Real> dst; // the live arrays
    Vec3<Real> const* pos;  // copies of them taken before the launch
    Quat<Real> const* quat;
    Vec3<Real> const* axis;
    Vec3<Real> const* vel;
    Vec3<Real> const* angmom;
    Vec3<Real> const* force;
    Vec3<Real> const* torque;
    Real const* energy;
    Real const* diam;
    Real const* half_len;
    Real const* inv_inertia;
    Real* diam_out; // the live shape arrays (ParticleView holds them const)
    Real* half_len_out;
    Real* inv_inertia_out;
    int const* from;

    SCPACK_HD void operator()(int k) const
    {
        int const o = from[k];
        dst.pos[k] = pos[o];
        dst.quat[k] = quat[o];
        dst.axis[k] = axis[o];
        dst.vel[k] = vel[o];
        dst.angmom[k] = angmom[o];
        dst.force[k] = force[o];
        dst.torque[k] = torque[o];
        dst.energy[k] = energy[o];
        diam_out[k] = diam[o];
        half_len_out[k] = half_len[o];
        inv_inertia_out[k] = inv_inertia[o];
    }
};

} // namespace scpack::kernels
