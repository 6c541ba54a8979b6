#include "planted.hpp"

#include <cmath>
#include <cstdio>

#include "scpack/geometry/spherocylinder.hpp"
#include "spectra.hpp"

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
            // the collapses: one overlap for every contact; exact lines for the response
            double const u = dz * std::pow(alpha, a_collapse);
            auto noisy = [&](int shift) { return 1 + 0.01 * p_noise[(k + shift) % std::size(p_noise)]; };
            double const d2 = std::pow(alpha, -b_overlap) * overlap_master(u) * noisy(1);
            for (auto& c : fx.contacts)
                c.overlap = std::sqrt(d2);
            // K_hat_s = K_s l / (phi z_s): the K_s that gives the planted K_hat_s
            double const phi = n_rods * scpack::geometry::sc_volume(1.0, alpha) / volume;
            double const z_s = 2.0 * double(n_c) / n_rods - 2.0 * double(n_ec) / n_rods;
            double const K_s = std::pow(alpha, -b_K) * bulk_side_master(u) * noisy(2) * phi * z_s / alpha;
            double const mu = std::pow(alpha, -b_mu) * C_mu * dz * noisy(3);
            fixtures::Series bulk{"bulk", {}, {}, {}, {}, {}, 1.0}, shear{"shear", {}, {}, {}, {}, {}, mu};
            for (int step = 0; step < 4; ++step)
            {
                double const g = 1e-5 * step;
                bulk.strain.push_back(g), bulk.stress.push_back(p + 1.0 * g), bulk.side.push_back(0.5 * p + K_s * g);
                shear.strain.push_back(g), shear.stress.push_back(mu * g), shear.side.push_back(0.5 * mu * g);
                for (auto* s : {&bulk, &shear})
                    s->branch.push_back(step == 0 ? 0 : 1), s->broken.push_back(0);
            }
            fx.response = {bulk, shear};
            fx.spectrum = spectra::model(n_rods, 2.0 * double(n_c) / n_rods, dz);
            fx.config_resolved = R"({"scene": {"alpha": )" + std::to_string(alpha) + "}}";
            char name[64];
            std::snprintf(name, sizeof name, "alpha%g_dz%g.h5", alpha, dz_t);
            out.emplace_back(name, std::move(fx));
        }
    return out;
}

} // namespace planted
