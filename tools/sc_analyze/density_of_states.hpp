#pragma once
// The vibrational density of states D(omega), averaged over the packings of one aspect ratio
// and one distance to jamming, with the mean sliding, transverse and rotation weights of the
// modes in each omega bin (what the soft modes are made of). The per-packing histograms on the
// common grid come from spectrum_stats.hpp.
//
//   D_b(packing) = counts_b / (nonzero_modes * width_b), so that sum_b D_b width_b = 1;
//   D_b(group)   = the mean of D_b over the group's packings (each packing counts once);
//   weight_b     = the mean weight of every mode of the group in bin b (pooled over packings).
//
// Groups: alpha rounded to 1e-6 (as by_alpha), then dz, the distance to jamming that the
// collapses use, in half-decades [10^(j/2), 10^((j+1)/2)); packings with dz <= 0 form one
// group of their own. Packings whose spectrum followed an unconverged minimisation, or that
// have no stable non-zero mode, are left out (listed in excluded).

#include <string>
#include <vector>

#include "packing_stats.hpp"

namespace scanalyze
{

inline constexpr int dz_groups_per_decade = 2;
double dz_group_edge(int j); // 10^(j / dz_groups_per_decade)

struct DosGroup
{
    double alpha = 0;
    bool dz_positive = true;   // false: the group of packings with dz <= 0
    int dz_group = 0;          // j, when dz_positive
    double dz_lo = 0, dz_hi = 0; // [dz_group_edge(j), dz_group_edge(j + 1)); (-inf, 0] when not dz_positive
    std::vector<std::size_t> members; // indices into the packings
    double dz_mean = 0;
    long long modes = 0, negative_modes = 0, zero_modes = 0; // summed over the members
    std::vector<long long> counts;                           // pooled, per bin of the common grid
    std::vector<double> D, D_err; // D_err: standard error of the mean over packings (NaN for one)
    std::vector<double> sliding, transverse, rotation; // NaN where the bin has no mode
};

struct DensityOfStates
{
    int first_bin = 0, bins = 0; // the grid: omega_edge(first_bin) ... omega_edge(first_bin + bins)
    std::vector<DosGroup> groups;      // alpha ascending, then dz ascending (dz <= 0 first)
    std::vector<std::string> paths;    // the packings used
    std::vector<std::string> excluded; // "PATH: why" for the packings with a spectrum not used
};

// Empty (no group, bins 0) when no packing has a usable spectrum.
DensityOfStates density_of_states(std::vector<PackingStats> const& packings);

} // namespace scanalyze
