#pragma once
// The Verlet list's criterion for one pair: backbone distance below d_ij + skin.

#include "scpack/box/periodic_box.hpp"
#include "scpack/geometry/segment_distance.hpp"

namespace scpack::neighbor
{

// Whether rod j is within d_ij + skin of rod i (i at xi, axis ui, half-length hi, diameter di):
// the list's one criterion, shared by the device build (kernels/neighbor_kernels.hpp) and the
// host one (segment_cells.hpp).
template <class Real>
SCPACK_HD inline bool within_skin(box::PeriodicBox<Real> const& box, Vec3<Real> const& xi, Vec3<Real> const& ui,
                                  Real hi, Real di, Vec3<Real> const& xj, Vec3<Real> const& uj, Real hj, Real dj,
                                  Real skin, bool tip_prefilter)
{
    Vec3<Real> const r0 = box.min_image(xi - xj);
    Real const cut = Real(0.5) * (di + dj) + skin;
    Real const reach = hi + hj + cut;
    if (norm2(r0) >= reach * reach)
        return false;
    // Every point of j's backbone is within h_j of j's centre, so if the centre is at least
    // h_j + cut from i's backbone, no point of j is within cut (triangle inequality). The
    // point-segment distance costs a third of the segment-segment one and rejects most of the
    // pairs the centre test lets through (59% at alpha 10 near jamming). The factor 1.0002 keeps
    // the test exact under round-off: what it rejects is at least 1e-4 (h_j + cut) beyond the
    // cut, so the list is the same without it.
    if (tip_prefilter)
    {
        Real const tip_reach = hj + cut;
        if (geometry::point_segment_dist2(r0, ui, hi) >= tip_reach * tip_reach * Real(1.0002))
            return false;
    }
    auto const ca = geometry::closest_points_exact(r0, ui, hi, uj, hj);
    return ca.dist2 < cut * cut;
}

} // namespace scpack::neighbor
