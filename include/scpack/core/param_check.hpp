#pragma once
// How a parameter struct refuses a value: scpack::Error with "<field> = <value>: <why>", the
// field named as in sc_jam's JSON config (section.key, e.g. fire.dt_max), so that a library
// user and a config user read the same message. The value is written in the shortest form
// that reads back to the same number of its own type (1e-08, not 1.0000000000000000209e-08).

#include <charconv>
#include <string>
#include <type_traits>

#include "scpack/core/error.hpp"

namespace scpack
{

template <class T> std::string param_value(T v)
{
    if constexpr (std::is_same_v<T, bool>)
        return v ? "true" : "false";
    else
    {
        char buf[64];
        auto const r = std::to_chars(buf, buf + sizeof buf, v);
        return std::string(buf, r.ptr);
    }
}

// Throws unless `ok`: the message names the field and its value.
template <class T, class Why> void require_param(bool ok, std::string const& field, T value, Why const& why)
{
    if (!ok)
        throw Error(field + " = " + param_value(value) + ": " + why);
}

} // namespace scpack
