#pragma once
// Observables of one packing from its contact list (docs/conventions.md, "Observables of one packing"). Host code, run once per
// packing. Contacts are the i < j records of contact::ContactRecord.
//
//   N_r, z, z_e, z_s, N_ec, f, z_c, dz: the counting rules of coordination.hpp
//   P_ab = (1/V) sum_{k<l} f^a_kl R^b_kl  (centre-of-mass separations of the interacting images)
//   p = tr P / 3;  p_s, P_s the same over side contacts (at neither participant's end)
//   sigma = -P_xy (and sigma_s), E/N, <delta^2> = 2E/(k_n N_c), <delta>, phi
// For spheres (l = 0) every contact sits "at the end" s = +h = 0: z_e = z and f = 0.

#include <cstddef>
#include <vector>

#include "scpack/contact/contact_record.hpp"
#include "scpack/observables/coordination.hpp"
#include "scpack/packing.hpp"

namespace scpack::observables
{

struct PackingObservables
{
    long long n = 0;
    long long contacts = 0;      // N_c
    long long rattlers = 0;      // N_r
    double z = 0, z_e = 0, z_s = 0;
    long long both_end_rods = 0; // N_ec
    double f = 0, z_c = 0, dz = 0;
    double pressure_tensor[3][3] = {};      // P_ab
    double pressure_tensor_side[3][3] = {}; // side-contact part
    double p = 0, p_s = 0;
    double sigma = 0, sigma_s = 0; // -P_xy
    double energy = 0;             // sum k delta^2 / 2 of the contacts given
    double energy_per_particle = 0;
    double mean_sq_overlap = 0;    // <delta^2>
    double mean_overlap = 0;       // <delta>
    double max_overlap = 0;
    double phi = 0;
    double volume = 0;
};

template <class Real>
PackingObservables compute_observables(Packing<Real> const& packing,
                                       std::vector<contact::ContactRecord<Real>> const& contacts, double k_n)
{
    PackingObservables o;
    std::size_t const n = packing.size();
    o.n = static_cast<long long>(n);
    o.volume = double(packing.box.volume());
    o.phi = packing.volume_fraction();
    CoordinationCounter counter(n);
    double sum_d = 0, sum_d2 = 0;
    for (auto const& c : contacts)
    {
        counter.add(c.i, c.end_i, c.j, c.end_j);
        bool const side = c.end_i == 0 && c.end_j == 0;
        Real const f[3] = {c.force.x, c.force.y, c.force.z};
        Real const R[3] = {c.com_sep.x, c.com_sep.y, c.com_sep.z};
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
            {
                double const v = double(f[a]) * double(R[b]) / o.volume;
                o.pressure_tensor[a][b] += v;
                if (side)
                    o.pressure_tensor_side[a][b] += v;
            }
        double const d = double(c.overlap);
        sum_d += d;
        sum_d2 += d * d;
        o.max_overlap = d > o.max_overlap ? d : o.max_overlap;
    }
    Coordination const k = counter.result();
    o.contacts = k.contacts;
    o.rattlers = k.rattlers;
    o.both_end_rods = k.both_end_rods;
    o.z = k.z;
    o.z_e = k.z_e;
    o.z_s = k.z_s;
    o.f = k.f;
    o.z_c = k.z_c;
    o.dz = k.dz;
    o.p = (o.pressure_tensor[0][0] + o.pressure_tensor[1][1] + o.pressure_tensor[2][2]) / 3.0;
    o.p_s = (o.pressure_tensor_side[0][0] + o.pressure_tensor_side[1][1] + o.pressure_tensor_side[2][2]) / 3.0;
    o.sigma = -o.pressure_tensor[0][1];
    o.sigma_s = -o.pressure_tensor_side[0][1];
    o.energy = 0.5 * k_n * sum_d2;
    o.energy_per_particle = o.energy / double(o.n);
    if (o.contacts > 0)
    {
        o.mean_sq_overlap = sum_d2 / double(o.contacts); // = 2E / (k_n N_c)
        o.mean_overlap = sum_d / double(o.contacts);
    }
    return o;
}

} // namespace scpack::observables
