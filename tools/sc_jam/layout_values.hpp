#pragma once
// The values file_layout.hpp hands to a sink: the texts of the `units` attributes, and array
// datasets (values and shape) built from the packing's vectors and a response's steps.

#include <cstddef>
#include <vector>

#include "scpack/core/vec.hpp"
#include "scpack/protocol/quasistatic_response.hpp"

namespace scjam::layout
{

// The `units` attribute of each numeric dataset: the texts of docs/units.md's table (the
// python_bindings test checks that every one written is there).
namespace unit
{
inline constexpr char const* length = "d";
inline constexpr char const* area = "d^2";
inline constexpr char const* volume = "d^3";
inline constexpr char const* energy = "k_n d^2";
inline constexpr char const* force = "k_n d";
inline constexpr char const* torque = "k_n d^2";
inline constexpr char const* pressure = "k_n / d"; // energy per volume: P, p, sigma, the moduli
inline constexpr char const* time = "sqrt(m / k_n)";
inline constexpr char const* frequency_squared = "k_n / m"; // omega^2 of the vibrational modes
inline constexpr char const* velocity = "d sqrt(k_n / m)";
inline constexpr char const* angular_momentum = "d^2 sqrt(m k_n)";
inline constexpr char const* none = "dimensionless"; // pure numbers, counts, indices, codes
inline constexpr char const* wall_time = "s (wall clock)";
inline constexpr char const* per_wall_time = "1/s (wall clock)";
inline constexpr char const* mixed = "mixed (docs/units.md)"; // a checkpoint's packed FIRE state
} // namespace unit

// Values and shape of an array dataset (row-major).
template <class T> struct Array
{
    std::vector<T> values;
    std::vector<std::size_t> shape;
};

template <class T> Array<T> column(std::vector<T> v)
{
    std::size_t const n = v.size();
    return {std::move(v), {n}};
}

inline Array<double> rows3(std::vector<scpack::Vec3<double>> const& v)
{
    Array<double> a{{}, {v.size(), 3}};
    a.values.reserve(3 * v.size());
    for (auto const& x : v)
        a.values.insert(a.values.end(), {x.x, x.y, x.z});
    return a;
}

inline Array<double> matrix3(double const (&m)[3][3]) { return {{&m[0][0], &m[0][0] + 9}, {3, 3}}; }

// One field of every step of a response series, as type T.
template <class T, class Get> Array<T> per_step(scpack::protocol::ResponseSeries const& s, Get get)
{
    std::vector<T> v;
    v.reserve(s.steps.size());
    for (auto const& st : s.steps)
        v.push_back(T(get(st)));
    return column(std::move(v));
}

inline Array<double> tensor_per_step(scpack::protocol::ResponseSeries const& s, bool side)
{
    Array<double> a{{}, {s.steps.size(), 3, 3}};
    for (auto const& st : s.steps)
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                a.values.push_back(side ? st.P_side[i][j] : st.P[i][j]);
    return a;
}

} // namespace scjam::layout
