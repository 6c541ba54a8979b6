#pragma once
// The paper's scaling collapses across aspect ratios (docs/analysis.md, "Scaling collapses"),
// each found by scpack::analysis::fit_collapse from the packings' recomputed numbers:
//   overlap:   alpha^b <delta^2>  vs  dz alpha^a
//   K_hat_s:   alpha^b_K K_hat_s  vs  dz alpha^a     (K_hat_s = K_s l / (phi z_s))
//   mu_alpha2: alpha^b mu         vs  dz             (a fixed at 0; the paper's b is 2)
// The paper's exponents: overlap a = b = 3; K_hat_s a = 3, b_K = 0.9; mu_alpha2 a = 0, b = 2.
// Only packings with dz > 0 and a positive quantity enter (logarithms); the rest are listed.

#include <string>
#include <vector>

#include "packing_stats.hpp"
#include "scpack/analysis/scaling_collapse.hpp"

namespace scanalyze
{

// The dz range an alpha group covers (packings with dz > 0 and the quantity).
struct DzRange
{
    double alpha = 0, dz_min = 0, dz_max = 0;
    int packings = 0;
};

struct Collapse
{
    std::string name, quantity; // e.g. "overlap", "mean_sq_overlap"
    bool a_fixed = false;
    scpack::analysis::CollapseOptions options;
    scpack::analysis::CollapseFit fit;
    // The same data at the paper's exponents (nothing fitted): its measure and overlap, to set
    // beside the fitted one.
    double paper_a = 0, paper_b = 0;
    scpack::analysis::CollapseFit paper;
    std::vector<DzRange> dz_ranges; // per alpha, ascending
    std::vector<std::string> paths;    // the packings it used
    std::vector<std::string> excluded; // "PATH: why" for the packings it could not use
};

std::vector<Collapse> fit_collapses(std::vector<PackingStats> const& packings);

} // namespace scanalyze
