#pragma once
// Fits over many packings: per aspect ratio (packings grouped by alpha rounded to 1e-6) the
// extrapolation f_0 = f(dz -> 0), the power law p ~ dz^t and the end-contact fraction z_e/z
// beside its random baseline; across aspect ratios f_0 ~ alpha^-x. Every line is
// scpack::analysis::fit_line (unweighted least squares with standard errors).

#include <optional>
#include <string>
#include <vector>

#include "packing_stats.hpp"
#include "scpack/analysis/linear_fit.hpp"

namespace scanalyze
{

// A line fit over some packings (or alphas), or the reason there is none.
struct FitOver
{
    std::optional<scpack::analysis::LineFit> line;
    std::string reason;              // empty when line is set
    std::vector<std::string> paths;  // the packings the fit used
};

struct EndFraction
{
    std::optional<double> mean, err; // mean z_e/z over packings with z > 0, standard error (n >= 2)
    double baseline = 0;             // 1 / (1 + alpha): the caps' share of the rod's surface
    std::vector<std::string> paths;
};

struct AlphaGroup
{
    double alpha = 0;                  // rounded to 1e-6
    std::vector<std::size_t> members;  // indices into the packings
    FitOver f0;                        // f vs dz: intercept f_0, slope df/d(dz)
    FitOver power_law;                 // log p vs log dz: slope t, intercept log A
    EndFraction end_fraction;
};

struct AcrossAlpha
{
    FitOver f0_law;             // log f_0 vs log alpha: slope -x, intercept log B
    std::vector<double> alphas; // the alphas it used
};

// Minimum packings (or alphas) per fit: a line through three points is the first with an error.
inline constexpr int min_fit_points = 3;

std::vector<AlphaGroup> fit_by_alpha(std::vector<PackingStats> const& packings);
AcrossAlpha fit_across_alpha(std::vector<AlphaGroup> const& groups);

} // namespace scanalyze
