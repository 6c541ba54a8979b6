#pragma once
// The Verlet list of one packing on a backend: the cell grid, the cell and list buffers and
// their capacities, the device status word (flags: rebuild wanted, overflows; the rebuild
// counter), the reference positions of the skin test, and the three rebuild passes
// (kernels/neighbor_kernels.hpp). Capacities start from the expected occupancy and only grow:
// an overflow is found at a host check, the buffers grow and the caller repeats its batch.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "scpack/box/periodic_box.hpp"
#include "scpack/core/error.hpp"
#include "scpack/core/views.hpp"
#include "scpack/geometry/spherocylinder.hpp"
#include "scpack/kernels/contact_tally.hpp" // CountNeighbors
#include "scpack/kernels/neighbor_kernels.hpp"
#include "scpack/neighbor/capture_generation.hpp"
#include "scpack/neighbor/cell_grid.hpp"
#include "scpack/neighbor/segment_cells.hpp"

namespace scpack::neighbor
{

// A backend that sets `static constexpr bool host_segment_lists = true` (the OpenMP one) builds
// its lists on the host from sub-segment cells (segment_cells.hpp); the others run the device
// passes of kernels/neighbor_kernels.hpp (rod-centre cells). Both give the same set per rod.
template <class Backend>
inline constexpr bool uses_segment_cells = requires { requires Backend::host_segment_lists; };

template <class Backend, class Real> class VerletList
{
    template <class T> using DVec = typename Backend::template vector<T>;

  public:
    // (Re)size the grid and the buffers for n rods of the given largest half-length and
    // diameter in `box`: after an upload, a deformation of the box, or an overflow. The
    // list is flagged for a rebuild by the caller (flag_rebuild).
    void setup(Backend const& be, box::PeriodicBox<Real> const& box, std::size_t n, Real h_max, Real d_max, Real skin)
    {
        n_ = n;
        h_max_ = h_max;
        d_max_ = d_max;
        skin_ = skin;
        if (be.size(flags_) != 2)
            be.upload(std::vector<int>{0, 0}, flags_);
        grid_ = make_cell_grid(box, reach());
        int const cells = grid_.total();
        double const per_cell = double(n_) / double(cells);
        if (cell_cap_ == 0 || cells != cells_)
            cell_cap_ = int(std::min<double>(double(n_), std::ceil(2.0 * per_cell + 4.0 * std::sqrt(per_cell) + 16)));
        cells_ = cells;
        if (nbr_cap_ == 0)
        {
            // expected neighbours: number density times the excluded volume at d_max + skin
            double const dens = double(n_) / double(box.volume());
            double const excl = geometry::sc_excluded_volume(double(d_max_ + skin_), double(2 * h_max_));
            nbr_cap_ = int(std::min<double>(double(n_ - 1), std::ceil(1.5 * dens * excl + 32)));
            nbr_cap_ = std::max(nbr_cap_, 1);
        }
        be.resize(cell_count_, std::size_t(cells));
        be.for_each(std::size_t(cells), kernels::ClearCells{be.data(cell_count_)});
        SCPACK_REQUIRE(double(cells) * double(cell_cap_) < 2147483647.0,
                       "scpack::Minimizer: cell grid too large for 32-bit slot indices");
        be.resize(cell_binned_, std::size_t(cells) * std::size_t(cell_cap_));
        be.resize(cell_slots_, std::size_t(cells) * std::size_t(cell_cap_));
        // lanes per rod in the tiled build: about one round of ballots per stencil cell
        build_lanes_ = 1;
        while (build_lanes_ < 32 && build_lanes_ < per_cell)
            build_lanes_ *= 2;
        SCPACK_REQUIRE(double(n_) * double(nbr_cap_) < 2147483647.0,
                       "scpack::Minimizer: neighbour lists too large for 32-bit indices (N x list capacity)");
        be.resize(nbr_count_, n_);
        be.resize(nbr_list_, n_ * std::size_t(nbr_cap_));
        if constexpr (uses_segment_cells<Backend>)
            segments_.setup(box, h_max_, d_max_, skin_);
        generation_.advance();
    }

    // Changes whenever the buffers, the grid or its box, or a build option change. The passes
    // hold all of these by value, so a backend replays launches it captured (run_steps) only
    // within one generation; a box change always comes through setup(). No other list of the
    // process, a copy included, ever has the same value (capture_generation.hpp).
    std::uint64_t generation() const { return generation_.value(); }

    // Largest centre distance at which two rods can be listed as neighbours.
    Real reach() const { return Real(2) * h_max_ + d_max_ + skin_; }

    // The skin test measures moves from these (the rebuild sets them; before it, the upload).
    Vec3<Real>* reference_pos(Backend const& be) { return be.data(ref_pos_); }
    Vec3<Real>* reference_axis(Backend const& be) { return be.data(ref_axis_); }
    DVec<Vec3<Real>>& reference_pos_array() { return ref_pos_; }
    DVec<Vec3<Real>>& reference_axis_array() { return ref_axis_; }

    // flags[0]: the status bits (core/error.hpp), flags[1]: rebuilds so far.
    int* flags(Backend const& be) { return be.data(flags_); }
    void set_rebuild_count(Backend const& be, long long rebuilds) { be.upload(std::vector<int>{0, int(rebuilds)}, flags_); }
    long long rebuilds(Backend const& be) const { return be.read(be.data(flags_) + 1); }

    void flag_rebuild(Backend const& be)
    {
        int const f = be.read(be.data(flags_));
        be.write(be.data(flags_), (f & ~int(CELL_OVERFLOW | NEIGHBOR_OVERFLOW)) | int(REBUILD_NEEDED));
    }

    // Grow whichever buffer overflowed and flag a rebuild; true if anything did (the caller
    // repeats what overflowed).
    bool grow_if_overflowed(Backend const& be)
    {
        int const f = be.read(be.data(flags_));
        if (!(f & (CELL_OVERFLOW | NEIGHBOR_OVERFLOW)))
            return false;
        if (f & CELL_OVERFLOW)
            cell_cap_ = int(std::min<std::size_t>(n_, std::size_t(cell_cap_) * 2));
        if (f & NEIGHBOR_OVERFLOW)
            nbr_cap_ = int(std::min<std::size_t>(n_ - 1, std::size_t(nbr_cap_) * 3 / 2 + 8));
        setup(be, grid_.box, n_, h_max_, d_max_, skin_);
        flag_rebuild(be);
        return true;
    }

    // The rebuild's three passes; each returns at once unless a rebuild is flagged, so they
    // run every step without a host decision.
    kernels::BinRods<Real> bin_pass(Backend const& be, ParticleView<Real> const& p)
    {
        return {p.pos, grid_, be.data(cell_count_), be.data(cell_binned_), cell_cap_, be.data(flags_)};
    }
    kernels::SortCells sort_pass(Backend const& be)
    {
        return {be.data(cell_count_), be.data(cell_binned_), be.data(cell_slots_), cell_cap_, be.data(flags_)};
    }
    kernels::BuildVerlet<Real> build_pass(Backend const& be, ParticleView<Real> const& p)
    {
        return {p.pos,         p.axis,          p.half_len,        p.diam,           grid_,
                be.data(cell_count_), be.data(cell_slots_), cell_cap_, be.data(nbr_count_), be.data(nbr_list_),
                nbr_cap_,      skin_,           be.data(ref_pos_), be.data(ref_axis_), be.data(flags_),
                h_max_,        d_max_,          cull_cells_,       tip_prefilter_};
    }
    void build(Backend const& be, ParticleView<Real> const& p)
    {
        if constexpr (uses_segment_cells<Backend>)
            if (segment_cells_)
            {
                build_from_segments(be, p);
                return;
            }
        be.for_each(n_, bin_pass(be, p));
        be.for_each(std::size_t(cells_) * std::size_t(cell_cap_), sort_pass(be));
        be.for_each_tiled(n_, build_lanes_, build_pass(be, p));
    }

    // The end of a rebuild (kernels/neighbor_kernels.hpp): the force pass's epilogue clears
    // the cells, then one thread counts the rebuild and clears the flag.
    kernels::RebuildEpilogue epilogue(Backend const& be)
    {
        return {be.data(flags_), be.data(cell_count_), cells_, int(n_)};
    }
    kernels::FinishRebuild finish(Backend const& be) { return kernels::FinishRebuild{be.data(flags_)}; }

    NeighborView view(Backend const& be) { return {be.data(nbr_count_), be.data(nbr_list_), nbr_cap_}; }
    int capacity() const { return nbr_cap_; }
    CellGrid<Real> const& grid() const { return grid_; }

    // Total list entries (pair evaluations per force pass).
    long long entries(Backend const& be)
    {
        DVec<long long> out;
        be.resize(out, 1);
        be.transform_reduce_into(n_, kernels::CountNeighbors{be.data(nbr_count_)}, 0LL, kernels::SumLL{},
                                 be.data(out));
        return be.read(be.data(out));
    }

    // Both are exact (the lists are the same either way); off only to measure their saving.
    void set_cell_culling(bool on)
    {
        cull_cells_ = on;
        generation_.advance();
    }
    void set_tip_prefilter(bool on)
    {
        tip_prefilter_ = on;
        generation_.advance();
    }
    // Where the backend builds on the host: off runs the device passes instead (the same set
    // per rod, in stencil-scan order), to compare the two and measure the saving.
    void set_segment_cells(bool on)
    {
        segment_cells_ = on;
        generation_.advance();
    }
    bool segment_cells() const { return uses_segment_cells<Backend> && segment_cells_; }

  private:
    // The host build; as BuildVerlet, only when a rebuild is flagged, and it sets the skin
    // test's reference positions.
    void build_from_segments(Backend const& be, ParticleView<Real> const& p)
    {
        int* flags = be.data(flags_);
        if (!(flags[0] & REBUILD_NEEDED))
            return;
        if (!segments_.build(p, n_, be.threads(), be.data(nbr_count_), be.data(nbr_list_), nbr_cap_, tip_prefilter_))
            flags[0] |= int(NEIGHBOR_OVERFLOW);
        Vec3<Real>* rp = be.data(ref_pos_);
        Vec3<Real>* ra = be.data(ref_axis_);
        for (std::size_t i = 0; i < n_; ++i)
        {
            rp[i] = p.pos[i];
            ra[i] = p.axis[i];
        }
    }

    std::size_t n_ = 0;
    Real h_max_ = 0, d_max_ = 0, skin_ = 0;
    CellGrid<Real> grid_{};
    int cells_ = 0, cell_cap_ = 0, nbr_cap_ = 0, build_lanes_ = 1;
    bool cull_cells_ = true;
    bool tip_prefilter_ = true;
    bool segment_cells_ = true;
    SegmentCells<Real> segments_; // used where uses_segment_cells<Backend>
    CaptureGeneration generation_; // unique in the process (capture_generation.hpp)
    DVec<int> cell_count_, cell_binned_, cell_slots_, nbr_count_, nbr_list_, flags_;
    DVec<Vec3<Real>> ref_pos_, ref_axis_;
};

} // namespace scpack::neighbor
