#pragma once
// Plain structs between sc_jam's front end (CLI11, JSON, HDF5) and the backend-templated run
// (run.hpp). Nothing here depends on JSON, HDF5 or CLI11, so a backend translation unit
// (run_omp.cpp, run_thrust_omp.cpp, run_cuda.cu) compiles with scpack alone.

#include <csignal>
#include <functional>
#include <string>
#include <vector>

#include "scpack/init/random_packing.hpp"
#include "scpack/kernels/contacts.hpp"
#include "scpack/minimize/fire2.hpp"
#include "scpack/minimize/minimizer.hpp"
#include "scpack/observables/contact_stats.hpp"
#include "scpack/observables/exact_geometry.hpp"
#include "scpack/packing.hpp"
#include "scpack/protocol/pressure_target.hpp"
#include "response.hpp"

namespace scjam
{

// The Minimizer's policy (fire.policy), a template parameter chosen at run time (run.hpp).
enum class FirePolicy
{
    fire,
    fire2
};

// sc_jam's default scene (a config without a scene section): N 512, alpha 4, phi 0.65, the
// library's bidisperse mixture (d 1 and 1.4, half each) and seed 1.
inline scpack::init::RandomPackingSpec default_scene()
{
    scpack::init::RandomPackingSpec s{};
    s.n = 512;
    s.phi = 0.65;
    return s;
}

// pressure.*: packings at target pressures (docs/pressure_target.md). Empty targets: a packing
// at the scene's phi, as without this section.
struct PressureSettings
{
    std::vector<double> targets; // descending; one: a packing at that p; more: a ladder
    scpack::protocol::PressureTargetParams search{};
};

// Every setting of one run, resolved (defaults filled in) and validated.
struct Settings
{
    using Fire2MinimizeParams = scpack::minimize::MinimizeParams<double, scpack::minimize::Fire2<double>>;

    // The defaults of every config key (config.cpp reads them from a default Settings): the
    // library's own, except the choices below that are sc_jam's.
    scpack::init::RandomPackingSpec scene = default_scene(); // the built-in default scene
    double min_box_over_length = 3.0;
    FirePolicy policy = FirePolicy::fire;
    scpack::minimize::MinimizeParams<double> params{}; // FIRE's; the reference for the shared fields
    // FIRE 2.0's: its own policy parameters; every other field mirrors `params` (set both
    // through set_params, so that no field can be forgotten for one policy).
    Fire2MinimizeParams params_fire2{};
    std::string output_path = "packing.h5";
    std::string checkpoint_path;          // empty: "<output>.ckpt"
    long long checkpoint_every_steps = 10000; // 0: no checkpoints
    double checkpoint_every_seconds = 0;  // 0: every boundary is written
    bool checkpoint_keep = false;
    std::string backend = "omp";
    int threads = 0; // 0: the backend's default
    ProtocolSettings protocol{}; // quasistatic protocols after the jam (or on a --from packing)
    PressureSettings pressure{}; // target pressures after the jam (or from a --from packing)

    // Apply f to the parameters of both policies (the fields they share).
    template <class F> void set_params(F const& f)
    {
        f(params);
        f(params_fire2);
    }
};

// Minimiser state saved in a checkpoint, enough to continue bit-identically.
struct Checkpoint
{
    scpack::Packing<double> packing; // with velocities and angular momenta
    scpack::minimize::ResumeState<double> resume{};
    double wall_seconds_before = 0;  // wall time of the earlier sessions
    long long sessions_before = 0;   // sessions so far, the writer included
};

// The signal (SIGINT or SIGTERM) that asked the run to stop, 0 while none did. Only
// main.cpp's handlers set it; the run reads it at its safe points: the jam after each check
// window's decisions (run.hpp's on_check: a checkpoint, then Interrupted), the protocols after
// each of their check windows and minimisations (Interrupted, no checkpoint).
inline volatile std::sig_atomic_t interrupt_signal = 0;

// Thrown at a safe point once interrupt_signal is set. Not a std::exception, so that the
// front end's "run failed" handlers do not take it.
struct Interrupted
{
    int signal = 0;
    long long step = 0;      // the FIRE step of the safe point
    bool checkpoint = false; // the checkpoint of that step was written (the jam; never the protocols)
};

// One rung of a pressure search, beside its packing (an Outcome): which target of the ladder,
// and the search's record (trials, steps, verdict).
struct PressureRung
{
    int index = 0;               // 0-based, in the order of PressureSettings::targets
    std::vector<double> targets; // the whole ladder
    scpack::protocol::TargetResult search;
};

struct Outcome;

struct Hooks
{
    std::function<void(scpack::minimize::Progress const&)> progress;
    std::function<void(Checkpoint const&)> write_checkpoint; // at checkpoint boundaries and on interrupt
    Checkpoint const* resume = nullptr;                      // continue from this state
    scpack::Packing<double> const* start = nullptr;          // else start here (--from), else random
    // Each rung of a pressure search as it ends (reached or not), with its packing.
    std::function<void(Outcome const&, PressureRung const&)> rung;
};

struct Outcome
{
    scpack::minimize::MinimizeResult result;
    scpack::Packing<double> packing;
    std::vector<scpack::kernels::ContactRecord<double>> contacts;       // model's rule
    std::vector<scpack::kernels::ContactRecord<double>> contacts_exact; // exact geometry
    scpack::observables::PackingObservables obs, obs_exact;
    scpack::observables::ExactGeometryDiagnostics exact_geometry; // the model's packing seen exactly
    std::vector<scpack::Vec3<double>> axis;
    double wall_seconds_total = 0; // all sessions
    long long sessions = 1;
    long long checkpoints_written = 0;
    std::string backend_name, device;
    int threads = 0;
    double skin = 0; // Verlet skin used
    std::vector<scpack::protocol::TargetResult> searches; // pressure search, one per rung run
};

} // namespace scjam
