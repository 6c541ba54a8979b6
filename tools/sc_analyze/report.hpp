#pragma once
// The analysis as one JSON document (every field: tools/sc_analyze/README.md); main.cpp writes
// it through scjam::write_file_atomic (tools/sc_jam/atomic_file.hpp).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "alpha_fits.hpp"
#include "collapses.hpp"
#include "density_of_states.hpp"
#include "packing_stats.hpp"

namespace scanalyze
{

struct Skipped
{
    std::string path, reason;
};

struct Analysis
{
    std::string command_line;
    std::vector<std::string> inputs; // the PATHs as given
    bool include_unconverged = false;
    std::size_t files_found = 0;
    std::vector<Skipped> skipped;
    std::vector<std::string> warnings;
    std::vector<PackingStats> packings;
    std::vector<AlphaGroup> groups;
    AcrossAlpha across;
    std::vector<Collapse> collapses;
    DensityOfStates dos;
};

nlohmann::json to_json(Analysis const& a);


} // namespace scanalyze
