#pragma once
// Writes a hand-made packing file in sc_jam's layout (README, "HDF5 layout"): the rods, the box,
// the contacts exactly as given, /observables from scpack's own compute_observables, /run,
// /config and optionally /response series. Test fixtures for sc_analyze: the numbers a test
// expects come from the contacts it chose, and go through sc_analyze's real reader.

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

struct Fixture
{
    std::vector<double> diam, length; // per rod
    double edge = 1;
    std::vector<Contact> contacts;
    std::string status = "converged";
    std::string config_resolved; // empty: no /config group
    std::vector<Series> response;
    std::string format = "scpack-packing";
    int format_version = 1;
    double observables_z_scale = 1; // != 1 plants a cross-check mismatch in /observables/z
};

void write_fixture(std::string const& path, Fixture const& fx);

// A contact along a unit axis n (0 x, 1 y, 2 z): force F n, overlap F (k_n = 1), com separation
// r n plus lateral_y along y (R_ij need not be parallel to n for rods).
Contact axial_contact(int i, int j, int end_i, int end_j, int axis, double F, double r, double lateral_y = 0);

} // namespace fixtures
