#pragma once
// Enumerate the contacts of a configuration (each pair once, i < j) for the observables.
// Runs once per packing, not per step. The force is the elastic part (a minimised packing is
// at rest; damping would add nothing).

#include "scpack/contact/contact_record.hpp"
#include "scpack/contact/contact_visitor.hpp"
#include "scpack/contact/pair_rules.hpp"
#include "scpack/core/views.hpp"

namespace scpack::kernels
{

// The record type lives with the contact code (contact/contact_record.hpp); this name is
// kept for the tools that spell it kernels::ContactRecord.
using contact::ContactRecord;

template <class Real> struct EnumerateContacts
{
    ParticleView<Real> p;
    NeighborView nbrs;
    box::PeriodicBox<Real> box;
    contact::ContactParams<Real> params;
    contact::ContactRecord<Real>* out; // out[i * nbrs.stride + k]
    int* out_count;

    SCPACK_HD void operator()(int i) const
    {
        int n = 0;
        contact::with_pair_rule(params.near_parallel.rule, [&](auto rule) {
            using Rule = decltype(rule);
            contact::for_each_contact_once<Rule>(p, nbrs, box, params, i, [&](int j, contact::PairContact<Real> const& c) {
                out[i * nbrs.stride + n] = contact::make_record(i, j, c, p.half_len[i], p.half_len[j]);
                ++n;
            });
        });
        out_count[i] = n;
    }
};

} // namespace scpack::kernels
