// sc_jam's two helpers that are not the jam itself: reading a config file, and --from with
// protocols only (main.cpp).

#include "respond_from.hpp"

#include <fstream>
#include <iostream>
#include <sstream>

#include "config.hpp"
#include "response_io.hpp"
#include "signals.hpp"
#include "summary.hpp"

namespace scjam
{

std::string read_text(std::string const& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw ConfigError(path + ": cannot read the config file");
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

// sc_jam --from: the protocols on a packing file, written as a copy of it with /response.
int respond_from(PackingFile const& in, std::string const& from, Settings const& s, BackendEntry const& be,
                 std::string const& command_line, bool quiet, bool json_summary)
{
    Response r;
    try
    {
        r = be.respond(s, in.packing);
    }
    catch (Interrupted const& e)
    {
        report_protocols_interrupted(e);
        return 128 + e.signal;
    }
    catch (std::exception const& e)
    {
        std::cerr << "sc_jam: --from " << from << ": " << e.what() << "\n";
        return 1;
    }
    try
    {
        HoldSignals hold;
        write_response_copy(from, s.output_path, r, s.protocol, command_line);
    }
    catch (std::exception const& e)
    {
        std::cerr << "sc_jam: cannot write " << s.output_path << ": " << e.what() << "\n";
        return 1;
    }
    note_late_signal("the protocols");
    bool const ok = unconverged_steps(r) == 0;
    if (json_summary || !quiet)
        print_response_summary(r, from, s.output_path, json_summary);
    return ok ? 0 : 3;
}

} // namespace scjam
