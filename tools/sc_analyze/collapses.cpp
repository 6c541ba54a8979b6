#include "collapses.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

namespace scanalyze
{
namespace
{

using scpack::analysis::CollapseOptions;
using scpack::analysis::CollapsePoint;

using Quantity = std::function<std::optional<double>(PackingStats const&)>;

// The modulus a quantity comes from (none: a property of the packing itself).
using Source = std::function<std::optional<UsedModulus> const*(PackingStats const&)>;

Collapse collapse(std::vector<PackingStats> const& ps, std::string name, std::string quantity, Quantity const& y,
                  CollapseOptions const& options, double paper_a, double paper_b, Source const& source = {})
{
    Collapse c;
    c.name = std::move(name), c.quantity = std::move(quantity);
    c.options = options;
    c.a_fixed = options.fixed_a.has_value();
    std::vector<CollapsePoint> pts;
    for (auto const& s : ps)
    {
        std::optional<double> const v = y(s);
        std::optional<UsedModulus> const* from = source ? source(s) : nullptr;
        if (from && *from && (*from)->unconverged_steps > 0)
            // a modulus over steps that are not minima carries the minimiser's error: not used
            c.excluded.push_back(s.path + ": " + c.quantity + " from " + (*from)->source + " with " +
                                 std::to_string((*from)->unconverged_steps) + " unconverged minimisation(s)");
        else if (!(s.dz > 0))
            c.excluded.push_back(s.path + ": dz = " + std::to_string(s.dz) + " is not > 0");
        else if (!v)
            c.excluded.push_back(s.path + ": no " + c.quantity);
        else if (!(*v > 0) || !std::isfinite(*v))
            c.excluded.push_back(s.path + ": " + c.quantity + " = " + std::to_string(*v) + " is not > 0");
        else
            pts.push_back({s.alpha, s.dz, *v}), c.paths.push_back(s.path);
    }
    c.fit = scpack::analysis::fit_collapse(pts, options);
    CollapseOptions at_paper = options;
    at_paper.fixed_a = paper_a, at_paper.fixed_b = paper_b, at_paper.bootstrap = 0;
    c.paper_a = paper_a, c.paper_b = paper_b;
    c.paper = scpack::analysis::fit_collapse(pts, at_paper);
    for (auto const& q : pts)
    {
        auto it = std::find_if(c.dz_ranges.begin(), c.dz_ranges.end(), [&](DzRange const& r) { return r.alpha == q.alpha; });
        if (it == c.dz_ranges.end())
            c.dz_ranges.push_back({q.alpha, q.x, q.x, 1});
        else
            it->dz_min = std::min(it->dz_min, q.x), it->dz_max = std::max(it->dz_max, q.x), ++it->packings;
    }
    std::sort(c.dz_ranges.begin(), c.dz_ranges.end(), [](DzRange const& a, DzRange const& b) { return a.alpha < b.alpha; });
    return c;
}

std::optional<double> side_bulk(PackingStats const& s) { return s.K_hat_s; }
std::optional<double> shear_modulus(PackingStats const& s)
{
    if (!s.mu_used || !std::isfinite(s.mu_used->value))
        return std::nullopt;
    return s.mu_used->value;
}

} // namespace

std::vector<Collapse> fit_collapses(std::vector<PackingStats> const& ps)
{
    CollapseOptions free_a;
    CollapseOptions no_a = free_a;
    no_a.fixed_a = 0.0;
    return {collapse(ps, "overlap", "mean_sq_overlap", [](PackingStats const& s) { return std::optional(s.mean_sq_overlap); }, free_a, 3, 3),
            collapse(ps, "K_hat_s", "K_hat_s", side_bulk, free_a, 3, 0.9, [](PackingStats const& s) { return &s.K_used; }),
            collapse(ps, "mu_alpha2", "mu", shear_modulus, no_a, 0, 2, [](PackingStats const& s) { return &s.mu_used; })};
}

} // namespace scanalyze
