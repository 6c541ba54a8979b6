#pragma once
// Closest approach of two spherocylinder backbones, exact and with the near-parallel blend.
//
// Backbone points p_i(s) = R_i + s u_i with s in [-h_i, h_i], h_i = l_i / 2 (docs/conventions.md, "Contact geometry").
// Given r0 = R_i - R_j (already the minimum image) the separation is
//     r(s, t) = r0 + s u_i - t u_j,
// and the exact contact location (s*, t*) minimises |r(s, t)| over the rectangle.
//
// Exact minimiser: the clamped-line method (C. Ericson, Real-Time Collision Detection, 5.1.9):
// solve the two infinite lines, clamp s, take the optimal t for that s, and if t had to be
// clamped, re-optimise s for the clamped t. For a convex quadratic on a rectangle this finds
// the global minimum. When the axes are parallel the minimiser is not unique; we then start
// from s = 0, which yields *a* closest pair (the distance is right, the location arbitrary).
//
// Near-parallel blend (the paper's fix): for exactly parallel rods the contact is put at the
// centre (s_c, t_c) of the overlap of the two segments projected on each other's axis. For
// theta = arccos|u_i.u_j| below a threshold, the location used is the blend
//     (s, t) = w (s*, t*) + (1 - w) (s_c, t_c),
// so the force is continuous in orientation. The blend is not conservative (docs/conventions.md, "Contact geometry").

#include <cmath>

#include "scpack/core/macros.hpp"
#include "scpack/core/vec.hpp"

