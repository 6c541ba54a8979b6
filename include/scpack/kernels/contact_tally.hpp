#pragma once
// Sum of contact-force magnitudes and contact count (each pair once), for the residual test
// "max |F| small against the mean contact force". Run only at convergence checks.

#include "scpack/contact/contact_visitor.hpp"
#include "scpack/contact/pair_rules.hpp"
#include "scpack/core/views.hpp"

namespace scpack::kernels
{

template <class Real> struct ContactTally
{
    Real force_sum = Real(0);
    Real max_overlap = Real(0);
    long long contacts = 0;
};

template <class Real> struct CombineTally
{
    SCPACK_HD ContactTally<Real> operator()(ContactTally<Real> const& a, ContactTally<Real> const& b) const
    {
        return {a.force_sum + b.force_sum, a.max_overlap > b.max_overlap ? a.max_overlap : b.max_overlap,
                a.contacts + b.contacts};
    }
};

template <class Real> struct TallyContacts
{
    ParticleView<Real> p;
    NeighborView nbrs;
    box::PeriodicBox<Real> box;
    contact::ContactParams<Real> params;

    SCPACK_HD ContactTally<Real> operator()(int i) const
    {
        ContactTally<Real> t;
        contact::with_pair_rule(params.near_parallel.rule, [&](auto rule) {
            using Rule = decltype(rule);
            contact::for_each_contact_once<Rule>(p, nbrs, box, params, i, [&](int, contact::PairContact<Real> const& c) {
                t.force_sum += c.magnitude;
                t.max_overlap = c.overlap > t.max_overlap ? c.overlap : t.max_overlap;
                t.contacts += 1;
            });
        });
        return t;
    }
};

struct CountNeighbors
{
    int const* count;
    SCPACK_HD long long operator()(int i) const { return count[i]; }
};

struct SumLL
{
    SCPACK_HD long long operator()(long long a, long long b) const { return a + b; }
};

} // namespace scpack::kernels
