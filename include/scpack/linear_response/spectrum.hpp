#pragma once
// The vibrational spectrum of a packing (docs/linear_response.md, "Spectrum"): the eigenvalues
// omega^2 of the dynamical matrix
//
//   D = M^-1/2 sym(H) M^-1/2,    sym(H) = (H + H^T) / 2,   M = diag(m, m, m, I_perp, I_perp)
//
// per rod (linear_response/stiffness.hpp's 5 coordinates; I_perp the rod's moment of inertia
// about an axis normal to it, geometry/spherocylinder.hpp). For the rules whose force is an
// energy gradient (exact, two_point) H is symmetric and D is the true one; for the location
// blends sym(H) is the symmetric part of a non-symmetric Jacobian (its asymmetry is reported).
// Dense: Eigen's SelfAdjointEigenSolver on the (5N)^2 matrix, O((5N)^3), for N up to a few
// thousand on a CPU.
//
// Per mode, the weights of its (unit) eigenvector in the mass-weighted coordinates: on sliding
// (translation along each rod's own axis), on transverse translation, on rotation; they sum
// to 1. Zero modes: |omega^2| below zero_tol times the largest |omega^2| (the eigensolver's
// round-off is about 1e-16 of it). The count is compared with what the contact geometry
// predicts (zero_mode_prediction): 3 translations of the whole packing, 5 per rattler (a rod
// without contacts), 2 turns per sphere with contacts (no torque on a sphere), and a sliding
// mode per rod of non-zero length with contacts of which none is at one of its ends and every
// one at its exact location (the rule's blend or two_point's end terms inactive there): sliding
// then leaves every contact distance unchanged, to all orders.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Sparse>

#include "scpack/contact/contact_params.hpp"
#include "scpack/contact/contact_record.hpp"
#include "scpack/contact/two_point_rule.hpp"
#include "scpack/core/error.hpp"
#include "scpack/geometry/segment_distance.hpp"
#include "scpack/geometry/spherocylinder.hpp"
#include "scpack/linear_response/spectrum_record.hpp"
#include "scpack/linear_response/stiffness.hpp"
#include "scpack/packing.hpp"

