#pragma once
// The sc_jam run, a template over the backend: random start (or a checkpoint), FIRE
// minimisation with checkpoints at fixed step boundaries, contacts and observables under the
// model's near-parallel rule and under the exact geometry. Instantiated once per backend in
// run_<backend>.cpp; the front end (main.cpp) reaches it through the registry in backends.hpp.
// fire.policy picks the Minimizer's policy, a template parameter: each backend's translation
// unit holds one instantiation per policy.
//
// Bit-identical resume: checkpoints are taken in Minimizer::minimize's on_check, which runs
// after every decision of a check window; Minimizer::restore() uploads the saved arrays bit
// for bit, so a killed-and-resumed run follows the uninterrupted trajectory exactly. The same
// point answers SIGINT/SIGTERM (settings.hpp, interrupt_signal): a checkpoint, then Interrupted.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "scpack/core/vec.hpp"
#include "settings.hpp"

namespace scjam
{

// The packing `m` holds, with its contacts and observables under the model's rule and under the
// exact geometry (none after a divergence), into `out`.
template <class M> void fill_packing(M& m, Outcome& out)
{
    out.packing = m.packing();
    out.axis.resize(out.packing.size());
    for (std::size_t i = 0; i < out.packing.size(); ++i)
        out.axis[i] = scpack::body_axis(scpack::normalized(out.packing.quat[i]));
    if (out.result.status == scpack::minimize::Status::diverged)
        return;
    out.contacts = m.contacts();
    scpack::geometry::NearParallelRule const exact = scpack::geometry::NearParallelRule::exact;
    out.contacts_exact = m.contacts(&exact);
    double const k_n = double(m.params().contact.k_n);
    out.obs = scpack::observables::compute_observables(out.packing, out.contacts, k_n);
    out.obs_exact = scpack::observables::compute_observables(out.packing, out.contacts_exact, k_n);
    out.exact_geometry =
        scpack::observables::exact_geometry_diagnostics(out.packing, out.contacts_exact, out.obs, out.obs_exact);
}

// The run with one policy; params are that policy's (Settings::params or params_fire2).
template <class Policy, class Backend>
Outcome run_policy(Backend backend, Settings const& s, scpack::minimize::MinimizeParams<double, Policy> const& params,
                   Hooks const& hooks)
{
    using M = scpack::minimize::Minimizer<Backend, double, Policy>;
    using clock = std::chrono::steady_clock;
    auto const t0 = clock::now();
    Outcome out;
    out.backend_name = backend.name();
    out.device = backend.device();

    scpack::Packing<double> const start = hooks.resume ? hooks.resume->packing
                                          : hooks.start  ? *hooks.start
                                                         : scpack::init::random_packing<double>(s.scene);
    M m(std::move(backend), start, params);
    double wall_before = 0;
    if (hooks.resume)
    {
        m.restore(hooks.resume->packing, hooks.resume->resume);
        wall_before = hooks.resume->wall_seconds_before;
        out.sessions = hooks.resume->sessions_before + 1;
    }
    out.threads = s.threads;

    double last_write = -1e300;
    auto write = [&](M& mm, scpack::minimize::ResumeState<double> const& rs, double el) {
        Checkpoint c;
        c.packing = mm.packing();
        c.resume = rs;
        c.wall_seconds_before = wall_before + el;
        c.sessions_before = out.sessions; // sessions so far, this one included
        hooks.write_checkpoint(c);
        last_write = el;
        ++out.checkpoints_written;
    };
    auto on_check = [&](M& mm) {
        auto const rs = mm.resume_state();
        double const el = std::chrono::duration<double>(clock::now() - t0).count();
        bool const due = hooks.write_checkpoint && s.checkpoint_every_steps > 0 &&
                         rs.fire.step % s.checkpoint_every_steps == 0 &&
                         !(s.checkpoint_every_seconds > 0 && el - last_write < s.checkpoint_every_seconds);
        if (due)
            write(mm, rs, el);
        // SIGINT/SIGTERM (main.cpp): this state is a clean resume point, so write it whatever
        // checkpoint.every_steps and every_seconds say (unless just written), and stop here
        if (int const sig = interrupt_signal)
        {
            if (hooks.write_checkpoint && !due)
                write(mm, rs, el);
            throw Interrupted{sig, rs.fire.step, bool(hooks.write_checkpoint)};
        }
    };

    out.result = m.minimize(hooks.progress, on_check);
    out.skin = m.params().skin; // the skin used (run.skin = 0 picks it per box)
    fill_packing(m, out);
    out.wall_seconds_total = wall_before + std::chrono::duration<double>(clock::now() - t0).count();

    // Target pressures (docs/pressure_target.md), from the jam's minimum (or from an unjammed
    // end: the search compresses). The search keeps no checkpoint: a signal stops it at the
    // next check window with Interrupted (rungs already handed to hooks.rung stay written).
    using scpack::minimize::Status;
    bool const search = !s.pressure.targets.empty() &&
                        (out.result.status == Status::converged || out.result.status == Status::unjammed);
    if (!search)
        return out;
    auto stop = [](M& mm) {
        if (int const sig = interrupt_signal)
            throw Interrupted{sig, mm.fire_state().step, false};
    };
    scpack::protocol::PressureTarget<M> pt(m, s.pressure.search, stop);
    for (std::size_t k = 0; k < s.pressure.targets.size(); ++k)
    {
        PressureRung rung;
        rung.index = int(k);
        rung.targets = s.pressure.targets;
        rung.search = pt.reach(s.pressure.targets[k]);
        out.searches.push_back(rung.search);
        out.result = rung.search.last;
        fill_packing(m, out);
        out.wall_seconds_total = wall_before + std::chrono::duration<double>(clock::now() - t0).count();
        if (hooks.rung)
            hooks.rung(out, rung);
        if (!rung.search.reached && !rung.search.jump) // a jump: the rung holds the minimum above its target
            break;
    }
    return out;
}

template <class Backend> Outcome run_jam(Backend backend, Settings const& s, Hooks const& hooks)
{
    switch (s.policy)
    {
    case FirePolicy::fire2:
        return run_policy<scpack::minimize::Fire2<double>>(std::move(backend), s, s.params_fire2, hooks);
    case FirePolicy::fire: break;
    }
    return run_policy<scpack::minimize::Fire<double>>(std::move(backend), s, s.params, hooks);
}

// The protocols' Minimizer: QuasistaticResponse calls minimize() with no arguments; this one
// passes an on_check that stops at the first check window after SIGINT/SIGTERM, and stops
// after a minimisation that ended first (Interrupted; the protocols keep no checkpoint). The
// check does not touch the state, so the series are those of the plain Minimizer.
template <class Base> struct InterruptibleMinimizer : Base
{
    using Base::Base;
    scpack::minimize::MinimizeResult minimize()
    {
        auto stop = [](Base& b) {
            if (int const sig = interrupt_signal)
                throw Interrupted{sig, b.fire_state().step, false};
        };
        auto res = Base::minimize({}, stop);
        stop(*this);
        return res;
    }
};

// The quasistatic protocols (settings.protocol.run) from `start`, a packing as sc_jam writes
// it (at rest): one Minimizer with the response tolerances, one series per protocol from the
// same start. The jam's run and a --from run on its file take the same path, so they give the
// same series bit for bit on one backend.
template <class Policy, class Backend>
Response respond_policy(Backend backend, Settings const& s,
                        scpack::minimize::MinimizeParams<double, Policy> const& params,
                        scpack::Packing<double> const& start)
{
    using M = InterruptibleMinimizer<scpack::minimize::Minimizer<Backend, double, Policy>>;
    auto const t0 = std::chrono::steady_clock::now();
    Response r;
    r.backend_name = backend.name();
    r.device = backend.device();
    scpack::Packing<double> p = start;
    p.vel.clear();
    p.angmom.clear();
    M m(std::move(backend), p, scpack::protocol::response_minimize_params(params, s.protocol.residual_tol));
    scpack::protocol::ResponseParams rp;
    rp.steps = s.protocol.steps;
    rp.dgamma = s.protocol.dgamma;
    if (s.protocol.dgamma_rel > 0)
    {
        auto const contacts = m.contacts();
        double const k_n = double(params.contact.k_n);
        double const p0 = scpack::observables::compute_observables(m.packing(), contacts, k_n).p;
        double const k_aff = scpack::observables::affine_bulk_modulus(contacts, double(m.box().volume()), p0, k_n);
        if (p0 > 0 && k_aff > 0)
            rp.dgamma = std::min(rp.dgamma, s.protocol.dgamma_rel * p0 / k_aff);
    }
    rp.both_signs = s.protocol.both_signs;
    rp.max_steps_per_step = s.protocol.max_steps_per_step;
    scpack::protocol::QuasistaticResponse<M> q(m, rp);
    for (auto kind : s.protocol.run)
        r.series.push_back(q.run(kind));
    if (s.protocol.run.linear()) // the series' start, bit for bit (minimised here if none ran)
    {
        r.has_hessian = s.protocol.run.hessian;
        r.has_spectrum = s.protocol.run.spectrum;
        r.hessian_start.record = q.restore_start();
        r.hessian_start.packing = m.packing();
        r.hessian_start.contacts = m.contacts();
    }
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

template <class Backend> Response run_response(Backend backend, Settings const& s, scpack::Packing<double> const& start)
{
    if (s.policy == FirePolicy::fire2)
        return respond_policy<scpack::minimize::Fire2<double>>(std::move(backend), s, s.params_fire2, start);
    return respond_policy<scpack::minimize::Fire<double>>(std::move(backend), s, s.params, start);
}

} // namespace scjam
