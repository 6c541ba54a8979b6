#pragma once
// Raw-pointer views of the particle and neighbour arrays, passed by value into functors.
// They hold no ownership and no backend types, so every kernel is trivially copyable.

#include "scpack/core/vec.hpp"

namespace scpack
{

template <class Real> struct ParticleView
{
    Vec3<Real>* pos;        // centres, wrapped into the box
    Quat<Real>* quat;       // orientation
    Vec3<Real>* axis;       // unit axis u = body_axis(quat), cached
    Vec3<Real>* vel;        // translational velocity
    Vec3<Real>* angmom;     // angular momentum, lab frame, kept normal to the axis
    Vec3<Real>* force;      // total force
    Vec3<Real>* torque;     // total torque about the centre
    Real* energy;           // per-particle share of the contact energy (half of each pair)
    Real const* diam;       // cap diameter d
    Real const* half_len;   // l / 2
    Real const* inv_inertia; // 1 / I_perp
};

struct NeighborView
{
    int const* count; // neighbours of i
    int const* list;  // list[i * stride + k], in the rebuild's deterministic stencil-scan order
    int stride;
};

} // namespace scpack
