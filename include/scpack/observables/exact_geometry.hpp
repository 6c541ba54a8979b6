#pragma once
// How far a packing minimised under a near-parallel rule is from what the same rods are in
// the exact spherocylinder geometry (docs/conventions.md, "Exact-geometry diagnostics"). Host
// code, once per packing, from the i < j contact records of the exact geometry
// (Minimizer::contacts with NearParallelRule::exact) and the observables of both geometries.
//
//   energy_rel_error  |E_model - E_exact| / E_exact
//   residual_force    max_i |sum_j f_ij| / fbar,         fbar = mean exact contact force k delta
//   residual_torque   max_i |sum_j (s_i u_i) x f_ij| / (fbar lbar),  lbar = mean half-length
//                     (as the minimiser's residuals, but of the exact forces)
//   z, p              of both geometries, side by side

#include <cmath>
#include <cstddef>
#include <vector>

#include "scpack/contact/contact_record.hpp"
#include "scpack/observables/contact_stats.hpp"
#include "scpack/packing.hpp"

namespace scpack::observables
{

struct ExactGeometryDiagnostics
{
    double energy_model = 0, energy_exact = 0;
    double energy_rel_error = 0;  // |E_model - E_exact| / E_exact (0 when both vanish)
    double max_net_force = 0;     // largest |F_i| of the exact geometry
    double max_net_torque = 0;    // largest |tau_i| of the exact geometry
    double mean_contact_force = 0; // fbar of the exact geometry
    double residual_force = 0, residual_torque = 0;
    double z_model = 0, z_exact = 0;
    double p_model = 0, p_exact = 0;
};

template <class Real>
ExactGeometryDiagnostics exact_geometry_diagnostics(Packing<Real> const& packing,
                                                    std::vector<contact::ContactRecord<Real>> const& exact_contacts,
                                                    PackingObservables const& model, PackingObservables const& exact)
{
    ExactGeometryDiagnostics d;
    std::size_t const n = packing.size();
    std::vector<Vec3<double>> force(n, Vec3<double>{0, 0, 0}), torque(n, Vec3<double>{0, 0, 0});
    double fsum = 0;
    for (auto const& c : exact_contacts)
    {
        Vec3<double> const f{double(c.force.x), double(c.force.y), double(c.force.z)};
        Vec3<Real> const ui = body_axis(normalized(packing.quat[std::size_t(c.i)]));
        Vec3<Real> const uj = body_axis(normalized(packing.quat[std::size_t(c.j)]));
        Vec3<double> const li{double(c.s_i * ui.x), double(c.s_i * ui.y), double(c.s_i * ui.z)};
        Vec3<double> const lj{double(c.s_j * uj.x), double(c.s_j * uj.y), double(c.s_j * uj.z)};
        force[std::size_t(c.i)] += f;
        force[std::size_t(c.j)] -= f;
        torque[std::size_t(c.i)] += cross(li, f);
        torque[std::size_t(c.j)] -= cross(lj, f);
        fsum += norm(f);
    }
    for (std::size_t i = 0; i < n; ++i)
    {
        d.max_net_force = std::fmax(d.max_net_force, norm(force[i]));
        d.max_net_torque = std::fmax(d.max_net_torque, norm(torque[i]));
    }
    // lbar as in the minimiser's torque residual: the mean half-length, or the mean radius
    // when every rod is a sphere
    double lsum = 0, dsum = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
        lsum += 0.5 * double(packing.length[i]);
        dsum += 0.5 * double(packing.diam[i]);
    }
    double const lbar = n == 0 ? 0.0 : (lsum > 0 ? lsum : dsum) / double(n);
    d.mean_contact_force = exact_contacts.empty() ? 0.0 : fsum / double(exact_contacts.size());
    d.residual_force = d.mean_contact_force > 0 ? d.max_net_force / d.mean_contact_force : 0.0;
    d.residual_torque = d.mean_contact_force > 0 && lbar > 0 ? d.max_net_torque / (d.mean_contact_force * lbar) : 0.0;
    d.energy_model = model.energy;
    d.energy_exact = exact.energy;
    d.energy_rel_error = exact.energy > 0 ? std::fabs(model.energy - exact.energy) / exact.energy : 0.0;
    d.z_model = model.z;
    d.z_exact = exact.z;
    d.p_model = model.p;
    d.p_exact = exact.p;
    return d;
}

} // namespace scpack::observables
