#pragma once
// Index maths of the cell grid used to build the Verlet list (pure host/device functions).
//
// Cells are laid out in fractional coordinates of the (possibly tilted) box, so the grid
// follows the Lees-Edwards tilt. A cell is at least `reach` wide measured normal to its faces,
// where reach = l_max + d_max + skin is the largest centre distance at which two rods can
// come within d_ij + skin. The stencil is the 3 x 3 x 3 block of cells around a rod's cell;
// with fewer than 3 cells along a direction the stencil shrinks so no cell is visited twice.

#include <cmath>

#include "scpack/box/periodic_box.hpp"
#include "scpack/core/macros.hpp"

namespace scpack::neighbor
{

template <class Real> struct CellGrid
{
    int n[3] = {1, 1, 1};
    box::PeriodicBox<Real> box{};

    SCPACK_INLINE int total() const { return n[0] * n[1] * n[2]; }

    SCPACK_INLINE int coord(Real f, int k) const
    {
        int c = int(f * Real(n[k]));
        c = c < 0 ? 0 : (c >= n[k] ? n[k] - 1 : c); // f in [0, 1) up to round-off
        return c;
    }

    SCPACK_INLINE int cell_of(Vec3<Real> pos) const
    {
        Vec3<Real> const f = box.fractional(pos);
        return flat(coord(f.x, 0), coord(f.y, 1), coord(f.z, 2));
    }

    SCPACK_INLINE int flat(int cx, int cy, int cz) const { return (cz * n[1] + cy) * n[0] + cx; }

    // Stencil offsets along direction k: {-1, 0, 1}, {0, 1} or {0} for n >= 3, 2, 1 cells.
    SCPACK_INLINE int offset_lo(int k) const { return n[k] >= 3 ? -1 : 0; }
    SCPACK_INLINE int offset_hi(int k) const { return n[k] >= 2 ? 1 : 0; }

    SCPACK_INLINE int wrap(int c, int k) const
    {
        return c < 0 ? c + n[k] : (c >= n[k] ? c - n[k] : c);
    }
};

// Grid with cells at least `reach` thick; the x-faces of a tilted box are closer together by
// 1/sqrt(1 + gamma^2).
template <class Real> inline CellGrid<Real> make_cell_grid(box::PeriodicBox<Real> const& b, Real reach)
{
    CellGrid<Real> g;
    g.box = b;
    Real const thick_x = b.edge / std::sqrt(Real(1) + b.strain * b.strain);
    Real const thick[3] = {thick_x, b.edge, b.edge};
    for (int k = 0; k < 3; ++k)
    {
        int c = int(std::floor(thick[k] / reach));
        g.n[k] = c < 1 ? 1 : (c > 1024 ? 1024 : c);
    }
    return g;
}

} // namespace scpack::neighbor
