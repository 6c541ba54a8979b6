// The checks of a parsed config (config.hpp): values (validate_settings, mostly the library's
// own checks) and the files a run will write (validate_paths).

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <thread>

#include "atomic_file.hpp"
#include "backends.hpp"
#include "config_keys.hpp"
#include "output.hpp" // rung_output_path
#include "scpack/geometry/spherocylinder.hpp"
#include "scpack/linear_response/spectrum_record.hpp"

namespace scjam
{

using config_detail::fail;
using config_detail::show;

namespace
{

// The scene's derived quantities (the rods' volume, the box edge, the reach of a contact) are
// finite, and the box is at most kMaxEdgeOverReach reaches wide (a box a million rods wide
// holds no packing; its cell grid would be capped at 1024^3 cells). The key named is the one
// that made them so.
constexpr double kMaxEdgeOverReach = 1000;

void check_scene_finite(scpack::init::RandomPackingSpec const& sc, double solid, double edge, double reach)
{
    if (!std::isfinite(solid) || !std::isfinite(reach))
    {
        // the rods as spheres (alpha 0): finite, then the length is at fault
        double const d = std::max(sc.d_small, sc.d_large);
        bool const spheres_finite = std::isfinite(double(sc.n) * scpack::geometry::sc_volume(d, 0.0));
        if (spheres_finite)
            fail("scene.alpha", sc.alpha, "the rods' length or total volume is not finite (l = alpha d)");
        bool const small = sc.d_small >= sc.d_large;
        fail(small ? "scene.d_small" : "scene.d_large", small ? sc.d_small : sc.d_large,
             "the rods' total volume is not finite");
    }
    if (!std::isfinite(edge) || !(edge <= kMaxEdgeOverReach * reach))
    {
        std::ostringstream os;
        os << "the box edge (rods' volume / phi)^(1/3) = " << edge << " is not finite or more than "
           << kMaxEdgeOverReach << " times a contact's reach l_max + d_max + skin = " << reach
           << ": too dilute to be a packing";
        fail("scene.phi", sc.phi, os.str());
    }
}

} // namespace

void validate_settings(Settings const& s)
{
    auto const& sc = s.scene;
    auto const& p = s.params;
    auto const pi = scpack::geometry::pi;
    // The scene and the minimiser's knobs are checked by the library, the one statement of each
    // range (init/random_packing.hpp, minimize/minimizer_params.hpp, the policies' Params); its
    // messages name these config keys. The policy that does not run is checked without its
    // bounds against run.dt: a run.dt fit for one policy must not be refused for the other's
    // defaults. What follows is sc_jam's own: the box rule, files, backend, protocols.
    try
    {
        scpack::init::validate(sc);
        if (s.policy == FirePolicy::fire)
        {
            p.validate();
            s.params_fire2.policy.validate_knobs();
        }
        else
        {
            s.params_fire2.validate();
            p.policy.validate_knobs();
        }
    }
    catch (scpack::Error const& e)
    {
        throw ConfigError(e.what());
    }
    if (!(s.min_box_over_length >= 0)) fail("scene.min_box_over_length", s.min_box_over_length, "must be >= 0");
    if (s.output_path.empty()) fail("output.path", s.output_path, "must not be empty");
    if (s.checkpoint_every_steps < 0) fail("checkpoint.every_steps", s.checkpoint_every_steps, "must be >= 0");
    if (s.checkpoint_every_steps % p.check_interval != 0)
        fail("checkpoint.every_steps", s.checkpoint_every_steps,
             "must be a multiple of run.check_interval = " + std::to_string(p.check_interval));
    if (!(s.checkpoint_every_seconds >= 0))
        fail("checkpoint.every_seconds", s.checkpoint_every_seconds, "must be >= 0");
    if (!find_backend(s.backend)) fail("execution.backend", s.backend, "unknown backend; available: " + backend_names());
    if (s.threads < 0) fail("execution.threads", s.threads, "must be >= 0");
    // far above the cores only costs (and libgomp fails or crashes creating tens of thousands)
    int const max_threads = std::max(64, 8 * int(std::thread::hardware_concurrency()));
    if (s.threads > max_threads)
        fail("execution.threads", s.threads,
             "must be at most " + std::to_string(max_threads) + " (8 times the " +
                 std::to_string(std::thread::hardware_concurrency()) + " cores here, and at least 64)");
    auto const& pr = s.protocol;
    if (pr.steps < 1) fail("protocol.steps", pr.steps, "must be >= 1");
    if (!(pr.dgamma > 0 && pr.dgamma <= 0.01)) fail("protocol.dgamma", pr.dgamma, "must be in (0, 0.01]");
    // sqrt(epsilon): below it the minimiser cannot resolve a residual (it refuses it too)
    if (!(pr.residual_tol >= 1.5e-8 && pr.residual_tol <= 1e-2))
        fail("protocol.residual_tol", pr.residual_tol, "must be in [1.5e-8, 1e-2]");
    if (!(pr.dgamma_rel >= 0 && pr.dgamma_rel < 1)) fail("protocol.dgamma_rel", pr.dgamma_rel, "must be in [0, 1)");
    if (pr.max_steps_per_step < 1) fail("protocol.max_steps_per_step", pr.max_steps_per_step, "must be >= 1");
    if (pr.run.spectrum && sc.n > int(scpack::linear_response::kDenseSpectrumMaxRods))
        fail("protocol.run", config_detail::protocols_string(pr.run),
             "spectrum: scene.n = " + std::to_string(sc.n) + " rods is above the dense solver's " +
                 std::to_string(scpack::linear_response::kDenseSpectrumMaxRods));
    auto const& ps = s.pressure.search;
    if (!(ps.rel_tol > 0 && ps.rel_tol <= 0.5)) fail("pressure.rel_tol", ps.rel_tol, "must be in (0, 0.5]");
    if (ps.max_trials < 1) fail("pressure.max_trials", ps.max_trials, "must be >= 1");
    if (!(ps.max_ln_phi_step > 0 && ps.max_ln_phi_step <= 0.5))
        fail("pressure.max_ln_phi_step", ps.max_ln_phi_step, "must be in (0, 0.5]");
    if (!(ps.below_energy_factor > 0 && ps.below_energy_factor < 1))
        fail("pressure.below_energy_factor", ps.below_energy_factor, "must be in (0, 1)");
    if (!(ps.phi_min > 0 && ps.phi_min < 1)) fail("pressure.phi_min", ps.phi_min, "must be in (0, 1)");
    if (ps.max_steps_per_trial < 1) fail("pressure.max_steps_per_trial", ps.max_steps_per_trial, "must be >= 1");

    // box: the same edge as init::random_packing
    int const n_large = int(std::lround(sc.large_fraction * sc.n));
    double solid = 0;
    for (int i = 0; i < sc.n; ++i)
    {
        double const d = i < sc.n - n_large ? sc.d_small : sc.d_large;
        solid += scpack::geometry::sc_volume(d, sc.alpha * d);
    }
    double const edge = std::cbrt(solid / sc.phi);
    double d_max = 0;
    if (n_large < sc.n) d_max = std::max(d_max, sc.d_small);
    if (n_large > 0) d_max = std::max(d_max, sc.d_large);
    double const l_max = sc.alpha * d_max;
    double const skin = p.skin > 0 ? double(p.skin) : scpack::minimize::kSmallSkin; // automatic: at least 0.3
    double const reach = l_max + d_max + skin;
    // Each value may be in range and the scene still not: alpha = 1e308 made the rods' volume
    // inf, phi = 4.9e-324 the box edge (written: box/edge = inf, positions and phi NaN).
    check_scene_finite(sc, solid, edge, reach);
    if (!(0.5 * edge > reach))
    {
        std::ostringstream os;
        os << "box edge " << edge << " is below the minimum-image limit 2 (l_max + d_max + skin) = " << 2 * reach
           << ": use more rods or a lower phi";
        fail("scene.n", sc.n, os.str());
    }
    if (edge < s.min_box_over_length * l_max)
    {
        std::ostringstream os;
        os << "box edge " << edge << " is below scene.min_box_over_length = " << s.min_box_over_length
           << " times l_max = " << l_max << ": use more rods, or relax scene.min_box_over_length explicitly";
        fail("scene.n", sc.n, os.str());
    }
}

namespace
{

// A file sc_jam will write: not a directory, in a directory that exists and that this process
// may create files in (access() also says EROFS for a read-only filesystem).
void check_writable(std::string const& field, std::string const& path)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::is_directory(path, ec))
        fail(field, path, "is a directory");
    fs::path dir = fs::path(path).parent_path();
    if (dir.empty())
        dir = ".";
    if (!fs::exists(dir, ec))
        fail(field, path, "its directory does not exist");
    if (!fs::is_directory(dir, ec))
        fail(field, path, "its directory is not a directory");
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        fail(field, path, "its directory is not writable (" + std::string(std::strerror(errno)) + ")");
    if (std::string const why = unfit_target(path); !why.empty())
        fail(field, path, why);
}

