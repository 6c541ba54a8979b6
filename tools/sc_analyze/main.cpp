// sc_analyze PATH... --output analysis.json [--include-unconverged] [--quiet]
//
// Reads packing files that sc_jam wrote, recomputes each packing's observables from its stored
// contacts, refits its moduli, fits across packings per aspect ratio and across aspect ratios,
// and writes one JSON file (README.md beside this file). Exit codes: 0 written; 2 bad command
// line (an output that is an input, or not a regular file), or no usable packing left
// (nothing written); 1 the output could not be written.

#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "../sc_jam/atomic_file.hpp"
#include "../sc_jam/command_line.hpp"
#include "alpha_fits.hpp"
#include "collapses.hpp"
#include "density_of_states.hpp"
#include "find_inputs.hpp"
#include "packing_file.hpp"
#include "packing_stats.hpp"
#include "report.hpp"
#include "summary.hpp"
#include "scpack/version.hpp"

namespace
{

using namespace scanalyze;

void skip(Analysis& a, std::string const& path, std::string const& reason_line)
{
    std::cerr << "sc_analyze: skipped " << reason_line << "\n";
    a.skipped.push_back({path, reason_line});
}

// Warns (stderr and the JSON's warnings) where the recomputed z or p is not the file's own.
void cross_check(Analysis& a, PackingStats const& s)
{
    auto warn = [&](char const* name, double mine, double theirs, double rel) {
        char buf[512];
        std::snprintf(buf, sizeof buf, "%s: recomputed %s = %.17g differs from /observables/%s = %.17g (relative %.3g > %.0e)",
                      s.path.c_str(), name, mine, name, theirs, rel, cross_check_tol);
        std::cerr << "sc_analyze: warning: " << buf << "\n";
        a.warnings.push_back(buf);
    };
    if (s.file_z && s.z_rel_diff > cross_check_tol)
        warn("z", s.z, *s.file_z, s.z_rel_diff);
    if (s.file_p && s.p_rel_diff > cross_check_tol)
        warn("p", s.p, *s.file_p, s.p_rel_diff);
    if (!s.file_z || !s.file_p)
    {
        std::string const w = s.path + ": no /observables/z or /observables/p: not cross-checked";
        std::cerr << "sc_analyze: warning: " << w << "\n";
        a.warnings.push_back(w);
    }
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"sc_analyze: observables, moduli and fits over packings that sc_jam wrote (tools/sc_analyze/README.md)"};
    std::vector<std::string> paths;
    std::string output;
    bool quiet = false, include_unconverged = false;
    app.add_option("paths", paths, "packing files, or folders searched recursively for *.h5")->required();
    app.add_option("-o,--output", output, "the JSON file to write (atomically)")->required();
    app.add_flag("--include-unconverged", include_unconverged,
                 "keep packings whose /run status is not converged (skipped by default)");
    app.add_flag("-q,--quiet", quiet, "print no summary on stdout");
    app.set_version_flag("--version", std::string("sc_analyze ") + scpack::version);
    try
    {
        app.parse(argc, argv);
    }
    catch (CLI::CallForHelp const& e)
    {
        return app.exit(e);
    }
    catch (CLI::CallForVersion const& e)
    {
        return app.exit(e);
    }
    catch (CLI::ParseError const& e)
    {
        std::cerr << "sc_analyze: " << e.what() << " (sc_analyze --help)\n";
        return 2;
    }

    Analysis a;
    a.command_line = scjam::command_line_of(argc, argv);
    a.inputs = paths;
    a.include_unconverged = include_unconverged;

    Inputs const in = find_inputs(paths);
    // The output is never one of the inputs (by identity: another name for the same file, or a
    // file found in a given folder) and never anything but a new name or a regular file.
    if (std::string const why = scjam::unfit_target(output); !why.empty())
    {
        std::cerr << "sc_analyze: --output " << output << ": " << why << "; nothing written\n";
        return 2;
    }
    if (scjam::FileId const out_id = scjam::file_id(output); out_id.exists())
        for (auto const& path : in.files)
            if (scjam::file_id(path) == out_id)
            {
                std::cerr << "sc_analyze: --output " << output << " is an input (" << path
                          << "): inputs are never overwritten; nothing written\n";
                return 2;
            }
    for (auto const& p : in.problems)
        std::cerr << "sc_analyze: " << p << "\n", a.warnings.push_back(p);
    a.files_found = in.files.size();
    for (auto const& path : in.files)
    {
        try
        {
            PackingFile const f = read_packing_file(path);
            if (f.status != "converged" && !include_unconverged)
            {
                skip(a, path, path + ": /run status '" + f.status + "', not converged (--include-unconverged keeps it)");
                continue;
            }
            a.packings.push_back(compute_stats(f));
            cross_check(a, a.packings.back());
        }
        catch (ReadError const& e)
        {
            skip(a, path, e.what());
        }
        catch (std::exception const& e) // anything else the reader met (allocation, HDF5 internals)
        {
            skip(a, path, path + ": " + e.what());
        }
    }
    if (a.packings.empty())
    {
        std::cerr << "sc_analyze: no usable packing (" << a.files_found << " file(s) found, " << a.skipped.size()
                  << " skipped); nothing written\n";
        return 2;
    }
    a.groups = fit_by_alpha(a.packings);
    a.across = fit_across_alpha(a.groups);
    a.collapses = fit_collapses(a.packings);
    a.dos = density_of_states(a.packings);
    // a file-size limit fails the write (EFBIG, reported) instead of killing sc_analyze mid-write
    std::signal(SIGXFSZ, SIG_IGN);
    try
    {
        scjam::write_file_atomic(output, to_json(a).dump(2) + "\n"); // whole, or the name untouched
    }
    catch (std::exception const& e)
    {
        std::cerr << "sc_analyze: cannot write " << output << ": " << e.what() << "\n";
        return 1;
    }
    if (!quiet)
        print_summary(std::cout, a, output);
    return 0;
}