namespace scpack::geometry
{

// How the contact location is chosen for nearly parallel rods.
enum class NearParallelRule : int
{
    exact = 0,        // always the exact minimiser (distance kink at theta = 0)
    linear_theta = 1, // the paper: w = theta / theta_thres
    smooth_theta = 2, // C1 weight: x = theta / theta_thres, w = x^2 (3 - 2x)
    lateral_miss = 3, // w = ((h_i + h_j)/2) sin(theta) / theta_thres: a threshold on the miss
    two_point = 4,    // conservative: energy blended towards the overlap-interval ends
                      // (contact/two_point_rule.hpp); the contact location here stays exact
};

template <class Real> struct NearParallelParams
{
    NearParallelRule rule = NearParallelRule::linear_theta;
    // the config's contact.theta_thres (one name in the config, the code and the file's /model):
    // radians for *_theta rules, a length for lateral_miss
    Real theta_thres = Real(0.1);
    // two_point only: the angle (radians) below which the energy moves from the exact overlap
    // towards the two ends of the projected overlap interval (contact/two_point_rule.hpp)
    Real two_point_angle = Real(0.1);
};

template <class Real> struct ClosestApproach
{
    Real s;        // parameter on segment i
    Real t;        // parameter on segment j
    Vec3<Real> r;  // r0 + s u_i - t u_j, points from j to i
    Real dist2;    // |r|^2
};

template <class Real> SCPACK_INLINE Real abs_of(Real x) { return x < Real(0) ? -x : x; }
template <class Real> SCPACK_INLINE Real min_of(Real a, Real b) { return a < b ? a : b; }
template <class Real> SCPACK_INLINE Real max_of(Real a, Real b) { return a < b ? b : a; }

// A zero-length segment (a sphere, h = 0) gives h itself, not x == 0: the same value, but a
// forward-mode Dual (core/dual.hpp) then carries no derivative of a parameter that cannot move.
template <class Real> SCPACK_INLINE Real clamp_to(Real x, Real h)
{
    return x < -h ? -h : (x > h ? h : (h > Real(0) ? x : h));
}

// Squared distance from the point r to the segment s u, s in [-h, h] (|u| = 1).
template <class Real> SCPACK_HD inline Real point_segment_dist2(Vec3<Real> r, Vec3<Real> u, Real h)
{
    Vec3<Real> const d = r - clamp_to(dot(r, u), h) * u;
    return dot(d, d);
}

// Exact closest points of two segments; u_i, u_j unit vectors, h_i, h_j >= 0 half-lengths.

template <class Real>
SCPACK_HD inline ClosestApproach<Real> closest_points_exact(Vec3<Real> r0, Vec3<Real> ui, Real hi,
                                                            Vec3<Real> uj, Real hj)
{
    Real const b = dot(ui, uj);
    Real const c1 = dot(ui, r0);
    Real const c2 = dot(uj, r0);
    Real const denom = Real(1) - b * b;
    // Below this the two lines are treated as parallel; the clamped formula would divide by
    // round-off. Any s is then optimal along the common direction; s = 0 is a valid start.
    Real const parallel_eps = Real(64) * Real(sizeof(Real) == 4 ? 1.2e-7 : 2.3e-16);
    Real s = denom > parallel_eps ? clamp_to((b * c2 - c1) / denom, hi) : Real(0);
    Real t = b * s + c2;
    if (t < -hj || t > hj || !(hj > Real(0))) // a sphere j: t = 0, and s for it
    {
        t = clamp_to(t, hj);
        s = clamp_to(b * t - c1, hi);
    }
    Vec3<Real> const r = r0 + s * ui - t * uj;
    return {s, t, r, norm2(r)};
}

// Centre of the overlap of segment i and segment j projected on each other's axis.
// Returns false when the projections do not overlap (end-to-end configurations).
template <class Real>
SCPACK_HD inline bool projected_overlap_centre(Vec3<Real> r0, Vec3<Real> ui, Real hi, Vec3<Real> uj,
                                               Real hj, Real& s_c, Real& t_c)
{
    Real const b = dot(ui, uj);
    Real const ab = b < Real(0) ? -b : b;
    Real const c1 = dot(ui, r0); // R_j projects on i's axis at s = -c1
    Real const c2 = dot(uj, r0); // R_i projects on j's axis at t = +c2
    Real const lo_s = max_of(-hi, -c1 - hj * ab), hi_s = min_of(hi, -c1 + hj * ab);
    Real const lo_t = max_of(-hj, c2 - hi * ab), hi_t = min_of(hj, c2 + hi * ab);
    if (lo_s > hi_s || lo_t > hi_t)
        return false;
    s_c = Real(0.5) * (lo_s + hi_s);
    t_c = Real(0.5) * (lo_t + hi_t);
    return true;
}

// Weight of the exact minimiser in the blend, in [0, 1]; 1 means "exact".
template <class Real>
SCPACK_HD inline Real exact_weight(Vec3<Real> ui, Real hi, Vec3<Real> uj, Real hj,
                                   NearParallelParams<Real> const& p)
{
    // two_point moves no contact location: it blends energies (contact/two_point_rule.hpp)
    if (p.rule == NearParallelRule::exact || p.rule == NearParallelRule::two_point || !(p.theta_thres > Real(0)))
        return Real(1);
    Real const sin_theta = norm(cross(ui, uj));
    if (p.rule == NearParallelRule::lateral_miss)
    {
        Real const x = Real(0.5) * (hi + hj) * sin_theta / p.theta_thres;
        return x < Real(1) ? x : Real(1);
    }
    // theta >= sin(theta): the common case theta >= threshold is decided without trigonometry
    if (sin_theta >= p.theta_thres)
        return Real(1);
    Real const cos_theta = abs_of(dot(ui, uj));
    using std::atan2; // unqualified: a forward-mode Dual (core/dual.hpp) brings its own
    Real const theta = atan2(sin_theta, cos_theta); // accurate at small angles, unlike acos
    Real x = theta / p.theta_thres;
    if (x >= Real(1))
        return Real(1);
    if (p.rule == NearParallelRule::smooth_theta)
        return x * x * (Real(3) - Real(2) * x);
    return x;
}

// Blend an exact result `c` towards the projected-overlap centre (see the file comment).
template <class Real>
SCPACK_HD inline ClosestApproach<Real> blend_near_parallel(ClosestApproach<Real> c, Vec3<Real> r0, Vec3<Real> ui,
                                                           Real hi, Vec3<Real> uj, Real hj,
                                                           NearParallelParams<Real> const& p)
{
    Real const w = exact_weight(ui, hi, uj, hj, p);
    if (w >= Real(1))
        return c;
    Real s_c, t_c;
    if (!projected_overlap_centre(r0, ui, hi, uj, hj, s_c, t_c))
        return c;
    c.s = w * c.s + (Real(1) - w) * s_c;
    c.t = w * c.t + (Real(1) - w) * t_c;
    c.r = r0 + c.s * ui - c.t * uj;
    c.dist2 = norm2(c.r);
    return c;
}

// Contact location as used by the force model (exact, or blended for near-parallel rods).
template <class Real>
SCPACK_HD inline ClosestApproach<Real> closest_approach(Vec3<Real> r0, Vec3<Real> ui, Real hi,
                                                        Vec3<Real> uj, Real hj,
                                                        NearParallelParams<Real> const& p)
{
    return blend_near_parallel(closest_points_exact(r0, ui, hi, uj, hj), r0, ui, hi, uj, hj, p);
}

// Unit contact normal from j to i. When the backbones cross (|r| = 0) the normal is taken
// along u_i x u_j, and for coincident parallel backbones along any direction normal to u_i, so
// the force stays finite and the pair (i, j) / (j, i) stays antisymmetric when the caller
// evaluates the pair in a canonical order.
template <class Real>
SCPACK_HD inline Vec3<Real> contact_normal(Vec3<Real> r, Real dist, Vec3<Real> ui, Vec3<Real> uj)
{
    Real const tiny = Real(sizeof(Real) == 4 ? 1e-6 : 1e-12);
    if (dist > tiny)
        return (Real(1) / dist) * r;
    Vec3<Real> n = cross(ui, uj);
    Real nn = norm(n);
    if (nn > tiny)
        return (Real(1) / nn) * n;
    // parallel and coincident: any direction normal to u_i
    Vec3<Real> const e = abs_of(ui.x) < Real(0.9) ? Vec3<Real>{1, 0, 0} : Vec3<Real>{0, 1, 0};
    n = cross(ui, e);
    nn = norm(n);
    return (Real(1) / nn) * n;
}

} // namespace scpack::geometry