bool same_file(std::string const& a, std::string const& b)
{
    std::error_code ec;
    return a == b || std::filesystem::equivalent(a, b, ec);
}

} // namespace

void validate_paths(Settings const& s, std::string const& checkpoint_path, std::vector<std::string> const& inputs,
                    std::string const& resume_from)
{
    check_writable("output.path", s.output_path);
    for (auto const& in : inputs)
        if (same_file(in, s.output_path))
            fail("output.path", s.output_path, "is an input (" + in + "): inputs are never overwritten");
    // a ladder's rung files (output.cpp's rung_output_path), checked as output.path is
    for (std::size_t k = 0; s.pressure.targets.size() > 1 && k < s.pressure.targets.size(); ++k)
    {
        std::string const rung = rung_output_path(s, k);
        check_writable("output.path", rung);
        for (auto const& in : inputs)
            if (same_file(in, rung))
                fail("output.path", s.output_path, "its rung file " + rung + " is an input (" + in + ")");
        if (!checkpoint_path.empty() && same_file(checkpoint_path, rung))
            fail("checkpoint.path", checkpoint_path, "is the rung file " + rung);
    }
    if (checkpoint_path.empty())
        return;
    check_writable("checkpoint.path", checkpoint_path);
    // (the checkpoint of --resume is an input and the checkpoint path at once: meant so)
    if (same_file(checkpoint_path, s.output_path))
        fail("checkpoint.path", checkpoint_path, "is the output file");
    // The run overwrites its checkpoint and removes it when it ends: only a file this run
    // writes, or the checkpoint it continues. Anything else already there (an earlier run's
    // checkpoint, a packing, any file) is left alone, and the run does not start.
    struct stat st{};
    bool const there = ::lstat(checkpoint_path.c_str(), &st) == 0;
    if (there && !(!resume_from.empty() && same_file(checkpoint_path, resume_from)))
        fail("checkpoint.path", checkpoint_path,
             "a file is already there, and a run overwrites and removes only checkpoints it wrote itself or continues"
             " (an earlier run's checkpoint? continue it with sc_jam --resume " + checkpoint_path +
             "; else remove it or choose another checkpoint.path)");
}

} // namespace scjam
