#pragma once
// What the spectrum of one packing gives (linear_response/spectrum.hpp computes it): plain
// numbers and vectors, no Eigen, so that sc_jam's backend translation units can hold it.

#include <cstddef>
#include <vector>

namespace scpack::linear_response
{

// The largest packing the dense solver takes: (5N)^2 doubles, three times over (D, its
// eigenvectors, the solver's work), 10 GB at this N.
constexpr std::size_t kDenseSpectrumMaxRods = 4096;

// The zero modes the contact geometry predicts (linear_response/spectrum.hpp's header).
struct ZeroModePrediction
{
    long long translations = 0; // of the whole packing: 3 when any rod has a contact
    long long rattlers = 0;     // rods without contacts, 5 modes each
    long long sliding = 0;      // rods with a sliding zero mode
    long long turning = 0;      // spheres with contacts, 2 modes each
    long long modes() const { return translations + 5 * rattlers + sliding + 2 * turning; }
};

// A mode's unit eigenvector in the mass-weighted coordinates, split by what moves; sums to 1.
struct ModeWeights
{
    double sliding = 0, transverse = 0, rotation = 0;
};

struct Spectrum
{
    std::vector<double> omega2;       // eigenvalues of the dynamical matrix, ascending
    std::vector<ModeWeights> weights; // per mode, in omega2's order
    double mass = 0;                  // of every rod (the moments of inertia follow from it)
    double zero_tol = 0;              // relative: |omega2| <= zero_tol max |omega2| is a zero mode
    double zero_threshold = 0;        // zero_tol max |omega2|
    long long zero_modes = 0;
    long long negative_modes = 0;     // omega2 below -zero_threshold
    double softest_nonzero = 0;       // the smallest |omega2| above the threshold (0: none)
    ZeroModePrediction predicted;
    // The predicted zero modes against the computed null space (the eigenvectors counted as
    // zero modes): the smallest fraction of a predicted vector that lies in it (1: all of it).
    double predicted_in_null_space = 1;
    double asymmetry = 0; // ||H - H^T||_F / ||H||_F
    double seconds = 0;   // assembly and eigensolver
};

} // namespace scpack::linear_response
