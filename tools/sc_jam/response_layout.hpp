#pragma once
// The /response part of file_layout.hpp's description of sc_jam's files: a group per
// quasistatic protocol (its series and fits), response/hessian (the linear response) and
// response/spectrum (the vibrational modes), with
// the same sink interface (file_layout.hpp's header comment).

#include <string>

#include "layout_values.hpp"
#include "response_io.hpp" // fit_series

namespace scjam::layout
{

// One protocol's series and its fits: response/bulk or response/shear.
template <class Sink> void series(Sink& f, scpack::protocol::ResponseSeries const& s, ProtocolSettings const& p)
{
    using St = scpack::protocol::ResponseStep;
    bool const bulk = s.kind == scpack::box::Deformation::bulk;
    f.group(scpack::box::to_string(s.kind), [&](auto& g) {
        g.attr("dgamma", double(s.dgamma));
        g.attr("steps", int(p.steps));
        g.attr("both_signs", p.both_signs ? 1 : 0);
        g.attr("residual_tol", double(p.residual_tol));
        g.attr("strain_definition", std::string(bulk ? "gamma = k dgamma after k steps of dV/V = -dgamma"
                                                     : "gamma = k dgamma after k steps of x += dgamma y"));
        g.array("strain", per_step<double>(s, [](St const& t) { return t.strain; }), unit::none);
        g.array("p", per_step<double>(s, [](St const& t) { return t.p; }), unit::pressure);
        g.array("p_s", per_step<double>(s, [](St const& t) { return t.p_s; }), unit::pressure);
        g.array("sigma", per_step<double>(s, [](St const& t) { return t.sigma; }), unit::pressure);
        g.array("sigma_s", per_step<double>(s, [](St const& t) { return t.sigma_s; }), unit::pressure);
        g.array("P", tensor_per_step(s, false), unit::pressure);
        g.array("P_side", tensor_per_step(s, true), unit::pressure);
        g.array("z", per_step<double>(s, [](St const& t) { return t.z; }), unit::none);
        g.array("z_e", per_step<double>(s, [](St const& t) { return t.z_e; }), unit::none);
        g.array("z_s", per_step<double>(s, [](St const& t) { return t.z_s; }), unit::none);
        g.array("f", per_step<double>(s, [](St const& t) { return t.f; }), unit::none);
        g.array("dz", per_step<double>(s, [](St const& t) { return t.dz; }), unit::none);
        g.array("E", per_step<double>(s, [](St const& t) { return t.energy; }), unit::energy);
        g.array("volume", per_step<double>(s, [](St const& t) { return t.volume; }), unit::volume);
        g.array("edge", per_step<double>(s, [](St const& t) { return t.edge; }), unit::length);
        g.array("box_strain", per_step<double>(s, [](St const& t) { return t.box_strain; }), unit::none);
        g.array("N_c", per_step<long long>(s, [](St const& t) { return t.contacts; }), unit::none);
        g.array("made", per_step<long long>(s, [](St const& t) { return t.made; }), unit::none);
        g.array("broken", per_step<long long>(s, [](St const& t) { return t.broken; }), unit::none);
        g.array("steps", per_step<long long>(s, [](St const& t) { return t.fire_steps; }), unit::none);
        g.array("residual_force", per_step<double>(s, [](St const& t) { return t.residual_force; }), unit::none);
        g.array("residual_torque", per_step<double>(s, [](St const& t) { return t.residual_torque; }), unit::none);
        g.array("status", per_step<int>(s, [](St const& t) { return int(t.status); }), unit::none);
        g.attr("status_codes", std::string("0 converged, 1 unjammed, 2 not_converged, 3 stalled, 4 diverged"));
        g.array("branch", column(std::vector<int>(s.branch.begin(), s.branch.end())), unit::none);
        g.scalar("fire_steps", (long long)s.fire_steps, unit::none);
        g.scalar("wall_seconds", double(s.wall_seconds), unit::wall_time);

        auto const fit = fit_series(s);
        std::string const m = bulk ? "K" : "mu";
        g.scalar((m).c_str(), double(fit.modulus), unit::pressure);
        g.scalar((m + "_err").c_str(), double(fit.modulus_err), unit::pressure);
        g.scalar((m + "_s").c_str(), double(fit.side), unit::pressure);
        g.scalar((m + "_s_err").c_str(), double(fit.side_err), unit::pressure);
        g.scalar("r2", double(fit.r2), unit::none);
        g.scalar("r2_s", double(fit.r2_side), unit::none);
        g.scalar("n_fit", int(fit.n_fit), unit::none);
        g.scalar("rearranged", int(fit.first_rearranged), unit::none);
        g.attr("fit", fit.note);
    });
}

// response/hessian: the moduli of the linear response at zero strain (docs/linear_response.md)
// and the minimisation and solves they rest on.
template <class Sink> void hessian(Sink& f, HessianRecord const& h, ProtocolSettings const& p)
{
    f.group("hessian", [&](auto& g) {
        g.attr("method", std::string("stiffness matrix by forward-mode differentiation of the pair rule; relaxation by "
                                     "sparse LU of H + shift I with iterative refinement"));
        g.attr("strain_definition", std::string("bulk: dV/V = -gamma; shear: x += gamma y (as the quasistatic protocols)"));
        g.attr("residual_tol", double(p.residual_tol));
        g.scalar("K", h.moduli.K, unit::pressure);
        g.scalar("K_s", h.moduli.K_s, unit::pressure);
        g.scalar("mu", h.moduli.mu, unit::pressure);
        g.scalar("mu_s", h.moduli.mu_s, unit::pressure);
        g.scalar("K_affine", h.moduli.K_affine, unit::pressure);
        g.scalar("K_s_affine", h.moduli.K_s_affine, unit::pressure);
        g.scalar("mu_affine", h.moduli.mu_affine, unit::pressure);
        g.scalar("mu_s_affine", h.moduli.mu_s_affine, unit::pressure);
        g.scalar("p", h.moduli.p, unit::pressure);
        g.scalar("p_s", h.moduli.p_s, unit::pressure);
        g.scalar("sigma", h.moduli.sigma, unit::pressure);
        g.scalar("sigma_s", h.moduli.sigma_s, unit::pressure);
        g.scalar("residual_bulk", h.moduli.residual_bulk, unit::none);
        g.scalar("residual_shear", h.moduli.residual_shear, unit::none);
        g.scalar("asymmetry", h.moduli.asymmetry, unit::none);
        g.scalar("shift", h.moduli.shift, unit::none);
        g.scalar("dofs", h.moduli.dofs, unit::none);
        g.scalar("nonzeros", h.moduli.nonzeros, unit::none);
        g.scalar("N_c", h.moduli.contacts, unit::none);
        g.scalar("status", int(h.start.status), unit::none);
        g.attr("status_codes", std::string("0 converged, 1 unjammed, 2 not_converged, 3 stalled, 4 diverged"));
        g.scalar("fire_steps", h.start.fire_steps, unit::none);
        g.scalar("residual_force", h.start.residual_force, unit::none);
        g.scalar("residual_torque", h.start.residual_torque, unit::none);
        g.scalar("z", h.start.z, unit::none);
        g.scalar("dz", h.start.dz, unit::none);
        g.scalar("wall_seconds", h.moduli.seconds, unit::wall_time);
    });
}

// response/spectrum: the vibrational modes of the dynamical matrix at the same configuration
// as response/hessian (docs/linear_response.md, "Spectrum"), with the zero-mode count and
// what the contact geometry predicts for it.
template <class Sink> void spectrum(Sink& f, HessianRecord const& h, scpack::linear_response::Spectrum const& sp)
{
    using W = scpack::linear_response::ModeWeights;
    auto weights = [&](double W::*part) {
        std::vector<double> v;
        v.reserve(sp.weights.size());
        for (auto const& w : sp.weights)
            v.push_back(w.*part);
        return column(std::move(v));
    };
    f.group("spectrum", [&](auto& g) {
        g.attr("method", std::string("dense eigenvalues of D = M^-1/2 sym(H) M^-1/2 (5 coordinates per rod: the "
                                     "centre and two turns normal to the axis; mass m, moment of inertia I_perp)"));
        g.attr("zero_mode_rule", std::string("|omega2| <= zero_tol max |omega2|; predicted: 3 translations + 5 per "
                                             "rattler + 2 per sphere with contacts + 1 per rod whose contacts are all "
                                             "side contacts at their exact location (sliding)"));
        g.array("omega2", column(sp.omega2), unit::frequency_squared);
        g.array("weight_sliding", weights(&W::sliding), unit::none);
        g.array("weight_transverse", weights(&W::transverse), unit::none);
        g.array("weight_rotation", weights(&W::rotation), unit::none);
        g.scalar("mass", sp.mass, unit::none);
        g.scalar("zero_tol", sp.zero_tol, unit::none);
        g.scalar("zero_threshold", sp.zero_threshold, unit::frequency_squared);
        g.scalar("zero_modes", sp.zero_modes, unit::none);
        g.scalar("negative_modes", sp.negative_modes, unit::none);
        g.scalar("softest_nonzero", sp.softest_nonzero, unit::frequency_squared);
        g.scalar("predicted_zero_modes", sp.predicted.modes(), unit::none);
        g.scalar("predicted_sliding", sp.predicted.sliding, unit::none);
        g.scalar("predicted_rattlers", sp.predicted.rattlers, unit::none);
        g.scalar("predicted_turning", sp.predicted.turning, unit::none);
        g.scalar("predicted_in_null_space", sp.predicted_in_null_space, unit::none);
        g.scalar("asymmetry", sp.asymmetry, unit::none);
        g.scalar("status", int(h.start.status), unit::none);
        g.attr("status_codes", std::string("0 converged, 1 unjammed, 2 not_converged, 3 stalled, 4 diverged"));
        g.scalar("residual_force", h.start.residual_force, unit::none);
        g.scalar("z", h.start.z, unit::none);
        g.scalar("dz", h.start.dz, unit::none);
        g.scalar("wall_seconds", sp.seconds, unit::wall_time);
    });
}

// Where a response written by `sc_jam --from` came from (attributes of /response).
struct ResponseSource
{
    std::string from, command_line;
};

// /response: the protocols' run and a group per protocol.
template <class Sink>
void response(Sink& f, Response const& r, ProtocolSettings const& p, ResponseSource const* source = nullptr)
{
    f.group("response", [&](auto& g) {
        g.attr("backend", r.backend_name);
        g.attr("device", r.device);
        g.attr("threads", int(r.threads));
        g.attr("wall_seconds", double(r.wall_seconds));
        for (auto const& s : r.series)
            series(g, s, p);
        if (r.has_hessian)
            hessian(g, r.hessian, p);
        if (r.has_spectrum)
            spectrum(g, r.hessian, r.spectrum);
        if (source)
        {
            g.attr("from", source->from);
            g.attr("command_line", source->command_line);
        }
    });
}

} // namespace scjam::layout
