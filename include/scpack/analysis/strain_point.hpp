#pragma once
// One point of a stress-strain series, as the modulus fit reads it (analysis/modulus_fit.hpp).
// Plain data, no Eigen: the protocols (device code may include them) produce these.

namespace scpack::analysis
{

struct StrainPoint
{
    double strain = 0;
    double stress = 0;      // p (bulk) or sigma (shear)
    double stress_side = 0; // its side-contact part
    int branch = 0;         // +1 / -1: the strain direction of the step; 0: the start
    long long broken = 0;   // contacts broken since the step before
    long long contacts = 0; // contacts after the step (0: unknown, any broken contact counts)
};

} // namespace scpack::analysis
