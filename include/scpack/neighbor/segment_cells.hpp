#pragma once
// The Verlet list built on the host from sub-segment cells (the OpenMP backend's build).
//
// Why: the rod-centre grid of cell_grid.hpp needs cells as wide as a rod's reach
// (l_max + d_max + skin), so a rod's stencil holds ~rho l^3 candidates while it touches ~rho l^2 d
// neighbours; at alpha 10, N 2000 the 5 x 5 x 5 stencil is the whole box and the build, every
// ~10 steps early in a jam, took 73% of a FIRE step (perf, one thread). Here every rod is cut
// into m_i = ceil(l_i / s) pieces of length l_i / m_i <= s, and the pieces' centres are binned
// into cells half a piece's reach wide, (s + d_max + skin) / 2: two rods within d_ij + skin of
// each other have pieces (the ones holding the closest points) whose centres are within
// a_p + a_q + d_ij + skin (a: half a piece's length), so scanning the 5 x 5 x 5 cells around
// each of rod i's pieces finds every neighbour; rows of cells farther than that are skipped. The
// candidates then grow like rho l^2 s, not rho l^3.
//
// The list is the same set as BuildVerlet's (the same exact test, within_skin.hpp, decides), each rod's
// neighbours in ascending index: deterministic whatever the thread count (each rod's entries are
// written by one thread), but in another order than the stencil scan, so forces are summed in
// another order than on the device backends.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "scpack/core/error.hpp"
#include "scpack/core/views.hpp"
#include "scpack/neighbor/cell_grid.hpp"
#include "scpack/neighbor/within_skin.hpp"

