#pragma once
// sc_jam's JSON configuration: the table of keys (type, default, doc), parsing with full
// validation, and the default config with its documentation.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "settings.hpp"

namespace scjam
{

// A bad config: `what()` is one line naming the field and the value. sc_jam exits with 2.
struct ConfigError : std::runtime_error
{
    using std::runtime_error::runtime_error;
};

struct ParsedConfig
{
    Settings settings;
    std::string given;    // the config as given (JSON text, "{}" for the built-in default)
    std::string resolved; // every key with its value, defaults filled in (JSON text)
};

// A config's bounds, checked before it is parsed (and, for a file, before it is read whole).
inline constexpr std::size_t kMaxConfigBytes = std::size_t(4) << 20;
inline constexpr int kMaxConfigDepth = 64;

// Parse and validate a config (JSON text). `origin` names it in messages. Refused before
// parsing: more than kMaxConfigBytes or nested deeper than kMaxConfigDepth; and a key given
// twice in one object.
ParsedConfig parse_config(std::string const& text, std::string const& origin);

// The complete default config; with_doc adds a "_doc" object to each section.
std::string default_config(bool with_doc);

// A markdown table of every key (docs/config_reference.md), and the --help epilog.
std::string config_reference_markdown();
std::string config_reference_text();

// The resolved config of settings (JSON text).
std::string resolved_config(Settings const& s);

// protocol.run's syntax ("bulk,shear"), for --protocol; `field` names it in messages.
ProtocolList parse_protocol_list(std::string const& text, std::string const& field);

// pressure.targets' syntax ("1e-4", "1e-2,1e-3", "1e-2:1e-7:2"), for --target-p; and the
// targets as the resolved config writes them (comma-separated).
std::vector<double> parse_target_list(std::string const& text, std::string const& field);
std::string target_list_text(std::vector<double> const& targets);

// --from: the packing file's stored (resolved) config with `overrides` (a JSON object holding
// only protocol, pressure, output and execution sections; empty: none) merged over it. The
// stored pressure.targets is not carried over: --from searches only for targets given now.
ParsedConfig parse_config_over_stored(std::string const& stored_resolved, std::string const& overrides,
                                      std::string const& origin);

// Re-check settings changed after parsing (command-line overrides); throws ConfigError.
// Values only: the filesystem is validate_paths' job.
void validate_settings(Settings const& s);

// The files a run will write, checked before it starts (after the command-line overrides):
// output.path and `checkpoint_path` (empty: none, the protocols of --from) are new names or
// regular files (never a directory, device, FIFO, socket or symbolic link), their directories
// exist and are writable, the checkpoint is not the output, neither output is one of `inputs`
// (the config file, --from's packing), and nothing is at `checkpoint_path` yet unless it is
// `resume_from`, the checkpoint this run continues. Throws ConfigError.
void validate_paths(Settings const& s, std::string const& checkpoint_path, std::vector<std::string> const& inputs,
                    std::string const& resume_from = "");

} // namespace scjam
