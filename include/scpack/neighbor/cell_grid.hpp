#pragma once
// Index maths of the cell grid used to build the Verlet list (pure host/device functions).
//
// Cells are laid out in fractional coordinates of the (possibly tilted) box, so the grid
// follows the Lees-Edwards tilt. reach = l_max + d_max + skin is the largest centre distance
// at which two rods can come within d_ij + skin. A cell is at least reach / span wide measured
// normal to its faces, and the stencil is the (2 span + 1)^3 block of cells around a rod's
// cell; with fewer than 2 span + 1 cells along a direction the stencil is that whole row, so
// no cell is visited twice. span = 2 searches about half the volume span = 1 does, which
// matters for long rods, whose reach is large against the box (measured: benchmarks/RESULTS.md).

#include <cmath>

#include "scpack/box/periodic_box.hpp"
#include "scpack/core/macros.hpp"

namespace scpack::neighbor
{

template <class Real> struct CellGrid
{
    int n[3] = {1, 1, 1};
    int span = 1;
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

    // Stencil offsets along direction k: -span..span, or the whole row 0..n-1 if it is shorter.
    SCPACK_INLINE int offset_lo(int k) const { return n[k] >= 2 * span + 1 ? -span : 0; }
    SCPACK_INLINE int offset_hi(int k) const { return n[k] >= 2 * span + 1 ? span : n[k] - 1; }

    // Whether every direction has 2 span + 1 cells or more (no whole-row stencils).
    SCPACK_INLINE bool full_stencil() const
    {
        return n[0] >= 2 * span + 1 && n[1] >= 2 * span + 1 && n[2] >= 2 * span + 1;
    }

    // Half the longest body diagonal of a cell (a parallelepiped in a tilted box).
    SCPACK_INLINE Real circumradius() const
    {
        Real const ax = box.edge / Real(n[0]), bx = box.strain * box.edge / Real(n[1]);
        Real const by = box.edge / Real(n[1]), cz = box.edge / Real(n[2]);
        Real const wide = (ax + (bx < 0 ? -bx : bx)); // |a + b| or |a - b|, the longer one
        return Real(0.5) * std::sqrt(wide * wide + by * by + cz * cz);
    }

    // Centre of the (unwrapped) cell c0 + (ox, oy, oz) relative to the point of fractional
    // coordinates f in cell c0, in Cartesian coordinates.
    SCPACK_INLINE Vec3<Real> centre_offset(int const c0[3], int ox, int oy, int oz, Vec3<Real> f) const
    {
        Vec3<Real> const df{(Real(c0[0] + ox) + Real(0.5)) / Real(n[0]) - f.x,
                            (Real(c0[1] + oy) + Real(0.5)) / Real(n[1]) - f.y,
                            (Real(c0[2] + oz) + Real(0.5)) / Real(n[2]) - f.z};
        return box.cartesian(df);
    }

    SCPACK_INLINE int wrap(int c, int k) const
    {
        c %= n[k];
        return c < 0 ? c + n[k] : c;
    }
};

// Grid with cells at least reach / span thick; the x-faces of a tilted box are closer together
// by 1/sqrt(1 + gamma^2).
template <class Real>
inline CellGrid<Real> make_cell_grid(box::PeriodicBox<Real> const& b, Real reach, int span = 2)
{
    CellGrid<Real> g;
    g.box = b;
    g.span = span;
    reach /= Real(span);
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
