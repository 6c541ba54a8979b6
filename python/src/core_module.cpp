// scpack._core: sc_jam's own code paths (tools/sc_jam: parse_config, the backend registry's
// run and respond, the fits, the file writers) called from Python, so that a packing jammed
// from Python is the one `sc_jam` writes for the same config, seed and thread count, bit for
// bit. The Python face is scpack/core.py; this module stays private (names may change).
//
// The GIL is released during a run. SIGINT (Ctrl-C, a notebook's interrupt) is taken over for
// the run's duration, as sc_jam does it: the run stops at its next check window and Python
// gets KeyboardInterrupt; nothing is kept (from Python there is no checkpoint to resume).

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <signal.h>

#include <optional>
#include <sstream>
#include <string>

#include "backends.hpp"
#include "config.hpp"
#include "output.hpp"
#include "records.hpp"
#include "response_io.hpp"
#include "scpack/version.hpp"

namespace py = pybind11;
using namespace scjam;

namespace
{

extern "C" void on_sigint(int sig)
{
    if (!interrupt_signal)
        interrupt_signal = sig;
}

// SIGINT handled by sc_jam's flag while a run is in flight (main thread only: elsewhere
// Python's handler stays and the run cannot be interrupted). Restores Python's handler after.
class SigintDuringRun
{
  public:
    SigintDuringRun()
    {
        interrupt_signal = 0;
        if (!py::module_::import("threading").attr("current_thread")().is(
                py::module_::import("threading").attr("main_thread")()))
            return;
        struct sigaction sa{};
        sa.sa_handler = on_sigint;
        ::sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESTART;
        installed_ = ::sigaction(SIGINT, &sa, &old_) == 0;
    }
    ~SigintDuringRun()
    {
        if (installed_)
            ::sigaction(SIGINT, &old_, nullptr);
        interrupt_signal = 0;
    }
    SigintDuringRun(SigintDuringRun const&) = delete;
    SigintDuringRun& operator=(SigintDuringRun const&) = delete;

  private:
    struct sigaction old_{};
    bool installed_ = false;
};

[[noreturn]] void raise_keyboard_interrupt()
{
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
}

// A parsed config: what sc_jam holds after its command line (the overrides applied, validated).
struct Config
{
    ParsedConfig pc;
};

// One jam: its settings, outcome and (where the protocols ran) response; enough to write the
// file sc_jam writes.
struct Jam
{
    ParsedConfig pc;
    Outcome outcome;
    std::optional<Response> response;
    Provenance provenance;
};

// The protocols on a packing file (sc_jam --from): the response and its settings.
struct FileResponse
{
    ParsedConfig pc;
    Response response;
    std::string from;
};

std::string const kCommandLine = "scpack (Python) " + std::string(scpack::version);

// Apply the keyword overrides as sc_jam applies its command-line options, then validate.
void apply_overrides(ParsedConfig& pc, int threads, long long max_steps, std::string const& protocols)
{
    if (threads >= 0)
        pc.settings.threads = threads;
    if (max_steps > 0)
        pc.settings.set_params([&](auto& p) { p.max_steps = max_steps; });
    if (!protocols.empty())
        pc.settings.protocol.run = parse_protocol_list(protocols, "protocols");
    validate_settings(pc.settings);
    // a ladder writes a file per rung as it goes (sc_jam's rung hook); these entry points return
    // one packing, so they refuse targets rather than hand back the last rung as if it were all
    if (!pc.settings.pressure.targets.empty())
        throw ConfigError("pressure.targets = \"" + target_list_text(pc.settings.pressure.targets) +
                          "\": target pressures are run by sc_jam (--target-p or pressure.targets), not by "
                          "scpack.jam or respond");
    pc.resolved = resolved_config(pc.settings);
}

BackendEntry const& backend_of(Settings const& s)
{
    BackendEntry const* be = find_backend(s.backend);
    if (!be) // parse_config checks execution.backend; this is only a guard
        throw ConfigError("execution.backend: '" + s.backend + "' is not built (" + backend_names() + ")");
    return *be;
}

Response respond_with(BackendEntry const& be, Settings const& s, scpack::Packing<double> const& start)
{
    SigintDuringRun guard;
    try
    {
        py::gil_scoped_release nogil;
        return be.respond(s, start);
    }
    catch (Interrupted const&)
    {
        raise_keyboard_interrupt();
    }
}

Jam jam(Config const& cfg, int threads, long long max_steps, std::string const& protocols)
{
    Jam j;
    j.pc = cfg.pc;
    apply_overrides(j.pc, threads, max_steps, protocols);
    Settings const& s = j.pc.settings;
    BackendEntry const& be = backend_of(s);
    {
        SigintDuringRun guard;
        try
        {
            py::gil_scoped_release nogil;
            j.outcome = be.run(s, Hooks{});
        }
        catch (Interrupted const&)
        {
            raise_keyboard_interrupt();
        }
    }
    auto const& r = j.outcome.result;
    if (r.status == scpack::minimize::Status::diverged)
        throw std::runtime_error("diverged after " + std::to_string(r.steps) + " steps: " + r.message +
                                 " (try a smaller run.dt or fire.dt_max)");
    // the protocols as sc_jam runs them after a jam: on the converged packing as it is
    if (!s.protocol.run.empty() && r.status == scpack::minimize::Status::converged)
        j.response = respond_with(be, s, j.outcome.packing);
    j.provenance = make_provenance(&j.outcome, s, kCommandLine);
    return j;
}

// The protocols on a jam's packing: its stored config with `overrides` (protocol, output and
// execution sections only), as sc_jam --from reads it from the jam's file.
Jam respond_jam(Jam const& in, std::string const& overrides, int threads, std::string const& protocols)
{
    Jam j = in;
    j.pc = parse_config_over_stored(in.pc.resolved, overrides, "the packing's config");
    j.pc.given = in.pc.given;
    apply_overrides(j.pc, threads, 0, protocols);
    if (j.pc.settings.protocol.run.empty())
        throw ConfigError("protocols: give bulk, shear and/or hessian (or protocol.run)");
    j.response = respond_with(backend_of(j.pc.settings), j.pc.settings, j.outcome.packing);
    return j;
}

FileResponse respond_file(std::string const& path, std::string const& overrides, int threads,
                          std::string const& protocols)
{
    PackingFile in;
    try
    {
        in = read_packing_file(path);
    }
    catch (std::exception const& e)
    {
        throw ConfigError(e.what());
    }
    FileResponse fr;
    fr.from = path;
    fr.pc = parse_config_over_stored(in.config_resolved, overrides, path);
    fr.pc.given = in.config_given;
    apply_overrides(fr.pc, threads, 0, protocols);
    if (fr.pc.settings.protocol.run.empty())
        throw ConfigError("protocols: give bulk, shear and/or hessian (or protocol.run)");
    fr.response = respond_with(backend_of(fr.pc.settings), fr.pc.settings, in.packing);
    return fr;
}

} // namespace

