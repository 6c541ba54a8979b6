#pragma once
// The stiffness matrix of a packing and the affine terms of its linear response
// (docs/linear_response.md). Host code (Eigen), run once per packing, from the packing and its
// contact records, on any backend's output.
//
// Degrees of freedom: 5 per rod, q_i = (x, y, z, omega_1, omega_2): the centre, and turns about
// the rod's two turn axes a_1, a_2 (linear_response/pair_derivatives.hpp; no spin: the model
// has no torque along the axis). The generalized forces Q_i = (F_i, tau_i . a_1, tau_i . a_2)
// are those the model applies, and
//
//   H = -dQ/dq          (5N x 5N, sparse: a 10 x 10 block per contact),
//   b = dQ/dgamma       (the force field of an affine strain step at fixed q; bulk and shear),
//
// each the exact derivative of the registered pair rule (forward-mode duals). H includes the
// pre-stress terms: the turning normal, the moving contact point, and the axial force on a
// turned axis (the -(g . u) term of the rotation's curvature) all come from the rule's code. It
// is symmetric for rules whose force is an energy gradient (exact, two_point) and not for the
// blends that move the contact location (docs/linear_response.md, "Symmetry").
//
// The stress observables S (p, p_s, sigma = -P_xy, sigma_s; observables/contact_stats.hpp) are
// differentiated the same way: dS/dq, and the affine dS/dgamma at fixed q (with the volume's
// change under bulk strain, V = V_0 (1 - gamma)).

#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Sparse>

#include "scpack/contact/contact_params.hpp"
#include "scpack/contact/contact_record.hpp"
#include "scpack/core/error.hpp"
#include "scpack/linear_response/pair_derivatives.hpp"
#include "scpack/packing.hpp"

