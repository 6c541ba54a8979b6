#pragma once
// Functors that rebuild the Verlet list on the device, written once for every backend.
//
// They run every step but return at once unless some rod has moved more than half the skin
// (flag REBUILD_NEEDED, set by the drift kernel): that keeps the whole FIRE step free of host
// decisions, so it can be captured in a CUDA graph.
//   1. BinRods:     atomically append each rod to its cell (capacity-checked); the counters
//                   are zero on entry (ClearCells at setup, RebuildEpilogue after each build)
//   2. SortCells:   put each cell's rods in index order (one thread per slot, by rank) --
//                   atomic binning order is not deterministic, the sorted cells are, and so
//                   is every list built from them
//   3. BuildVerlet: for each rod, scan the stencil cells in a fixed order and keep j with
//                   backbone distance < d_ij + skin. A tiled functor (core/tile.hpp): the
//                   tile's lanes test one round of a cell's rods at once and compact the hits
//                   with a ballot, so the list comes out in scan order whatever the tile size.
//                   Stencil cells too far from the rod's backbone to hold a neighbour are
//                   skipped (cell culling; exact, the list is unchanged).
//   4. RebuildEpilogue (in the force kernel) clears the cell counters; FinishRebuild (one
//                   thread, after it) counts the rebuild and clears the flag.
// Overflows set flag bits; the host grows the buffers and repeats the batch.

#include "scpack/core/atomic.hpp"
#include "scpack/core/error.hpp"
#include "scpack/core/tile.hpp"
#include "scpack/core/views.hpp"
#include "scpack/geometry/segment_distance.hpp"
#include "scpack/neighbor/cell_grid.hpp"
#include "scpack/neighbor/within_skin.hpp"

namespace scpack::kernels
{

// Unconditional: used when the cell buffers are (re)allocated.
struct ClearCells
{
    int* cell_count;

    SCPACK_HD void operator()(int c) const { cell_count[c] = 0; }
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

// One index per cell slot (cells x capacity): the slot's rod goes to its rank among the
// cell's rods, read from the binned (unordered) copy. Every slot is independent, so the
// sort is as parallel as the binning; a cell's m entries are one or two cache lines.
struct SortCells
{
    int const* cell_count;
    int const* binned; // BinRods' output, in atomic order
    int* cell_slots;   // the same rods, ascending
    int cell_capacity;
    int const* flags;

    SCPACK_HD void operator()(int t) const
    {
        if (!(*flags & REBUILD_NEEDED))
            return;
        int const c = t / cell_capacity, k = t - c * cell_capacity;
        int m = cell_count[c];
        m = m < cell_capacity ? m : cell_capacity;
        if (k >= m)
            return;
        int const* in = binned + c * cell_capacity;
        int const v = in[k];
        int rank = 0;
        for (int q = 0; q < m; ++q)
            rank += in[q] < v ? 1 : 0; // rod indices are distinct: ranks are a permutation
        cell_slots[c * cell_capacity + rank] = v;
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
    Real max_half_len; // h and d of the largest rods: how far a neighbour's centre can be
    Real max_diam;
    bool cull_cells = true; // off only to measure what culling saves (benchmarks)
    bool tip_prefilter = true; // likewise: off only to measure what the prefilter saves

    // Whether j is within d_ij + skin of rod i (backbone distance, exact geometry).
    SCPACK_HD bool near(Vec3<Real> const& xi, Vec3<Real> const& ui, Real hi, Real di, int j) const
    {
        return neighbor::within_skin(grid.box, xi, ui, hi, di, pos[j], axis[j], half_len[j], diam[j], skin,
                                     tip_prefilter);
    }

    template <class Tile> SCPACK_HD void operator()(int i, Tile const& tile) const
    {
        if (!(*flags & REBUILD_NEEDED))
            return;
        int const lane = tile.rank(), lanes = tile.size();
        Vec3<Real> const xi = pos[i], ui = axis[i];
        Real const hi = half_len[i], di = diam[i];
        Vec3<Real> const f = grid.box.fractional(xi);
        int const c0[3] = {grid.coord(f.x, 0), grid.coord(f.y, 1), grid.coord(f.z, 2)};
        int* out = nbr_list + i * nbr_capacity;
        int count = 0; // the same on every lane of the tile
        // Cell culling: a neighbour's centre lies within h_max + d_ij + skin of rod i's
        // backbone, so a cell whose centre is farther than that plus the cell's circumradius
        // holds no neighbour and is not scanned (the list is unchanged; long rods skip most of
        // the stencil). Needs the full stencil in every direction, where the stencil cell
        // c0 + o is the image that holds the neighbours' nearest images.
        bool const cull = cull_cells && grid.full_stencil();
        Real const keep = (grid.circumradius() + max_half_len + Real(0.5) * (di + max_diam) + skin) * Real(1.0001);
        for (int oz = grid.offset_lo(2); oz <= grid.offset_hi(2); ++oz)
            for (int oy = grid.offset_lo(1); oy <= grid.offset_hi(1); ++oy)
                for (int ox = grid.offset_lo(0); ox <= grid.offset_hi(0); ++ox)
                {
                    if (cull && geometry::point_segment_dist2(grid.centre_offset(c0, ox, oy, oz, f), ui, hi) > keep * keep)
                        continue;
                    int const c = grid.flat(grid.wrap(c0[0] + ox, 0), grid.wrap(c0[1] + oy, 1),
                                            grid.wrap(c0[2] + oz, 2));
                    int m = cell_count[c];
                    m = m < cell_capacity ? m : cell_capacity;
                    int const* slots = cell_slots + c * cell_capacity;
                    for (int base = 0; base < m; base += lanes)
                    {
                        int const k = base + lane;
                        int const j = k < m ? slots[k] : i;
                        bool const hit = j != i && near(xi, ui, hi, di, j);
                        unsigned const mask = tile.ballot(hit);
                        int const at = count + bits_below(mask, lane);
                        if (hit && at < nbr_capacity)
                            out[at] = j;
                        count += bit_count(mask);
                    }
                }
        if (lane != 0)
            return;
        if (count > nbr_capacity)
        {
            atomic_fetch_or(flags, int(NEIGHBOR_OVERFLOW));
            count = nbr_capacity;
        }
        nbr_count[i] = count;
        ref_pos[i] = xi;
        ref_axis[i] = ui;
    }

    SCPACK_HD void operator()(int i) const { (*this)(i, SerialTile{}); }
};

// The end of a rebuild, in two parts, since no kernel may both read and clear the flag:
//   RebuildEpilogue, called by every index of the force kernel (the first kernel after the
//     build, which only reads the flag): clear this index's share of the cell counters;
//   FinishRebuild, one thread after the force kernel (with the FIRE decision): count the
//     rebuild and clear the flag.
struct RebuildEpilogue
{
    int const* flags;
    int* cell_count;
    int cells;
    int n;

    SCPACK_HD void operator()(int i) const
    {
        if (flags[0] & REBUILD_NEEDED)
            for (int c = i; c < cells; c += n)
                cell_count[c] = 0;
    }
};

struct FinishRebuild
{
    int* flags; // flags[1]: rebuild counter, read by the host

    SCPACK_HD void operator()(int) const
    {
        if (flags[0] & REBUILD_NEEDED)
        {
            flags[1] += 1;
            flags[0] &= ~int(REBUILD_NEEDED);
        }
    }
};

// Two one-thread functors in sequence.
template <class A, class B> struct AndThen
{
    A a;
    B b;
    SCPACK_HD void operator()(int i) const
    {
        a(i);
        b(i);
    }
};

} // namespace scpack::kernels
