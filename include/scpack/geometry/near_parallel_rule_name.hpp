#pragma once
// The name of each near-parallel rule in configs, files and messages: one spelling for every
// reader and writer (sc_jam's config and output, the Python records).

#include <string>
#include <string_view>

#include "scpack/geometry/segment_distance.hpp"

namespace scpack::geometry
{

inline constexpr char const* to_string(NearParallelRule r)
{
    switch (r)
    {
    case NearParallelRule::exact: return "exact";
    case NearParallelRule::linear_theta: return "linear_theta";
    case NearParallelRule::smooth_theta: return "smooth_theta";
    case NearParallelRule::lateral_miss: return "lateral_miss";
    case NearParallelRule::two_point: return "two_point";
    }
    return "?";
}

// Every rule, in the enum's order: what readers accept and what their messages list.
inline constexpr NearParallelRule kNearParallelRules[] = {NearParallelRule::exact, NearParallelRule::linear_theta,
                                                          NearParallelRule::smooth_theta,
                                                          NearParallelRule::lateral_miss, NearParallelRule::two_point};

// The rule named `name` (to_string's spelling); false if none is.
inline bool from_string(std::string_view name, NearParallelRule& r)
{
    for (NearParallelRule c : kNearParallelRules)
        if (name == to_string(c))
        {
            r = c;
            return true;
        }
    return false;
}

// "exact, linear_theta, ...": the names for a message.
inline std::string near_parallel_rule_names()
{
    std::string out;
    for (NearParallelRule c : kNearParallelRules)
        out += (out.empty() ? "" : ", ") + std::string(to_string(c));
    return out;
}

} // namespace scpack::geometry
