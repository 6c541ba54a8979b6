#pragma once
// A config key's integer in the type of the field it sets (config_keys.cpp's INT and PINT keys).

#include <climits>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "config.hpp" // ConfigError

namespace scjam::config_detail
{

// An integer key's value in its field's type, refused (naming the key and the value as given)
// where it does not fit: a plain cast would wrap 2^32 + 512 to 512.
template <class T> T integer_in_range(nlohmann::ordered_json const& v, char const* sec, char const* name)
{
    using Limits = std::numeric_limits<T>;
    bool const huge = v.is_number_unsigned() && v.get<unsigned long long>() > (unsigned long long)LLONG_MAX;
    long long const x = huge ? 0 : v.get<long long>();
    if (huge || x < static_cast<long long>(Limits::min()) || x > static_cast<long long>(Limits::max()))
        throw ConfigError(std::string(sec) + "." + name + " = " + v.dump() + ": out of range (an integer in [" +
                          std::to_string(static_cast<long long>(Limits::min())) + ", " +
                          std::to_string(static_cast<long long>(Limits::max())) + "])");
    return static_cast<T>(x);
}

} // namespace scjam::config_detail
