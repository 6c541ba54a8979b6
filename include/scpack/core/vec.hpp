#pragma once
// Small fixed-size vector and quaternion types usable in device code.
//
// Eigen stays on the host side (tools, analysis); kernels use these plain aggregates so that
// every functor is trivially copyable and compiles with nvcc and g++ alike.

#include <cmath>

#include "scpack/core/macros.hpp"

namespace scpack
{

template <class Real> struct Vec3
{
    Real x, y, z;

    SCPACK_INLINE Real& operator[](int k) { return k == 0 ? x : (k == 1 ? y : z); }
    SCPACK_INLINE Real operator[](int k) const { return k == 0 ? x : (k == 1 ? y : z); }
};

template <class Real> SCPACK_INLINE Vec3<Real> operator+(Vec3<Real> a, Vec3<Real> b)
{
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class Real> SCPACK_INLINE Vec3<Real> operator-(Vec3<Real> a, Vec3<Real> b)
{
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class Real> SCPACK_INLINE Vec3<Real> operator-(Vec3<Real> a) { return {-a.x, -a.y, -a.z}; }
template <class Real> SCPACK_INLINE Vec3<Real> operator*(Real s, Vec3<Real> a)
{
    return {s * a.x, s * a.y, s * a.z};
}
template <class Real> SCPACK_INLINE Vec3<Real> operator*(Vec3<Real> a, Real s) { return s * a; }
template <class Real> SCPACK_INLINE Vec3<Real>& operator+=(Vec3<Real>& a, Vec3<Real> b)
{
    a.x += b.x;
    a.y += b.y;
    a.z += b.z;
    return a;
}
template <class Real> SCPACK_INLINE Vec3<Real>& operator-=(Vec3<Real>& a, Vec3<Real> b)
{
    a.x -= b.x;
    a.y -= b.y;
    a.z -= b.z;
    return a;
}
template <class Real> SCPACK_INLINE Real dot(Vec3<Real> a, Vec3<Real> b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class Real> SCPACK_INLINE Vec3<Real> cross(Vec3<Real> a, Vec3<Real> b)
{
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class Real> SCPACK_INLINE Real norm2(Vec3<Real> a) { return dot(a, a); }
// Unqualified sqrt: a forward-mode Dual (core/dual.hpp) brings its own; for float and double it is std::sqrt.
template <class Real> SCPACK_INLINE Real norm(Vec3<Real> a)
{
    using std::sqrt;
    return sqrt(dot(a, a));
}

// Unit quaternion q = (w, x, y, z) = w + x i + y j + z k; rotates body vectors into the lab.
template <class Real> struct Quat
{
    Real w, x, y, z;
};

template <class Real> SCPACK_INLINE Quat<Real> operator*(Quat<Real> a, Quat<Real> b)
{
    return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

template <class Real> SCPACK_INLINE Real norm(Quat<Real> q)
{
    return std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
}

template <class Real> SCPACK_INLINE Quat<Real> normalized(Quat<Real> q)
{
    Real const inv = Real(1) / norm(q);
    return {q.w * inv, q.x * inv, q.y * inv, q.z * inv};
}

// a * b + c rounded once, on the host and on the device alike (explicit, so no compiler's
// choice of contraction can make the two differ).
SCPACK_INLINE double fused_multiply_add(double a, double b, double c) { return ::fma(a, b, c); }
SCPACK_INLINE float fused_multiply_add(float a, float b, float c) { return ::fmaf(a, b, c); }

// Body axis: the rod's axis is the body-frame z axis, u = q e_z q*. Written with explicit
// FMAs: the axis is stored state, recomputed from q wherever q comes from (a step on the
// device, a checkpoint read on the host), and a resumed run continues bit for bit only if
// every such place gives the same bits; nvcc otherwise contracts `x*z + w*y` as it likes.
template <class Real> SCPACK_INLINE Vec3<Real> body_axis(Quat<Real> q)
{
    return {Real(2) * fused_multiply_add(q.x, q.z, q.w * q.y), Real(2) * fused_multiply_add(q.y, q.z, -(q.w * q.x)),
            Real(1) - Real(2) * fused_multiply_add(q.x, q.x, q.y * q.y)};
}

// Rotate v by q (lab = q v q*).
template <class Real> SCPACK_INLINE Vec3<Real> rotate(Quat<Real> q, Vec3<Real> v)
{
    Vec3<Real> const u{q.x, q.y, q.z};
    Vec3<Real> const t = Real(2) * cross(u, v);
    return v + q.w * t + cross(u, t);
}

// Quaternion whose body axis is the given unit vector (shortest rotation from e_z).
template <class Real> SCPACK_INLINE Quat<Real> quat_from_axis(Vec3<Real> u)
{
    // rotation taking e_z to u: q = (1 + e_z.u, e_z x u) normalised
    Real const w = Real(1) + u.z;
    if (w < Real(1e-12))
        return {Real(0), Real(1), Real(0), Real(0)}; // u = -e_z: half turn about x
    return normalized(Quat<Real>{w, -u.y, u.x, Real(0)});
}

} // namespace scpack
