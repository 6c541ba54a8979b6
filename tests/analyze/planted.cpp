#include "planted.hpp"

#include <cmath>
#include <cstdio>

namespace planted
{

std::vector<std::pair<std::string, fixtures::Fixture>> packings()
{
    std::vector<std::pair<std::string, fixtures::Fixture>> out;
    for (double alpha : alphas)
        for (int k = 0; k < int(std::size(dz_targets)); ++k)
        {
            double const dz_t = dz_targets[k];
            long long const n_ec = std::llround(n_rods * (f0(alpha) + c * dz_t)) + f_noise[k];
            long long const n_c = std::llround(n_rods * (dz_t + 8) / 2 + double(n_ec));
            // the packing's actual dz, computed as sc_analyze computes it
            double const dz = 2.0 * double(n_c) / n_rods - (8.0 + 2.0 * (double(n_ec) / n_rods));
            fixtures::Fixture fx;
            fx.diam.assign(n_rods, 1.0);
            fx.length.assign(n_rods, alpha);
            fx.edge = 20;
            double const volume = fx.edge * fx.edge * fx.edge;
            double const p = A * std::pow(dz, t) * (1 + 0.02 * p_noise[k]);
            double const F = 3 * volume * p / double(n_c);
            for (long long m = 0; m < n_c; ++m)
            {
                int const step = int(1 + m / n_rods), a = int(m % n_rods), b = (a + step) % n_rods;
                int end_a = 0;
                if (a < n_ec && step <= 2)
                    end_a = step == 1 ? +1 : -1;
                // canonical order i < j; f^a R^b is unchanged when both flip sign
                fx.contacts.push_back(a < b ? fixtures::axial_contact(a, b, end_a, 0, 0, F, 1)
                                            : fixtures::axial_contact(b, a, 0, end_a, 0, F, 1));
            }
            fx.config_resolved = R"({"scene": {"alpha": )" + std::to_string(alpha) + "}}";
            char name[64];
            std::snprintf(name, sizeof name, "alpha%g_dz%g.h5", alpha, dz_t);
            out.emplace_back(name, std::move(fx));
        }
    return out;
}

} // namespace planted
