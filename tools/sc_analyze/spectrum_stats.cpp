#include "spectrum_stats.hpp"

#include <algorithm>

namespace scanalyze
{

double log_edge(int k, int per_decade) { return std::pow(10.0, double(k) / per_decade); }

int log_bin(double x, int per_decade)
{
    // the logarithm guesses; the comparisons with the edges as written decide, so that a value
    // on an edge falls in the bin the JSON's edges say
    int k = int(std::floor(std::log10(x) * per_decade));
    while (x < log_edge(k, per_decade))
        --k;
    while (x >= log_edge(k + 1, per_decade))
        ++k;
    return k;
}

double omega_edge(int k) { return log_edge(k, omega_bins_per_decade); }
int omega_bin(double omega) { return log_bin(omega, omega_bins_per_decade); }

SpectrumStats spectrum_stats(SpectrumData const& s)
{
    SpectrumStats out;
    out.modes = (long long)s.omega2.size();
    out.zero_modes = s.zero_modes;
    out.negative_modes = s.negative_modes;
    out.predicted_zero_modes = s.predicted_zero_modes;
    out.predicted_sliding = s.predicted_sliding;
    out.predicted_rattlers = s.predicted_rattlers;
    out.predicted_turning = s.predicted_turning;
    out.predicted_in_null_space = s.predicted_in_null_space;
    out.zero_threshold = s.zero_threshold;
    out.softest_nonzero = s.softest_nonzero;
    out.z = s.z;
    out.dz = s.dz;
    out.status = s.status;
    std::vector<std::size_t> stable; // the modes of D(omega)
    double lo = INFINITY, hi = 0;
    for (std::size_t k = 0; k < s.omega2.size(); ++k)
        if (s.omega2[k] > s.zero_threshold)
            stable.push_back(k), lo = std::min(lo, s.omega2[k]), hi = std::max(hi, s.omega2[k]);
    out.nonzero_modes = (long long)stable.size();
    if (stable.empty())
        return out;
    out.omega_min = std::sqrt(lo);
    out.omega_max = std::sqrt(hi);
    ModeHistogram& h = out.histogram;
    h.first_bin = omega_bin(out.omega_min);
    std::size_t const bins = std::size_t(omega_bin(out.omega_max) - h.first_bin + 1);
    h.counts.assign(bins, 0);
    h.sliding.assign(bins, 0.0), h.transverse.assign(bins, 0.0), h.rotation.assign(bins, 0.0);
    for (std::size_t k : stable)
    {
        std::size_t const b = std::size_t(omega_bin(std::sqrt(s.omega2[k])) - h.first_bin);
        ++h.counts[b];
        h.sliding[b] += s.weight_sliding[k];
        h.transverse[b] += s.weight_transverse[k];
        h.rotation[b] += s.weight_rotation[k];
    }
    return out;
}

} // namespace scanalyze
