// sc_jam: JSON config in, one HDF5 packing out (README.md, "sc_jam").
//
//   sc_jam [CONFIG.json] [--output FILE] [--backend NAME] [--threads N] [--quiet] [--json]
//   sc_jam --resume CHECKPOINT [--output FILE] [--backend NAME] [--threads N]
//   sc_jam --print-default-config
//
// Exit codes: 0 converged and written; 3 written, status not converged (not_converged,
// stalled, unjammed); 1 run failed (diverged: nothing written; or an I/O error); 2 bad
// command line or config (nothing written).

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "backends.hpp"
#include "config.hpp"
#include "h5util.hpp"
#include "output.hpp"
#include "scpack/core/error.hpp"

namespace
{

using namespace scjam;

std::string read_text(std::string const& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw ConfigError(path + ": cannot read the config file");
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

std::string fmt(double v, int prec = 6)
{
    char b[64];
    std::snprintf(b, sizeof b, "%.*g", prec, v);
    return b;
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"sc_jam: a jammed packing of soft spherocylinders by FIRE minimisation, from a JSON config to an "
                 "HDF5 file. With no config, a small built-in default scene."};
    std::string config_path, output, backend, resume;
    int threads = -1;
    bool quiet = false, json_summary = false, print_default = false, print_reference = false;
    app.add_option("config", config_path, "JSON config (missing keys take their defaults)");
    app.add_option("-o,--output", output, "output HDF5 file (overrides output.path)");
    app.add_option("-b,--backend", backend, "backend: " + backend_names() + " (overrides execution.backend)");
    app.add_option("-t,--threads", threads, "threads (overrides execution.threads; 0: backend default)");
    app.add_option("--resume", resume, "continue from a checkpoint (its stored config is used)");
    app.add_flag("-q,--quiet", quiet, "no progress line and no summary");
    app.add_flag("--json", json_summary, "print the summary as one JSON object on stdout");
    app.add_flag("--print-default-config", print_default, "print the complete default config with a \"_doc\" per section");
    app.add_flag("--print-config-reference", print_reference, "print the config keys as a markdown table");
    app.footer(config_reference_text() +
               "\nExit codes: 0 converged; 3 written but not converged; 1 failed (diverged: nothing written); "
               "2 bad command line or config.");
    try
    {
        app.parse(argc, argv);
    }
    catch (CLI::ParseError const& e)
    {
        int const rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    }
    if (print_default)
    {
        std::cout << default_config(true) << "\n";
        return 0;
    }
    if (print_reference)
    {
        std::cout << config_reference_markdown();
        return 0;
    }

    std::string command_line;
    for (int i = 0; i < argc; ++i)
        command_line += (i ? " " : "") + std::string(argv[i]);

    ParsedConfig pc;
    Checkpoint ckpt;
    bool const resuming = !resume.empty();
    try
    {
        if (resuming)
        {
            if (!config_path.empty())
                throw ConfigError("--resume takes its config from the checkpoint: give no CONFIG");
            std::string given, resolved;
            try
            {
                ckpt = read_checkpoint(resume, given, resolved);
            }
            catch (std::exception const& e)
            {
                throw ConfigError("--resume " + resume + ": " + e.what());
            }
            pc = parse_config(resolved, resume);
            pc.given = given;
        }
        else if (!config_path.empty())
            pc = parse_config(read_text(config_path), config_path);
        else
        {
            pc = parse_config("{}", "built-in default");
            pc.given = "{}";
        }
        if (!output.empty())
            pc.settings.output_path = output;
        if (!backend.empty())
            pc.settings.backend = backend;
        if (threads >= 0)
            pc.settings.threads = threads;
        validate_settings(pc.settings);
        pc.resolved = resolved_config(pc.settings);
    }
    catch (ConfigError const& e)
    {
        std::cerr << "sc_jam: config error: " << e.what() << "\n";
        return 2;
    }
    Settings const& s = pc.settings;
    std::string const ckpt_path = s.checkpoint_path.empty() ? s.output_path + ".ckpt" : s.checkpoint_path;
    BackendEntry const* be = find_backend(s.backend);

    bool const live = !quiet && !json_summary && ::isatty(STDERR_FILENO);
    bool live_shown = false;
    long long step0 = resuming ? ckpt.resume.fire.step : 0;
    Hooks hooks;
    hooks.resume = resuming ? &ckpt : nullptr;
    hooks.progress = [&](scpack::minimize::Progress const& p) {
        if (!live || p.elapsed < 2.0)
            return;
        double const sps = p.elapsed > 0 ? double(p.step - step0) / p.elapsed : 0;
        std::fprintf(stderr, "\r  step %lld  E/N %.6e  max|F| %.3e  %.0f steps/s  %.1f s   ", p.step,
                     p.energy_per_particle, p.max_force, sps, p.elapsed);
        std::fflush(stderr);
        live_shown = true;
    };
    Provenance prov0 = make_provenance(nullptr, s, command_line);
    hooks.write_checkpoint = [&](Checkpoint const& c) {
        write_checkpoint(ckpt_path, c, pc.given, pc.resolved, prov0);
    };

    Outcome o;
    try
    {
        o = be->run(s, hooks);
    }
    catch (std::exception const& e)
    {
        if (live_shown)
            std::fprintf(stderr, "\n");
        std::cerr << "sc_jam: run failed: " << e.what() << "\n";
        return 1;
    }
    if (live_shown)
        std::fprintf(stderr, "\n");
    auto const& r = o.result;
    if (r.status == scpack::minimize::Status::diverged)
    {
        std::cerr << "sc_jam: diverged after " << r.steps << " steps: " << r.message
                  << "; no packing written (try a smaller run.dt or fire.dt_max)\n";
        return 1;
    }
    try
    {
        write_packing(s.output_path, o, s, pc.given, pc.resolved, make_provenance(&o, s, command_line));
    }
    catch (std::exception const& e)
    {
        std::cerr << "sc_jam: cannot write " << s.output_path << ": " << e.what() << "\n";
        return 1;
    }
    if (!s.checkpoint_keep)
    {
        std::error_code ec;
        std::filesystem::remove(ckpt_path, ec);
    }
    bool const converged = r.status == scpack::minimize::Status::converged;
    auto const& ob = o.obs;
    if (json_summary)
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
        std::cout << j.dump() << "\n";
    }
    else if (!quiet)
    {
        std::cout << "sc_jam: " << scpack::minimize::to_string(r.status) << " (" << r.message << ")\n"
                  << "  steps " << r.steps << ", " << fmt(o.wall_seconds_total, 3) << " s ("
                  << fmt(r.steps_per_second, 4) << " steps/s, " << o.backend_name << ", " << o.device << ")\n"
                  << "  N " << ob.n << ", phi " << fmt(ob.phi, 5) << ", N_c " << ob.contacts << ", N_r " << ob.rattlers
                  << "\n"
                  << "  z " << fmt(ob.z, 5) << ", f " << fmt(ob.f, 4) << ", z_c " << fmt(ob.z_c, 5) << ", dz "
                  << fmt(ob.dz, 4) << "\n"
                  << "  p " << fmt(ob.p, 5) << ", E/N " << fmt(ob.energy_per_particle, 5) << " (exact geometry "
                  << fmt(o.obs_exact.energy_per_particle, 5) << ")\n"
                  << "  written " << s.output_path << "\n";
    }
    return converged ? 0 : 3;
}
