#pragma once
// The contacts, forces and torques of a packing by a plain all-pairs loop over the registered
// pair rule (no neighbour list, no backend): what the linear-response tests differentiate by
// central differences and hand to the stiffness matrix as its contact records.
#include <vector>

#include "scpack/contact/contact_record.hpp"
#include "scpack/contact/pair_rules.hpp"
#include "scpack/core/views.hpp"
#include "scpack/packing.hpp"

namespace test_harness
{

struct PairSum
{
    std::vector<scpack::Vec3<double>> force, torque;
    std::vector<scpack::contact::ContactRecord<double>> records; // i < j
};

// axis[i]: rod i's axis (given apart from the quaternions, so a test can turn it exactly).
inline PairSum pair_sum(scpack::Packing<double> const& pk, std::vector<scpack::Vec3<double>> axis,
                        scpack::contact::ContactParams<double> const& prm)
{
    using namespace scpack;
    std::size_t const n = pk.size();
    PairSum out;
    out.force.assign(n, {0, 0, 0});
    out.torque.assign(n, {0, 0, 0});
    std::vector<Vec3<double>> pos = pk.pos;
    std::vector<double> half(n), diam = pk.diam;
    for (std::size_t i = 0; i < n; ++i)
        half[i] = 0.5 * pk.length[i];
    ParticleView<double> v{pos.data(), nullptr, axis.data(), nullptr, nullptr, nullptr, nullptr, nullptr,
                           diam.data(), half.data(), nullptr};
    contact::with_pair_rule(prm.near_parallel.rule, [&](auto rule) {
        using Rule = decltype(rule);
        for (int i = 0; i < int(n); ++i)
            for (int j = 0; j < int(n); ++j)
            {
                if (i == j)
                    continue;
                contact::PairContact<double> c;
                double const d = contact::pair_contact_distance(diam[i], diam[j]);
                if (!Rule::template evaluate<false>(v, i, j, d, pk.box, prm, c))
                    continue;
                out.force[i] += c.force;
                out.torque[i] += c.torque;
                if (i < j)
                {
                    Rule::describe(prm, c);
                    out.records.push_back(contact::make_record(i, j, c, half[i], half[j]));
                }
            }
    });
    return out;
}

inline std::vector<scpack::Vec3<double>> axes_of(scpack::Packing<double> const& pk)
{
    std::vector<scpack::Vec3<double>> a;
    for (auto const& q : pk.quat)
        a.push_back(scpack::body_axis(scpack::normalized(q)));
    return a;
}

} // namespace test_harness
