#pragma once
// Spectra for the sc_analyze fixtures (/response/spectrum, fixture_file.hpp). Their numbers are
// checked by tests/analyze/spectrum_check.py, which reads omega2 and the weights back from the
// files and recomputes the histograms itself.

#include <cstddef>

#include "fixture_file.hpp"

namespace spectra
{

// The hand spectra of a 5-rod packing (25 modes), listed in spectra.cpp:
//   0  three zero modes (one a round-off negative) and 22 stable modes
//   1  one negative mode, three zero modes, 21 stable modes; 4 zero modes predicted (a mismatch)
//   2  as 0, but after a minimisation that did not converge (status 2): not averaged
fixtures::Spectrum hand(int variant);

// A model spectrum of n rods: 3 zero modes, then 5n - 3 modes whose density is
// D(omega) ~ omega^2 below omega* = dz / 2 and flat up to 3, the low ones mostly sliding and the
// high ones mostly rotation (shapes to draw, not physics).
fixtures::Spectrum model(std::size_t n_rods, double z, double dz);

} // namespace spectra
