#include "packing_stats.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "scpack/geometry/spherocylinder.hpp"
#include "scpack/observables/coordination.hpp"

namespace scanalyze
{
namespace
{

// Median of l_i / d_i: the aspect ratio when the config does not say it.
double median_aspect_ratio(PackingFile const& p)
{
    std::vector<double> r(p.n);
    for (std::size_t i = 0; i < p.n; ++i)
        r[i] = p.length[i] / p.diameter[i];
    std::sort(r.begin(), r.end());
    std::size_t const h = r.size() / 2;
    return r.size() % 2 ? r[h] : 0.5 * (r[h - 1] + r[h]);
}

// z, z_e, f, ... recounted from the file's contact list (not read from its observables/), by the
// library's counting rules
void count_contacts(PackingFile const& p, PackingStats& s)
{
    scpack::observables::CoordinationCounter counter(p.n);
    for (std::size_t k = 0; k < p.ci.size(); ++k)
        counter.add(std::size_t(p.ci[k]), p.end_i[k], std::size_t(p.cj[k]), p.end_j[k]);
    scpack::observables::Coordination const c = counter.result();
    s.n = c.n;
    s.n_c = c.contacts;
    s.n_r = c.rattlers;
    s.n_ec = c.both_end_rods;
    s.z = c.z;
    s.z_e = c.z_e;
    s.z_s = c.z_s;
    s.f = c.f;
    s.z_c = c.z_c;
    s.dz = c.dz;
}

// P_ab = (1/V) sum f^a R^b, and its side-contact part (end_i == end_j == 0).
void pressure(PackingFile const& p, PackingStats& s)
{
    double sum_d2 = 0;
    for (std::size_t k = 0; k < p.ci.size(); ++k)
    {
        bool const side = p.end_i[k] == 0 && p.end_j[k] == 0;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
            {
                double const v = p.force[3 * k + a] * p.com_sep[3 * k + b] / s.volume;
                s.P[a][b] += v;
                if (side)
                    s.P_side[a][b] += v;
            }
        sum_d2 += p.overlap[k] * p.overlap[k];
    }
    s.p = (s.P[0][0] + s.P[1][1] + s.P[2][2]) / 3.0;
    s.p_s = (s.P_side[0][0] + s.P_side[1][1] + s.P_side[2][2]) / 3.0;
    s.sigma = -s.P[0][1];
    s.sigma_s = -s.P_side[0][1];
    s.mean_sq_overlap = s.n_c > 0 ? sum_d2 / double(s.n_c) : 0.0;
}

std::optional<ModulusResult> refit(std::optional<ResponseSeries> const& series)
{
    if (!series)
        return std::nullopt;
    std::vector<scpack::analysis::StrainPoint> pts;
    for (std::size_t k = 0; k < series->strain.size(); ++k)
        pts.push_back({series->strain[k], series->stress[k], series->stress_side[k], series->branch[k], series->broken[k],
                       series->contacts[k]});
    ModulusResult m;
    try
    {
        m.fit = scpack::analysis::fit_modulus(pts);
    }
    catch (std::exception const& e) // e.g. every strain equal: no line through the points
    {
        m.fit.note = std::string("no fit: ") + e.what();
    }
    m.points = int(pts.size());
    m.unconverged_steps = series->unconverged_steps;
    m.stored_modulus = series->stored_modulus;
    m.stored_modulus_err = series->stored_modulus_err;
    return m;
}

// The rule of UsedModulus (packing_stats.hpp).
std::optional<UsedModulus> used(std::optional<ModulusResult> const& q, std::optional<HessianModuli> const& h, bool bulk)
{
    auto quasistatic = [&] {
        return UsedModulus{q->fit.modulus, q->fit.side, q->fit.modulus_err, "quasistatic", q->unconverged_steps};
    };
    if (q && q->unconverged_steps == 0)
        return quasistatic();
    if (h)
        return UsedModulus{bulk ? h->K : h->mu, bulk ? h->K_s : h->mu_s, NAN, "hessian", h->status != 0 ? 1 : 0};
    if (q)
        return quasistatic();
    return std::nullopt;
}

} // namespace

double rel_diff(double a, double b)
{
    double const scale = std::max(std::abs(a), std::abs(b));
    return scale > 0 ? std::abs(a - b) / scale : 0.0;
}

PackingStats compute_stats(PackingFile const& p)
{
    PackingStats s;
    s.path = p.path;
    s.status = p.status;
    if (p.config_alpha)
        s.alpha = *p.config_alpha, s.alpha_source = "config";
    else
        s.alpha = median_aspect_ratio(p), s.alpha_source = "median l/d";
    s.edge = p.edge;
    s.volume = p.edge * p.edge * p.edge;
    double solid = 0;
    for (std::size_t i = 0; i < p.n; ++i)
        solid += scpack::geometry::sc_volume(p.diameter[i], p.length[i]);
    s.phi = solid / s.volume;
    for (double l : p.length)
        s.l_mean += l;
    s.l_mean = p.n > 0 ? s.l_mean / double(p.n) : 0.0;
    count_contacts(p, s);
    pressure(p, s);
    s.bulk = refit(p.bulk);
    s.shear = refit(p.shear);
    s.hessian = p.hessian;
    s.K_used = used(s.bulk, p.hessian, true);
    s.mu_used = used(s.shear, p.hessian, false);
    if (p.spectrum)
        s.spectrum = spectrum_stats(*p.spectrum);
    // the side-contact moduli per side contact and per unit length (docs/analysis.md)
    auto reduced = [&](std::optional<UsedModulus> const& m) -> std::optional<double> {
        if (!m || !std::isfinite(m->side) || !(s.z_s > 0) || !(s.phi > 0))
            return std::nullopt;
        return m->side * s.l_mean / (s.phi * s.z_s);
    };
    s.K_hat_s = reduced(s.K_used);
    s.mu_hat_s = reduced(s.mu_used);
    s.file_z = p.file_z;
    s.file_p = p.file_p;
    if (s.file_z)
        s.z_rel_diff = rel_diff(s.z, *s.file_z);
    if (s.file_p)
        s.p_rel_diff = rel_diff(s.p, *s.file_p);
    return s;
}

} // namespace scanalyze
