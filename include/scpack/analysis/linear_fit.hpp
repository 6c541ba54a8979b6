#pragma once
// Straight-line least squares y = a + b x with the standard error of both coefficients and
// R^2 (host code; needs Eigen). The moduli are slopes of such fits (docs/moduli.md).

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "scpack/core/error.hpp"

namespace scpack::analysis
{

struct LineFit
{
    double intercept = 0, slope = 0;
    double intercept_err = 0, slope_err = 0; // standard errors (NaN with two points)
    double r2 = 0;                           // 1 - SSR / SST (1 when y is constant and fitted exactly)
    int points = 0;
};

inline LineFit fit_line(std::vector<double> const& x, std::vector<double> const& y)
{
    SCPACK_REQUIRE(x.size() == y.size(), "fit_line: x and y differ in length");
    SCPACK_REQUIRE(x.size() >= 2, "fit_line: a line needs at least two points");
    Eigen::Index const n = Eigen::Index(x.size());
    Eigen::MatrixXd A(n, 2);
    Eigen::VectorXd b(n);
    for (Eigen::Index k = 0; k < n; ++k)
    {
        A(k, 0) = 1;
        A(k, 1) = x[std::size_t(k)];
        b(k) = y[std::size_t(k)];
    }
    // QR rather than the normal equations: strains of 1e-5 make A^T A ill-conditioned
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    SCPACK_REQUIRE(qr.rank() == 2, "fit_line: all x are equal");
    Eigen::Vector2d const c = qr.solve(b);
    Eigen::VectorXd const res = b - A * c;
    double const ssr = res.squaredNorm();
    double const mean = b.mean();
    double const sst = (b.array() - mean).square().sum();
    LineFit f;
    f.intercept = c(0);
    f.slope = c(1);
    f.points = int(n);
    f.r2 = sst > 0 ? 1.0 - ssr / sst : 1.0;
    if (n > 2)
    {
        // centred sums: (A^T A)^-1 would lose digits at strains of 1e-5
        Eigen::VectorXd const xs = A.col(1);
        double const xbar = xs.mean();
        double const sxx = (xs.array() - xbar).square().sum();
        double const s2 = ssr / double(n - 2);
        f.slope_err = std::sqrt(s2 / sxx);
        f.intercept_err = std::sqrt(s2 * (1.0 / double(n) + xbar * xbar / sxx));
    }
    else
        f.intercept_err = f.slope_err = std::numeric_limits<double>::quiet_NaN();
    return f;
}

} // namespace scpack::analysis
