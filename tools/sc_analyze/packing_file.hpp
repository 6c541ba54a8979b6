#pragma once
// One packing file as sc_analyze needs it: the raw arrays, read from sc_jam's layout
// (docs/file_format.md) and checked (format, shapes, types, finite values, index ranges). Nothing is
// computed here; packing_stats.hpp recomputes the observables from these arrays.

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace scanalyze
{

// What() is one line: "PATH: DATASET: why" (or "PATH: why" for the file as a whole).
struct ReadError : std::runtime_error
{
    using std::runtime_error::runtime_error;
};

// One /response/<kind> group: the series the modulus fit needs, and the file's own fit.
struct ResponseSeries
{
    std::vector<double> strain, stress, stress_side; // p, p_s (bulk) or sigma, sigma_s (shear)
    std::vector<int> branch;                         // +1 / -1, 0 the start
    std::vector<long long> broken;                   // contacts broken since the step before
    std::vector<long long> contacts;                 // N_c after each step
    int unconverged_steps = 0;                       // steps whose status is not 0 (converged)
    std::optional<double> stored_modulus, stored_modulus_err, stored_side, stored_side_err;
};

// /response/hessian: the moduli of the linear response (sc_jam --protocol hessian).
struct HessianModuli
{
    double K = 0, K_s = 0, mu = 0, mu_s = 0;
    double K_affine = 0, mu_affine = 0;
    double residual_bulk = 0, residual_shear = 0, asymmetry = 0;
    int status = 0; // of the minimisation it was taken after (0 converged)
};

// /response/spectrum: the vibrational modes of the dynamical matrix (sc_jam --protocol
// spectrum; tools/sc_jam/response_layout.hpp). Checked on reading: 5N modes, finite values,
// weights in [0, 1] summing to 1, and the file's zero and negative counts agreeing with omega2.
struct SpectrumData
{
    std::vector<double> omega2; // ascending, in k_n / m
    std::vector<double> weight_sliding, weight_transverse, weight_rotation; // per mode, summing to 1
    long long zero_modes = 0;     // |omega2| <= zero_threshold
    long long negative_modes = 0; // omega2 < -zero_threshold (an unstable direction)
    long long predicted_zero_modes = 0, predicted_sliding = 0, predicted_rattlers = 0, predicted_turning = 0;
    double predicted_in_null_space = 1; // smallest share of a predicted zero mode in the computed null space
    double zero_threshold = 0, softest_nonzero = 0;
    double z = 0, dz = 0; // of the configuration the modes belong to (after the Hessian's minimisation)
    int status = 0;       // of that minimisation (0 converged)
};

struct PackingFile
{
    std::string path;
    std::string status, message; // /run attributes
    std::size_t n = 0;           // rods
    std::vector<double> diameter, length;
    double edge = 0; // cubic box edge; V = edge^3
    // model-geometry contacts, each pair once; force and com_sep are (M, 3) row-major
    std::vector<int> ci, cj, end_i, end_j;
    std::vector<double> overlap, force, com_sep;
    std::optional<double> config_alpha; // scene.alpha of /config/resolved
    std::string config_note;            // why config_alpha is absent
    std::optional<double> file_z, file_p; // /observables/z, /observables/p (for the cross-check)
    std::optional<ResponseSeries> bulk, shear;
    std::optional<HessianModuli> hessian;
    std::optional<SpectrumData> spectrum;
};

// Throws ReadError for anything that is not a complete, finite scpack-packing file.
PackingFile read_packing_file(std::string const& path);

} // namespace scanalyze
