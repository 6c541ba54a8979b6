#pragma once
// The conservative near-parallel rule `two_point` (docs/conventions.md, "The two_point rule").
//
// The other rules move the contact *location*; this one blends *energies*, so that forces and
// torques can be the exact gradient of the energy that FIRE descends:
//
//   U    = w U* + (1 - w) Ubar
//   U*   = k/2 max(0, d - |r*|)^2                 at the exact closest points (s*, t*)
//   Ubar = 1/4 sum_{e = 1..4} k/2 max(0, d - D_e)^2
//   w    = x^2 (3 - 2 x),  x = min(1, theta / angle),  theta = atan2(|u_a x u_b|, |u_a . u_b|)
//
// The four D_e: on each rod's axis, the other rod's backbone projects onto the interval
// [X_-, X_+] = centre -+ h_other |u_a . u_b|; each end, clamped into the rod's own backbone,
// is a backbone point p_e, and D_e is the distance from p_e to the other backbone (point to
// segment). Both axes are used, so the rule does not depend on which rod is called a.
// For parallel rods whose projections overlap, every D_e is the lateral distance, so U = U*;
// when the projections do not overlap (end to end), both ends of an axis clamp to the same
// rod end and D_e is the end-to-segment distance, so U is continuous through the moment the
// interval empties. w is C1 in theta and ~ theta^2 near 0, which is smooth in the
// orientations and cancels the kink of U* at theta = 0 (the closest points jump between the
// rods' ends there).
//
// Gradient. With (s, t) a minimiser of |r(s, t)|, r = r0 + s u_a - t u_b, the derivative of
// the distance is that at fixed (s, t) (envelope theorem): d|r| = n . (dr0 + s du_a - t du_b).
// That covers U* and the inner minimisation of each D_e. An end p_e that is not clamped moves
// with the configuration, X = -u_p . r0_p + sigma h_q |u_a . u_b| (r0_p = R_p - R_q), which
// adds (n . u_p) dX. dw = w'(theta) dtheta, dtheta/d(u_a . u_b) = -sign(u_a . u_b) / sin(theta).
// Torque on a rod: tau = -u x dU/du (a rotation du = dphi x u), as for the other rules.
//
// Smoothness: U is C1. Where one rod's end passes the projection of the other's end, a hard
// clamp of the end p_e (moving -> fixed) would make the force jump by (1 - w)/4 k delta_e
// (n_e . u_p); FIRE stalled on such jumps at residuals 1e-3 to 9e-3 (two_point at 0.1 rad,
// benchmarks/RESULTS_physics.md, "Near-parallel rules"). So the end is clamped smoothly: s = X inside, s = +-h_p beyond,
// and s = +-(h_p - (h_p + eps - |X|)^2 / (4 eps)) for |X| within eps of h_p
// (eps = end_clamp_width: a quarter of min(h_p, d)), which is C1 in X; the term then adds
// (n . u_p) s'(X) dX, with s' going from 1 to 0 across the band. Each term is harmonic, so U
// is C1 through touching.

#include <cmath>

#include "scpack/box/periodic_box.hpp"
#include "scpack/contact/contact_params.hpp"
#include "scpack/contact/pair_contact.hpp"
#include "scpack/contact/pair_geometry.hpp"
#include "scpack/core/views.hpp"
#include "scpack/geometry/segment_distance.hpp"

