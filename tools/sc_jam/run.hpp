#pragma once
// The sc_jam run, a template over the backend: random start (or a checkpoint), FIRE
// minimisation with checkpoints at fixed step boundaries, contacts and observables under the
// model's near-parallel rule and under the exact geometry. Instantiated once per backend in
// run_<backend>.cpp; the front end (main.cpp) reaches it through the registry in backends.hpp.
//
// Bit-identical resume. Minimizer::restore() re-uploads the packing through the same path as
// the constructor (positions wrapped, quaternions renormalised, axial angular momentum
// removed), which is not idempotent to the last bit. So at every checkpoint boundary (step a
// multiple of checkpoint_every_steps) the run itself downloads its state and restores it,
// whether or not a file is written then: an uninterrupted run and a killed-and-resumed run
// follow the same trajectory. A boundary where the paper's criterion holds is skipped (the
// minimiser's stall counter moves after on_check there, and the run may end at that check).

#include <chrono>
#include <cmath>
#include <utility>

#include "scpack/core/vec.hpp"
#include "settings.hpp"

namespace scjam
{

template <class Backend> Outcome run_jam(Backend backend, Settings const& s, Hooks const& hooks)
{
    using M = scpack::minimize::Minimizer<Backend, double>;
    using clock = std::chrono::steady_clock;
    auto const t0 = clock::now();
    Outcome out;
    out.backend_name = backend.name();
    out.device = backend.device();

    scpack::Packing<double> const start =
        hooks.resume ? hooks.resume->packing : scpack::init::random_packing<double>(s.scene);
    M m(std::move(backend), start, s.params);
    double wall_before = 0;
    long long rebuilds_before = 0;
    if (hooks.resume)
    {
        m.restore(hooks.resume->packing, hooks.resume->resume);
        wall_before = hooks.resume->wall_seconds_before;
        rebuilds_before = hooks.resume->rebuilds_before;
        out.sessions = hooks.resume->sessions_before + 1;
    }
    out.threads = s.threads;

    double const n = double(m.size());
    double prev_energy = m.resume_state().energy_at_last_check;
    double last_write = -1e300;
    auto on_check = [&](M& mm) {
        auto rs = mm.resume_state();
        double const e = rs.energy_at_last_check;
        // the minimiser's paper criterion, evaluated the same way (minimizer.hpp)
        bool const paper = prev_energy > 0 && std::abs(e - prev_energy) < double(s.params.energy_rel_tol) * prev_energy &&
                           double(rs.fire.ekin) / n < double(s.params.ekin_tol);
        prev_energy = e;
        if (s.checkpoint_every_steps <= 0 || rs.fire.step % s.checkpoint_every_steps != 0 || paper)
            return;
        Checkpoint c;
        c.packing = mm.packing();
        c.resume = rs;
        mm.restore(c.packing, c.resume); // the canonical state, see the header comment
        double const el = std::chrono::duration<double>(clock::now() - t0).count();
        if (!hooks.write_checkpoint || (s.checkpoint_every_seconds > 0 && el - last_write < s.checkpoint_every_seconds))
            return;
        c.wall_seconds_before = wall_before + el;
        c.sessions_before = out.sessions; // sessions so far, this one included
        c.rebuilds_before = rebuilds_before; // the current session's count is not exposed mid-run
        hooks.write_checkpoint(c);
        last_write = el;
        ++out.checkpoints_written;
    };

    out.result = m.minimize(hooks.progress, on_check);
    out.result.rebuilds += rebuilds_before;
    out.packing = m.packing();
    out.axis.resize(out.packing.size());
    for (std::size_t i = 0; i < out.packing.size(); ++i)
        out.axis[i] = scpack::body_axis(scpack::normalized(out.packing.quat[i]));
    if (out.result.status != scpack::minimize::Status::diverged)
    {
        out.contacts = m.contacts();
        scpack::geometry::NearParallelRule const exact = scpack::geometry::NearParallelRule::exact;
        out.contacts_exact = m.contacts(&exact);
        double const k_n = double(s.params.contact.k_n);
        out.obs = scpack::observables::compute_observables(out.packing, out.contacts, k_n);
        out.obs_exact = scpack::observables::compute_observables(out.packing, out.contacts_exact, k_n);
    }
    out.wall_seconds_total = wall_before + std::chrono::duration<double>(clock::now() - t0).count();
    return out;
}

} // namespace scjam
