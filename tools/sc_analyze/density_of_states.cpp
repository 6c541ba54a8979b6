#include "density_of_states.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "spectrum_stats.hpp"

namespace scanalyze
{
namespace
{

// The j with dz_group_edge(j) <= dz < dz_group_edge(j + 1), for dz > 0.
int dz_group(double dz) { return log_bin(dz, dz_groups_per_decade); }

// Why a packing's spectrum is not averaged ("" when it is).
std::string unusable(SpectrumStats const& s)
{
    if (s.status != 0)
        return "its spectrum follows a minimisation that did not converge (status " + std::to_string(s.status) + ")";
    if (s.nonzero_modes == 0)
        return "no stable non-zero mode";
    return "";
}

// The group's averages over its members, on the grid [first, first + bins).
void average(DosGroup& g, std::vector<PackingStats> const& ps, int first, int bins)
{
    std::size_t const nb = std::size_t(bins);
    g.counts.assign(nb, 0);
    std::vector<double> sum(nb, 0.0), sum_sq(nb, 0.0), sl(nb, 0.0), tr(nb, 0.0), ro(nb, 0.0);
    for (std::size_t m : g.members)
    {
        SpectrumStats const& s = *ps[m].spectrum;
        ModeHistogram const& h = s.histogram;
        g.dz_mean += ps[m].dz / double(g.members.size());
        g.modes += s.nonzero_modes, g.zero_modes += s.zero_modes, g.negative_modes += s.negative_modes;
        std::vector<double> d(nb, 0.0); // this packing's D, 0 outside its own bins
        for (std::size_t k = 0; k < h.counts.size(); ++k)
        {
            int const bin = h.first_bin + int(k);
            std::size_t const b = std::size_t(bin - first);
            double const width = omega_edge(bin + 1) - omega_edge(bin);
            d[b] = double(h.counts[k]) / (double(s.nonzero_modes) * width);
            g.counts[b] += h.counts[k];
            sl[b] += h.sliding[k], tr[b] += h.transverse[k], ro[b] += h.rotation[k];
        }
        for (std::size_t b = 0; b < nb; ++b)
            sum[b] += d[b], sum_sq[b] += d[b] * d[b];
    }
    double const n = double(g.members.size());
    g.D.resize(nb), g.D_err.resize(nb), g.sliding.resize(nb), g.transverse.resize(nb), g.rotation.resize(nb);
    for (std::size_t b = 0; b < nb; ++b)
    {
        g.D[b] = sum[b] / n;
        // sample standard deviation over the packings, / sqrt(n); clamped at 0 against round-off
        g.D_err[b] = n > 1 ? std::sqrt(std::max(0.0, (sum_sq[b] - n * g.D[b] * g.D[b]) / (n - 1)) / n) : NAN;
        double const c = double(g.counts[b]);
        g.sliding[b] = c > 0 ? sl[b] / c : NAN;
        g.transverse[b] = c > 0 ? tr[b] / c : NAN;
        g.rotation[b] = c > 0 ? ro[b] / c : NAN;
    }
}

} // namespace

double dz_group_edge(int j) { return log_edge(j, dz_groups_per_decade); }

DensityOfStates density_of_states(std::vector<PackingStats> const& ps)
{
    DensityOfStates out;
    // (alpha in units of 1e-6 as in by_alpha, dz_positive, j) -> members, in the order written
    std::map<std::tuple<long long, bool, int>, std::vector<std::size_t>> members;
    int first = 0, end = 0;
    for (std::size_t m = 0; m < ps.size(); ++m)
    {
        if (!ps[m].spectrum)
            continue;
        SpectrumStats const& s = *ps[m].spectrum;
        if (std::string const why = unusable(s); !why.empty())
        {
            out.excluded.push_back(ps[m].path + ": " + why);
            continue;
        }
        bool const positive = ps[m].dz > 0;
        members[{std::llround(ps[m].alpha * 1e6), positive, positive ? dz_group(ps[m].dz) : 0}].push_back(m);
        out.paths.push_back(ps[m].path);
        first = out.paths.size() == 1 ? s.histogram.first_bin : std::min(first, s.histogram.first_bin);
        end = out.paths.size() == 1 ? s.histogram.end_bin() : std::max(end, s.histogram.end_bin());
    }
    out.first_bin = first;
    out.bins = end - first;
    for (auto const& [key, list] : members)
    {
        DosGroup g;
        g.alpha = double(std::get<0>(key)) * 1e-6;
        g.dz_positive = std::get<1>(key);
        g.dz_group = std::get<2>(key);
        g.dz_lo = g.dz_positive ? dz_group_edge(g.dz_group) : -INFINITY;
        g.dz_hi = g.dz_positive ? dz_group_edge(g.dz_group + 1) : 0.0;
        g.members = list;
        average(g, ps, first, out.bins);
        out.groups.push_back(std::move(g));
    }
    return out;
}

} // namespace scanalyze
