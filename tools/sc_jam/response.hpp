#pragma once
// The quasistatic protocols of one sc_jam run as plain structs (no JSON, HDF5 or Eigen here,
// so the backend translation units, CUDA included, see only scpack): what to run, and the
// series each protocol measured. The fits are made by the front end (response_io.hpp).

#include <string>
#include <vector>

#include "scpack/box/deformation.hpp"
#include "scpack/protocol/quasistatic_response.hpp"

namespace scjam
{

struct ProtocolSettings
{
    std::vector<scpack::box::Deformation> run; // empty: jam only
    int steps = 8;
    double dgamma = 1e-5;
    // > 0: the strain per step follows the packing, dgamma = min(protocol.dgamma,
    // dgamma_rel p / K_aff) (K_aff: protocol/pressure_target.hpp's affine bulk modulus), so the
    // stress step K dgamma stays the same fraction of p towards jamming (docs/moduli.md)
    double dgamma_rel = 0;
    double residual_tol = 1e-6; // of each response step's minimisation (docs/moduli.md)
    bool both_signs = false;
    long long max_steps_per_step = 100000;
};

struct Response
{
    std::vector<scpack::protocol::ResponseSeries> series; // in the order of ProtocolSettings::run
    double wall_seconds = 0;
    std::string backend_name, device;
    int threads = 0;
};

} // namespace scjam
