#pragma once
// Planted answers for the sc_analyze fit tests: packings whose contacts are built so that, across
// the packings of one alpha, f = f_0(alpha) + c dz and p = A dz^t (up to a small known noise),
// with f_0(alpha) = B alpha^-x. The writer (write_fixtures.cpp) and the checker
// (check_json.cpp) share these numbers.
//
// How a packing is planted (no geometry is involved; sc_analyze reads only the contact list):
// N rods; contact m joins rod (m mod N) and rod (m mod N) + 1 + m / N (mod N), so every rod has
// at least 8 contacts (no rattlers) and every pair occurs once. Rods below N_ec get a +1 end flag
// on their first contact and a -1 on their second, so exactly N_ec rods touch at both ends. N_ec
// is chosen for the target f, then N_c for the target dz: z = 2 N_c / N, dz = z - 8 - 2 N_ec / N.
// Both are integers, so dz and f land within 1/N of the targets. Every contact carries a force
// F along x with separation 1 along x, so p = N_c F / (3 V): F is set from the packing's actual
// dz to give p = A dz^t times (1 + noise).

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "fixture_file.hpp"

namespace planted
{

inline constexpr int n_rods = 1000;
inline constexpr double alphas[] = {1, 2, 4, 8};
inline constexpr double dz_targets[] = {0.05, 0.1, 0.2, 0.4, 0.8, 1.6};
inline constexpr double B = 0.4, x = 0.5; // f_0(alpha) = B alpha^-x
inline constexpr double c = 0.1;          // df/d(dz)
inline constexpr double A = 0.02, t = 1.5; // p = A dz^t
// deterministic noise: f gets f_noise[k] / N (in rods), p a factor 1 + 0.02 p_noise[k]
inline constexpr int f_noise[] = {1, -1, 0, 1, -1, 0};
inline constexpr double p_noise[] = {0.7, -1.0, 0.3, 0.9, -0.4, -0.6};

inline double f0(double alpha) { return B * std::pow(alpha, -x); }

// The collapses (every contact carries the same overlap; the response series are exact lines):
//   <delta^2> = alpha^-b_overlap F(dz alpha^a),  F(u) = C u^2.5 / (1 + u^1.5)
//   K_hat_s   = alpha^-b_K F_K(dz alpha^a),      F_K(u) = C_K (1 + u)
//   mu        = alpha^-b_mu C_mu dz               (a = 0: the paper's mu alpha^2 = dz form)
// each with the noise factor 1 + 0.01 noise[k] (noise[] below, shifted per quantity).
inline constexpr double a_collapse = 1.5, b_overlap = 2.0, b_K = 0.9, b_mu = 2.0;
inline constexpr double C = 1e-4, C_K = 0.05, C_mu = 0.1;
inline double overlap_master(double u) { return C * std::pow(u, 2.5) / (1 + std::pow(u, 1.5)); }
inline double bulk_side_master(double u) { return C_K * (1 + u); }

// Every planted packing also has a model spectrum (spectra.hpp) at its dz, for the density of
// states and its figures.

// (file name, fixture) for every planted packing.
std::vector<std::pair<std::string, fixtures::Fixture>> packings();

} // namespace planted
