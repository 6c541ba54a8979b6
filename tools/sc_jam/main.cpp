// sc_jam: JSON config in, one HDF5 packing out (docs/sc_jam.md).
//
//   sc_jam [CONFIG.json] [--output FILE] [--backend NAME] [--threads N] [--max-steps N] [--quiet] [--json]
//   sc_jam --resume CHECKPOINT [--output FILE] [--backend NAME] [--threads N] [--max-steps N]
//   sc_jam CONFIG.json --protocol bulk,shear         jam, then the quasistatic protocols
//   sc_jam --from PACKING.h5 --protocol bulk,shear --output RESPONSE.h5 [CONFIG.json]
//   sc_jam --print-default-config
//
// Exit codes: 0 converged and written; 3 written, not converged (or a protocol step not
// converged); 1 run failed; 2 bad command line or config (nothing written); 130 / 143 interrupted
// by SIGINT / SIGTERM: the jam leaves a checkpoint that --resume ends bit for bit as an
// uninterrupted run, the protocols leave nothing (docs/sc_jam.md has the whole story).
// A signal ignored when sc_jam starts (SIGINT in a script's background job) stays ignored.

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "backends.hpp"
#include "command_line.hpp"
#include "config.hpp"
#include "h5util.hpp"
#include "input.hpp"
#include "output.hpp"
#include "respond_from.hpp"
#include "response_io.hpp"
#include "signals.hpp"
#include "summary.hpp"
#include "scpack/core/error.hpp"
#include "scpack/version.hpp"

using namespace scjam;

