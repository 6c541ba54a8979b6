// The exact-geometry diagnostics of a packing (observables/exact_geometry.hpp) against an
// independent brute-force sum over all N^2/2 pairs (nearest image by search over lattice
// shifts): the exact forces, torques, energy, contact count and pressure, and the model's
// energy, contact count and pressure for the rule the packing was minimised with.
#include "catch_compat.hpp"

#include <cmath>
#include <vector>

#include "harness/scenes.hpp"
#include "harness/test_backend.hpp"
#include "harness/two_point_reference.hpp"
#include "scpack/scpack.hpp"

using namespace scpack;
using geometry::NearParallelRule;

namespace
{
struct BruteForce
{
    double energy_exact = 0, energy_model = 0;
    double max_force = 0, max_torque = 0, mean_force = 0;
    double z_exact = 0, z_model = 0, p_exact = 0, p_model = 0;
};

double z_of(std::vector<int> const& degree, long long contacts)
{
    long long active = 0;
    for (int d : degree)
        active += d > 0;
    return active > 0 ? 2.0 * double(contacts) / double(active) : 0.0;
}

BruteForce brute_force(Packing<double> const& pk, contact::ContactParams<double> const& cp)
{
    BruteForce b;
    std::size_t const n = pk.size();
    double const V = pk.box.edge * pk.box.edge * pk.box.edge, k = cp.k_n;
    std::vector<Vec3<double>> u(n), F(n, Vec3<double>{0, 0, 0}), T(n, Vec3<double>{0, 0, 0});
    for (std::size_t i = 0; i < n; ++i)
        u[i] = body_axis(normalized(pk.quat[i]));
    std::vector<int> deg_exact(n, 0), deg_model(n, 0);
    long long nc_exact = 0, nc_model = 0;
    double fsum = 0;
    auto const& np = cp.near_parallel;
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j)
        {
            Vec3<double> const R = test_harness::brute_image(pk.box.edge, pk.box.strain, pk.pos[i] - pk.pos[j]);
            double const hi = 0.5 * pk.length[i], hj = 0.5 * pk.length[j], d = 0.5 * (pk.diam[i] + pk.diam[j]);
            // exact geometry
            auto const ex = geometry::closest_points_exact(R, u[i], hi, u[j], hj);
            double const dist = std::sqrt(ex.dist2);
            if (dist < d)
            {
                Vec3<double> const f = (k * (d - dist)) * geometry::contact_normal(ex.r, dist, u[i], u[j]);
                F[i] += f;
                F[j] -= f;
                T[i] += cross(ex.s * u[i], f);
                T[j] -= cross(ex.t * u[j], f);
                b.energy_exact += 0.5 * k * (d - dist) * (d - dist);
                b.p_exact += dot(f, R) / (3 * V);
                fsum += norm(f);
                ++nc_exact;
                ++deg_exact[i];
                ++deg_exact[j];
            }
            // the model: the blend moves the location; two_point's pair force is -dU/dR_ij
            if (np.rule == NearParallelRule::two_point)
            {
                test_harness::Pair const p{R, u[i], u[j], hi, hj, d};
                double const U = test_harness::reference_energy(p, np.two_point_angle, k);
                if (U > 0)
                {
                    double const h = 1e-6;
                    Vec3<double> f{0, 0, 0};
                    for (int c = 0; c < 3; ++c)
                    {
                        test_harness::Pair a = p, m = p;
                        a.r0[c] += h;
                        m.r0[c] -= h;
                        f[c] = -(test_harness::reference_energy(a, np.two_point_angle, k) -
                                 test_harness::reference_energy(m, np.two_point_angle, k)) /
                               (2 * h);
                    }
                    b.energy_model += U;
                    b.p_model += dot(f, R) / (3 * V);
                    ++nc_model;
                    ++deg_model[i];
                    ++deg_model[j];
                }
            }
            else
            {
                auto const c = geometry::closest_approach(R, u[i], hi, u[j], hj, np);
                double const dm = std::sqrt(c.dist2);
                if (dm < d)
                {
                    Vec3<double> const f = (k * (d - dm)) * geometry::contact_normal(c.r, dm, u[i], u[j]);
                    b.energy_model += 0.5 * k * (d - dm) * (d - dm);
                    b.p_model += dot(f, R) / (3 * V);
                    ++nc_model;
                    ++deg_model[i];
                    ++deg_model[j];
                }
            }
        }
    for (std::size_t i = 0; i < n; ++i)
    {
        b.max_force = std::max(b.max_force, norm(F[i]));
        b.max_torque = std::max(b.max_torque, norm(T[i]));
    }
    b.mean_force = fsum / double(nc_exact);
    b.z_exact = z_of(deg_exact, nc_exact);
    b.z_model = z_of(deg_model, nc_model);
    return b;
}
} // namespace

