#pragma once
// Every pair rule, registered once. A pair rule is a struct with
//   static constexpr bool serves(geometry::NearParallelRule)   which config values it evaluates
//   template <bool Damped> static bool evaluate(p, i, j, d_ij, box, params, PairContact& c)
//                                 the contact as i sees it; false when the rods do not touch
//   static void describe(params, PairContact& c)   overlap, magnitude, normal for the records
//   static constexpr bool damps                    whether evaluate<true> (c_n > 0) exists
// (contact/location_rules.hpp, contact/two_point_rule.hpp). A new near-parallel rule: its file
// here in contact/ and one entry in PairRules (and its NearParallelRule value, named in
// geometry/near_parallel_rule_name.hpp: to_string and kNearParallelRules). The force pass,
// the tallies, the contact records and the stiffness matrix all pick their rule through
// with_pair_rule, so that line is all they need.

#include "scpack/contact/location_rules.hpp"
#include "scpack/contact/two_point_rule.hpp"

namespace scpack::contact
{

template <class... Rules> struct PairRuleList
{
};

// The first rule that serves a value evaluates it; the last one takes what none serves.
using PairRules = PairRuleList<TwoPointRule, LocationRules>;

// f(Rule{}) with the registered rule of r: a branch taken once per rod, not per pair.
template <class F, class Rule, class... Rest>
SCPACK_HD inline void with_pair_rule(geometry::NearParallelRule r, F&& f, PairRuleList<Rule, Rest...>)
{
    if constexpr (sizeof...(Rest) == 0)
        f(Rule{});
    else if (Rule::serves(r))
        f(Rule{});
    else
        with_pair_rule(r, f, PairRuleList<Rest...>{});
}

template <class F> SCPACK_HD inline void with_pair_rule(geometry::NearParallelRule r, F&& f)
{
    with_pair_rule(r, f, PairRules{});
}

} // namespace scpack::contact