int main(int argc, char** argv)
{
    bound_openmp_spinning(argv);
    CLI::App app{"sc_jam: a jammed packing of soft spherocylinders by FIRE minimisation, from a JSON config to an "
                 "HDF5 file. With no config, a small built-in default scene."};
    std::string config_path, output, backend, resume, from, protocols, targets, max_steps;
    int threads = -1;
    bool quiet = false, json_summary = false, print_default = false, print_reference = false;
    app.set_version_flag("--version", std::string("sc_jam ") + scpack::version);
    app.add_option("config", config_path, "JSON config (missing keys take their defaults)");
    CLI::Option* output_opt = app.add_option("-o,--output", output, "output HDF5 file (overrides output.path)");
    app.add_option("-b,--backend", backend, "backend: " + backend_names() + " (overrides execution.backend)");
    CLI::Option* threads_opt = app.add_option("-t,--threads", threads,
                   "OpenMP threads (overrides execution.threads; 0: OMP_NUM_THREADS, else the core count). "
                   "Idle threads spin 1000 rounds, then sleep (GOMP_SPINCOUNT=1000), unless GOMP_SPINCOUNT or "
                   "OMP_WAIT_POLICY is set");
    CLI::Option* max_steps_opt =
        app.add_option("--max-steps", max_steps, "step cap (overrides run.max_steps; reaching it: not_converged)");
    app.add_option("--resume", resume, "continue from a checkpoint (its stored config is used)");
    CLI::Option* protocol_opt = app.add_option(
        "--protocol", protocols, "protocols after the jam: bulk, shear (quasistatic), hessian (linear response) and/or spectrum, comma-separated (overrides protocol.run)");
    CLI::Option* targets_opt = app.add_option(
        "--target-p", targets,
        "target pressures after the jam: one (\"1e-4\"), a descending list (\"1e-2,1e-3\") or a ladder "
        "FROM:TO:PER_DECADE (\"1e-2:1e-7:2\") (overrides pressure.targets; with --from: from that packing)");
    app.add_option("--from", from,
                   "run the protocols on this packing file (written by sc_jam; only read) instead of jamming; its "
                   "stored config is used, CONFIG may give protocol, output and execution sections");
    app.add_flag("-q,--quiet", quiet, "no progress line and no summary");
    app.add_flag("--json", json_summary, "print the summary as one JSON object on stdout");
    app.add_flag("--print-default-config", print_default, "print the complete default config with a \"_doc\" per section");
    app.add_flag("--print-config-reference", print_reference, "print the config keys as a markdown table");
    app.footer(config_reference_text() +
               "\nExit codes: 0 converged; 3 written but not converged; 1 failed (diverged: nothing written); "
               "2 bad command line or config; 130 (SIGINT) or 143 (SIGTERM) interrupted: during the jam, at the "
               "next check window, with a checkpoint (checkpoint.path, else <output>.ckpt; continue with "
               "--resume) and no packing; during the protocols, nothing written (run them again).");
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

    std::string const command_line = command_line_of(argc, argv);

    ParsedConfig pc;
    Checkpoint ckpt;
    bool const resuming = !resume.empty();
    bool const responding = !from.empty();
    PackingFile from_file;
    std::string ckpt_path;
    try
    {
        if (responding && resuming)
            throw ConfigError("--from and --resume exclude each other");
        if (responding)
        {
            try
            {
                from_file = read_packing_file(from);
                read_stored_config(from, from_file.config_resolved, from_file.packing.size());
            }
            catch (InputError const& e)
            {
                throw ConfigError("--from " + std::string(e.what()));
            }
            pc = parse_config_over_stored(from_file.config_resolved, config_path.empty() ? "" : read_text(config_path),
                                          from);
            pc.given = from_file.config_given;
            if (output.empty())
                throw ConfigError("--from needs --output (the input file is never modified)");
        }
        else if (resuming)
        {
            if (!config_path.empty())
                throw ConfigError("--resume takes its config from the checkpoint: give no CONFIG");
            std::string given, resolved;
            try
            {
                ckpt = read_checkpoint(resume, given, resolved);
                pc = read_stored_config(resume, resolved, ckpt.packing.size());
            }
            catch (InputError const& e)
            {
                throw ConfigError("--resume " + std::string(e.what()));
            }
            pc.given = given;
        }
        else if (!config_path.empty())
            pc = parse_config(read_text(config_path), config_path);
        else
        {
            pc = parse_config("{}", "built-in default");
            pc.given = "{}";
        }
        if (output_opt->count() > 0 && output.empty()) // as output.path = "" (it wrote packing.h5)
            throw ConfigError("--output = \"\": must not be empty");
        if (!output.empty())
            pc.settings.output_path = output;
        if (!backend.empty())
            pc.settings.backend = backend;
        if (threads_opt->count() > 0)
        {
            if (threads < 0)
                throw ConfigError("--threads = " + std::to_string(threads) + ": must be >= 0");
            pc.settings.threads = threads;
        }
        if (max_steps_opt->count() > 0)
            pc.settings.set_params([&, n = parse_cli_integer("--max-steps", max_steps)](auto& p) { p.max_steps = n; });
        if (protocol_opt->count() > 0)
            pc.settings.protocol.run = parse_protocol_list(protocols, "--protocol");
        if (targets_opt->count() > 0)
            pc.settings.pressure.targets = parse_target_list(targets, "--target-p");
        if (responding)
        {
            if (pc.settings.protocol.run.empty() && pc.settings.pressure.targets.empty())
                throw ConfigError("--from needs --protocol bulk, shear, hessian, spectrum or a list of them (or protocol.run), or "
                                  "--target-p (or pressure.targets)");
            std::error_code ec;
            if (std::filesystem::equivalent(from, pc.settings.output_path, ec))
                throw ConfigError("--output " + pc.settings.output_path + " is the --from file: it is never modified");
        }
        validate_settings(pc.settings);
        Settings const& s = pc.settings;
        ckpt_path = s.checkpoint_path.empty() ? s.output_path + ".ckpt" : s.checkpoint_path;
        std::vector<std::string> inputs;
        if (!config_path.empty())
            inputs.push_back(config_path);
        if (responding)
            inputs.push_back(from);
        validate_paths(s, responding ? "" : ckpt_path, inputs, resume); // --from keeps no checkpoint
        if (responding && !s.pressure.targets.empty())
            ckpt_path.clear();
        pc.resolved = resolved_config(pc.settings);
    }
    catch (ConfigError const& e)
    {
        std::cerr << "sc_jam: config error: " << e.what() << "\n";
        return 2;
    }
    Settings const& s = pc.settings;
    BackendEntry const* be = find_backend(s.backend);
    install_interrupt_handlers();
    // A file-size limit (ulimit -f) would kill sc_jam with SIGXFSZ in the middle of a write;
    // ignored, the write fails with EFBIG instead, and sc_jam says so and cleans up.
    ::signal(SIGXFSZ, SIG_IGN);
    bool const searching = !s.pressure.targets.empty();
    if (responding && !searching)
        return respond_from(from_file, from, s, *be, command_line, quiet, json_summary);

    bool const live = !quiet && !json_summary && ::isatty(STDERR_FILENO);
    bool live_shown = false;
    long long step0 = resuming ? ckpt.resume.fire.step : 0;
    Hooks hooks;
    hooks.resume = resuming ? &ckpt : nullptr;
    hooks.start = responding ? &from_file.packing : nullptr; // --from with target pressures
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
    // A checkpoint that cannot be written (disk full, a file-size limit, the directory gone)
    // does not stop the run: a warning (once per run of failures), the previous checkpoint
    // stays as it was, and the packing may still be written at the end. ckpt_error: why the
    // latest write failed, empty when it did not.
    std::string ckpt_error;
    // The checkpoint file this run may remove when it ends: the one it last wrote, else the one
    // it continues (validate_paths saw to it that nothing else was at ckpt_path).
    FileId ckpt_owned = resuming ? file_id(resume) : FileId{};
    if (!ckpt_path.empty())
        hooks.write_checkpoint = [&](Checkpoint const& c) {
        HoldSignals hold; // a second signal cannot cut the checkpoint short
        bool const was_failing = !ckpt_error.empty();
        try
        {
            // never over a file this run did not write (another run's, or one put there by hand)
            if (file_id(ckpt_path) != ckpt_owned)
                throw WriteError("another file is there now, not the checkpoint this run wrote or continues: left as it "
                                 "is");
            ckpt_owned = write_checkpoint(ckpt_path, c, pc.given, pc.resolved, prov0);
            ckpt_error.clear();
            if (was_failing)
                std::cerr << (live_shown ? "\n" : "") << "sc_jam: checkpoint at step " << c.resume.fire.step
                          << " written to " << ckpt_path << " again\n";
        }
        catch (std::exception const& e)
        {
            ckpt_error = e.what();
            if (!was_failing && !interrupt_signal) // interrupted: the line on the interrupt says it
                std::cerr << (live_shown ? "\n" : "") << "sc_jam: warning: checkpoint at step " << c.resume.fire.step
                          << " not written to " << ckpt_path << ": " << ckpt_error
                          << "; the run goes on (further failures are not reported until one is written)\n";
        }
    };

    // Target pressures: each rung reached is written as it ends (with its protocols), so an
    // interrupted or failed ladder keeps the rungs before; a rung not reached writes nothing.
    int rungs_written = 0, rungs_unconverged = 0;
    std::vector<RungSummary> rung_summaries;
    std::string rung_failure;
    bool phi_limit = false;
    if (searching)
        hooks.rung = [&](Outcome const& ro, PressureRung const& rung) {
            std::string const path = rung_output_path(s, std::size_t(rung.index));
            if (live_shown)
                std::fprintf(stderr, "\n"), live_shown = false;
            rung_summaries.push_back({rung.search, path, 0});
            if (!rung.search.reached && !rung.search.jump)
            {
                std::ostringstream os;
                phi_limit = rung.search.message.find("phi_min") != std::string::npos;
                os << (phi_limit ? "pressure.phi_min = " : "pressure.targets = ")
                   << (phi_limit ? std::to_string(s.pressure.search.phi_min) : target_list_text(s.pressure.targets)) << ": target "
                   << rung.search.target << " (rung " << rung.index << ") not reached after "
                   << rung.search.trials.size() << " trials: " << rung.search.message << "; trials (phi p verdict):";
                for (auto const& t : rung.search.trials)
                    os << " " << t.phi << " " << t.p << " " << scpack::protocol::to_string(t.verdict) << ";";
                rung_failure = os.str();
                return;
            }
            Response rr;
            bool const respond_here = !s.protocol.run.empty();
            if (respond_here)
                rr = be->respond(s, ro.packing); // Interrupted and errors go to the handlers below
            HoldSignals hold;
            write_packing(path, ro, s, pc.given, pc.resolved, make_provenance(&ro, s, command_line),
                          respond_here ? &rr : nullptr, &rung);
            ++rungs_written;
            rungs_unconverged += unconverged_steps(rr) > 0;
            rung_summaries.back().unconverged_protocol_steps = unconverged_steps(rr);
            if (rung.search.jump) // written, and the ladder goes on (stderr also with --quiet: it is a warning)
                std::fprintf(stderr, "sc_jam: warning: rung %d (target %.4g): %s; %s holds that minimum\n", rung.index,
                             rung.search.target, rung.search.message.c_str(), path.c_str());
            if (!quiet) // stderr: also with --json, whose summary goes to stdout (a log of the ladder)
            {
                auto const& t = rung.search.trials.back();
                std::fprintf(stderr, "sc_jam: rung %d p %.4g (target %.4g) phi %.6f z %.3f dz %.4f: %zu trials, %lld steps, "
                             "%.1f s -> %s\n",
                             rung.index, t.p, rung.search.target, t.phi, t.z, t.dz, rung.search.trials.size(),
                             rung.search.steps, rung.search.wall_seconds, path.c_str());
            }
        };

    Outcome o;
    try
    {
        o = be->run(s, hooks);
    }
    catch (Interrupted const& e)
    {
        if (live_shown)
            std::fprintf(stderr, "\n");
        std::cerr << "sc_jam: interrupted by " << signal_name(e.signal) << " at step " << e.step;
        if (e.checkpoint && ckpt_error.empty())
            std::cerr << "; checkpoint written to " << ckpt_path << " (continue with sc_jam --resume " << ckpt_path
                      << ")";
        else if (e.checkpoint)
            std::cerr << "; the checkpoint could not be written to " << ckpt_path << " (" << ckpt_error
                      << "): an earlier checkpoint there, if any, is still a valid resume point";
        std::cerr << "\n";
        return 128 + e.signal;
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
    if (searching && !o.searches.empty())
    {
        if (!s.checkpoint_keep && ckpt_owned.exists() && file_id(ckpt_path) == ckpt_owned)
            ::unlink(ckpt_path.c_str());
        note_late_signal("the pressure search");
        if (json_summary || !quiet)
            print_search_summary(o, rung_summaries, json_summary);
        if (!rung_failure.empty())
        {
            std::cerr << "sc_jam: " << rung_failure << " (" << rungs_written << " rung file"
                      << (rungs_written == 1 ? "" : "s") << " written before it)\n";
            return phi_limit ? 2 : 3; // a target below pressure.phi_min is a request that cannot be met
        }
        return rungs_unconverged == 0 ? 0 : 3;
    }
    // the protocols start from the packing exactly as the file holds it (as --from would)
    Response response;
    bool const respond = !s.protocol.run.empty() && r.status == scpack::minimize::Status::converged;
    if (respond)
    {
        try
        {
            response = be->respond(s, o.packing);
        }
        catch (Interrupted const& e)
        {
            report_protocols_interrupted(e);
            return 128 + e.signal;
        }
        catch (std::exception const& e)
        {
            std::cerr << "sc_jam: protocols failed: " << e.what() << "; no packing written\n";
            return 1;
        }
    }
    try
    {
        HoldSignals hold;
        write_packing(s.output_path, o, s, pc.given, pc.resolved, make_provenance(&o, s, command_line),
                      respond ? &response : nullptr);
    }
    catch (std::exception const& e)
    {
        std::cerr << "sc_jam: cannot write " << s.output_path << ": " << e.what() << "\n";
        std::error_code ec;
        if (std::filesystem::is_regular_file(ckpt_path, ec))
            std::cerr << "sc_jam: the checkpoint " << ckpt_path << " is kept (continue with sc_jam --resume "
                      << ckpt_path << ")\n";
        return 1;
    }
    if (!s.checkpoint_keep && ckpt_owned.exists() && file_id(ckpt_path) == ckpt_owned)
        ::unlink(ckpt_path.c_str()); // only while it is still the file this run wrote or continued
    note_late_signal(respond ? "the protocols" : "the jam's last check window");
    bool const converged = r.status == scpack::minimize::Status::converged && unconverged_steps(response) == 0;
    if (json_summary || !quiet)
        print_jam_summary(o, s, respond ? &response : nullptr, json_summary);
    return converged ? 0 : 3;
}
