#pragma once
// Geometry of one contact between rods i and j in the periodic box (docs/conventions.md, "Contact geometry").
//
// The pair is always evaluated in canonical order (lower index first) and mirrored for the
// other participant. Both threads of a full neighbour list thus compute bit-identical
// geometry, so f_ji = -f_ij exactly, even in the degenerate parallel case where the exact
// minimiser is not unique.

#include "scpack/box/periodic_box.hpp"
#include "scpack/core/vec.hpp"
#include "scpack/geometry/segment_distance.hpp"

namespace scpack::contact
{

template <class Real> struct PairGeometry
{
    Vec3<Real> com_sep; // R_ij: minimum image of R_i - R_j (the interacting image)
    Vec3<Real> r;       // r_ij = R_ij + s_i u_i - s_j u_j, from j to i
    Vec3<Real> normal;  // n_ij, unit, from j to i
    Real dist;          // |r_ij|
    Real s_i, s_j;      // contact location on each backbone (as used by the force model)
    Vec3<int> image;    // lattice shift of j's image relative to i (R_ij = R_i - R_j - H image)
};

// Returns false (and leaves g partly filled) when the rods do not touch: |r_ij| >= d_ij.
template <class Real>
SCPACK_HD inline bool pair_geometry(int i, int j, Vec3<Real> const* pos, Vec3<Real> const* axis,
                                    Real const* half_len, Real contact_dist,
                                    box::PeriodicBox<Real> const& box,
                                    geometry::NearParallelParams<Real> const& np,
                                    PairGeometry<Real>& g)
{
    bool const flip = i > j;
    int const a = flip ? j : i;
    int const b = flip ? i : j;
    Vec3<int> image;
    Vec3<Real> const r0 = box.min_image(pos[a] - pos[b], &image);
    Real const ha = half_len[a], hb = half_len[b];
    // cheap reject: the backbones cannot come closer than |R_ab| - h_a - h_b
    Real const reach = ha + hb + contact_dist;
    if (norm2(r0) >= reach * reach)
        return false;
    Vec3<Real> const ua = axis[a], ub = axis[b];
    // The blended distance is never below the exact one, so the exact test rejects first.
    auto c = geometry::closest_points_exact(r0, ua, ha, ub, hb);
    if (c.dist2 >= contact_dist * contact_dist)
        return false;
    if (np.rule != geometry::NearParallelRule::exact)
    {
        c = geometry::blend_near_parallel(c, r0, ua, ha, ub, hb, np);
        if (c.dist2 >= contact_dist * contact_dist)
            return false;
    }
    Real const dist = std::sqrt(c.dist2);
    Vec3<Real> const n = geometry::contact_normal(c.r, dist, ua, ub);
    g.dist = dist;
    if (!flip)
    {
        g.com_sep = r0;
        g.r = c.r;
        g.normal = n;
        g.s_i = c.s;
        g.s_j = c.t;
        g.image = image;
    }
    else
    {
        g.com_sep = -r0;
        g.r = -c.r;
        g.normal = -n;
        g.s_i = c.t;
        g.s_j = c.s;
        g.image = {-image.x, -image.y, -image.z};
    }
    return true;
}

// End/side classification of one participant: +1 or -1 when s sits at that end, 0 on the side.
template <class Real> SCPACK_INLINE int end_flag(Real s, Real h)
{
    // Clamped parameters are exactly +-h; blending two end values may leave a few ulps.
    Real const tol = Real(sizeof(Real) == 4 ? 1e-5 : 1e-10) * (h > Real(1) ? h : Real(1));
    if (s >= h - tol)
        return 1;
    if (s <= -h + tol)
        return -1;
    return 0;
}

} // namespace scpack::contact
