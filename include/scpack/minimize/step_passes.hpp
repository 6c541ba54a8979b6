#pragma once
// One FIRE step as a fixed sequence of backend launches, with no host decision in it:
//   Drift -> BinRods -> SortCells -> BuildVerlet -> PairForces(+kick) -> reduce, then Decide
// The three neighbour passes return at once unless the drift flagged a rebuild on the device;
// they go through run_if. Without damping the kick is fused into the force pass and the last
// three go through for_each_grouped_reduce_then (one launch sequence the CUDA backend may
// fuse); with damping the kick must wait for every force (it reads neighbours' velocities).
//
// StepPasses borrows the Minimizer's parts for one call and builds each pass's functor from
// them. The functors hold device pointers and the box by value: captured launches are
// replayed only within one VerletList::generation().

#include <cstddef>

#include "scpack/box/periodic_box.hpp"
#include "scpack/contact/pair_rules.hpp"
#include "scpack/kernels/contact_tally.hpp"
#include "scpack/kernels/integrate.hpp"
#include "scpack/kernels/neighbor_kernels.hpp"
#include "scpack/kernels/pair_forces.hpp"
#include "scpack/minimize/fire_state.hpp"
#include "scpack/minimize/minimizer_params.hpp"
#include "scpack/minimize/particle_state.hpp"
#include "scpack/neighbor/verlet_list.hpp"

namespace scpack::minimize
{

template <class Backend, class Real, class Policy> struct StepPasses
{
    Backend const& be;
    ParticleState<Backend, Real>& rods;
    neighbor::VerletList<Backend, Real>& list;
    box::PeriodicBox<Real> const& box;
    MinimizeParams<Real, Policy> const& prm;
    FireState<Real>* fire; // device
    StepSums<Real>* sums;  // device

    bool damped() const { return prm.contact.c_n > 0; }

    void build_neighbors() const { list.build(be, rods.view(be)); }

    template <class Rule, bool Damped, bool Kick> kernels::PairForcesOf<Real, Damped, Kick, Rule> pair_forces() const
    {
        return {rods.view(be), list.view(be), box, prm.contact, fire, Real(1) / prm.mass, list.epilogue(be)};
    }

    // launch(pass) with the force pass of the registered rule that serves the config's
    // near-parallel rule (contact/pair_rules.hpp), damped when c_n > 0 (validate_params refuses
    // c_n > 0 for a rule that does not damp, so that kernel is never built). Kick: fuse the
    // second half kick (undamped only).
    template <bool Kick, class Launch> void with_pair_forces(Launch&& launch) const
    {
        contact::with_pair_rule(prm.contact.near_parallel.rule, [&](auto rule) {
            using Rule = decltype(rule);
            if constexpr (Rule::damps && !Kick)
                if (damped())
                    return launch(pair_forces<Rule, true, false>());
            launch(pair_forces<Rule, false, Kick>());
        });
    }

    kernels::Drift<Real> drift() const
    {
        return {rods.view(be), fire, box, Real(1) / prm.mass, list.reference_pos(be), list.reference_axis(be),
                Real(0.5) * prm.skin, list.flags(be)};
    }

    kernels::StepSumsOf<Real> step_terms() const { return {rods.view(be), prm.mass, fire}; }

    // the policy's decision from the step's sums, then the end of a rebuild (one thread)
    auto decide() const
    {
        using Decide = typename Policy::Decide;
        return kernels::AndThen<Decide, kernels::FinishRebuild>{Decide{fire, sums, prm.policy}, list.finish(be)};
    }

    void step() const
    {
        std::size_t const n = rods.size();
        be.for_each(n, drift());
        be.run_if(list.flags(be), int(REBUILD_NEEDED), [this] { build_neighbors(); });
        if (!damped()) // forces with the kick, then the step's sums and decision
        {
            with_pair_forces<true>([&](auto const& pass) {
                be.for_each_grouped_reduce_then(n, pass, step_terms(), StepSums<Real>{}, CombineStepSums<Real>{}, sums,
                                                decide());
            });
            return;
        }
        with_pair_forces<false>([&](auto const& pass) { be.for_each_grouped(n, pass); });
        be.for_each(n, kernels::Kick<Real>{rods.view(be), fire, Real(1) / prm.mass});
        be.transform_reduce_then(n, step_terms(), StepSums<Real>{}, CombineStepSums<Real>{}, sums, decide());
    }

    // Forces, torques and energies of the current configuration, the list rebuilt if flagged
    // (no time step, FIRE state untouched).
    void forces() const
    {
        std::size_t const n = rods.size();
        build_neighbors();
        with_pair_forces<false>([&](auto const& pass) { be.for_each_grouped(n, pass); });
        be.for_each(1, list.finish(be));
    }

    // forces() with a fresh list, repeated with grown buffers until nothing overflows.
    void refresh_forces() const
    {
        list.flag_rebuild(be);
        do
            forces();
        while (list.grow_if_overflowed(be));
    }

    // refresh_forces(), then the FIRE state's energy and largest force and torque from them.
    void initial_forces() const
    {
        refresh_forces();
        be.transform_reduce_into(rods.size(), step_terms(), StepSums<Real>{}, CombineStepSums<Real>{}, sums);
        StepSums<Real> const s = be.read(sums);
        FireState<Real> f = be.read(fire);
        f.energy = s.energy;
        f.max_force2 = s.max_force2;
        f.max_torque2 = s.max_torque2;
        be.write(fire, f);
    }

    // Contact count and force sum of the current configuration (the residuals' scale).
    kernels::ContactTally<Real> contact_tally(kernels::ContactTally<Real>* out) const
    {
        be.transform_reduce_into(rods.size(), kernels::TallyContacts<Real>{rods.view(be), list.view(be), box, prm.contact},
                                 kernels::ContactTally<Real>{}, kernels::CombineTally<Real>{}, out);
        return be.read(out);
    }
};

} // namespace scpack::minimize
