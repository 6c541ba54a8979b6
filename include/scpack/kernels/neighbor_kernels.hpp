#pragma once
// Functors that rebuild the Verlet list on the device, written once for every backend.
//
// The three kernels run every step but return at once unless some rod has moved more than
// half the skin (flag REBUILD_NEEDED, set by the drift kernel): that keeps the whole FIRE step
// free of host decisions, so it can be captured in a CUDA graph.
//   1. ClearCells:   zero the cell counters
//   2. BinRods:      atomically append each rod to its cell (capacity-checked)
//   3. BuildVerlet:  for each rod, scan the stencil, keep j with backbone distance < d_ij + skin,
//                    sort the list by j (binning order is not deterministic, the list is)
// Overflows set flag bits; the host grows the buffers and repeats the batch.

#include "scpack/core/atomic.hpp"
#include "scpack/core/error.hpp"
#include "scpack/core/views.hpp"
#include "scpack/geometry/segment_distance.hpp"
#include "scpack/neighbor/cell_grid.hpp"

namespace scpack::kernels
{

struct ClearCells
{
    int* cell_count;
    int const* flags;

    SCPACK_HD void operator()(int c) const
    {
        if (*flags & REBUILD_NEEDED)
            cell_count[c] = 0;
    }
};

template <class Real> struct BinRods
{
    Vec3<Real> const* pos;
    neighbor::CellGrid<Real> grid;
    int* cell_count;
    int* cell_slots;
    int cell_capacity;
    int* flags;

    SCPACK_HD void operator()(int i) const
    {
        if (!(*flags & REBUILD_NEEDED))
            return;
        int const c = grid.cell_of(pos[i]);
        int const slot = atomic_fetch_add(&cell_count[c], 1);
        if (slot < cell_capacity)
            cell_slots[c * cell_capacity + slot] = i;
        else
            atomic_fetch_or(flags, int(CELL_OVERFLOW));
    }
};

template <class Real> struct BuildVerlet
{
    Vec3<Real> const* pos;
    Vec3<Real> const* axis;
    Real const* half_len;
    Real const* diam;
    neighbor::CellGrid<Real> grid;
    int const* cell_count;
    int const* cell_slots;
    int cell_capacity;
    int* nbr_count;
    int* nbr_list;
    int nbr_capacity;
    Real skin;
    Vec3<Real>* ref_pos;
    Vec3<Real>* ref_axis;
    int* flags;

    SCPACK_HD void operator()(int i) const
    {
        if (!(*flags & REBUILD_NEEDED))
            return;
        Vec3<Real> const xi = pos[i], ui = axis[i];
        Real const hi = half_len[i], di = diam[i];
        Vec3<Real> const f = grid.box.fractional(xi);
        int const c0[3] = {grid.coord(f.x, 0), grid.coord(f.y, 1), grid.coord(f.z, 2)};
        int* out = nbr_list + i * nbr_capacity;
        int count = 0;
        for (int oz = grid.offset_lo(2); oz <= grid.offset_hi(2); ++oz)
            for (int oy = grid.offset_lo(1); oy <= grid.offset_hi(1); ++oy)
                for (int ox = grid.offset_lo(0); ox <= grid.offset_hi(0); ++ox)
                {
                    int const c = grid.flat(grid.wrap(c0[0] + ox, 0), grid.wrap(c0[1] + oy, 1),
                                            grid.wrap(c0[2] + oz, 2));
                    int m = cell_count[c];
                    m = m < cell_capacity ? m : cell_capacity;
                    for (int k = 0; k < m; ++k)
                    {
                        int const j = cell_slots[c * cell_capacity + k];
                        if (j == i)
                            continue;
                        Vec3<Real> const r0 = grid.box.min_image(xi - pos[j]);
                        Real const cut = Real(0.5) * (di + diam[j]) + skin;
                        Real const reach = hi + half_len[j] + cut;
                        if (norm2(r0) >= reach * reach)
                            continue;
                        auto const ca = geometry::closest_points_exact(r0, ui, hi, axis[j], half_len[j]);
                        if (ca.dist2 >= cut * cut)
                            continue;
                        if (count < nbr_capacity)
                            out[count] = j;
                        ++count;
                    }
                }
        if (count > nbr_capacity)
        {
            atomic_fetch_or(flags, int(NEIGHBOR_OVERFLOW));
            count = nbr_capacity;
        }
        // insertion sort: lists are short, and a fixed order makes force sums deterministic
        for (int a = 1; a < count; ++a)
        {
            int const v = out[a];
            int b = a - 1;
            while (b >= 0 && out[b] > v)
            {
                out[b + 1] = out[b];
                --b;
            }
            out[b + 1] = v;
        }
        nbr_count[i] = count;
        ref_pos[i] = xi;
        ref_axis[i] = ui;
    }
};

} // namespace scpack::kernels
