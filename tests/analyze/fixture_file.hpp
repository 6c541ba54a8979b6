#pragma once
// Writes a hand-made packing file in sc_jam's layout (docs/file_format.md): the rods, the box,
// the contacts exactly as given, /observables from scpack's own compute_observables, /run,
// /config and optionally /response series. Test fixtures for sc_analyze: the numbers a test
// expects come from the contacts it chose, and go through sc_analyze's real reader.

#include <optional>
#include <string>
#include <vector>

#include "scpack/kernels/contacts.hpp"

namespace fixtures
{

using Contact = scpack::kernels::ContactRecord<double>;

struct Series // one /response/<kind> group; stress is p (bulk) or sigma (shear)
{
    std::string kind;
    std::vector<double> strain, stress, side;
    std::vector<int> branch;
    std::vector<long long> broken;
    double stored_modulus = 0; // written as K / mu (and _err = 0)
};

struct Spectrum // /response/spectrum (tools/sc_jam/response_layout.hpp); written as given, unchecked
{
    std::vector<double> omega2, sliding, transverse, rotation;
    long long zero_modes = 0, negative_modes = 0;
    long long predicted_zero_modes = 0, predicted_sliding = 0, predicted_rattlers = 0, predicted_turning = 0;
    double zero_threshold = 0, softest_nonzero = 0, predicted_in_null_space = 1;
    double z = 0, dz = 0;
    int status = 0;
};

struct Fixture
{
    std::vector<double> diam, length; // per rod
    double edge = 1;
    std::vector<Contact> contacts;
    std::string status = "converged";
    std::string config_resolved; // empty: no /config group
    std::vector<Series> response;
    std::optional<Spectrum> spectrum;
    std::string format = "scpack-packing";
    int format_version = 1;
    double observables_z_scale = 1; // != 1 plants a cross-check mismatch in /observables/z
};

void write_fixture(std::string const& path, Fixture const& fx);

// A contact along a unit axis n (0 x, 1 y, 2 z): force F n, overlap F (k_n = 1), com separation
// r n plus lateral_y along y (R_ij need not be parallel to n for rods).
Contact axial_contact(int i, int j, int end_i, int end_j, int axis, double F, double r, double lateral_y = 0);

} // namespace fixtures
