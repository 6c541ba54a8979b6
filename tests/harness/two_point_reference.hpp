#pragma once
// The two_point rule's pair energy written from its definition (docs/conventions.md, "The
// two_point rule"), independently of contact/two_point_rule.hpp: the projected interval from
// the projections of the other rod's two end points, point-to-segment distances by their own
// clamp, theta by atan2. Only the exact closest points are the library's (closest_points_exact,
// checked against brute force in test_geometry.cpp).
#include <algorithm>
#include <cmath>

#include "scpack/core/vec.hpp"
#include "scpack/geometry/segment_distance.hpp"

namespace test_harness
{
using scpack::Vec3;

struct Pair
{
    Vec3<double> r0; // R_a - R_b
    Vec3<double> ua, ub;
    double ha, hb, d;
};

inline double harmonic(double dist, double d, double k) { return dist < d ? 0.5 * k * (d - dist) * (d - dist) : 0.0; }

// Distance from the point x to the segment c + t u, |t| <= h.
inline double point_segment(Vec3<double> x, Vec3<double> c, Vec3<double> u, double h)
{
    double t = dot(x - c, u);
    t = t < -h ? -h : (t > h ? h : t);
    return norm(x - (c + t * u));
}

// The ends of the interval onto which rod q's backbone projects on rod p's axis, clamped into
// p's backbone, as distances to q's backbone.
inline void end_distances(Vec3<double> cp, Vec3<double> up, double hp, Vec3<double> cq, Vec3<double> uq,
                          double hq, double d, double out[2])
{
    double const e1 = dot(cq + hq * uq - cp, up), e2 = dot(cq - hq * uq - cp, up);
    double ends[2] = {std::min(e1, e2), std::max(e1, e2)};
    for (int k = 0; k < 2; ++k)
    {
        // clamped into p's backbone over a band of half-width eps = min(hp, d)/4 around its
        // ends, by a parabola tangent to s = X and to s = +-hp (the definition's C1 clamp)
        double const eps = 0.25 * std::min(hp, d), a = std::abs(ends[k]);
        double s = std::max(-hp, std::min(hp, ends[k]));
        if (eps > 0 && a > hp - eps && a < hp + eps)
            s = std::copysign(hp - (a - hp - eps) * (a - hp - eps) / (4 * eps), ends[k]);
        out[k] = point_segment(cp + s * up, cq, uq, hq);
    }
}

inline double weight(Vec3<double> ua, Vec3<double> ub, double angle)
{
    double const theta = std::atan2(norm(cross(ua, ub)), std::abs(dot(ua, ub)));
    double const x = std::min(1.0, theta / angle);
    return x * x * (3 - 2 * x);
}

// The rule's energy from its definition; rod b at the origin, rod a at r0.
inline double reference_energy(Pair const& p, double angle, double k = 1.0)
{
    auto const ex = scpack::geometry::closest_points_exact(p.r0, p.ua, p.ha, p.ub, p.hb);
    double const u_exact = harmonic(std::sqrt(ex.dist2), p.d, k);
    double da[2], db[2];
    Vec3<double> const zero{0, 0, 0};
    end_distances(p.r0, p.ua, p.ha, zero, p.ub, p.hb, p.d, da);
    end_distances(zero, p.ub, p.hb, p.r0, p.ua, p.ha, p.d, db);
    double ubar = 0;
    for (int e = 0; e < 2; ++e)
        ubar += 0.25 * (harmonic(da[e], p.d, k) + harmonic(db[e], p.d, k));
    double const w = weight(p.ua, p.ub, angle);
    return w * u_exact + (1 - w) * ubar;
}

// Distance of the pair from the rule's only kinks: an interval end passing a rod's end.
inline double kink_distance(Pair const& p)
{
    double const ab = std::abs(dot(p.ua, p.ub));
    double const c1 = dot(p.ua, p.r0), c2 = dot(p.ub, p.r0);
    double best = 1e300;
    for (double sigma : {-1.0, 1.0})
    {
        for (double h : {-p.ha, p.ha})
            best = std::min(best, std::abs(-c1 + sigma * p.hb * ab - h));
        for (double h : {-p.hb, p.hb})
            best = std::min(best, std::abs(c2 + sigma * p.ha * ab - h));
    }
    return best;
}

} // namespace test_harness
