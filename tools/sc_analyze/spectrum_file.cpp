// Reads and checks /response/spectrum (tools/sc_jam/response_layout.hpp, `spectrum`): the
// modes are used only when they are what sc_jam writes, since a density of states from a
// damaged or foreign array would look like physics.

#include <cmath>
#include <cstdio>
#include <string>

#include "reader.hpp"

namespace scanalyze::detail
{
namespace
{

// How far from [0, 1] and from a sum of 1 a mode's weights may be: they are squares of a unit
// eigenvector's parts, exact to ~1e-13 in sc_jam's files; 1e-6 leaves room for another writer.
constexpr double weight_tol = 1e-6;

std::string text(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

void check_weights(Reader const& r, std::string const& g, SpectrumData const& s)
{
    std::vector<double> const* parts[] = {&s.weight_sliding, &s.weight_transverse, &s.weight_rotation};
    char const* names[] = {"weight_sliding", "weight_transverse", "weight_rotation"};
    for (std::size_t k = 0; k < s.omega2.size(); ++k)
    {
        double sum = 0;
        for (int c = 0; c < 3; ++c)
        {
            double const w = (*parts[c])[k];
            if (!(w >= -weight_tol && w <= 1 + weight_tol))
                r.fail(g + names[c], "mode " + std::to_string(k) + " has weight " + text(w) + ", not in [0, 1]");
            sum += w;
        }
        if (!(std::abs(sum - 1) <= weight_tol))
            r.fail(g + "weight_sliding, weight_transverse, weight_rotation",
                   "mode " + std::to_string(k) + ": weights sum to " + text(sum) + ", not 1");
    }
}

// The file's counts must be those of its own omega2 under its own threshold (the rule of
// linear_response/spectrum.hpp): the zero modes are then the entries just above the negative
// ones, which is where the density of states leaves them out.
void check_counts(Reader const& r, std::string const& g, SpectrumData const& s)
{
    for (std::size_t k = 1; k < s.omega2.size(); ++k)
        if (s.omega2[k] < s.omega2[k - 1])
            r.fail(g + "omega2", "not ascending at element " + std::to_string(k));
    if (!(s.zero_threshold >= 0))
        r.fail(g + "zero_threshold", "negative");
    long long zero = 0, negative = 0;
    for (double w2 : s.omega2)
    {
        zero += std::abs(w2) <= s.zero_threshold;
        negative += w2 < -s.zero_threshold;
    }
    auto mismatch = [&](char const* name, long long stored, long long counted, char const* rule) {
        if (stored != counted)
            r.fail(g + name, std::to_string(stored) + ", but omega2 has " + std::to_string(counted) + " entries with " +
                                 rule + " (zero_threshold " + text(s.zero_threshold) + ")");
    };
    mismatch("zero_modes", s.zero_modes, zero, "|omega2| <= zero_threshold");
    mismatch("negative_modes", s.negative_modes, negative, "omega2 < -zero_threshold");
    if (s.predicted_zero_modes < 0)
        r.fail(g + "predicted_zero_modes", "negative");
}

} // namespace

std::optional<SpectrumData> read_spectrum(Reader const& r, std::size_t n)
{
    if (!r.has("/response/spectrum"))
        return std::nullopt;
    std::string const g = "/response/spectrum/";
    long long const modes = 5 * (long long)n; // 3 translations and 2 turns normal to the axis per rod
    // a column of any length first, so that a wrong one is reported against 5N, not as a bare shape
    auto per_mode = [&](char const* name) {
        auto v = r.data<double>(g + name, {any});
        if ((long long)v.size() != modes)
            r.fail(g + name, "length " + std::to_string(v.size()) + ", expected 5N = " + std::to_string(modes) +
                                 " (N = " + std::to_string(n) + " rods)");
        return v;
    };
    SpectrumData s;
    s.omega2 = per_mode("omega2");
    s.weight_sliding = per_mode("weight_sliding");
    s.weight_transverse = per_mode("weight_transverse");
    s.weight_rotation = per_mode("weight_rotation");
    s.zero_modes = r.scalar<long long>(g + "zero_modes");
    s.negative_modes = r.scalar<long long>(g + "negative_modes");
    s.predicted_zero_modes = r.scalar<long long>(g + "predicted_zero_modes");
    s.predicted_sliding = r.scalar<long long>(g + "predicted_sliding");
    s.predicted_rattlers = r.scalar<long long>(g + "predicted_rattlers");
    s.predicted_turning = r.scalar<long long>(g + "predicted_turning");
    s.predicted_in_null_space = r.scalar<double>(g + "predicted_in_null_space");
    s.zero_threshold = r.scalar<double>(g + "zero_threshold");
    s.softest_nonzero = r.scalar<double>(g + "softest_nonzero");
    s.z = r.scalar<double>(g + "z");
    s.dz = r.scalar<double>(g + "dz");
    s.status = r.scalar<int>(g + "status");
    check_weights(r, g, s);
    check_counts(r, g, s);
    return s;
}

} // namespace scanalyze::detail
