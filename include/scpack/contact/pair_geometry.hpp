#pragma once
// Geometry of one contact between rods i and j in the periodic box (docs/conventions.md, "Contact geometry").
//
// The pair is always evaluated in canonical order (lower index first) and mirrored for the
// other participant. Both threads of a full neighbour list thus compute bit-identical
// geometry, so f_ji = -f_ij exactly, even in the degenerate parallel case where the exact
// minimiser is not unique. Every rule starts from the same PairFrame (pair_frame below).

#include "scpack/box/periodic_box.hpp"
#include "scpack/core/vec.hpp"
#include "scpack/geometry/segment_distance.hpp"

namespace scpack::contact
{

// The pair (a, b) = (min(i, j), max(i, j)) at its interacting image, and the exact closest
// points of the two backbones: what every near-parallel rule starts from.
template <class Real> struct PairFrame
{
    bool flip;        // i > j: a = j, b = i; what a rule finds for a is mirrored for i
    Vec3<Real> r0;    // R_a - R_b, the minimum image
    Vec3<int> image;  // lattice shift of b's image relative to a
    Vec3<Real> ua, ub;
    Real ha, hb;
    geometry::ClosestApproach<Real> exact;

    // As i sees it: R_ij and the image shift (R_ij = R_i - R_j - H image).
    SCPACK_HD Vec3<Real> com_sep() const { return flip ? -r0 : r0; }
    SCPACK_HD Vec3<int> image_of_j() const { return flip ? Vec3<int>{-image.x, -image.y, -image.z} : image; }
};

// Returns false when the rods do not touch in the exact geometry (|r*| >= d_ij); then no rule
// has a contact either: every distance a rule uses is one between backbone points.
template <class Real>
SCPACK_HD inline bool pair_frame(int i, int j, Vec3<Real> const* pos, Vec3<Real> const* axis, Real const* half_len,
                                 Real contact_dist, box::PeriodicBox<Real> const& box, PairFrame<Real>& f)
{
    f.flip = i > j;
    int const a = f.flip ? j : i;
    int const b = f.flip ? i : j;
    f.r0 = box.min_image(pos[a] - pos[b], &f.image);
    f.ha = half_len[a];
    f.hb = half_len[b];
    // cheap reject: the backbones cannot come closer than |R_ab| - h_a - h_b
    Real const reach = f.ha + f.hb + contact_dist;
    if (norm2(f.r0) >= reach * reach)
        return false;
    f.ua = axis[a];
    f.ub = axis[b];
    f.exact = geometry::closest_points_exact(f.r0, f.ua, f.ha, f.ub, f.hb);
    return !(f.exact.dist2 >= contact_dist * contact_dist);
}

template <class Real> struct PairGeometry
{
    Vec3<Real> com_sep; // R_ij: minimum image of R_i - R_j (the interacting image)
    Vec3<Real> r;       // r_ij = R_ij + s_i u_i - s_j u_j, from j to i
    Vec3<Real> normal;  // n_ij, unit, from j to i
    Real dist;          // |r_ij|
    Real s_i, s_j;      // contact location on each backbone (as used by the force model)
    Vec3<int> image;    // lattice shift of j's image relative to i (R_ij = R_i - R_j - H image)
};

// The contact location of the rules that move it (exact and the blends of
// geometry/segment_distance.hpp), as i sees it. Returns false (and leaves g partly filled)
// when the rods do not touch: |r_ij| >= d_ij.
template <class Real>
SCPACK_HD inline bool pair_geometry(int i, int j, Vec3<Real> const* pos, Vec3<Real> const* axis,
                                    Real const* half_len, Real contact_dist,
                                    box::PeriodicBox<Real> const& box,
                                    geometry::NearParallelParams<Real> const& np,
                                    PairGeometry<Real>& g)
{
    PairFrame<Real> f;
    if (!pair_frame(i, j, pos, axis, half_len, contact_dist, box, f))
        return false;
    // The blended distance is never below the exact one, so the exact test rejects first.
    geometry::ClosestApproach<Real> c = f.exact;
    if (np.rule != geometry::NearParallelRule::exact)
    {
        c = geometry::blend_near_parallel(c, f.r0, f.ua, f.ha, f.ub, f.hb, np);
        if (c.dist2 >= contact_dist * contact_dist)
            return false;
    }
    using std::sqrt; // unqualified: core/dual.hpp's Dual brings its own
    Real const dist = sqrt(c.dist2);
    Vec3<Real> const n = geometry::contact_normal(c.r, dist, f.ua, f.ub);
    g.dist = dist;
    g.com_sep = f.com_sep();
    g.image = f.image_of_j();
    g.r = f.flip ? -c.r : c.r;
    g.normal = f.flip ? -n : n;
    g.s_i = f.flip ? c.t : c.s;
    g.s_j = f.flip ? c.s : c.t;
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
