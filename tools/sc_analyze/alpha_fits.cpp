#include "alpha_fits.hpp"

#include <cmath>
#include <map>

namespace scanalyze
{
namespace
{

using scpack::analysis::fit_line;

FitOver line_or_reason(std::vector<double> const& x, std::vector<double> const& y, std::vector<std::string> paths,
                       std::string const& what)
{
    FitOver out;
    out.paths = std::move(paths);
    if (int(x.size()) < min_fit_points)
    {
        out.reason = what + ": " + std::to_string(x.size()) + " usable, need at least " + std::to_string(min_fit_points);
        return out;
    }
    try
    {
        out.line = fit_line(x, y);
    }
    catch (std::exception const& e) // every x equal
    {
        out.reason = std::string("no line: ") + e.what();
    }
    return out;
}

FitOver fit_f0(std::vector<PackingStats> const& ps, std::vector<std::size_t> const& members)
{
    std::vector<double> x, y;
    std::vector<std::string> paths;
    for (std::size_t k : members)
        x.push_back(ps[k].dz), y.push_back(ps[k].f), paths.push_back(ps[k].path);
    return line_or_reason(x, y, paths, "packings");
}

FitOver fit_power_law(std::vector<PackingStats> const& ps, std::vector<std::size_t> const& members)
{
    std::vector<double> x, y;
    std::vector<std::string> paths;
    for (std::size_t k : members)
        if (ps[k].dz > 0 && ps[k].p > 0) // the logarithms need both positive
            x.push_back(std::log(ps[k].dz)), y.push_back(std::log(ps[k].p)), paths.push_back(ps[k].path);
    return line_or_reason(x, y, paths, "packings with dz > 0 and p > 0");
}

EndFraction end_fraction(std::vector<PackingStats> const& ps, std::vector<std::size_t> const& members, double alpha)
{
    EndFraction e;
    e.baseline = 1.0 / (1.0 + alpha);
    std::vector<double> v;
    for (std::size_t k : members)
        if (ps[k].z > 0)
            v.push_back(ps[k].z_e / ps[k].z), e.paths.push_back(ps[k].path);
    if (v.empty())
        return e;
    double mean = 0;
    for (double a : v)
        mean += a;
    mean /= double(v.size());
    e.mean = mean;
    if (v.size() >= 2) // standard error of the mean from the sample standard deviation
    {
        double ss = 0;
        for (double a : v)
            ss += (a - mean) * (a - mean);
        e.err = std::sqrt(ss / double(v.size() - 1) / double(v.size()));
    }
    return e;
}

} // namespace

std::vector<AlphaGroup> fit_by_alpha(std::vector<PackingStats> const& ps)
{
    std::map<long long, std::vector<std::size_t>> by_key; // alpha in units of 1e-6, ascending
    for (std::size_t k = 0; k < ps.size(); ++k)
        by_key[std::llround(ps[k].alpha * 1e6)].push_back(k);
    std::vector<AlphaGroup> out;
    for (auto const& [key, members] : by_key)
    {
        AlphaGroup g;
        g.alpha = double(key) * 1e-6;
        g.members = members;
        g.f0 = fit_f0(ps, members);
        g.power_law = fit_power_law(ps, members);
        g.end_fraction = end_fraction(ps, members, g.alpha);
        out.push_back(std::move(g));
    }
    return out;
}

AcrossAlpha fit_across_alpha(std::vector<AlphaGroup> const& groups)
{
    AcrossAlpha a;
    std::vector<double> x, y;
    std::vector<std::string> paths;
    for (auto const& g : groups)
        if (g.f0.line && g.f0.line->intercept > 0 && g.alpha > 0)
        {
            x.push_back(std::log(g.alpha)), y.push_back(std::log(g.f0.line->intercept));
            a.alphas.push_back(g.alpha);
            paths.insert(paths.end(), g.f0.paths.begin(), g.f0.paths.end());
        }
    a.f0_law = line_or_reason(x, y, paths, "alphas with alpha > 0 and a fitted f_0 > 0");
    return a;
}

} // namespace scanalyze
