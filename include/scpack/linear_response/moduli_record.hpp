#pragma once
// What the linear response of one packing gives (linear_response/hessian_moduli.hpp computes
// it): plain numbers, no Eigen, so that sc_jam's backend translation units can hold it.

namespace scpack::linear_response
{

struct HessianModuli
{
    // the stress observables at the packing (they equal compute_observables' to round-off)
    double p = 0, p_s = 0, sigma = 0, sigma_s = 0;
    // the moduli, and their affine parts (the response without relaxation)
    double K = 0, K_s = 0, mu = 0, mu_s = 0;
    double K_affine = 0, K_s_affine = 0, mu_affine = 0, mu_s_affine = 0;
    double residual_bulk = 0, residual_shear = 0; // of the relaxation solves
    int refinements_bulk = 0, refinements_shear = 0;
    double asymmetry = 0;   // ||H - H^T|| / ||H||
    double shift = 0;       // delta
    long long dofs = 0, nonzeros = 0, contacts = 0;
    double seconds = 0;     // assembly and solves
};

} // namespace scpack::linear_response
