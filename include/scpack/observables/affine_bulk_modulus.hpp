#pragma once
// The affine bulk modulus of a packing from its contacts (the pressure search's step
// prediction, protocol/pressure_target.hpp; protocol.dgamma_rel's scale, docs/moduli.md).

namespace scpack::observables
{

// dp / d(ln phi) of a packing under an affine isotropic compression at fixed orientations,
// from its contacts (harmonic law, stiffness k_n): a contact's overlap grows by
// (R.n) d(ln phi) / 3, its force by k_n times that, and with the volume's own factor
//     K_aff = sum_c k_n (R_c . n_c)^2 / (9 V) + 2 p / 3.
// Left out: the turn of each normal n_c, a term of relative size overlap / diameter (0.4 % at
// p = 1e-2, alpha 4; tests/test_pressure_target.cpp), which does not matter for a step
// prediction. The relaxed modulus is smaller (relaxation only lowers the curvature).
template <class Contacts> double affine_bulk_modulus(Contacts const& contacts, double volume, double p, double k_n)
{
    double s = 0;
    for (auto const& c : contacts)
    {
        double const rn = double(c.com_sep.x * c.normal.x + c.com_sep.y * c.normal.y + c.com_sep.z * c.normal.z);
        s += rn * rn;
    }
    return k_n * s / (9 * volume) + 2 * p / 3;
}

} // namespace scpack::observables
