#pragma once
// The one description of sc_jam's files: every group, dataset and attribute of a packing
// (docs/file_format.md), of its /response, and of a checkpoint, in file order, with the
// unit of each dataset (docs/units.md) and where its value comes from. Two writers walk it,
// so they cannot disagree on a name, a type, a shape or a unit: the HDF5 writer
// (output.cpp, response_io.cpp: H5Sink) and the Python bindings' records (python/src/records.hpp),
// which give from memory what h5py reads from the file.
//
// A sink is any type with these members (a sink for a group is made by the sink's group()):
//   attr(name, v)             an attribute of the group; v: std::string, double or int
//   scalar(name, v, unit)     a scalar dataset; v: double, int or long long
//   array(name, a, unit)      an Array<T> (T: double, int, long long): its values and shape
//   text(name, s)             a scalar string dataset
//   group(name, body)         a sub-group: body(sink of the sub-group)
// `unit` is the text of the dataset's `units` attribute: one of layout_values.hpp's `unit::` names.

#include <cstddef>
#include <string>
#include <vector>

#include "layout_values.hpp"
#include "output.hpp"      // Provenance
#include "response_layout.hpp" // /response
#include "scpack/geometry/near_parallel_rule_name.hpp"
#include "scpack/minimize/status.hpp"

