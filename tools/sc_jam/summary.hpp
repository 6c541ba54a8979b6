#pragma once
// sc_jam's summaries on stdout: one JSON object (--json) or a few readable lines.

#include <string>

#include "settings.hpp"

namespace scjam
{

// Protocol steps of `r` that did not converge (their stresses carry the minimiser's error).
long long unconverged_steps(Response const& r);

// A jam's result; `response`: its protocols, or null when they did not run.
void print_jam_summary(Outcome const& o, Settings const& s, Response const* response, bool json);

// The protocols of `sc_jam --from`, run on the packing `from` and written to `output`.
// One rung of a pressure search as the summary shows it.
struct RungSummary
{
    scpack::protocol::TargetResult search;
    std::string output; // its file (written when reached)
    long long unconverged_protocol_steps = 0;
};
void print_search_summary(Outcome const& o, std::vector<RungSummary> const& rungs, bool json);

void print_response_summary(Response const& r, std::string const& from, std::string const& output, bool json);

} // namespace scjam
