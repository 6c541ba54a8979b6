#pragma once
// The quasistatic protocols of one sc_jam run as plain structs (no JSON, HDF5 or Eigen here,
// so the backend translation units, CUDA included, see only scpack): what to run, and the
// series each protocol measured. The fits are made by the front end (response_io.hpp).

#include <string>
#include <vector>

#include "scpack/box/deformation.hpp"
#include "scpack/linear_response/moduli_record.hpp"
#include "scpack/linear_response/spectrum_record.hpp"
#include "scpack/protocol/quasistatic_response.hpp"

namespace scjam
{

// protocol.run: the quasistatic protocols in their order, the linear response from the
// Hessian and the spectrum of its dynamical matrix (docs/linear_response.md); iterating gives
// the quasistatic ones.
struct ProtocolList
{
    std::vector<scpack::box::Deformation> quasistatic;
    bool hessian = false;
    bool spectrum = false;

    bool linear() const { return hessian || spectrum; } // taken at the series' start
    bool empty() const { return quasistatic.empty() && !linear(); }
    auto begin() const { return quasistatic.begin(); }
    auto end() const { return quasistatic.end(); }
};

struct ProtocolSettings
{
    ProtocolList run; // empty: jam only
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

// Where the linear response and the spectrum are taken: the packing minimised with the response tolerances (the
// quasistatic series' step 0), with its contacts; the moduli themselves are computed by the
// front end (response_io.hpp: Eigen stays out of the backend translation units).
struct HessianStart
{
    scpack::Packing<double> packing;
    std::vector<scpack::contact::ContactRecord<double>> contacts;
    scpack::protocol::ResponseStep record; // status, FIRE steps and residuals of that minimisation
};

// The Hessian's moduli and what they rest on (response/hessian in the file).
struct HessianRecord
{
    scpack::linear_response::HessianModuli moduli;
    scpack::protocol::ResponseStep start; // FIRE's relaxation before it (the series' step 0)
    bool converged() const { return start.status == scpack::minimize::Status::converged; } // moduli trusted
};

struct Response
{
    std::vector<scpack::protocol::ResponseSeries> series; // in the order of ProtocolSettings::run
    bool has_hessian = false, has_spectrum = false;
    HessianStart hessian_start; // filled by the backend when protocol.run has hessian or spectrum
    HessianRecord hessian;      // filled by the front end from hessian_start
    scpack::linear_response::Spectrum spectrum; // likewise
    double wall_seconds = 0;
    std::string backend_name, device;
    int threads = 0;
};

} // namespace scjam
