#include "summary.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace scanalyze
{
namespace
{

std::string fmt(char const* f, double v)
{
    if (!std::isfinite(v))
        return "-";
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

std::string pm(double v, double e) { return fmt("%.5g", v) + " +- " + fmt("%.2g", e); }

// The spectra's zero-mode counts per packing, then the density-of-states groups; nothing when
// no packing has a spectrum.
void print_spectra(std::ostream& out, Analysis const& a)
{
    long long with = 0, match = 0, unstable = 0;
    for (auto const& s : a.packings)
        if (s.spectrum)
            ++with, match += s.spectrum->zero_modes_match(), unstable += s.spectrum->negative_modes > 0;
    if (with == 0)
        return;
    out << "spectra: " << with << " packing(s); zero modes = predicted in " << match << ", negative modes in "
        << unstable << "\n";
    char line[512];
    std::snprintf(line, sizeof line, "  %-10s %9s %6s %9s %6s %9s %11s  %s\n", "alpha", "dz", "zero", "predicted",
                  "match", "negative", "omega_min", "file");
    out << line;
    for (auto const& p : a.packings)
        if (auto const& s = p.spectrum)
        {
            std::snprintf(line, sizeof line, "  %-10.6g %9.4f %6lld %9lld %6s %9lld %11s  %s\n", p.alpha, p.dz,
                          s->zero_modes, s->predicted_zero_modes, s->zero_modes_match() ? "yes" : "NO",
                          s->negative_modes, fmt("%.4g", s->omega_min).c_str(), p.path.c_str());
            out << line;
        }
    auto const& d = a.dos;
    if (d.groups.empty())
        out << "D(omega): none (no usable spectrum)\n";
    else
        out << "D(omega): " << omega_bins_per_decade << " bins per decade, omega " << fmt("%.3g", omega_edge(d.first_bin))
            << "-" << fmt("%.3g", omega_edge(d.first_bin + d.bins)) << ", " << d.groups.size() << " group(s):\n";
    for (auto const& g : d.groups)
        out << "  alpha " << fmt("%.6g", g.alpha) << ", dz "
            << (g.dz_positive ? fmt("%.3g", g.dz_lo) + "-" + fmt("%.3g", g.dz_hi) : std::string("<= 0")) << ": "
            << g.members.size() << " packing(s), " << g.modes << " modes, " << g.negative_modes << " negative\n";
    for (auto const& e : d.excluded)
        out << "  left out: " << e << "\n";
}

} // namespace

void print_summary(std::ostream& out, Analysis const& a, std::string const& output_path)
{
    out << a.packings.size() << " packing(s) used of " << a.files_found << " file(s) found, " << a.skipped.size()
        << " skipped\n";
    char line[512];
    std::snprintf(line, sizeof line, "%-10s %6s %8s %8s %7s %9s %11s %11s %11s  %s\n", "alpha", "N", "z", "z_e", "f",
                  "dz", "p", "K", "mu", "file");
    out << line;
    for (auto const& s : a.packings)
    {
        double const K = s.K_used ? s.K_used->value : NAN, mu = s.mu_used ? s.mu_used->value : NAN;
        std::snprintf(line, sizeof line, "%-10.6g %6lld %8.4f %8.4f %7.4f %9.4f %11.4e %11s %11s  %s\n", s.alpha, s.n,
                      s.z, s.z_e, s.f, s.dz, s.p, fmt("%.4e", K).c_str(), fmt("%.4e", mu).c_str(), s.path.c_str());
        out << line;
    }
    for (auto const& g : a.groups)
    {
        out << "alpha " << fmt("%.6g", g.alpha) << " (" << g.members.size() << " packing(s)):\n";
        if (g.f0.line)
            out << "  f_0 = " << pm(g.f0.line->intercept, g.f0.line->intercept_err) << "  (f vs dz over "
                << g.f0.line->points << ")\n";
        else
            out << "  f_0: none (" << g.f0.reason << ")\n";
        if (g.power_law.line)
            out << "  p ~ dz^t: t = " << pm(g.power_law.line->slope, g.power_law.line->slope_err) << ", prefactor "
                << fmt("%.4g", std::exp(g.power_law.line->intercept)) << "  (over " << g.power_law.line->points << ")\n";
        else
            out << "  p ~ dz^t: none (" << g.power_law.reason << ")\n";
        auto const& e = g.end_fraction;
        out << "  z_e/z = " << (e.mean ? pm(*e.mean, e.err.value_or(NAN)) : std::string("-"))
            << "  (random baseline 1/(1+alpha) = " << fmt("%.4f", e.baseline) << ")\n";
    }
    if (a.across.f0_law.line)
        out << "f_0 ~ alpha^-x: x = " << pm(-a.across.f0_law.line->slope, a.across.f0_law.line->slope_err) << " over "
            << a.across.alphas.size() << " alphas\n";
    else
        out << "f_0 ~ alpha^-x: none (" << a.across.f0_law.reason << ")\n";
    for (auto const& c : a.collapses)
    {
        auto const& f = c.fit;
        out << "collapse " << c.name << " (alpha^b " << c.quantity << " vs dz alpha^a): ";
        if (!f.ok)
            out << "none (" << f.reason << ")\n";
        else
            out << "a = " << (c.a_fixed ? fmt("%.4g", f.a) + " (fixed)" : pm(f.a, f.a_err.value_or(NAN))) << ", b = "
                << pm(f.b, f.b_err.value_or(NAN)) << "  (" << f.points << " packings, " << f.groups
                << " alphas, rms log residual " << fmt("%.3g", std::sqrt(f.measure)) << " over " << f.overlapping_points
                << " overlapping points" << (f.a_at_edge ? ", a AT THE EDGE of the search range" : "") << ")\n";
        if (c.dz_ranges.empty())
            continue;
        auto const& q = c.paper;
        out << "  at the paper's a = " << fmt("%.3g", c.paper_a) << ", b = " << fmt("%.3g", c.paper_b) << ": ";
        if (q.ok)
            out << "rms log residual " << fmt("%.3g", std::sqrt(q.measure)) << " over " << q.overlapping_points
                << " overlapping points\n";
        else
            out << "none (" << q.reason << ")\n";
        out << "  dz range per alpha:";
        for (auto const& r : c.dz_ranges)
            out << " " << fmt("%.4g", r.alpha) << ": " << fmt("%.3g", r.dz_min) << "-" << fmt("%.3g", r.dz_max) << " ("
                << r.packings << ")";
        out << "\n";
    }
    print_spectra(out, a);
    out << "written: " << output_path << "\n";
}

} // namespace scanalyze
