#pragma once
// The order of the rods in device memory. At large N the minimiser keeps rods in cell order:
// neighbours then sit near each other in memory, so a warp's gathers share cache lines even
// where the arrays fit in L2: 1.05-1.10x at N 6144 on the H100, 1.1-1.2x at N 1024-6144 on the
// CPU, 2.17x at 1e6 (benchmarks/RESULTS.md). Every output (packing, forces, contacts) is mapped
// back to the caller's order, so the layout is invisible outside the minimiser.

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

#include "scpack/core/vec.hpp"
#include "scpack/neighbor/cell_grid.hpp"

namespace scpack::neighbor
{

// automatic: cell order from kSortMinRods rods up; cell_sorted / as_given force it either
// way (tests, benchmarks).
enum class RodOrder
{
    automatic,
    cell_sorted,
    as_given
};
inline constexpr std::size_t kSortMinRods = 1024;

inline bool cell_sorted_layout(RodOrder o, std::size_t n)
{
    return o == RodOrder::cell_sorted || (o == RodOrder::automatic && n >= kSortMinRods);
}

inline std::vector<int> identity_order(std::size_t n)
{
    std::vector<int> o(n);
    std::iota(o.begin(), o.end(), 0);
    return o;
}

// Which caller rod each device slot holds. Host-side bookkeeping only: the device arrays are
// permuted by whoever owns them (minimize/particle_state.hpp).
class RodPermutation
{
  public:
    bool is_identity() const { return order_.empty(); }
    void reset() { order_.clear(); } // arrays uploaded in the caller's order
    int caller_index(int slot) const { return order_.empty() ? slot : order_[std::size_t(slot)]; }

    // Device-slot order -> the caller's order (host copies).
    template <class T> void to_caller_order(std::vector<T>& v) const
    {
        if (order_.empty())
            return;
        std::vector<T> out(v.size());
        for (std::size_t k = 0; k < v.size(); ++k)
            out[std::size_t(order_[k])] = v[k];
        v.swap(out);
    }

    // To make slot k hold caller rod order[k]: slot k takes the current slot from[k]. Empty if
    // the layout already is `order`.
    std::vector<int> gather_from(std::vector<int> const& order) const
    {
        std::vector<int> const& now = order_.empty() ? identity_order(order.size()) : order_;
        if (order == now)
            return {};
        std::vector<int> slot_of(order.size()), from(order.size());
        for (std::size_t k = 0; k < order.size(); ++k)
            slot_of[std::size_t(now[k])] = int(k);
        for (std::size_t k = 0; k < order.size(); ++k)
            from[k] = slot_of[std::size_t(order[k])];
        return from;
    }

    // The layout is now `order` (after the gather).
    void set(std::vector<int> const& order)
    {
        bool const identity = std::is_sorted(order.begin(), order.end()); // a sorted permutation
        order_ = identity ? std::vector<int>{} : order;                    // empty: the identity
    }

  private:
    std::vector<int> order_; // device slot -> caller's rod index; empty: the identity
};

// Cells in grid order, the rods of a cell by caller index: a counting sort, O(N). `pos` in the
// caller's order; the result is a permutation of 0..n-1 (slot -> caller index).
template <class Real> std::vector<int> cell_order(CellGrid<Real> const& grid, std::vector<Vec3<Real>> const& pos)
{
    std::size_t const n = pos.size();
    std::vector<int> cell(n), start(std::size_t(grid.total()) + 1, 0);
    for (std::size_t id = 0; id < n; ++id)
    {
        cell[id] = grid.cell_of(pos[id]);
        ++start[std::size_t(cell[id]) + 1];
    }
    for (std::size_t c = 1; c < start.size(); ++c)
        start[c] += start[c - 1];
    std::vector<int> order(n);
    for (std::size_t id = 0; id < n; ++id)
        order[std::size_t(start[std::size_t(cell[id])]++)] = int(id);
    return order;
}

} // namespace scpack::neighbor