namespace scpack::contact
{

// The weight of U* and its derivative with respect to b = u_a . u_b (unit axes).
template <class Real> struct TwoPointWeight
{
    Real w;
    Real dw_db;
};

template <class Real>
SCPACK_HD inline TwoPointWeight<Real> two_point_weight(Vec3<Real> ua, Vec3<Real> ub, Real angle)
{
    if (!(angle > Real(0)))
        return {Real(1), Real(0)};
    Real const b = dot(ua, ub);
    Real const sin_theta = norm(cross(ua, ub));
    if (sin_theta >= angle) // theta >= sin(theta): no trigonometry in the common case
        return {Real(1), Real(0)};
    using std::atan2; // unqualified here and below: core/dual.hpp's Dual brings its own
    Real const theta = atan2(sin_theta, geometry::abs_of(b));
    Real const x = theta / angle;
    if (x >= Real(1))
        return {Real(1), Real(0)};
    // dw/dtheta = 6 x (1 - x) / angle; dtheta/db = -sign(b) / sin(theta); theta / sin -> 1
    Real const theta_over_sin = sin_theta > Real(0) ? theta / sin_theta : Real(1);
    Real const sign_b = b < Real(0) ? Real(-1) : Real(1);
    return {x * x * (Real(3) - Real(2) * x), -sign_b * Real(6) * (Real(1) - x) * theta_over_sin / (angle * angle)};
}

// The half-width of the band over which an interval end is clamped into its rod (the
// Smoothness note above): small against the rod and the contact, zero for spheres (hp = 0).
template <class Real> SCPACK_HD inline Real end_clamp_width(Real hp, Real d)
{
    return Real(0.25) * geometry::min_of(hp, d);
}

// X clamped into [-h, h], C1: X itself up to h - eps, +-h from h + eps, a parabola between;
// ds_dX its derivative (1 inside, 0 beyond). eps = 0: the hard clamp.
template <class Real> SCPACK_HD inline Real c1_clamp(Real X, Real h, Real eps, Real& ds_dX)
{
    Real const a = geometry::abs_of(X);
    if (a <= h - eps)
    {
        ds_dX = Real(1);
        return X;
    }
    if (a >= h + eps)
    {
        ds_dX = Real(0);
        return X < Real(0) ? -h : h;
    }
    Real const g = h + eps - a; // in (0, 2 eps)
    ds_dX = g / (Real(2) * eps);
    Real const m = h - g * g / (Real(4) * eps);
    return X < Real(0) ? -m : m;
}

// One end of the projected interval on rod p's axis and its distance to rod q's backbone:
// the energy k/2 delta^2 and its gradient with respect to r0 = R_p - R_q, u_p and u_q.
template <class Real> struct EndTerm
{
    Real energy = Real(0);
    Real force = Real(0); // k delta, 0 when apart
    Real s_p = Real(0), s_q = Real(0); // the point on p's axis and its closest point on q's
    Vec3<Real> g_r{0, 0, 0}, g_up{0, 0, 0}, g_uq{0, 0, 0};
};

// sigma = -1 (lower end) or +1 (upper end); b = u_p . u_q, sign_b its sign.
template <class Real>
SCPACK_HD inline EndTerm<Real> end_term(Vec3<Real> r0, Vec3<Real> up, Real hp, Vec3<Real> uq, Real hq, Real b,
                                        Real sign_b, Real sigma, Real d, Real k)
{
    EndTerm<Real> e;
    Real const c1 = dot(up, r0), c2 = dot(uq, r0);
    Real const X = -c1 + sigma * hq * (sign_b * b);
    Real ds_dX = Real(0);
    Real const s = c1_clamp(X, hp, end_clamp_width(hp, d), ds_dX);
    Real const t = geometry::clamp_to(c2 + b * s, hq);
    Vec3<Real> const r = r0 + s * up - t * uq;
    Real const dist = norm(r);
    e.s_p = s;
    e.s_q = t;
    if (!(dist < d))
        return e;
    Vec3<Real> const n = geometry::contact_normal(r, dist, up, uq);
    Real const delta = d - dist;
    e.force = k * delta;
    e.energy = Real(0.5) * k * delta * delta;
    // dU = -k delta d|r|, d|r| = n . (dr0 + s du_p - t du_q) + (n . u_p) dX
    e.g_r = -e.force * n;
    e.g_up = (-e.force * s) * n;
    e.g_uq = (e.force * t) * n;
    if (ds_dX > Real(0))
    {
        Real const fm = e.force * dot(n, up) * ds_dX;
        Real const lever = sigma * hq * sign_b; // dX/du_p = -r0 + lever u_q, dX/du_q = lever u_p
        e.g_r += fm * up;
        e.g_up += fm * r0 - (fm * lever) * uq;
        e.g_uq -= (fm * lever) * up;
    }
    return e;
}

// The pair as the rule sees it, rods a and b in the caller's order.
template <class Real> struct TwoPointResult
{
    Vec3<Real> force;     // on a; the force on b is -force
    Vec3<Real> torque_a;  // about R_a
    Vec3<Real> torque_b;  // about R_b
    Real energy;          // U, the whole pair's
    Real s_a, s_b;        // the terms' locations weighted by their forces (records, end/side)
};

// The overlap of a single harmonic contact of energy U: the records' overlap, so that
// E = sum k delta^2 / 2 and <delta^2> = 2E / (k N_c) hold for this rule too.
template <class Real> SCPACK_INLINE Real equivalent_overlap(Real energy, Real k)
{
    using std::sqrt;
    return sqrt(Real(2) * energy / k);
}

// r0 = R_a - R_b (the interacting image), ex the exact closest points of the two backbones,
// d the contact distance. The caller has checked ex.dist2 < d^2 (otherwise U = 0).
template <class Real>
SCPACK_HD inline TwoPointResult<Real> two_point_interaction(Vec3<Real> r0, Vec3<Real> ua, Real ha, Vec3<Real> ub,
                                                            Real hb, geometry::ClosestApproach<Real> const& ex,
                                                            Real d, Real k, Real angle)
{
    TwoPointResult<Real> out;
    using std::sqrt;
    Real const dist = sqrt(ex.dist2);
    Vec3<Real> const n = geometry::contact_normal(ex.r, dist, ua, ub);
    Real const delta = d - dist;
    Real const fx = k * delta;
    Real const ux = Real(0.5) * k * delta * delta;
    TwoPointWeight<Real> const wt = two_point_weight(ua, ub, angle);
    if (wt.w >= Real(1))
    {
        out.force = fx * n;
        out.torque_a = cross(ex.s * ua, out.force);
        out.torque_b = cross(ex.t * ub, -out.force);
        out.energy = ux;
        out.s_a = ex.s;
        out.s_b = ex.t;
        return out;
    }
    Real const w = wt.w, v = Real(1) - w;
    Real const b = dot(ua, ub);
    Real const sign_b = b < Real(0) ? Real(-1) : Real(1);
    // exact term: dU*/dr0 = -f n, dU*/du_a = -f s* n, dU*/du_b = f t* n
    Vec3<Real> g_r = (-w * fx) * n, g_ua = (-w * fx * ex.s) * n, g_ub = (w * fx * ex.t) * n;
    Real ubar = Real(0);
    Real wsum = w * fx, s_sum = w * fx * ex.s, t_sum = w * fx * ex.t;
    Real const q = Real(0.25) * v;
    for (int e = 0; e < 4; ++e)
    {
        Real const sigma = (e & 1) ? Real(1) : Real(-1);
        if (e < 2) // on a's axis, distance to b's backbone
        {
            EndTerm<Real> const t = end_term(r0, ua, ha, ub, hb, b, sign_b, sigma, d, k);
            ubar += t.energy;
            g_r += q * t.g_r;
            g_ua += q * t.g_up;
            g_ub += q * t.g_uq;
            wsum += q * t.force;
            s_sum += q * t.force * t.s_p;
            t_sum += q * t.force * t.s_q;
        }
        else // on b's axis: the same with the roles swapped, r0 -> -r0
        {
            EndTerm<Real> const t = end_term(-r0, ub, hb, ua, ha, b, sign_b, sigma, d, k);
            ubar += t.energy;
            g_r -= q * t.g_r;
            g_ub += q * t.g_up;
            g_ua += q * t.g_uq;
            wsum += q * t.force;
            s_sum += q * t.force * t.s_q;
            t_sum += q * t.force * t.s_p;
        }
    }
    ubar *= Real(0.25);
    // dw terms: dU/du_a += (U* - Ubar) dw/db u_b, dU/du_b += (U* - Ubar) dw/db u_a
    Real const dw = (ux - ubar) * wt.dw_db;
    g_ua += dw * ub;
    g_ub += dw * ua;
    out.force = -g_r;
    out.torque_a = -cross(ua, g_ua);
    out.torque_b = -cross(ub, g_ub);
    out.energy = w * ux + v * ubar;
    out.s_a = wsum > Real(0) ? s_sum / wsum : ex.s;
    out.s_b = wsum > Real(0) ? t_sum / wsum : ex.t;
    return out;
}

// One pair in the periodic box as participant i sees it (canonical order, like pair_geometry).
// Returns false when the rods do not touch in the exact geometry (then U = 0: every distance
// the rule uses is one between backbone points, never below the exact one).
template <class Real>
SCPACK_HD inline bool two_point_pair(int i, int j, Vec3<Real> const* pos, Vec3<Real> const* axis,
                                     Real const* half_len, Real contact_dist, box::PeriodicBox<Real> const& box,
                                     Real k, Real angle, PairContact<Real>& c)
{
    PairFrame<Real> f;
    if (!pair_frame(i, j, pos, axis, half_len, contact_dist, box, f))
        return false;
    TwoPointResult<Real> const t = two_point_interaction(f.r0, f.ua, f.ha, f.ub, f.hb, f.exact, contact_dist, k, angle);
    c.energy = t.energy;
    c.energy_share = Real(0.5) * t.energy;
    c.force = f.flip ? -t.force : t.force;
    c.torque = f.flip ? t.torque_b : t.torque_a;
    c.s_i = f.flip ? t.s_b : t.s_a;
    c.s_j = f.flip ? t.s_a : t.s_b;
    c.com_sep = f.com_sep();
    c.image = f.image_of_j();
    return true;
}

// The pair rule of two_point (registered in contact/pair_rules.hpp).
struct TwoPointRule
{
    static constexpr bool serves(geometry::NearParallelRule r) { return r == geometry::NearParallelRule::two_point; }

