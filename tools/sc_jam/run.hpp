#pragma once
// The sc_jam run, a template over the backend: random start (or a checkpoint), FIRE
// minimisation with checkpoints at fixed step boundaries, contacts and observables under the
// model's near-parallel rule and under the exact geometry. Instantiated once per backend in
// run_<backend>.cpp; the front end (main.cpp) reaches it through the registry in backends.hpp.
//
// Bit-identical resume: checkpoints are taken in Minimizer::minimize's on_check, which runs
// after every decision of a check window; Minimizer::restore() uploads the saved arrays bit
// for bit, so a killed-and-resumed run follows the uninterrupted trajectory exactly.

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
    if (hooks.resume)
    {
        m.restore(hooks.resume->packing, hooks.resume->resume);
        wall_before = hooks.resume->wall_seconds_before;
        out.sessions = hooks.resume->sessions_before + 1;
    }
    out.threads = s.threads;

    double last_write = -1e300;
    auto on_check = [&](M& mm) {
        auto const rs = mm.resume_state();
        if (s.checkpoint_every_steps <= 0 || rs.fire.step % s.checkpoint_every_steps != 0)
            return;
        Checkpoint c;
        c.packing = mm.packing();
        c.resume = rs;
        double const el = std::chrono::duration<double>(clock::now() - t0).count();
        if (!hooks.write_checkpoint || (s.checkpoint_every_seconds > 0 && el - last_write < s.checkpoint_every_seconds))
            return;
        c.wall_seconds_before = wall_before + el;
        c.sessions_before = out.sessions; // sessions so far, this one included
        hooks.write_checkpoint(c);
        last_write = el;
        ++out.checkpoints_written;
    };

    out.result = m.minimize(hooks.progress, on_check);
    out.packing = m.packing();
    out.skin = m.params().skin; // the skin used (run.skin = 0 picks it per box)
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
