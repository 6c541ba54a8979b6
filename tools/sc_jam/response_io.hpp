#pragma once
// The response of sc_jam's protocols in HDF5 (docs/file_format.md, response/), their
// fits, and the copy of a packing that `--from` writes (its reader: input.hpp).

#include <hdf5.h>

#include <string>
#include <vector>

#include "input.hpp" // read_packing_file, for the callers that include this header
#include "response.hpp"
#include "scpack/analysis/modulus_fit.hpp"

namespace scjam
{

// K, K_s (bulk) or mu, mu_s (shear) of a series.
scpack::analysis::ModulusFit fit_series(scpack::protocol::ResponseSeries const& s);

// r.hessian and r.spectrum from r.hessian_start where the backend filled it (r.has_hessian,
// r.has_spectrum): the stiffness matrix, the moduli and the spectrum of linear_response/ under
// the run's contact law.
void complete_hessian(Response& r, Settings const& s);

// Write /response into an open file (a group per protocol).
void write_response(hid_t file, Response const& r, ProtocolSettings const& p);

// `output` = a copy of `input` with its /response replaced by r, built in memory and written
// whole (atomic_file.hpp). The input is only read.
void write_response_copy(std::string const& input, std::string const& output, Response const& r,
                         ProtocolSettings const& p, std::string const& command_line);

} // namespace scjam
