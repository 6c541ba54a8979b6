#include "report.hpp"

#include <cmath>
#include <stdexcept>

#include "scpack/version.hpp"

namespace scanalyze
{
namespace
{

using nlohmann::json;

// JSON has no NaN or infinity: a number that is not finite is written as null.
json num(double v) { return std::isfinite(v) ? json(v == 0 ? 0.0 : v) : json(nullptr); } // -0 as 0
json num(std::optional<double> const& v) { return v ? num(*v) : json(nullptr); }

json tensor(double const (&t)[3][3])
{
    json j = json::array();
    for (auto const& row : t)
        j.push_back({num(row[0]), num(row[1]), num(row[2])});
    return j;
}

json modulus(std::optional<ModulusResult> const& m, std::string const& name)
{
    if (!m)
        return nullptr;
    auto const& f = m->fit;
    return {{name, num(f.modulus)},
            {name + "_err", num(f.modulus_err)},
            {name + "_s", num(f.side)},
            {name + "_s_err", num(f.side_err)},
            {"r2", num(f.r2)},
            {"r2_s", num(f.r2_side)},
            {"n_fit", f.n_fit},
            {"points", m->points},
            {"first_rearranged", f.first_rearranged},
            {"rearranged", f.rearranged},
            {"note", f.note},
            {"unconverged_steps", m->unconverged_steps},
            {"stored_" + name, num(m->stored_modulus)},
            {"stored_" + name + "_err", num(m->stored_modulus_err)}};
}

json used(std::optional<UsedModulus> const& m)
{
    if (!m)
        return nullptr;
    return {{"value", num(m->value)},
            {"err", num(m->err)},
            {"side", num(m->side)},
            {"source", m->source},
            {"unconverged", m->unconverged_steps}};
}

json hessian(std::optional<HessianModuli> const& h)
{
    if (!h)
        return nullptr;
    return {{"K", num(h->K)},
            {"K_s", num(h->K_s)},
            {"mu", num(h->mu)},
            {"mu_s", num(h->mu_s)},
            {"K_affine", num(h->K_affine)},
            {"mu_affine", num(h->mu_affine)},
            {"residual_bulk", num(h->residual_bulk)},
            {"residual_shear", num(h->residual_shear)},
            {"asymmetry", num(h->asymmetry)},
            {"status", h->status}};
}

json numbers(std::vector<double> const& v)
{
    json j = json::array();
    for (double x : v)
        j.push_back(num(x));
    return j;
}

json spectrum(std::optional<SpectrumStats> const& s)
{
    if (!s)
        return nullptr;
    return {{"modes", s->modes},
            {"zero_modes", s->zero_modes},
            {"predicted_zero_modes", s->predicted_zero_modes},
            {"zero_modes_match", s->zero_modes_match()},
            {"predicted", {{"sliding", s->predicted_sliding}, {"rattlers", s->predicted_rattlers},
                           {"turning", s->predicted_turning}}},
            {"predicted_in_null_space", num(s->predicted_in_null_space)},
            {"negative_modes", s->negative_modes},
            {"nonzero_modes", s->nonzero_modes},
            {"zero_threshold", num(s->zero_threshold)},
            {"softest_nonzero", num(s->softest_nonzero)},
            {"omega_min", num(s->omega_min)},
            {"omega_max", num(s->omega_max)},
            {"z", num(s->z)},
            {"dz", num(s->dz)},
            {"status", s->status},
            {"histogram", {{"first_bin", s->histogram.first_bin}, {"counts", s->histogram.counts}}}};
}

// null when no packing has a spectrum; else the grid, the groups and the packings left out.
json density_of_states(DensityOfStates const& d, std::vector<PackingStats> const& ps)
{
    if (d.paths.empty() && d.excluded.empty())
        return nullptr;
    std::vector<double> edges, centres;
    for (int k = d.first_bin; k <= d.first_bin + d.bins; ++k)
        edges.push_back(omega_edge(k));
    for (int k = d.first_bin; k < d.first_bin + d.bins; ++k)
        centres.push_back(std::sqrt(omega_edge(k) * omega_edge(k + 1)));
    json groups = json::array();
    for (auto const& g : d.groups)
    {
        json paths = json::array();
        for (std::size_t m : g.members)
            paths.push_back(ps[m].path);
        groups.push_back({{"alpha", num(g.alpha)},
                          {"dz_positive", g.dz_positive},
                          {"dz_min", g.dz_positive ? num(g.dz_lo) : json(nullptr)},
                          {"dz_max", num(g.dz_hi)},
                          {"dz_mean", num(g.dz_mean)},
                          {"n_packings", g.members.size()},
                          {"paths", paths},
                          {"modes", g.modes},
                          {"zero_modes", g.zero_modes},
                          {"negative_modes", g.negative_modes},
                          {"counts", g.counts},
                          {"D", numbers(g.D)},
                          {"D_err", numbers(g.D_err)},
                          {"weight_sliding", numbers(g.sliding)},
                          {"weight_transverse", numbers(g.transverse)},
                          {"weight_rotation", numbers(g.rotation)}});
    }
    return {{"omega_bins_per_decade", omega_bins_per_decade},
            {"first_bin", d.first_bin},
            {"bins", d.bins},
            {"omega_edges", edges},
            {"omega_centres", centres},
            {"dz_groups_per_decade", dz_groups_per_decade},
            {"groups", groups},
            {"paths", d.paths},
            {"excluded", d.excluded}};
}

json packing(PackingStats const& s)
{
    json j = {{"path", s.path},
              {"status", s.status},
              {"alpha", num(s.alpha)},
              {"alpha_source", s.alpha_source},
              {"N", s.n},
              {"N_c", s.n_c},
              {"N_r", s.n_r},
              {"z", num(s.z)},
              {"z_e", num(s.z_e)},
              {"z_s", num(s.z_s)},
              {"N_ec", s.n_ec},
              {"f", num(s.f)},
              {"z_c", num(s.z_c)},
              {"dz", num(s.dz)},
              {"P", tensor(s.P)},
              {"P_side", tensor(s.P_side)},
              {"p", num(s.p)},
              {"p_s", num(s.p_s)},
              {"sigma", num(s.sigma)},
              {"sigma_s", num(s.sigma_s)},
              {"mean_sq_overlap", num(s.mean_sq_overlap)},
              {"phi", num(s.phi)},
              {"volume", num(s.volume)},
              {"edge", num(s.edge)},
              {"l_mean", num(s.l_mean)},
              {"K_hat_s", num(s.K_hat_s)},
              {"mu_hat_s", num(s.mu_hat_s)},
              {"bulk", modulus(s.bulk, "K")},
              {"shear", modulus(s.shear, "mu")},
              {"hessian", hessian(s.hessian)},
              {"K_used", used(s.K_used)},
              {"mu_used", used(s.mu_used)},
              {"spectrum", spectrum(s.spectrum)}};
    if (s.file_z || s.file_p)
        j["cross_check"] = {{"z_file", num(s.file_z)},
                            {"p_file", num(s.file_p)},
                            {"z_rel_diff", s.file_z ? num(s.z_rel_diff) : json(nullptr)},
                            {"p_rel_diff", s.file_p ? num(s.p_rel_diff) : json(nullptr)},
                            {"tolerance", cross_check_tol},
                            {"ok", s.z_rel_diff <= cross_check_tol && s.p_rel_diff <= cross_check_tol}};
    else
        j["cross_check"] = nullptr;
    return j;
}

json f0_fit(FitOver const& f)
{
    if (!f.line)
        return {{"f0", nullptr}, {"reason", f.reason}, {"paths", f.paths}};
    auto const& l = *f.line;
    return {{"f0", num(l.intercept)}, {"f0_err", num(l.intercept_err)}, {"slope", num(l.slope)},
            {"slope_err", num(l.slope_err)}, {"r2", num(l.r2)}, {"n", l.points}, {"paths", f.paths}};
}

// log y = log A + e log x: the exponent (sign chosen by the caller), A = exp(intercept) and its
// first-order error A * intercept_err.
json power_law(FitOver const& f, std::string const& exponent, double sign)
{
    if (!f.line)
        return {{exponent, nullptr}, {"reason", f.reason}, {"paths", f.paths}};
    auto const& l = *f.line;
    double const a = std::exp(l.intercept);
    return {{exponent, num(sign * l.slope)}, {exponent + "_err", num(l.slope_err)}, {"prefactor", num(a)},
            {"prefactor_err", num(a * l.intercept_err)}, {"log_prefactor", num(l.intercept)},
            {"log_prefactor_err", num(l.intercept_err)}, {"r2", num(l.r2)}, {"n", l.points}, {"paths", f.paths}};
}

json group(AlphaGroup const& g, std::vector<PackingStats> const& ps)
{
    json paths = json::array();
    for (std::size_t k : g.members)
        paths.push_back(ps[k].path);
    auto const& e = g.end_fraction;
    return {{"alpha", num(g.alpha)},
            {"n_packings", g.members.size()},
            {"paths", paths},
            {"f0", f0_fit(g.f0)},
            {"pressure_power_law", power_law(g.power_law, "t", 1.0)},
            {"end_fraction", {{"mean", num(e.mean)}, {"err", num(e.err)}, {"n", e.paths.size()},
                              {"baseline", num(e.baseline)}, {"paths", e.paths}}}};
}

json collapse(Collapse const& c)
{
    auto const& f = c.fit;
    auto const& o = c.options;
    json j = {{"quantity", c.quantity},
              {"x", "dz"},
              {"ok", f.ok},
              {"a", f.ok ? num(f.a) : json(nullptr)},
              {"a_err", num(f.a_err)},
              {"a_fixed", c.a_fixed},
              {"b", f.ok ? num(f.b) : json(nullptr)},
              {"b_err", num(f.b_err)},
              {"measure", f.ok ? num(f.measure) : json(nullptr)},
              {"terms", f.terms},
              {"overlapping_points", f.overlapping_points},
              {"points", f.points},
              {"groups", f.groups},
              {"a_at_edge", f.a_at_edge},
              {"bootstrap", {{"resamples", f.bootstrap_total}, {"defined", f.bootstrap_ok}, {"seed", o.seed}}},
              {"search", {{"a_min", o.a_min}, {"a_max", o.a_max}, {"a_step", o.a_step},
                          {"min_overlap_fraction", o.min_overlap_fraction}}},
              {"paths", c.paths},
              {"excluded", c.excluded}};
    if (!f.ok)
        j["reason"] = f.reason;
    auto const& q = c.paper;
    j["at_paper_exponents"] = {{"a", c.paper_a},
                               {"b", c.paper_b},
                               {"ok", q.ok},
                               {"measure", q.ok ? num(q.measure) : json(nullptr)},
                               {"rms_log_residual", q.ok ? num(std::sqrt(q.measure)) : json(nullptr)},
                               {"terms", q.terms},
                               {"overlapping_points", q.overlapping_points}};
    if (!q.ok)
        j["at_paper_exponents"]["reason"] = q.reason;
    j["rms_log_residual"] = f.ok ? num(std::sqrt(f.measure)) : json(nullptr);
    json ranges = json::array();
    for (auto const& r : c.dz_ranges)
        ranges.push_back({{"alpha", r.alpha}, {"dz_min", r.dz_min}, {"dz_max", r.dz_max}, {"packings", r.packings}});
    j["dz_range"] = ranges;
    j["search"]["min_group_overlap"] = o.min_group_overlap;
    return j;
}

} // namespace

json to_json(Analysis const& a)
{
    json skipped = json::array();
    for (auto const& s : a.skipped)
        skipped.push_back({{"path", s.path}, {"reason", s.reason}});
    json packings = json::array(), groups = json::array();
    for (auto const& p : a.packings)
        packings.push_back(packing(p));
    for (auto const& g : a.groups)
        groups.push_back(group(g, a.packings));
    json across = power_law(a.across.f0_law, "x", -1.0);
    across["alphas"] = a.across.alphas;
    json collapses = json::object();
    for (auto const& c : a.collapses)
        collapses[c.name] = collapse(c);
    return {{"format", "scpack-analysis"},
            {"format_version", 1},
            {"scpack_version", scpack::version},
            {"command_line", a.command_line},
            {"options", {{"include_unconverged", a.include_unconverged}}},
            {"inputs", a.inputs},
            {"files", {{"found", a.files_found}, {"used", a.packings.size()}, {"skipped", skipped}}},
            {"warnings", a.warnings},
            {"packings", packings},
            {"by_alpha", groups},
            {"across_alpha", {{"f0_power_law", across}, {"collapses", collapses}}},
            {"density_of_states", density_of_states(a.dos, a.packings)}};
}

} // namespace scanalyze
