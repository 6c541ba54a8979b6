#pragma once
// One packing's vibrational spectrum as sc_analyze reports it (README.md beside this file,
// "spectrum"): the zero-mode count against its prediction, and the non-zero modes on the common
// log-spaced omega grid that the density of states (density_of_states.hpp) averages over.

#include <cmath>
#include <vector>

#include "packing_file.hpp"

namespace scanalyze
{

// The omega grid: bin k is [omega_edge(k), omega_edge(k + 1)), omega_edge(k) = 10^(k / 10).
// Fixed edges on decades, not fitted to the data, so that every packing, group and analysis
// shares them; only the bins the data reach are written.
inline constexpr int omega_bins_per_decade = 10;
// Bins of per_decade to a decade: bin k is [log_edge(k), log_edge(k + 1)), log_edge(k) =
// 10^(k / per_decade); log_bin(x) is the k that holds x > 0 (the edges as computed decide).
double log_edge(int k, int per_decade);
int log_bin(double x, int per_decade);
double omega_edge(int k);
int omega_bin(double omega); // the k with omega_edge(k) <= omega < omega_edge(k + 1); omega > 0

// One packing's modes on the grid: the modes in D(omega) are the stable non-zero ones,
// omega2 > zero_threshold (omega = sqrt(omega2)); zero modes and negative ones are left out.
struct ModeHistogram
{
    int first_bin = 0;                                 // k of counts[0]
    std::vector<long long> counts;                     // modes per bin
    std::vector<double> sliding, transverse, rotation; // the sums of those modes' weights per bin
    int end_bin() const { return first_bin + int(counts.size()); }
};

struct SpectrumStats
{
    long long modes = 0;         // 5 N
    long long zero_modes = 0;    // the file's count: |omega2| <= zero_threshold
    long long negative_modes = 0;
    long long nonzero_modes = 0; // stable, non-zero: those in D(omega)
    long long predicted_zero_modes = 0, predicted_sliding = 0, predicted_rattlers = 0, predicted_turning = 0;
    double predicted_in_null_space = 1, zero_threshold = 0, softest_nonzero = 0;
    double omega_min = NAN, omega_max = NAN; // over the non-zero stable modes
    double z = 0, dz = 0;                    // of the configuration the modes belong to
    int status = 0;                          // of the minimisation before the modes (0 converged)
    ModeHistogram histogram;
    bool zero_modes_match() const { return zero_modes == predicted_zero_modes; }
};

SpectrumStats spectrum_stats(SpectrumData const& s);

} // namespace scanalyze
