#include "summary.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "response_io.hpp"

namespace scjam
{
namespace
{

// v with `prec` significant digits, never "-0".
std::string fmt(double v, int prec = 6)
{
    char b[64];
    std::snprintf(b, sizeof b, "%.*g", prec, v == 0 ? 0.0 : v); // never "-0"
    return b;
}

// Steps of a response that did not converge (their stresses carry the minimiser's error).
long long unconverged_steps(scpack::protocol::ResponseSeries const& s)
{
    long long n = 0;
    for (auto const& st : s.steps)
        n += st.status != scpack::minimize::Status::converged;
    return n;
}

} // namespace

long long unconverged_steps(Response const& r)
{
    long long n = 0;
    for (auto const& s : r.series)
        n += unconverged_steps(s);
    if (r.has_hessian || r.has_spectrum) // the minimisation the linear response is taken after
        n += !r.hessian.converged();
    return n;
}

namespace
{

nlohmann::json response_json(Response const& r)
{
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    nlohmann::json j = nlohmann::json::object();
    for (auto const& s : r.series)
    {
        auto const f = fit_series(s);
        bool const bulk = s.kind == scpack::box::Deformation::bulk;
        std::string const m = bulk ? "K" : "mu";
        long long const bad = unconverged_steps(s);
        j[scpack::box::to_string(s.kind)] = {{m, num(f.modulus)},         {m + "_err", num(f.modulus_err)},
                                             {m + "_s", num(f.side)},     {m + "_s_err", num(f.side_err)},
                                             {"r2", num(f.r2)},           {"n_fit", f.n_fit},
                                             {"rearranged", f.first_rearranged}, {"unconverged_steps", bad},
                                             {"fire_steps", s.fire_steps}, {"wall_seconds", s.wall_seconds}};
    }
    if (r.has_hessian)
    {
        auto const& h = r.hessian.moduli;
        auto const& st = r.hessian.start;
        j["hessian"] = {{"K", num(h.K)},
                        {"K_s", num(h.K_s)},
                        {"mu", num(h.mu)},
                        {"mu_s", num(h.mu_s)},
                        {"K_affine", num(h.K_affine)},
                        {"mu_affine", num(h.mu_affine)},
                        {"residual_bulk", num(h.residual_bulk)},
                        {"residual_shear", num(h.residual_shear)},
                        {"asymmetry", num(h.asymmetry)},
                        {"converged", r.hessian.converged()},
                        {"fire_status", scpack::minimize::to_string(st.status)},
                        {"fire_steps", st.fire_steps},
                        {"residual_force", num(st.residual_force)},
                        {"wall_seconds", h.seconds}};
    }
    if (r.has_spectrum)
    {
        auto const& sp = r.spectrum;
        j["spectrum"] = {{"dofs", sp.omega2.size()},
                         {"zero_modes", sp.zero_modes},
                         {"predicted_zero_modes", sp.predicted.modes()},
                         {"predicted_sliding", sp.predicted.sliding},
                         {"predicted_rattlers", sp.predicted.rattlers},
                         {"predicted_in_null_space", num(sp.predicted_in_null_space)},
                         {"negative_modes", sp.negative_modes},
                         {"softest_nonzero", num(sp.softest_nonzero)},
                         {"omega2_max", num(sp.omega2.empty() ? 0.0 : sp.omega2.back())},
                         {"converged", r.hessian.converged()},
                         {"wall_seconds", sp.seconds}};
    }
    return j;
}

void print_response(Response const& r)
{
    for (auto const& s : r.series)
    {
        auto const f = fit_series(s);
        bool const bulk = s.kind == scpack::box::Deformation::bulk;
        std::cout << "  " << scpack::box::to_string(s.kind) << ": " << (bulk ? "K " : "mu ") << fmt(f.modulus, 5)
                  << " +- " << fmt(f.modulus_err, 2) << ", " << (bulk ? "K_s " : "mu_s ") << fmt(f.side, 5) << " +- "
                  << fmt(f.side_err, 2) << " (" << f.note << "; R^2 " << fmt(f.r2, 8) << "; " << s.fire_steps
                  << " FIRE steps, " << fmt(s.wall_seconds, 3) << " s)\n";
    }
    if (r.has_hessian)
    {
        auto const& h = r.hessian.moduli;
        auto const& st = r.hessian.start;
        std::cout << "  hessian: K " << fmt(h.K, 6) << " (affine " << fmt(h.K_affine, 4) << "), K_s " << fmt(h.K_s, 5)
                  << ", mu " << fmt(h.mu, 6) << " (affine " << fmt(h.mu_affine, 4) << "), mu_s " << fmt(h.mu_s, 5) << " ("
                  << h.dofs << " dofs; residuals " << fmt(h.residual_bulk, 2) << ", " << fmt(h.residual_shear, 2)
                  << "; after " << st.fire_steps << " FIRE steps, " << scpack::minimize::to_string(st.status)
                  << ": residual " << fmt(st.residual_force, 2) << (r.hessian.converged() ? "" : ", NOT converged") << "; "
                  << fmt(h.seconds, 3) << " s)\n";
    }
    if (r.has_spectrum)
    {
        auto const& sp = r.spectrum;
        std::cout << "  spectrum: " << sp.omega2.size() << " modes, " << sp.zero_modes << " zero (predicted "
                  << sp.predicted.modes() << ": " << sp.predicted.translations << " + 5 x " << sp.predicted.rattlers << " rattlers + "
                  << sp.predicted.sliding << " sliding" << (sp.predicted.turning ? " + 2 x " : "")
                  << (sp.predicted.turning ? std::to_string(sp.predicted.turning) + " spheres" : "") << "), "
                  << sp.negative_modes << " negative; softest other omega^2 " << fmt(sp.softest_nonzero, 3)
                  << ", largest " << fmt(sp.omega2.empty() ? 0.0 : sp.omega2.back(), 3) << " ("
                  << fmt(sp.seconds, 3) << " s)\n";
        if (sp.zero_modes != sp.predicted.modes())
            std::cout << "  warning: the zero-mode count differs from the contact geometry's prediction\n";
    }
    if (long long const bad = unconverged_steps(r))
        std::cout << "  warning: " << bad << " protocol step(s) did not converge to protocol.residual_tol; their "
                  << "stresses carry the minimiser's error (docs/moduli.md: far above jamming a step can need "
                  << "more than protocol.max_steps_per_step, and the linear_theta rule can floor above the tolerance)\n";
}

} // namespace

void print_jam_summary(Outcome const& o, Settings const& s, Response const* response, bool json)
{
    auto const& r = o.result;
    auto const& ob = o.obs;
    if (json)
    {
        nlohmann::json j = {{"status", scpack::minimize::to_string(r.status)},
                            {"message", r.message},
                            {"output", s.output_path},
                            {"steps", r.steps},
                            {"N", ob.n},
                            {"N_c", ob.contacts},
                            {"N_r", ob.rattlers},
                            {"z", ob.z},
                            {"z_e", ob.z_e},
                            {"z_s", ob.z_s},
                            {"f", ob.f},
                            {"z_c", ob.z_c},
                            {"dz", ob.dz},
                            {"p", ob.p},
                            {"p_s", ob.p_s},
                            {"sigma", ob.sigma},
                            {"E_per_N", ob.energy_per_particle},
                            {"E_per_N_exact", o.obs_exact.energy_per_particle},
                            {"phi", ob.phi},
                            {"residual_force", r.residual_force},
                            {"residual_torque", r.residual_torque},
                            {"wall_seconds", o.wall_seconds_total},
                            {"steps_per_second", r.steps_per_second},
                            {"backend", o.backend_name},
                            {"threads", o.threads},
                            {"sessions", o.sessions}};
        if (response)
            j["response"] = response_json(*response);
        std::cout << j.dump() << "\n";
    }
    else
    {
        std::cout << "sc_jam: " << scpack::minimize::to_string(r.status) << " (" << r.message << ")\n"
                  << "  steps " << r.steps << ", " << fmt(o.wall_seconds_total, 3) << " s ("
                  << fmt(r.steps_per_second, 4) << " steps/s, " << o.backend_name << ", " << o.device << ")\n"
                  << "  N " << ob.n << ", phi " << fmt(ob.phi, 5) << ", N_c " << ob.contacts << ", N_r " << ob.rattlers
                  << "\n"
                  << "  z " << fmt(ob.z, 5) << " (z_e " << fmt(ob.z_e, 5) << ", z_s " << fmt(ob.z_s, 5) << "), f "
                  << fmt(ob.f, 4) << ", z_c " << fmt(ob.z_c, 5) << ", dz " << fmt(ob.dz, 4) << "\n"
                  << "  p " << fmt(ob.p, 5) << " (p_s " << fmt(ob.p_s, 5) << "), E/N " << fmt(ob.energy_per_particle, 5)
                  << " (exact geometry " << fmt(o.obs_exact.energy_per_particle, 5) << ")\n"
                  << "  written " << s.output_path << "\n";
        if (response)
            print_response(*response);
        else if (!s.protocol.run.empty())
            std::cout << "  protocols not run: the packing did not converge\n";
    }
}

void print_search_summary(Outcome const& o, std::vector<RungSummary> const& rungs, bool json)
{
    if (json)
    {
        nlohmann::json a = nlohmann::json::array();
        for (auto const& r : rungs)
        {
            scpack::protocol::Trial const t = r.search.trials.empty() ? scpack::protocol::Trial{} : r.search.trials.back();
            nlohmann::json trials = nlohmann::json::array();
            for (auto const& x : r.search.trials)
                trials.push_back({{"phi", x.phi}, {"p", x.p}, {"E", x.energy}, {"z", x.z}, {"steps", x.steps},
                                  {"verdict", scpack::protocol::to_string(x.verdict)}});
            a.push_back({{"target", r.search.target},  {"reached", r.search.reached},
                         {"message", r.search.message}, {"p", t.p},
                         {"phi", t.phi},                {"z", t.z},
                         {"dz", t.dz},                  {"E", t.energy},
                         {"trials", r.search.trials.size()}, {"steps", r.search.steps},
                         {"wall_seconds", r.search.wall_seconds}, {"output", r.output},
                         {"unconverged_protocol_steps", r.unconverged_protocol_steps},
                         {"trial_list", trials}});
        }
        std::cout << nlohmann::json{{"rungs", a},
                                    {"steps", o.result.steps},
                                    {"wall_seconds", o.wall_seconds_total},
                                    {"backend", o.backend_name},
                                    {"threads", o.threads}}
                         .dump()
                  << "\n";
        return;
    }
    std::cout << "sc_jam: pressure search, " << rungs.size() << " rung(s), " << o.result.steps << " steps, "
              << fmt(o.wall_seconds_total, 3) << " s (" << o.backend_name << ", " << o.device << ")\n"
              << "  rung  target      p           phi        z       dz       trials  steps     s        file\n";
    for (std::size_t k = 0; k < rungs.size(); ++k)
    {
        auto const& r = rungs[k];
        scpack::protocol::Trial const t = r.search.trials.empty() ? scpack::protocol::Trial{} : r.search.trials.back();
        char line[512];
        std::snprintf(line, sizeof line, "  %-4zu  %-10.4g  %-10.4g  %-9.6f  %-6.3f  %-7.4f  %-6zu  %-8lld  %-7.1f  %s\n", k,
                      r.search.target, t.p, t.phi, t.z, t.dz, r.search.trials.size(), r.search.steps,
                      r.search.wall_seconds, r.search.reached ? r.output.c_str() : "(not reached: nothing written)");
        std::cout << line;
        if (r.unconverged_protocol_steps)
            std::cout << "        warning: " << r.unconverged_protocol_steps << " protocol step(s) did not converge\n";
    }
}

void print_response_summary(Response const& r, std::string const& from, std::string const& output, bool json)
{
    if (json)
        std::cout << nlohmann::json{{"from", from}, {"output", output}, {"response", response_json(r)},
                                    {"backend", r.backend_name}, {"threads", r.threads},
                                    {"wall_seconds", r.wall_seconds}}
                         .dump()
                  << "\n";
    else
    {
        std::cout << "sc_jam: protocols on " << from << " (" << r.backend_name << ", " << r.device << ", "
                  << fmt(r.wall_seconds, 3) << " s)\n";
        print_response(r);
        std::cout << "  written " << output << "\n";
    }
}

} // namespace scjam