PYBIND11_MODULE(_core, m)
{
    m.doc() = "scpack's compiled core: sc_jam's run and protocols (private; use scpack.jam and scpack.respond)";
    m.attr("version") = scpack::version;
    py::register_exception_translator([](std::exception_ptr p) {
        try
        {
            if (p)
                std::rethrow_exception(p);
        }
        catch (ConfigError const& e)
        {
            PyErr_SetString(PyExc_ValueError, e.what());
        }
    });

    py::class_<Config>(m, "Config")
        .def_property_readonly("given", [](Config const& c) { return c.pc.given; })
        .def_property_readonly("resolved", [](Config const& c) { return c.pc.resolved; });
    m.def(
        "parse_config",
        [](std::string const& text, std::string const& origin) {
            Config c;
            c.pc = parse_config(text, origin); // given: the text as sc_jam stores it (normalised)
            return c;
        },
        py::arg("text"), py::arg("origin"), "Parse and validate a config (JSON text); ValueError naming the key");
    m.def("default_config", &default_config, py::arg("with_doc") = false);
    m.def("backends", &backend_names);

    py::class_<Jam>(m, "Jam")
        .def_property_readonly("status",
                               [](Jam const& j) { return scpack::minimize::to_string(j.outcome.result.status); })
        .def_property_readonly("has_response", [](Jam const& j) { return j.response.has_value(); })
        .def("record",
             [](Jam const& j) {
                 return scpack_py::packing_record(j.outcome, j.pc.settings, j.pc.given, j.pc.resolved, j.provenance,
                                                  j.response ? &*j.response : nullptr)
                     .triple();
             })
        .def(
            "save",
            [](Jam const& j, std::string const& path) {
                // as sc_jam --output: the stored config names the file it is in
                Settings s = j.pc.settings;
                s.output_path = path;
                write_packing(path, j.outcome, s, j.pc.given, resolved_config(s), j.provenance,
                              j.response ? &*j.response : nullptr);
            },
            py::arg("path"));
    m.def("jam", &jam, py::arg("config"), py::arg("threads") = -1, py::arg("max_steps") = 0,
          py::arg("protocols") = "");
    m.def("respond_jam", &respond_jam, py::arg("jam"), py::arg("overrides") = "", py::arg("threads") = -1,
          py::arg("protocols") = "");

    py::class_<FileResponse>(m, "FileResponse")
        .def("record",
             [](FileResponse const& r) {
                 return scpack_py::response_record(r.response, r.pc.settings.protocol, {r.from, kCommandLine});
             })
        .def(
            "save",
            [](FileResponse const& r, std::string const& path) {
                write_response_copy(r.from, path, r.response, r.pc.settings.protocol, kCommandLine);
            },
            py::arg("path"));
    m.def("respond_file", &respond_file, py::arg("path"), py::arg("overrides") = "", py::arg("threads") = -1,
          py::arg("protocols") = "");
}
