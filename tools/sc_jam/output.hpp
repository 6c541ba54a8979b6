#pragma once
// sc_jam's HDF5 files: the packing (layout in docs/file_format.md) and the checkpoint.
// Both are built in memory and written whole (atomic_file.hpp). Their readers: input.hpp.

#include <string>

#include "atomic_file.hpp" // FileId
#include "input.hpp" // read_checkpoint, for the callers that include this header
#include "settings.hpp"

namespace scjam
{

struct Provenance
{
    std::string scpack_version, git_revision, backend, device, host, date, command_line;
    int threads = 0;
};

Provenance make_provenance(Outcome const* o, Settings const& s, std::string const& command_line);

// With `response`: its /response group too (the protocols run on this packing); with `rung`,
// its /pressure group (a packing at a target pressure).
void write_packing(std::string const& path, Outcome const& o, Settings const& s, std::string const& config_given,
                   std::string const& config_resolved, Provenance const& prov, Response const* response = nullptr,
                   PressureRung const* rung = nullptr);

// The file of rung k of pressure.targets: output.path for a single target, else
// "<output.path without .h5>.rungKK.h5" (KK: k with two digits at least).
std::string rung_output_path(Settings const& s, std::size_t k);

// Returns the identity of the file written: the run removes at its end only a checkpoint
// that is still this file.
FileId write_checkpoint(std::string const& path, Checkpoint const& c, std::string const& config_given,
                        std::string const& config_resolved, Provenance const& prov);

} // namespace scjam
