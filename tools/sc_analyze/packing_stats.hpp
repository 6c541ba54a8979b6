#pragma once
// The observables of one packing, recomputed from its stored contacts and rods (the
// definitions of docs/conventions.md, "Observables of one packing"), its moduli refitted from
// the stored response series, and the cross-check against the file's own /observables.

#include <optional>
#include <string>

#include "packing_file.hpp"
#include "spectrum_stats.hpp"
#include "scpack/analysis/modulus_fit.hpp"

namespace scanalyze
{

struct ModulusResult
{
    scpack::analysis::ModulusFit fit; // K, K_s (bulk) or mu, mu_s (shear), with errors
    int points = 0;                   // steps in the stored series
    int unconverged_steps = 0;        // steps whose minimisation did not converge
    std::optional<double> stored_modulus, stored_modulus_err; // the file's own fit
};

// The modulus a packing contributes to the fits and collapses (docs/analysis.md): the
// quasistatic fit where every step of its series converged; else the Hessian's
// (response/hessian) where the file has it; else the quasistatic fit, flagged by its
// unconverged steps (the collapses leave it out).
struct UsedModulus
{
    double value = 0, side = 0;
    double err = 0;            // the fit's standard error of value (NaN for the Hessian's: no fit)
    std::string source;        // "quasistatic" or "hessian"
    int unconverged_steps = 0; // quasistatic: its unconverged steps; hessian: 1 if its minimisation did not converge
};

struct PackingStats
{
    std::string path, status;
    double alpha = 0;
    std::string alpha_source; // "config" (scene.alpha) or "median l/d"
    long long n = 0, n_c = 0, n_r = 0, n_ec = 0;
    double z = 0, z_e = 0, z_s = 0, f = 0, z_c = 0, dz = 0;
    double P[3][3] = {}, P_side[3][3] = {};
    double p = 0, p_s = 0, sigma = 0, sigma_s = 0;
    double mean_sq_overlap = 0, phi = 0, volume = 0, edge = 0;
    double l_mean = 0; // number mean of the cylinder lengths: the l of the side-contact rescalings
    std::optional<ModulusResult> bulk, shear;
    std::optional<HessianModuli> hessian;
    std::optional<UsedModulus> K_used, mu_used;
    std::optional<SpectrumStats> spectrum; // absent without /response/spectrum
    // K_hat_s = K_s l / (phi z_s), mu_hat_s = mu_s l / (phi z_s) (absent without the fit or z_s)
    std::optional<double> K_hat_s, mu_hat_s;
    // cross-check with /observables (absent when the file has none)
    std::optional<double> file_z, file_p;
    double z_rel_diff = 0, p_rel_diff = 0;
};

PackingStats compute_stats(PackingFile const& file);

// Relative tolerance of the cross-check with /observables/z and /observables/p.
inline constexpr double cross_check_tol = 1e-9;
// |a - b| / max(|a|, |b|), 0 when both are 0.
double rel_diff(double a, double b);

} // namespace scanalyze