namespace scpack::linear_response
{

constexpr int kDofsPerRod = 5;

// The stress observables the moduli are slopes of, in this order.
enum StressObservable : int
{
    stress_p = 0,       // tr P / 3
    stress_p_side = 1,  // its side-contact part
    stress_sigma = 2,   // -P_xy
    stress_sigma_side = 3,
};
constexpr int kStressObservables = 4;

enum StrainKind : int
{
    strain_bulk = 0,  // dV/V = -gamma
    strain_shear = 1, // x += gamma y
};

struct StiffnessSystem
{
    Eigen::SparseMatrix<double> H;                  // -dQ/dq
    Eigen::VectorXd dQ_dstrain[2];                  // b, per StrainKind
    Eigen::VectorXd dS_dq[kStressObservables];      // per StressObservable
    double S[kStressObservables] = {};              // the observables at the packing
    double dS_dstrain[kStressObservables][2] = {};  // affine: at fixed q
    std::vector<TurnAxes> turn_axes;                // per rod: the rotational coordinates
    std::vector<int> contacts_of_rod;               // contacts each rod takes part in
    double volume = 0;
    double energy = 0;
    long long contacts = 0;
};

// The system of `packing` with its contact records (i < j, as Minimizer::contacts gives them)
// under the contact law prm. Throws scpack::Error if the rule finds no contact where a record
// says there is one (records from another rule or another configuration).
template <class Real>
StiffnessSystem stiffness_system(Packing<Real> const& packing, std::vector<contact::ContactRecord<Real>> const& records,
                                 contact::ContactParams<double> const& prm)
{
    std::size_t const n = packing.size();
    long long const dofs = static_cast<long long>(n) * kDofsPerRod;
    StiffnessSystem sys;
    sys.volume = double(packing.box.volume());
    std::vector<Vec3<double>> axis(n);
    sys.turn_axes.resize(n);
    sys.contacts_of_rod.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i)
    {
        Quat<double> const q{double(packing.quat[i].w), double(packing.quat[i].x), double(packing.quat[i].y),
                             double(packing.quat[i].z)};
        axis[i] = body_axis(normalized(q));
        sys.turn_axes[i] = turn_axes(axis[i]);
    }
    for (auto& v : sys.dQ_dstrain)
        v = Eigen::VectorXd::Zero(dofs);
    for (auto& v : sys.dS_dq)
        v = Eigen::VectorXd::Zero(dofs);

    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(records.size() * 100);
    double const inv_v = 1.0 / sys.volume;
    for (auto const& c : records)
    {
        int const i = c.i, j = c.j;
        PairDerivatives d;
        Vec3<double> const R0{double(c.com_sep.x), double(c.com_sep.y), double(c.com_sep.z)};
        if (!pair_derivatives(R0, axis[i], axis[j], sys.turn_axes[i], sys.turn_axes[j], 0.5 * double(packing.length[i]),
                              0.5 * double(packing.length[j]), double(packing.diam[i]), double(packing.diam[j]), prm, d))
            throw Error("linear_response::stiffness_system: the rule finds no contact between rods " +
                        std::to_string(i) + " and " + std::to_string(j) + " where the contact list has one");
        ++sys.contacts;
        ++sys.contacts_of_rod[i];
        ++sys.contacts_of_rod[j];
        sys.energy += d.energy.v;

        // the generalized forces of the pair on i and on j
        PairDual Q[10];
        TurnAxes const& ti = sys.turn_axes[i];
        TurnAxes const& tj = sys.turn_axes[j];
        for (int k = 0; k < 3; ++k)
        {
            Q[k] = d.force[k];
            Q[5 + k] = -d.force[k];
        }
        Q[3] = dot(d.torque_i, detail::constant(ti.a1));
        Q[4] = dot(d.torque_i, detail::constant(ti.a2));
        Q[8] = dot(d.torque_j, detail::constant(tj.a1));
        Q[9] = dot(d.torque_j, detail::constant(tj.a2));
        long long const base[2] = {static_cast<long long>(i) * kDofsPerRod, static_cast<long long>(j) * kDofsPerRod};

        // d/dq of a pair quantity, column by column: the displacement enters as +u_i - u_j
        auto columns = [&](PairDual const& x, auto&& add) {
            for (int k = 0; k < 3; ++k)
            {
                add(base[0] + k, x.d[in_delta + k]);
                add(base[1] + k, -x.d[in_delta + k]);
            }
            for (int k = 0; k < 2; ++k)
            {
                add(base[0] + 3 + k, x.d[in_turn_i + k]);
                add(base[1] + 3 + k, x.d[in_turn_j + k]);
            }
        };
        for (int r = 0; r < 10; ++r)
        {
            long long const row = base[r / 5] + r % 5;
            columns(Q[r], [&](long long col, double v) {
                if (v != 0)
                    triplets.emplace_back(int(row), int(col), -v);
            });
            sys.dQ_dstrain[strain_bulk][row] += Q[r].d[in_bulk];
            sys.dQ_dstrain[strain_shear][row] += Q[r].d[in_shear];
        }

        // the pair's part of each stress observable, times V: f_a R_b
        bool const side = c.end_i == 0 && c.end_j == 0;
        PairDual const trace = (d.force.x * d.sep.x + d.force.y * d.sep.y + d.force.z * d.sep.z) / PairDual(3);
        PairDual const sigma = -(d.force.x * d.sep.y);
        PairDual const* part[kStressObservables] = {&trace, side ? &trace : nullptr, &sigma, side ? &sigma : nullptr};
        for (int s = 0; s < kStressObservables; ++s)
        {
            if (!part[s])
                continue;
            PairDual const& x = *part[s];
            sys.S[s] += x.v * inv_v;
            sys.dS_dstrain[s][strain_bulk] += x.d[in_bulk] * inv_v;
            sys.dS_dstrain[s][strain_shear] += x.d[in_shear] * inv_v;
            columns(x, [&](long long col, double v) { sys.dS_dq[s][col] += v * inv_v; });
        }
    }
    // 1/V grows as 1/(1 - gamma) under bulk strain: d(1/V)/dgamma = 1/V at gamma = 0
    for (int s = 0; s < kStressObservables; ++s)
        sys.dS_dstrain[s][strain_bulk] += sys.S[s];

    sys.H.resize(dofs, dofs);
    sys.H.setFromTriplets(triplets.begin(), triplets.end()); // duplicates are summed
    sys.H.makeCompressed();
    return sys;
}

// ||H - H^T||_F / ||H||_F: 0 up to round-off for the conservative rules.
inline double asymmetry(Eigen::SparseMatrix<double> const& H)
{
    Eigen::SparseMatrix<double> const Ht = H.transpose();
    double const n = H.norm();
    return n > 0 ? (H - Ht).norm() / n : 0.0;
}

} // namespace scpack::linear_response
