#pragma once
// The response of sc_jam's protocols in HDF5 (README.md, "HDF5 layout", response/), their
// fits, and the reader of a packing file that `--from` starts from.

#include <hdf5.h>

#include <string>
#include <vector>

#include "response.hpp"
#include "scpack/analysis/modulus_fit.hpp"
#include "scpack/packing.hpp"

namespace scjam
{

// K, K_s (bulk) or mu, mu_s (shear) of a series.
scpack::analysis::ModulusFit fit_series(scpack::protocol::ResponseSeries const& s);

// Write /response into an open file (a group per protocol).
void write_response(hid_t file, Response const& r, ProtocolSettings const& p);

// A packing written by sc_jam, as --from reads it. Throws h5::Error naming the file and
// the dataset for anything else (a checkpoint, a foreign or newer file, wrong shapes,
// non-finite numbers).
struct PackingFile
{
    scpack::Packing<double> packing;
    std::string config_given, config_resolved;
};
PackingFile read_packing_file(std::string const& path);

// Copy `input` to a temporary file beside `output`, replace its /response with r, rename it
// into place. The input is only read.
void write_response_copy(std::string const& input, std::string const& output, Response const& r,
                         ProtocolSettings const& p, std::string const& command_line);

} // namespace scjam