namespace scjam::layout
{

// --- the groups ----------------------------------------------------------------------------

// particles/ (`axis`: empty in a checkpoint, which does not store it) and box/.
template <class Sink>
void particles_and_box(Sink& f, scpack::Packing<double> const& p, std::vector<scpack::Vec3<double>> const& axis)
{
    f.group("particles", [&](auto& g) {
        g.array("position", rows3(p.pos), unit::length);
        Array<double> q{{}, {p.size(), 4}};
        for (auto const& a : p.quat)
            q.values.insert(q.values.end(), {a.w, a.x, a.y, a.z});
        g.array("quaternion", q, unit::none);
        g.attr("quaternion_order", std::string("w, x, y, z; axis = q e_z q*"));
        if (!axis.empty())
            g.array("axis", rows3(axis), unit::none);
        g.array("diameter", column(p.diam), unit::length);
        g.array("length", column(p.length), unit::length);
    });
    f.group("box", [&](auto& g) {
        g.scalar("edge", double(p.box.edge), unit::length);
        g.scalar("shear_strain", double(p.box.strain), unit::none);
        g.scalar("volume", double(p.box.volume()), unit::volume);
    });
}

template <class Sink>
void contacts(Sink& f, char const* name, std::vector<scpack::kernels::ContactRecord<double>> const& cs)
{
    std::size_t const m = cs.size();
    std::vector<int> i(m), j(m), ei(m), ej(m);
    Array<int> img{std::vector<int>(3 * m), {m, 3}};
    std::vector<double> ov(m), si(m), sj(m);
    std::vector<scpack::Vec3<double>> nrm(m), frc(m), sep(m);
    for (std::size_t k = 0; k < m; ++k)
    {
        auto const& c = cs[k];
        i[k] = c.i;
        j[k] = c.j;
        ei[k] = c.end_i;
        ej[k] = c.end_j;
        img.values[3 * k] = c.image.x;
        img.values[3 * k + 1] = c.image.y;
        img.values[3 * k + 2] = c.image.z;
        ov[k] = c.overlap;
        si[k] = c.s_i;
        sj[k] = c.s_j;
        nrm[k] = c.normal;
        frc[k] = c.force;
        sep[k] = c.com_sep;
    }
    f.group(name, [&](auto& g) {
        g.array("i", column(i), unit::none);
        g.array("j", column(j), unit::none);
        g.array("overlap", column(ov), unit::length);
        g.array("normal", rows3(nrm), unit::none);
        g.array("s_i", column(si), unit::length);
        g.array("s_j", column(sj), unit::length);
        g.array("end_i", column(ei), unit::none);
        g.array("end_j", column(ej), unit::none);
        g.array("force", rows3(frc), unit::force);
        g.array("image", img, unit::none);
        g.array("com_separation", rows3(sep), unit::length);
    });
}

template <class Sink>
void observables(Sink& f, char const* name, scpack::observables::PackingObservables const& o, char const* geometry)
{
    f.group(name, [&](auto& g) {
        g.attr("geometry", std::string(geometry));
        g.scalar("N", (long long)o.n, unit::none);
        g.scalar("N_c", (long long)o.contacts, unit::none);
        g.scalar("N_r", (long long)o.rattlers, unit::none);
        g.scalar("z", double(o.z), unit::none);
        g.scalar("z_e", double(o.z_e), unit::none);
        g.scalar("z_s", double(o.z_s), unit::none);
        g.scalar("N_ec", (long long)o.both_end_rods, unit::none);
        g.scalar("f", double(o.f), unit::none);
        g.scalar("z_c", double(o.z_c), unit::none);
        g.scalar("dz", double(o.dz), unit::none);
        g.array("P", matrix3(o.pressure_tensor), unit::pressure);
        g.array("P_side", matrix3(o.pressure_tensor_side), unit::pressure);
        g.scalar("p", double(o.p), unit::pressure);
        g.scalar("p_s", double(o.p_s), unit::pressure);
        g.scalar("sigma", double(o.sigma), unit::pressure);
        g.scalar("sigma_s", double(o.sigma_s), unit::pressure);
        g.scalar("E", double(o.energy), unit::energy);
        g.scalar("E_per_N", double(o.energy_per_particle), unit::energy);
        g.scalar("mean_sq_overlap", double(o.mean_sq_overlap), unit::area);
        g.scalar("mean_overlap", double(o.mean_overlap), unit::length);
        g.scalar("max_overlap", double(o.max_overlap), unit::length);
        g.scalar("phi", double(o.phi), unit::none);
        g.scalar("volume", double(o.volume), unit::volume);
    });
}

// model/: the near-parallel rule and each rule's parameter under its config name
// (contact.theta_thres, contact.two_point_angle), the contact law's constants, the energies.
template <class Sink> void model(Sink& f, Outcome const& o, Settings const& s)
{
    auto const& c = s.params.contact;
    f.group("model", [&](auto& g) {
        g.attr("near_parallel_rule", std::string(scpack::geometry::to_string(c.near_parallel.rule)));
        g.attr("theta_thres", double(c.near_parallel.theta_thres));
        g.attr("two_point_angle", double(c.near_parallel.two_point_angle));
        g.attr("k_n", double(c.k_n));
        g.attr("c_n", double(c.c_n));
        g.scalar("E_model", double(o.obs.energy), unit::energy);
        g.scalar("E_exact", double(o.obs_exact.energy), unit::energy);
        g.scalar("E_per_N_model", double(o.obs.energy_per_particle), unit::energy);
        g.scalar("E_per_N_exact", double(o.obs_exact.energy_per_particle), unit::energy);
    });
}

// exact_geometry/: the model's packing seen in the exact geometry (docs/conventions.md).
template <class Sink> void exact_geometry(Sink& f, scpack::observables::ExactGeometryDiagnostics const& x)
{
    f.group("exact_geometry", [&](auto& g) {
        g.scalar("E_model", double(x.energy_model), unit::energy);
        g.scalar("E_exact", double(x.energy_exact), unit::energy);
        g.scalar("energy_rel_error", double(x.energy_rel_error), unit::none);
        g.scalar("max_net_force", double(x.max_net_force), unit::force);
        g.scalar("max_net_torque", double(x.max_net_torque), unit::torque);
        g.scalar("mean_contact_force", double(x.mean_contact_force), unit::force);
        g.scalar("residual_force", double(x.residual_force), unit::none);
        g.scalar("residual_torque", double(x.residual_torque), unit::none);
        g.scalar("z_model", double(x.z_model), unit::none);
        g.scalar("z_exact", double(x.z_exact), unit::none);
        g.scalar("p_model", double(x.p_model), unit::pressure);
        g.scalar("p_exact", double(x.p_exact), unit::pressure);
    });
}

template <class Sink> void run(Sink& f, Outcome const& o, Settings const& s)
{
    auto const& r = o.result;
    f.group("run", [&](auto& g) {
        g.attr("status", std::string(scpack::minimize::to_string(r.status)));
        g.attr("message", r.message);
        g.scalar("steps", (long long)r.steps, unit::none);
        g.scalar("E", double(r.energy), unit::energy);
        g.scalar("E_kin", double(r.ekin), unit::energy);
        g.scalar("max_force", double(r.max_force), unit::force);
        g.scalar("max_torque", double(r.max_torque), unit::torque);
        g.scalar("mean_contact_force", double(r.mean_contact_force), unit::force);
        g.scalar("residual_force", double(r.residual_force), unit::none);
        g.scalar("residual_torque", double(r.residual_torque), unit::none);
        g.scalar("dt", double(r.dt), unit::time);
        g.scalar("resets", (long long)r.resets, unit::none);
        g.scalar("rebuilds", (long long)r.rebuilds, unit::none);
        g.scalar("skin", double(o.skin), unit::length);
        g.scalar("wall_seconds", double(o.wall_seconds_total), unit::wall_time);
        g.scalar("wall_seconds_last_session", double(r.wall_seconds), unit::wall_time);
        g.scalar("steps_per_second", double(r.steps_per_second), unit::per_wall_time);
        g.scalar("sessions", (long long)o.sessions, unit::none);
        g.scalar("seed", (long long)s.scene.seed, unit::none);
    });
}

template <class Sink>
void config_and_provenance(Sink& f, std::string const& given, std::string const& resolved, Provenance const& pv)
{
    f.group("config", [&](auto& g) {
        g.text("given", given);
        g.text("resolved", resolved);
    });
    f.group("provenance", [&](auto& g) {
        g.attr("scpack_version", pv.scpack_version);
        g.attr("git_revision", pv.git_revision);
        g.attr("backend", pv.backend);
        g.attr("threads", pv.threads);
        g.attr("device", pv.device);
        g.attr("host", pv.host);
        g.attr("date", pv.date);
        g.attr("command_line", pv.command_line);
    });
}

// /pressure: a packing at a target pressure, one rung of a search (docs/pressure_target.md):
// the target, the ladder, and every trial minimisation of this rung in order (the last is this
// file's packing).
template <class Sink> void pressure(Sink& f, PressureRung const& rung, PressureSettings const& ps)
{
    using scpack::protocol::Trial;
    auto const& r = rung.search;
    auto per_trial = [&](auto get) {
        using T = decltype(get(r.trials.front()));
        std::vector<T> v;
        for (auto const& t : r.trials)
            v.push_back(get(t));
        return column(v);
    };
    f.group("pressure", [&](auto& g) {
        g.attr("reached", r.reached ? 1 : 0);
        g.attr("jump", r.jump ? 1 : 0); // p jumps across the target: this file holds the minimum just above it
        g.attr("message", r.message);
        g.attr("rel_tol", double(ps.search.rel_tol));
        g.attr("verdict_codes", std::string("0 reached, 1 above, 2 below, 3 unjammed, 4 below_early, 5 unconverged"));
        g.scalar("target", double(r.target), unit::pressure);
        g.scalar("rung", int(rung.index), unit::none);
        g.array("targets", column(rung.targets), unit::pressure);
        g.scalar("phi", r.trials.empty() ? 0.0 : double(r.trials.back().phi), unit::none);
        g.scalar("p", r.trials.empty() ? 0.0 : double(r.trials.back().p), unit::pressure);
        g.scalar("steps", (long long)r.steps, unit::none);
        g.scalar("wall_seconds", double(r.wall_seconds), unit::wall_time);
        g.array("trial_phi", per_trial([](Trial const& t) { return double(t.phi); }), unit::none);
        g.array("trial_p", per_trial([](Trial const& t) { return double(t.p); }), unit::pressure);
        g.array("trial_E", per_trial([](Trial const& t) { return double(t.energy); }), unit::energy);
        g.array("trial_z", per_trial([](Trial const& t) { return double(t.z); }), unit::none);
        g.array("trial_dz", per_trial([](Trial const& t) { return double(t.dz); }), unit::none);
        g.array("trial_steps", per_trial([](Trial const& t) { return (long long)t.steps; }), unit::none);
        g.array("trial_verdict", per_trial([](Trial const& t) { return int(t.verdict); }), unit::none);
    });
}

// format_version of a packing: the same as before the units attributes and the /model
// attributes theta_thres, two_point_angle (which replaced near_parallel_threshold and
// near_parallel_parameter): no reader of sc_jam's files reads /model or needs the units.
inline constexpr int packing_format_version = 1;
inline constexpr int checkpoint_format_version = 1;

// The whole file of a jam (with /response where the protocols ran on it).
template <class Sink>
void packing(Sink& f, Outcome const& o, Settings const& s, std::string const& given, std::string const& resolved,
             Provenance const& prov, Response const* resp, PressureRung const* rung = nullptr)
{
    f.attr("format", std::string("scpack-packing"));
    f.attr("format_version", packing_format_version);
    particles_and_box(f, o.packing, o.axis);
    contacts(f, "contacts", o.contacts);
    observables(f, "observables", o.obs, "model");
    observables(f, "observables_exact", o.obs_exact, "exact");
    contacts(f, "contacts_exact", o.contacts_exact);
    model(f, o, s);
    exact_geometry(f, o.exact_geometry);
    run(f, o, s);
    config_and_provenance(f, given, resolved, prov);
    if (resp)
        response(f, *resp, s.protocol);
    if (rung)
        pressure(f, *rung, s.pressure);
}

// A checkpoint: the packing's rods and box, the velocities and the FIRE and stopping-rule state.
template <class Sink>
void checkpoint(Sink& f, Checkpoint const& c, std::string const& given, std::string const& resolved,
                Provenance const& prov)
{
    f.attr("format", std::string("scpack-checkpoint"));
    f.attr("format_version", checkpoint_format_version);
    particles_and_box(f, c.packing, {});
    f.group("checkpoint", [&](auto& g) {
        g.array("velocity", rows3(c.packing.vel), unit::velocity);
        g.array("angular_momentum", rows3(c.packing.angmom), unit::angular_momentum);
        auto const& fs = c.resume.fire;
        g.scalar("fire_dt", double(fs.dt), unit::time);
        g.scalar("fire_alpha", double(fs.alpha), unit::none);
        g.scalar("fire_n_positive", int(fs.n_positive), unit::none);
        g.scalar("fire_step", (long long)fs.step, unit::none);
        g.scalar("fire_resets", (long long)fs.resets, unit::none);
        g.array("fire_mix", Array<double>{{fs.mix_v, fs.mix_f, fs.mix_l, fs.mix_t}, {4}}, unit::mixed);
        g.scalar("fire_backtrack", double(fs.backtrack), unit::time);
        g.array("fire_reductions",
                Array<double>{{fs.energy, fs.ekin, fs.power, fs.max_force2, fs.max_torque2, fs.max_move}, {6}},
                unit::mixed);
        g.scalar("energy_at_last_check", double(c.resume.energy_at_last_check), unit::energy);
        g.scalar("energy_start", double(c.resume.energy_start), unit::energy);
        g.scalar("stall_count", int(c.resume.stall_count), unit::none);
        g.scalar("wall_seconds_before", double(c.wall_seconds_before), unit::wall_time);
        g.scalar("rebuilds", (long long)c.resume.rebuilds, unit::none);
        g.scalar("sessions_before", (long long)c.sessions_before, unit::none);
    });
    config_and_provenance(f, given, resolved, prov);
}

} // namespace scjam::layout
