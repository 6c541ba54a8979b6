#pragma once
// A modulus from a quasistatic stress-strain series (docs/moduli.md): the slope of a
// least-squares line through the elastic branch, with its standard error and R^2.
//
// The elastic branch of a strain direction is step 0 and the steps after it up to, not
// including, the first step where the contact network rearranged: the stress moved against
// the strain (a stress drop), or more than kBrokenFraction of the contacts broke. A few
// contacts of vanishing overlap open in any step of a large packing without a trace in the
// stress (measured: N 3072, alpha 10, 2-5 of 16,545 per step of 1e-5, the stress increments
// constant to 1e-3), so a single broken contact does not end the branch there. The fit says where that happened, and
// uses both strain directions when the series has both (a central estimate).

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "scpack/analysis/linear_fit.hpp"
#include "scpack/analysis/strain_point.hpp"

namespace scpack::analysis
{

struct ModulusFit
{
    double modulus = std::numeric_limits<double>::quiet_NaN(); // K or mu
    double modulus_err = std::numeric_limits<double>::quiet_NaN();
    double side = std::numeric_limits<double>::quiet_NaN();    // K_s or mu_s
    double side_err = std::numeric_limits<double>::quiet_NaN();
    double r2 = std::numeric_limits<double>::quiet_NaN(), r2_side = std::numeric_limits<double>::quiet_NaN();
    int n_fit = 0;              // points in the fit
    int first_rearranged = -1;  // index of the first rearranged step (any branch); -1: none
    std::vector<int> rearranged; // indices of every step flagged as rearranged
    std::string note;           // which points were used, in words
};

inline constexpr double kBrokenFraction = 1e-3;

// Whether a step rearranged: the stress moved against the strain, or more than
// kBrokenFraction of the contacts broke (any broken contact when the count is unknown).
inline bool rearranged_step(StrainPoint const& prev, StrainPoint const& now)
{
    double const allowed = kBrokenFraction * double(prev.contacts);
    return double(now.broken) > allowed || double(now.branch) * (now.stress - prev.stress) < 0;
}

// points: step 0 (branch 0) first, then each branch's steps in strain order.
inline ModulusFit fit_modulus(std::vector<StrainPoint> const& points)
{
    ModulusFit out;
    std::vector<double> x, y, ys;
    int elastic_steps[2] = {0, 0}; // per branch (+, -)
    bool ended[2] = {false, false};
    StrainPoint const* last[2] = {nullptr, nullptr};
    for (std::size_t k = 0; k < points.size(); ++k)
    {
        StrainPoint const& pt = points[k];
        if (pt.branch == 0)
        {
            x.push_back(pt.strain), y.push_back(pt.stress), ys.push_back(pt.stress_side);
            last[0] = last[1] = &pt;
            continue;
        }
        int const b = pt.branch > 0 ? 0 : 1;
        bool const flagged = last[b] != nullptr && rearranged_step(*last[b], pt);
        if (flagged)
        {
            out.rearranged.push_back(int(k));
            if (out.first_rearranged < 0)
                out.first_rearranged = int(k);
            ended[b] = true;
        }
        last[b] = &pt;
        if (ended[b])
            continue;
        x.push_back(pt.strain), y.push_back(pt.stress), ys.push_back(pt.stress_side);
        ++elastic_steps[b];
    }
    out.n_fit = int(x.size());
    out.note = std::to_string(out.n_fit) + " points: the start and " + std::to_string(elastic_steps[0]) +
               " step(s) of +dgamma" + (elastic_steps[1] > 0 ? " and " + std::to_string(elastic_steps[1]) + " of -dgamma" : "");
    if (out.first_rearranged >= 0)
        out.note += "; elastic branch ends before step " + std::to_string(out.first_rearranged) +
                    " (the stress dropped or over 0.1 % of the contacts broke)";
    if (x.size() < 2)
    {
        out.note += "; too few elastic points for a fit";
        return out;
    }
    LineFit const f = fit_line(x, y), fs = fit_line(x, ys);
    out.modulus = f.slope, out.modulus_err = f.slope_err, out.r2 = f.r2;
    out.side = fs.slope, out.side_err = fs.slope_err, out.r2_side = fs.r2;
    return out;
}

} // namespace scpack::analysis
