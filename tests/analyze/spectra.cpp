#include "spectra.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace spectra
{
namespace
{

// omega2 = the given zero (or negative) entries, then omega^2 of the given omegas; weights from
// omega (sliding 1 / (1 + omega), rotation omega / (2 (1 + omega)), transverse the rest), so
// every mode's weights sum to 1.
fixtures::Spectrum from_omegas(std::vector<double> const& low, std::vector<double> const& omegas)
{
    fixtures::Spectrum s;
    s.omega2 = low;
    for (double w : omegas)
        s.omega2.push_back(w * w);
    double largest = 0;
    for (double w2 : s.omega2)
        largest = std::max(largest, std::abs(w2));
    s.zero_threshold = 1e-10 * largest; // sc_jam's rule, zero_tol 1e-10
    for (double w2 : s.omega2)
    {
        double const w = std::sqrt(std::max(w2, 0.0));
        s.sliding.push_back(1 / (1 + w));
        s.rotation.push_back(w / (2 * (1 + w)));
        s.transverse.push_back(1 - s.sliding.back() - s.rotation.back());
        s.zero_modes += std::abs(w2) <= s.zero_threshold;
        s.negative_modes += w2 < -s.zero_threshold;
    }
    s.predicted_zero_modes = s.zero_modes;
    s.softest_nonzero = omegas.front() * omegas.front();
    return s;
}

} // namespace

fixtures::Spectrum hand(int variant)
{
    // no omega on a bin edge 10^(k/10) (1, 2.512, 3.162, ...), so no rounding decides a bin
    std::vector<double> const omegas0 = {0.05, 0.12, 0.3, 0.31, 0.33, 0.5, 0.7, 0.9, 1.1, 1.5, 2,
                                         2.2,  2.4,  2.6, 3,    3.3,  4,   5,   6,   7,   8,   9};
    std::vector<double> const omegas1 = {0.07, 0.2, 0.45, 0.46, 0.6, 0.8, 1.2, 1.3, 1.4, 1.7, 1.8,
                                         2.1,  2.3, 2.7,  2.8,  3.5, 4.2, 4.4, 5.5, 6.6, 7.5};
    fixtures::Spectrum s = variant == 1 ? from_omegas({-0.01, -1e-16, 0.0, 2e-16}, omegas1)
                                        : from_omegas({-3e-16, 1e-16, 4e-16}, omegas0);
    if (variant == 1)
        s.predicted_zero_modes = 4, s.predicted_rattlers = 0, s.predicted_sliding = 1;
    if (variant == 2)
        s.status = 2;
    s.z = 3, s.dz = -6; // the hand packing's (check_json.cpp)
    return s;
}

fixtures::Spectrum model(std::size_t n_rods, double z, double dz)
{
    double const w_star = std::min(dz / 2, 1.5), w_max = 3;
    // the cumulative of D: w^3 / (3 w*^2) below w*, w*/3 + (w - w*) above; inverted at even steps
    double const total = w_star / 3 + (w_max - w_star);
    std::size_t const m = 5 * n_rods - 3;
    std::vector<double> omegas(m);
    for (std::size_t i = 0; i < m; ++i)
    {
        double const u = (double(i) + 0.5) / double(m) * total;
        omegas[i] = u < w_star / 3 ? std::cbrt(3 * u * w_star * w_star) : w_star + (u - w_star / 3);
    }
    fixtures::Spectrum s = from_omegas({-4e-16, 1e-16, 5e-16}, omegas);
    for (std::size_t k = 0; k < s.omega2.size(); ++k) // sliding-rich below w*, rotation-rich above
    {
        double const w = std::sqrt(std::max(s.omega2[k], 0.0));
        s.sliding[k] = 0.7 * std::exp(-w / w_star);
        s.rotation[k] = 0.8 * (1 - std::exp(-w)) * (1 - s.sliding[k]);
        s.transverse[k] = 1 - s.sliding[k] - s.rotation[k];
    }
    s.z = z, s.dz = dz;
    return s;
}

} // namespace spectra
