#pragma once
// The one loop over a rod's contacts: its neighbour list, each pair evaluated by a pair rule
// (contact/pair_rules.hpp) in canonical order and handed to visit(j, PairContact const&) as
// rod i sees it. The force pass, the tallies and the contact records are visitors.

#include "scpack/box/periodic_box.hpp"
#include "scpack/contact/contact_params.hpp"
#include "scpack/contact/pair_contact.hpp"
#include "scpack/core/views.hpp"

namespace scpack::contact
{

// List entries k = lane, lane + lanes, ... (a backend may share one rod's list among a tile of
// threads). Once: only j > i, each pair once over all rods, and described (Rule::describe).
template <class Rule, bool Damped, bool Once, class Real, class Visit>
SCPACK_HD inline void visit_contacts(ParticleView<Real> const& p, NeighborView const& nbrs,
                                     box::PeriodicBox<Real> const& box, ContactParams<Real> const& prm, int i,
                                     int lane, int lanes, Visit&& visit)
{
    Real const di = p.diam[i];
    int const m = nbrs.count[i];
    int const* list = nbrs.list + i * nbrs.stride;
    for (int k = lane; k < m; k += lanes)
    {
        int const j = list[k];
        if (Once && j < i)
            continue;
        Real const dij = pair_contact_distance(di, p.diam[j]);
        PairContact<Real> c;
        if (!Rule::template evaluate<Damped>(p, i, j, dij, box, prm, c))
            continue;
        if constexpr (Once)
            Rule::describe(prm, c);
        visit(j, c);
    }
}

// The force pass's view: every entry of this lane, with the velocity term when Damped.
template <class Rule, bool Damped, class Real, class Visit>
SCPACK_HD inline void for_each_contact(ParticleView<Real> const& p, NeighborView const& nbrs,
                                       box::PeriodicBox<Real> const& box, ContactParams<Real> const& prm, int i,
                                       int lane, int lanes, Visit&& visit)
{
    visit_contacts<Rule, Damped, false>(p, nbrs, box, prm, i, lane, lanes, visit);
}

// The records' and tallies' view: each pair once (j > i), elastic, described.
template <class Rule, class Real, class Visit>
SCPACK_HD inline void for_each_contact_once(ParticleView<Real> const& p, NeighborView const& nbrs,
                                            box::PeriodicBox<Real> const& box, ContactParams<Real> const& prm, int i,
                                            Visit&& visit)
{
    visit_contacts<Rule, false, true>(p, nbrs, box, prm, i, 0, 1, visit);
}

} // namespace scpack::contact
