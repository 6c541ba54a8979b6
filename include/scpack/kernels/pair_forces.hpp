#pragma once
// Contact forces, torques and energies: one thread per rod over its full neighbour list, so
// thread i writes only slot i (no atomics); each pair is evaluated by both participants in
// canonical order (contact/pair_geometry.hpp), so f_ji = -f_ij exactly. The loop and the law
// are contact/'s (contact_visitor.hpp, pair_rules.hpp); this pass sums and stores.

#include "scpack/contact/contact_visitor.hpp"
#include "scpack/core/views.hpp"
#include "scpack/kernels/neighbor_kernels.hpp"
#include "scpack/kernels/step_state.hpp"

namespace scpack::kernels
{

// Partial sums of one rod's contacts over a subset of its neighbour list.
template <class Real> struct PairPartial
{
    Vec3<Real> force{0, 0, 0};
    Vec3<Real> torque{0, 0, 0};
    Real energy = Real(0);
};

// Damped: whether c_n != 0 (the velocity term is compiled out otherwise).
// KickAfter: fuse the second half kick (only without damping: damping reads j's velocity).
// Rule: the pair rule (contact/pair_rules.hpp) that serves params.near_parallel.rule; the
// Minimizer picks it through contact::with_pair_rule, so every registered rule reaches this
// pass. A compile-time choice, so that the kernel of one rule carries no code, and no register
// use, of another.
//
// The functor is "grouped": partial(i, lane, lanes) sums the list entries k = lane, lane +
// lanes, ...; combine() adds partials; finish() stores the total. A backend may give each rod
// a group of threads (the CUDA backend uses a tile of threads and a shuffle reduction) or
// call operator()(i), which is the whole list on one thread.
template <class Real, bool Damped, bool KickAfter, class Rule> struct PairForcesOf
{
    ParticleView<Real> p;
    NeighborView nbrs;
    box::PeriodicBox<Real> box;
    contact::ContactParams<Real> params;
    FireState<Real> const* fire; // dt for the fused kick
    Real inv_mass;
    RebuildEpilogue upkeep; // every build kernel has run: reset the cells, count the rebuild

    using Partial = PairPartial<Real>;

    SCPACK_HD Partial partial(int i, int lane, int lanes) const
    {
        static_assert(!(Damped && KickAfter), "damping reads neighbours' velocities: kick separately");
        Partial out;
        contact::for_each_contact<Rule, Damped>(p, nbrs, box, params, i, lane, lanes,
                                                [&](int, contact::PairContact<Real> const& c) {
                                                    out.force += c.force;
                                                    out.torque += c.torque;
                                                    out.energy += c.energy_share;
                                                });
        return out;
    }

    SCPACK_HD static Partial combine(Partial a, Partial const& b)
    {
        a.force += b.force;
        a.torque += b.torque;
        a.energy += b.energy;
        return a;
    }

    SCPACK_HD void finish(int i, Partial const& t) const
    {
        upkeep(i);
        p.force[i] = t.force;
        p.torque[i] = t.torque;
        p.energy[i] = t.energy;
        if constexpr (KickAfter)
        {
            Real const h = Real(0.5) * fire->dt;
            p.vel[i] += (h * inv_mass) * t.force;
            p.angmom[i] += h * t.torque;
        }
    }

    SCPACK_HD void operator()(int i) const { finish(i, partial(i, 0, 1)); }
};

} // namespace scpack::kernels