namespace scpack::neighbor
{

template <class Real> class SegmentCells
{
  public:
    // Piece length s = piece_factor (d_max + skin), cells a piece's reach / span wide. Measured
    // at alpha 40, N 6144, phi 0.12, one thread, ms per FIRE step early in the jam (an earlier
    // form of the scan, other jobs sharing the machine): span 2: 75.8 (factor 2), 128.6 (1);
    // span 3: 77.3 (2), 145.6 (1); the device passes 157.9 (benchmarks/RESULTS.md has today's).
    static constexpr double piece_factor = 2.0;
    static constexpr int span_ = 2;

    void setup(box::PeriodicBox<Real> const& box, Real h_max, Real d_max, Real skin)
    {
        piece_ = Real(piece_factor) * (d_max + skin);
        d_max_ = d_max;
        skin_ = skin;
        // a piece's half-length is at most piece_ / 2, so piece centres of neighbours are within
        // piece_ + d_max + skin; at least as wide as the rods' own reach would need when rods
        // are shorter than a piece (spheres: one piece, the centre)
        reach_ = std::min(piece_ + d_max + skin, Real(2) * h_max + d_max + skin);
        grid_ = make_cell_grid(box, reach_, span_);
    }

    // Rebuild the list of every rod (count[i], list[i * capacity + k]); false if some rod has
    // more neighbours than capacity (its count is then capacity and the caller grows and repeats).
    bool build(ParticleView<Real> const& p, std::size_t n, int threads, int* count, int* list, int capacity,
               bool tip_prefilter)
    {
        bin_pieces(p, n);
        stamps_.resize(std::size_t(std::max(threads, 1)));
        bool overflow = false;
        long long const m = static_cast<long long>(n);
#pragma omp parallel num_threads(threads) reduction(|| : overflow)
        {
            int t = 0;
#ifdef _OPENMP
            t = omp_get_thread_num();
#endif
            std::vector<int>& stamp = stamps_[std::size_t(t)];
            stamp.assign(n, -1);
#pragma omp for schedule(static)
            for (long long ii = 0; ii < m; ++ii)
                overflow = !list_rod(p, int(ii), stamp, count, list, capacity, tip_prefilter) || overflow;
        }
        return !overflow;
    }

    CellGrid<Real> const& grid() const { return grid_; }
    std::size_t pieces() const { return own_.size(); }

  private:
    // One piece as the scan reads it: stored in cell order, so that a run of cells is one
    // contiguous stretch of memory.
    struct Piece
    {
        Vec3<Real> at; // centre, wrapped into the box
        Real reach;    // half its length plus half its rod's diameter
        int rod;
    };

    // Pieces of every rod, in rod order (own_), and counting-sorted into their cells (binned_,
    // each cell's pieces in index order).
    void bin_pieces(ParticleView<Real> const& p, std::size_t n)
    {
        own_.clear();
        first_piece_.assign(n + 1, 0);
        for (std::size_t i = 0; i < n; ++i)
        {
            Real const h = p.half_len[i];
            int const m = h > Real(0) ? std::max(1, int(std::ceil(Real(2) * h / piece_))) : 1;
            Real const a = h / Real(m); // the piece's half-length
            first_piece_[i] = int(own_.size());
            for (int k = 0; k < m; ++k)
            {
                Real const off = -h + a * Real(2 * k + 1);
                own_.push_back({grid_.box.wrap(p.pos[i] + off * p.axis[i]), a + Real(0.5) * p.diam[i], int(i)});
            }
        }
        first_piece_[n] = int(own_.size());
        std::size_t const np = own_.size();
        SCPACK_REQUIRE(double(np) < 2147483647.0, "scpack::SegmentCells: too many rod pieces for 32-bit indices");
        std::size_t const cells = std::size_t(grid_.total());
        cell_start_.assign(cells + 1, 0);
        piece_cell_.resize(np);
        for (std::size_t q = 0; q < np; ++q)
        {
            piece_cell_[q] = grid_.cell_of(own_[q].at);
            ++cell_start_[std::size_t(piece_cell_[q]) + 1];
        }
        for (std::size_t c = 0; c < cells; ++c)
            cell_start_[c + 1] += cell_start_[c];
        binned_.resize(np);
        std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
        for (std::size_t q = 0; q < np; ++q)
            binned_[std::size_t(fill[std::size_t(piece_cell_[q])]++)] = own_[q];
    }

    // Rod i's list: every rod with a piece near one of i's pieces, tested once (stamp) with the
    // exact criterion, then sorted.
    bool list_rod(ParticleView<Real> const& p, int i, std::vector<int>& stamp, int* count, int* list, int capacity,
                  bool tip_prefilter) const
    {
        Vec3<Real> const xi = p.pos[i], ui = p.axis[i];
        Real const hi = p.half_len[i], di = p.diam[i];
        int* out = list + std::size_t(i) * std::size_t(capacity);
        int found = 0;
        stamp[std::size_t(i)] = i;
        // j's pieces in cells first..last (flat indices, a run of one row), seen from `here`
        // (i's piece centre less the lattice shift of those cells' image), or through the
        // minimum image where the stencil wraps onto itself
        auto scan = [&](int first, int last, Vec3<Real> const& here, Real reach_i, bool direct) {
            Piece const* const end = binned_.data() + cell_start_[std::size_t(last) + 1];
            for (Piece const* q = binned_.data() + cell_start_[std::size_t(first)]; q != end; ++q)
            {
                int const j = q->rod;
                // 1e-4 wider than the bound: round-off in the piece centres never drops a pair
                // that within_skin keeps
                Real const reach = (reach_i + q->reach) * Real(1.0001);
                Vec3<Real> dq = here - q->at;
                if (!direct)
                    dq = grid_.box.min_image(dq);
                if (norm2(dq) >= reach * reach || stamp[std::size_t(j)] == i)
                    continue; // too far, i itself, or j already decided
                stamp[std::size_t(j)] = i;
                if (!within_skin(grid_.box, xi, ui, hi, di, p.pos[j], p.axis[j], p.half_len[j], p.diam[j], skin_,
                                 tip_prefilter))
                    continue;
                if (found < capacity)
                    out[found] = j;
                ++found;
            }
        };
        bool const full = grid_.full_stencil();
        int const nx = grid_.n[0];
        for (int pi = first_piece_[std::size_t(i)]; pi < first_piece_[std::size_t(i) + 1]; ++pi)
        {
            Vec3<Real> const ci = own_[std::size_t(pi)].at;
            Real const ai = own_[std::size_t(pi)].reach + skin_; // its share of the pieces' reach
            Vec3<Real> const f = grid_.box.fractional(ci);
            int const c0[3] = {grid_.coord(f.x, 0), grid_.coord(f.y, 1), grid_.coord(f.z, 2)};
            if (!full) // a short row: every cell once, minimum images
            {
                for (int oz = grid_.offset_lo(2); oz <= grid_.offset_hi(2); ++oz)
                    for (int oy = grid_.offset_lo(1); oy <= grid_.offset_hi(1); ++oy)
                        for (int ox = grid_.offset_lo(0); ox <= grid_.offset_hi(0); ++ox)
                        {
                            int const c = grid_.flat(grid_.wrap(c0[0] + ox, 0), grid_.wrap(c0[1] + oy, 1),
                                                     grid_.wrap(c0[2] + oz, 2));
                            scan(c, c, ci, ai, false);
                        }
                continue;
            }
            // The full stencil: the cells c0 + o are the images of their pieces nearest to ci,
            // scanned a row (fixed y, z) at a time, a row being contiguous in memory up to its
            // wrap in x. A row's cells share their Cartesian y and z (tilted box or not): rows
            // whose y-z rectangle is farther than the reach R from ci are skipped, and of the
            // others only the cells whose x-range (at the row's y, in the tilt) meets
            // ci.x +- sqrt(R^2 - (y-z distance)^2).
            Real const edge = grid_.box.edge, gamma = grid_.box.strain;
            Real const cy = edge / Real(grid_.n[1]), cz = edge / Real(grid_.n[2]);
            Real const R = reach_ * Real(1.0001);
            auto gap = [](Real x, Real lo, Real hi) { return x < lo ? lo - x : (x > hi ? x - hi : Real(0)); };
            for (int oz = -span_; oz <= span_; ++oz)
                for (int oy = -span_; oy <= span_; ++oy)
                {
                    int const uy = c0[1] + oy, uz = c0[2] + oz;
                    Real const y_lo = Real(uy) * cy, y_hi = y_lo + cy;
                    Real const gy = gap(ci.y, y_lo, y_hi), gz = gap(ci.z, Real(uz) * cz, Real(uz + 1) * cz);
                    Real const rx2 = R * R - gy * gy - gz * gz;
                    if (rx2 <= Real(0))
                        continue;
                    Real const rx = std::sqrt(rx2);
                    Real const t_lo = std::min(gamma * y_lo, gamma * y_hi), t_hi = std::max(gamma * y_lo, gamma * y_hi);
                    int const ux_lo = std::max(c0[0] - span_, int(std::floor((ci.x - rx - t_hi) / edge * Real(nx))));
                    int const ux_hi = std::min(c0[0] + span_, int(std::floor((ci.x + rx - t_lo) / edge * Real(nx))));
                    int const wy = floor_div(uy, grid_.n[1]), wz = floor_div(uz, grid_.n[2]);
                    int const row = grid_.flat(0, uy - wy * grid_.n[1], uz - wz * grid_.n[2]);
                    int ux = ux_lo;
                    while (ux <= ux_hi) // runs of one x-image
                    {
                        int const wx = floor_div(ux, nx);
                        int const end = std::min(ux_hi, (wx + 1) * nx - 1);
                        Vec3<Real> const shift = grid_.box.cartesian(Vec3<Real>{Real(wx), Real(wy), Real(wz)});
                        scan(row + ux - wx * nx, row + end - wx * nx, ci - shift, ai, true);
                        ux = end + 1;
                    }
                }
        }
        bool const fits = found <= capacity;
        count[i] = fits ? found : capacity;
        std::sort(out, out + count[i]);
        return fits;
    }

    static int floor_div(int a, int n) { return a >= 0 ? a / n : -((n - 1 - a) / n); }

    Real piece_ = 1, reach_ = 1, d_max_ = 0, skin_ = 0;
    CellGrid<Real> grid_{};
    std::vector<Piece> own_, binned_;
    std::vector<int> first_piece_, piece_cell_, cell_start_;
    std::vector<std::vector<int>> stamps_; // per thread: stamp[j] == i once j is decided for i
};

} // namespace scpack::neighbor