TEST_CASE("exact-geometry diagnostics equal a brute-force pair sum", "[observables][exact_geometry]")
{
    struct Case
    {
        NearParallelRule rule;
        double strain;
    };
    for (Case const cs : {Case{NearParallelRule::linear_theta, 0.0}, Case{NearParallelRule::two_point, 0.0},
                          Case{NearParallelRule::smooth_theta, 0.1}})
    {
        INFO("rule " << int(cs.rule) << ", strain " << cs.strain);
        minimize::MinimizeParams<double> prm;
        prm.contact.near_parallel.rule = cs.rule;
        prm.contact.near_parallel.theta_thres = 0.3;      // the blends: many pairs inside the rule's range
        prm.contact.near_parallel.two_point_angle = 0.3; // the same for two_point
        prm.contact.k_n = 1.5;
        prm.max_steps = 1500; // towards a minimum of the model, not necessarily converged
        Packing<double> start = test_harness::random_scene(256, 3, 0.70, 17);
        start.box.strain = cs.strain;
        minimize::Minimizer<TestBackend> m(make_test_backend(), start, prm);
        auto const r = m.minimize();
        Packing<double> const pk = m.packing();
        auto const model = observables::compute_observables(pk, m.contacts(), prm.contact.k_n);
        NearParallelRule const exact = NearParallelRule::exact;
        auto const ce = m.contacts(&exact);
        auto const xact = observables::compute_observables(pk, ce, prm.contact.k_n);
        auto const x = observables::exact_geometry_diagnostics(pk, ce, model, xact);
        BruteForce const b = brute_force(pk, prm.contact);
        INFO(r.message << "; |E_model - E_exact| / E_exact " << x.energy_rel_error << ", exact residuals "
                       << x.residual_force << " " << x.residual_torque);
        CHECK(x.energy_exact == Approx(b.energy_exact).epsilon(1e-11));
        CHECK(x.energy_model == Approx(b.energy_model).epsilon(1e-11));
        CHECK(x.energy_rel_error == Approx(std::abs(b.energy_model - b.energy_exact) / b.energy_exact).epsilon(1e-8));
        CHECK(x.max_net_force == Approx(b.max_force).epsilon(1e-9));
        CHECK(x.max_net_torque == Approx(b.max_torque).epsilon(1e-9));
        CHECK(x.mean_contact_force == Approx(b.mean_force).epsilon(1e-11));
        double lbar = 0;
        for (double l : pk.length)
            lbar += 0.5 * l / double(pk.size());
        CHECK(x.residual_force == Approx(b.max_force / b.mean_force).epsilon(1e-9));
        CHECK(x.residual_torque == Approx(b.max_torque / (b.mean_force * lbar)).epsilon(1e-9));
        CHECK(x.z_exact == Approx(b.z_exact).epsilon(1e-14));
        CHECK(x.z_model == Approx(b.z_model).epsilon(1e-14));
        CHECK(x.p_exact == Approx(b.p_exact).epsilon(1e-11));
        CHECK(x.p_model == Approx(b.p_model).epsilon(1e-7)); // two_point: finite differences
        // the diagnostics see something: the model minimum is no exact one
        CHECK(x.energy_rel_error > 1e-4);
        CHECK(x.residual_force > 1e-2);
    }
}