    // No single contact point to damp: c_n must be 0 (Minimizer::validate_params).
    static constexpr bool damps = false;

    template <bool Damped, class Real>
    SCPACK_HD static bool evaluate(ParticleView<Real> const& p, int i, int j, Real d, box::PeriodicBox<Real> const& box,
                                   ContactParams<Real> const& prm, PairContact<Real>& c)
    {
        static_assert(!Damped, "two_point has no damping (damps = false)");
        return two_point_pair(i, j, p.pos, p.axis, p.half_len, d, box, prm.k_n, prm.near_parallel.two_point_angle, c);
    }

    // What records and tallies read: the pair's net force (its -dE/dR_i, which the pressure
    // tensor needs) and its size, the overlap of a single contact of the same energy (so that
    // E = sum k delta^2 / 2 still holds), the normal along the force. End or side is judged on
    // the force-weighted location of the rule's terms.
    template <class Real> SCPACK_HD static void describe(ContactParams<Real> const& prm, PairContact<Real>& c)
    {
        c.overlap = equivalent_overlap(c.energy, prm.k_n);
        Real const f = norm(c.force);
        c.magnitude = f;
        c.normal = f > Real(0) ? (Real(1) / f) * c.force : Vec3<Real>{0, 0, 0};
    }
};

} // namespace scpack::contact