namespace scpack::linear_response
{

namespace detail
{
inline double contact_angle(Vec3<double> ui, Vec3<double> uj)
{
    return std::atan2(norm(cross(ui, uj)), std::abs(dot(ui, uj)));
}

// Whether the rule puts this contact at the exact closest points with nothing else in its
// energy: for the location blends, an exact weight of 1; for two_point, an angle at or above
// its two_point_angle (below it the energy takes in the overlap-interval ends).
inline bool at_exact_location(Vec3<double> ui, double hi, Vec3<double> uj, double hj,
                              contact::ContactParams<double> const& prm)
{
    auto const& np = prm.near_parallel;
    if (np.rule == geometry::NearParallelRule::two_point)
        return contact_angle(ui, uj) >= np.two_point_angle;
    return geometry::exact_weight(ui, hi, uj, hj, np) >= 1.0;
}
} // namespace detail

// The zero modes the contact geometry predicts, and the rods with a sliding mode (slides[i]).
template <class Real>
ZeroModePrediction zero_mode_prediction(Packing<Real> const& packing,
                                        std::vector<contact::ContactRecord<Real>> const& records,
                                        contact::ContactParams<double> const& prm, std::vector<char>* slides = nullptr)
{
    std::size_t const n = packing.size();
    std::vector<int> contacts(n, 0);
    std::vector<char> can_slide(n, 1);
    std::vector<Vec3<double>> axis(n);
    for (std::size_t i = 0; i < n; ++i)
    {
        auto const& q = packing.quat[i];
        axis[i] = body_axis(normalized(Quat<double>{double(q.w), double(q.x), double(q.y), double(q.z)}));
        can_slide[i] = packing.length[i] > 0;
    }
    for (auto const& c : records)
    {
        ++contacts[c.i], ++contacts[c.j];
        bool const exact = detail::at_exact_location(axis[c.i], 0.5 * double(packing.length[c.i]), axis[c.j],
                                                     0.5 * double(packing.length[c.j]), prm);
        if (c.end_i != 0 || !exact)
            can_slide[c.i] = 0;
        if (c.end_j != 0 || !exact)
            can_slide[c.j] = 0;
    }
    ZeroModePrediction z;
    z.translations = records.empty() ? 0 : 3;
    for (std::size_t i = 0; i < n; ++i)
    {
        if (contacts[i] == 0)
            ++z.rattlers;
        else if (!(packing.length[i] > 0))
            ++z.turning;
        else if (can_slide[i])
            ++z.sliding;
        if (slides)
            slides->push_back(contacts[i] > 0 && packing.length[i] > 0 && can_slide[i]);
    }
    return z;
}

// The spectrum of `packing` (contact records as for stiffness_system), rods of mass `mass`.
template <class Real>
Spectrum spectrum(Packing<Real> const& packing, std::vector<contact::ContactRecord<Real>> const& records,
                  contact::ContactParams<double> const& prm, double mass, double zero_tol = 1e-10)
{
    auto const t0 = std::chrono::steady_clock::now();
    if (!(mass > 0))
        throw Error("linear_response::spectrum: mass = " + std::to_string(mass) + ": must be > 0");
    std::size_t const n = packing.size();
    if (n > kDenseSpectrumMaxRods)
        throw Error("linear_response::spectrum: N = " + std::to_string(n) + " rods is above the dense solver's " +
                    std::to_string(kDenseSpectrumMaxRods) + " ((5N)^2 doubles, three times over)");
    Eigen::Index const dofs = Eigen::Index(n) * kDofsPerRod;
    StiffnessSystem const sys = stiffness_system(packing, records, prm);
    Spectrum out;
    out.mass = mass;
    out.zero_tol = zero_tol;
    out.asymmetry = asymmetry(sys.H);

    // M^-1/2 per coordinate
    Eigen::VectorXd inv_sqrt_m(dofs);
    for (std::size_t i = 0; i < n; ++i)
    {
        double const inertia = geometry::sc_inertia(mass, double(packing.diam[i]), double(packing.length[i])).perpendicular;
        for (int k = 0; k < kDofsPerRod; ++k)
            inv_sqrt_m[Eigen::Index(i) * kDofsPerRod + k] = 1.0 / std::sqrt(k < 3 ? mass : inertia);
    }
    Eigen::MatrixXd D = Eigen::MatrixXd(sys.H);
    D = 0.5 * (D + D.transpose()).eval();
    D = inv_sqrt_m.asDiagonal() * D * inv_sqrt_m.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(D);
    if (eig.info() != Eigen::Success)
        throw Error("linear_response::spectrum: the eigensolver did not converge (" + std::to_string(dofs) + " dofs)");
    out.omega2.assign(eig.eigenvalues().data(), eig.eigenvalues().data() + dofs);
    Eigen::MatrixXd const& V = eig.eigenvectors();

    double const largest = dofs ? eig.eigenvalues().cwiseAbs().maxCoeff() : 0.0;
    out.zero_threshold = zero_tol * largest;
    std::vector<Eigen::Index> zero;
    out.softest_nonzero = 0;
    for (Eigen::Index k = 0; k < dofs; ++k)
    {
        double const w2 = out.omega2[std::size_t(k)];
        if (std::abs(w2) <= out.zero_threshold)
            zero.push_back(k);
        else
        {
            out.negative_modes += w2 < 0;
            if (out.softest_nonzero == 0 || std::abs(w2) < out.softest_nonzero)
                out.softest_nonzero = std::abs(w2);
        }
    }
    out.zero_modes = static_cast<long long>(zero.size());

    std::vector<Vec3<double>> axis(n);
    for (std::size_t i = 0; i < n; ++i)
    {
        auto const& q = packing.quat[i];
        axis[i] = body_axis(normalized(Quat<double>{double(q.w), double(q.x), double(q.y), double(q.z)}));
    }
    out.weights.resize(std::size_t(dofs));
    for (Eigen::Index k = 0; k < dofs; ++k)
    {
        ModeWeights w;
        for (std::size_t i = 0; i < n; ++i)
        {
            Eigen::Index const b = Eigen::Index(i) * kDofsPerRod;
            Vec3<double> const t{V(b, k), V(b + 1, k), V(b + 2, k)};
            double const s = dot(t, axis[i]);
            w.sliding += s * s;
            w.transverse += norm2(t) - s * s;
            w.rotation += V(b + 3, k) * V(b + 3, k) + V(b + 4, k) * V(b + 4, k);
        }
        out.weights[std::size_t(k)] = w;
    }

    // the predicted zero modes (unit vectors in mass-weighted coordinates; translations and
    // sliding have the one mass m, so no weighting is needed) against the null space found
    std::vector<char> slides;
    out.predicted = zero_mode_prediction(packing, records, prm, &slides);
    Eigen::MatrixXd Z(dofs, Eigen::Index(zero.size()));
    for (std::size_t c = 0; c < zero.size(); ++c)
        Z.col(Eigen::Index(c)) = V.col(zero[c]);
    auto in_null = [&](Eigen::VectorXd const& e) {
        out.predicted_in_null_space = std::min(out.predicted_in_null_space, (Z.transpose() * e).squaredNorm() / e.squaredNorm());
    };
    std::vector<int> contacts(n, 0);
    for (auto const& c : records)
        ++contacts[c.i], ++contacts[c.j];
    if (out.predicted.translations)
        for (int a = 0; a < 3; ++a)
        {
            Eigen::VectorXd e = Eigen::VectorXd::Zero(dofs);
            for (std::size_t i = 0; i < n; ++i)
                if (contacts[i] > 0)
                    e[Eigen::Index(i) * kDofsPerRod + a] = 1;
            in_null(e);
        }
    for (std::size_t i = 0; i < n; ++i)
    {
        Eigen::Index const b = Eigen::Index(i) * kDofsPerRod;
        for (int k = 0; k < kDofsPerRod; ++k)
        {
            bool const free = contacts[i] == 0 || (k >= 3 && !(packing.length[i] > 0));
            if (!free)
                continue;
            Eigen::VectorXd e = Eigen::VectorXd::Zero(dofs);
            e[b + k] = 1;
            in_null(e);
        }
        if (slides[i])
        {
            Eigen::VectorXd e = Eigen::VectorXd::Zero(dofs);
            for (int a = 0; a < 3; ++a)
                e[b + a] = axis[i][a];
            in_null(e);
        }
    }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

} // namespace scpack::linear_response
