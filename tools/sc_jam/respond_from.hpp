#pragma once
// sc_jam's front-end helpers beside main.cpp (respond_from.cpp).

#include <string>

#include "backends.hpp"
#include "input.hpp"
#include "settings.hpp"

namespace scjam
{

// The text of a config file; ConfigError when it cannot be read.
std::string read_text(std::string const& path);

// An integer option's text as a long long, refused (ConfigError naming `field` and the text)
// when it is not one or out of range: CLI11 clamped --max-steps 99999999999999999999.
long long parse_cli_integer(std::string const& field, std::string const& text);

// sc_jam --from with protocols only: the protocols on `in`, written as a copy of the file with
// /response. Returns sc_jam's exit code.
int respond_from(PackingFile const& in, std::string const& from, Settings const& s, BackendEntry const& be,
                 std::string const& command_line, bool quiet, bool json_summary);

} // namespace scjam
