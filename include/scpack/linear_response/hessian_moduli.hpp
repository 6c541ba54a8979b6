#pragma once
// Moduli from the linear response of a packing (docs/linear_response.md): for a strain gamma
// applied affinely, the rods relax by dq/dgamma = H^+ b (force balance to first order,
// linear_response/stiffness.hpp), and every stress observable changes by
//
//   dS/dgamma = dS/dgamma|_affine + (dS/dq) . dq/dgamma.
//
// K = dp/dgamma and K_s = dp_s/dgamma under bulk strain, mu = dsigma/dgamma and mu_s under
// shear: the slopes the quasistatic protocols fit (protocol/quasistatic_response.hpp), at
// zero strain, with no strain step, no minimisation and no contact change. Host code (Eigen).
//
// The solve. H is singular: rods without contacts, the three translations of the whole
// packing, and every other exact zero mode (a rod sliding along its axis with no end contact
// under the exact rule). b has no part along an exact zero mode (the energy does not change
// along it at any strain), so the relaxation is defined up to zero modes, which no stress
// observable sees. Sparse LU of H + delta I (delta 1e-12 of H's largest diagonal term: a
// pivot for every zero mode) followed by iterative refinement against H itself, which removes
// the shift's bias from every mode stiffer than delta; the residual |H x - b| / |b| is
// reported. H need not be symmetric (the location blends), so LU rather than Cholesky or CG.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include <Eigen/SparseLU>

#include "scpack/core/error.hpp"
#include "scpack/linear_response/moduli_record.hpp"
#include "scpack/linear_response/stiffness.hpp"

namespace scpack::linear_response
{

struct RelaxationSolve
{
    Eigen::VectorXd x;      // dq/dgamma
    double residual = 0;    // |H x - b| / |b| (0 when b = 0)
    int refinements = 0;    // LU solves after the first
};

// Solve H x = b with the factorisation lu of H + delta I, refining until the residual stops
// falling (at most max_refinements further solves).
inline RelaxationSolve solve_relaxation(Eigen::SparseMatrix<double> const& H,
                                        Eigen::SparseLU<Eigen::SparseMatrix<double>> const& lu,
                                        Eigen::VectorXd const& b, int max_refinements = 30)
{
    RelaxationSolve s;
    double const nb = b.norm();
    s.x = Eigen::VectorXd::Zero(b.size());
    if (!(nb > 0))
        return s;
    Eigen::VectorXd r = b;
    double best = 1.0;
    Eigen::VectorXd best_x = s.x;
    for (int k = 0; k <= max_refinements; ++k)
    {
        s.x += lu.solve(r);
        r = b - H * s.x;
        double const res = r.norm() / nb;
        if (k > 0)
            ++s.refinements;
        if (res < best)
        {
            bool const slow = res > 0.5 * best;
            best = res;
            best_x = s.x;
            if (slow || res < 1e-14)
                break;
        }
        else
            break;
    }
    s.x = best_x;
    s.residual = best;
    return s;
}

inline HessianModuli hessian_moduli(StiffnessSystem const& sys)
{
    HessianModuli m;
    m.p = sys.S[stress_p], m.p_s = sys.S[stress_p_side];
    m.sigma = sys.S[stress_sigma], m.sigma_s = sys.S[stress_sigma_side];
    m.K_affine = sys.dS_dstrain[stress_p][strain_bulk];
    m.K_s_affine = sys.dS_dstrain[stress_p_side][strain_bulk];
    m.mu_affine = sys.dS_dstrain[stress_sigma][strain_shear];
    m.mu_s_affine = sys.dS_dstrain[stress_sigma_side][strain_shear];
    m.dofs = sys.H.rows();
    m.nonzeros = sys.H.nonZeros();
    m.contacts = sys.contacts;
    m.asymmetry = asymmetry(sys.H);
    if (sys.contacts == 0)
    {
        m.K = m.K_affine, m.K_s = m.K_s_affine, m.mu = m.mu_affine, m.mu_s = m.mu_s_affine;
        return m;
    }

    double max_diag = 0;
    for (Eigen::Index k = 0; k < sys.H.rows(); ++k)
        max_diag = std::max(max_diag, std::abs(sys.H.coeff(k, k)));
    m.shift = 1e-12 * max_diag;
    Eigen::SparseMatrix<double> A = sys.H;
    for (Eigen::Index k = 0; k < A.rows(); ++k)
        A.coeffRef(k, k) += m.shift;
    A.makeCompressed();
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(A);
    if (lu.info() != Eigen::Success)
        throw Error("linear_response::hessian_moduli: the sparse LU of the stiffness matrix failed (" +
                    std::string(lu.lastErrorMessage()) + ")");
    RelaxationSolve const bulk = solve_relaxation(sys.H, lu, sys.dQ_dstrain[strain_bulk]);
    RelaxationSolve const shear = solve_relaxation(sys.H, lu, sys.dQ_dstrain[strain_shear]);
    m.residual_bulk = bulk.residual, m.refinements_bulk = bulk.refinements;
    m.residual_shear = shear.residual, m.refinements_shear = shear.refinements;
    m.K = m.K_affine + sys.dS_dq[stress_p].dot(bulk.x);
    m.K_s = m.K_s_affine + sys.dS_dq[stress_p_side].dot(bulk.x);
    m.mu = m.mu_affine + sys.dS_dq[stress_sigma].dot(shear.x);
    m.mu_s = m.mu_s_affine + sys.dS_dq[stress_sigma_side].dot(shear.x);
    return m;
}

// The whole chain from a packing and its contact records.
template <class Real>
HessianModuli hessian_moduli(Packing<Real> const& packing, std::vector<contact::ContactRecord<Real>> const& records,
                             contact::ContactParams<double> const& prm)
{
    auto const t0 = std::chrono::steady_clock::now();
    HessianModuli m = hessian_moduli(stiffness_system(packing, records, prm));
    m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return m;
}

} // namespace scpack::linear_response
