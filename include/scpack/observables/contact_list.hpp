#pragma once
// Every contact of a configuration as i < j records in the caller's rod indices, sorted by
// (i, j): the input of the observables (contact_stats.hpp) and of the files. Run once per
// packing, not per step: the device writes each rod's contacts from its Verlet list
// (kernels/contacts.hpp), the host gathers them, maps device slots to the caller's indices
// (neighbor/rod_order.hpp) and sorts, so the output does not depend on the memory layout.

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "scpack/box/periodic_box.hpp"
#include "scpack/contact/harmonic_contact.hpp"
#include "scpack/core/views.hpp"
#include "scpack/kernels/contacts.hpp"
#include "scpack/neighbor/rod_order.hpp"

namespace scpack::observables
{

// The same contact seen from the other rod: i and j, and every signed quantity, swapped.
template <class Real> void swap_sides(kernels::ContactRecord<Real>& c)
{
    std::swap(c.i, c.j);
    std::swap(c.s_i, c.s_j);
    std::swap(c.end_i, c.end_j);
    c.normal = -c.normal;
    c.force = -c.force;
    c.com_sep = -c.com_sep;
    c.image = Vec3<int>{-c.image.x, -c.image.y, -c.image.z};
}

// n rods in `rods` with lists `nbrs` (device views), contact law `cp`; `order`: which caller
// rod each device slot holds.
template <class Backend, class Real>
std::vector<kernels::ContactRecord<Real>> list_contacts(Backend const& be, std::size_t n, ParticleView<Real> const& rods,
                                                        NeighborView const& nbrs, box::PeriodicBox<Real> const& box,
                                                        contact::ContactParams<Real> const& cp,
                                                        neighbor::RodPermutation const& order)
{
    using Contact = kernels::ContactRecord<Real>;
    typename Backend::template vector<Contact> out;
    typename Backend::template vector<int> count;
    be.resize(out, n * std::size_t(nbrs.stride));
    be.resize(count, n);
    be.for_each(n, kernels::EnumerateContacts<Real>{rods, nbrs, box, cp, be.data(out), be.data(count)});
    std::vector<Contact> all;
    std::vector<int> cnt;
    be.download(out, all);
    be.download(count, cnt);
    std::vector<Contact> res;
    for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < cnt[i]; ++k)
            res.push_back(all[i * std::size_t(nbrs.stride) + std::size_t(k)]);
    if (!order.is_identity()) // device slots -> caller's indices, i < j again
        for (auto& c : res)
        {
            c.i = order.caller_index(c.i);
            c.j = order.caller_index(c.j);
            if (c.i > c.j)
                swap_sides(c);
        }
    // by (i, j): lists are in stencil-scan order, the output is in index order
    std::sort(res.begin(), res.end(), [](Contact const& a, Contact const& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
    return res;
}

} // namespace scpack::observables
