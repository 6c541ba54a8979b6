// The two_point rule through the engine (the pair-force kernel every backend runs), against
// the energy written from its definition (harness/two_point_reference.hpp) summed over all
// pairs by brute force: per-rod forces and torques are central finite differences of it on
// periodic clusters of nearly aligned rods; plain dynamics conserves it; the pressure tensor
// of the contact records is its affine-strain derivative; a small packing jams with it.
#include "catch_compat.hpp"

#include <cmath>
#include <vector>

#include "harness/force_balance.hpp"
#include "harness/gradient_check.hpp"
#include "harness/random_geometry.hpp"
#include "harness/scenes.hpp"
#include "harness/test_backend.hpp"
#include "harness/two_point_reference.hpp"
#include "scpack/minimize/plain_dynamics.hpp"
#include "scpack/scpack.hpp"

using namespace scpack;
using geometry::NearParallelRule;

using test_harness::random_unit;

namespace
{
constexpr double kAngle = 0.25; // two_point_angle of these tests: most pairs of the scenes below it

// An axis within about `tilt` of +-z.
Vec3<double> near_z(init::SplitMix64& g, double tilt)
{
    Vec3<double> a = Vec3<double>{0, 0, g.uniform() < 0.5 ? 1.0 : -1.0} + tilt * random_unit(g);
    return (1 / norm(a)) * a;
}

using test_harness::Rods;
using test_harness::to_packing;

test_harness::Pair pair_of(Rods const& s, int i, int j)
{
    Vec3<double> const r0 = test_harness::brute_image(s.L, s.gamma, s.pos[i] - s.pos[j]);
    return {r0, s.axis[i], s.axis[j], s.half[i], s.half[j], 0.5 * (s.diam[i] + s.diam[j])};
}

double energy(Rods const& s, double k)
{
    double e = 0;
    for (std::size_t i = 0; i < s.pos.size(); ++i)
        for (std::size_t j = i + 1; j < s.pos.size(); ++j)
            e += test_harness::reference_energy(pair_of(s, int(i), int(j)), kAngle, k);
    return e;
}

template <class Policy = minimize::Fire<double>>
minimize::MinimizeParams<double, Policy> two_point_params(double k = 1.0)
{
    minimize::MinimizeParams<double, Policy> prm;
    prm.contact.near_parallel.rule = NearParallelRule::two_point;
    prm.contact.near_parallel.two_point_angle = kAngle;
    prm.contact.k_n = k;
    return prm;
}

// A bundle of n nearly aligned rods (two of them exactly parallel) around `centre`, every
// contact well away from |r| = 0 and from the rule's kinks, with at least n contacts of
// which some below the angle.
Rods aligned_cluster(init::SplitMix64& g, int n, Vec3<double> centre, double L, double gamma, double tilt = 0.3)
{
    while (true)
    {
        Rods s;
        s.L = L;
        s.gamma = gamma;
        for (int i = 0; i < n; ++i)
        {
            s.pos.push_back(centre + Vec3<double>{1.6 * (g.uniform() - 0.5), 1.6 * (g.uniform() - 0.5),
                                                  3.0 * (g.uniform() - 0.5)});
            s.axis.push_back(i == 1 ? s.axis[0] : near_z(g, tilt));
            s.diam.push_back(g.uniform() < 0.5 ? 1.0 : 1.4);
            s.half.push_back(0.8 + 1.5 * g.uniform());
        }
        int contacts = 0, below = 0;
        bool ok = true;
        for (int i = 0; i < n && ok; ++i)
            for (int j = i + 1; j < n && ok; ++j)
            {
                auto const p = pair_of(s, i, j);
                auto const ex = geometry::closest_points_exact(p.r0, p.ua, p.ha, p.ub, p.hb);
                double const dist = std::sqrt(ex.dist2);
                if (dist >= p.d)
                    continue;
                ++contacts;
                below += std::atan2(norm(cross(p.ua, p.ub)), std::abs(dot(p.ua, p.ub))) < kAngle;
                ok = dist > 0.05 && test_harness::kink_distance(p) > 1e-4;
            }
        if (ok && contacts >= (n == 2 ? 1 : n) && below >= (n == 2 ? 1 : 2))
            return s;
    }
}

// A random start with the axes turned towards z: many contacts below the angle.
Packing<double> aligned_scene(int n, double alpha, double phi, std::uint64_t seed, double tilt)
{
    Packing<double> p = test_harness::random_scene(n, alpha, phi, seed);
    init::SplitMix64 g(seed + 1000);
    for (auto& q : p.quat)
        q = quat_from_axis(near_z(g, tilt));
    return p;
}
} // namespace

TEST_CASE("two_point: per-rod forces and torques are -grad E on periodic clusters", "[forces][two_point]")
{
    init::SplitMix64 g(2024);
    struct Scene
    {
        char const* name;
        Vec3<double> centre;
        double gamma;
    };
    for (Scene const sc : {Scene{"inside the box", {10, 10, 10}, 0.0},
                           Scene{"across the corner", {0.2, 19.9, 0.1}, 0.0},
                           Scene{"across the corner, Lees-Edwards gamma = 0.3", {0.3, 0.1, 19.8}, 0.3}})
        for (int n : {3, 5, 7})
        {
            INFO(sc.name << ", " << n << " rods");
            Rods s = aligned_cluster(g, n, sc.centre, 20, sc.gamma);
            double const k = n == 5 ? 2.0 : 1.0;
            minimize::Minimizer<TestBackend> m(make_test_backend(), to_packing(s), two_point_params(k));
            std::vector<Vec3<double>> F, T;
            m.forces(F, T);
            double const e = energy(s, k);
            REQUIRE(e > 0);
            CHECK(m.fire_state().energy == Approx(e).epsilon(1e-12));
            test_harness::check_gradients(s, F, T, [k](Rods const& r) { return energy(r, k); });
            // an isolated cluster: no net force, no net torque about a common origin
            Vec3<double> net_f{0, 0, 0}, net_t{0, 0, 0};
            for (int i = 0; i < n; ++i)
            {
                net_f += F[i];
                net_t += T[i] + cross(s.pos[i] - sc.centre, F[i]);
                CHECK(std::abs(dot(T[i], s.axis[i])) < 1e-12 * (1 + norm(T[i])));
            }
            CHECK(norm(net_f) < 1e-12);
            CHECK(norm(net_t) < 1e-11);
        }
}

TEST_CASE("two_point: two rods through the engine, f_ji = -f_ij bit for bit", "[forces][two_point]")
{
    init::SplitMix64 g(8);
    for (int k = 0; k < 30; ++k)
    {
        Rods s = aligned_cluster(g, 2, {0.1, 0.1, 0.1}, 20, 0.1);
        minimize::Minimizer<TestBackend> m(make_test_backend(), to_packing(s), two_point_params());
        std::vector<Vec3<double>> F, T;
        m.forces(F, T);
        REQUIRE(F[0].x == -F[1].x);
        REQUIRE(F[0].y == -F[1].y);
        REQUIRE(F[0].z == -F[1].z);
    }
    // damping has no single contact point to act on with this rule: refused
    auto prm = two_point_params();
    prm.contact.c_n = 0.1;
    Rods const s = aligned_cluster(g, 2, {5, 5, 5}, 20, 0);
    REQUIRE_THROWS_AS(minimize::Minimizer<TestBackend>(make_test_backend(), to_packing(s), prm), Error);
}

TEST_CASE("two_point: plain dynamics conserves E + E_kin through near-parallel contacts", "[stability][two_point]")
{
    // a bundle of six nearly aligned rods, overlapping, set moving and turning: the angles
    // between them cross the rule's angle and pass near 0 (checked); with forces and torques
    // the gradient of E, velocity Verlet keeps E + E_kin to O(dt^2)
    init::SplitMix64 g(12);
    Rods const s = aligned_cluster(g, 6, {10, 10, 10}, 30, 0, 0.12);
    Packing<double> p = to_packing(s);
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        p.vel.push_back(0.02 * random_unit(g));
        p.angmom.push_back(cross(s.axis[i], 0.05 * random_unit(g))); // normal to the axis
    }
    using Policy = minimize::PlainDynamics<double>;
    auto deviation = [&](double dt, double& e0, double& min_theta,
                         NearParallelRule rule = NearParallelRule::two_point) {
        auto prm = two_point_params<Policy>();
        prm.contact.near_parallel.rule = rule;
        prm.contact.near_parallel.theta_thres = kAngle; // the blend of the control below
        prm.dt = dt;
        prm.check_interval = 100000;
        minimize::Minimizer<TestBackend, double, Policy> m(make_test_backend(), p, prm);
        m.run_steps(1);
        auto const f0 = m.fire_state();
        e0 = double(f0.energy + f0.ekin);
        double dev = 0;
        min_theta = 10;
        int const blocks = 50;
        long long const per = (long long)std::llround(50.0 / dt / blocks); // 50 time units
        for (int b = 0; b < blocks; ++b)
        {
            m.run_steps(per);
            auto const f = m.fire_state();
            dev = std::max(dev, std::abs(double(f.energy + f.ekin) - e0));
            Packing<double> const q = m.packing();
            for (std::size_t i = 0; i < q.size(); ++i)
                for (std::size_t j = i + 1; j < q.size(); ++j)
                {
                    Vec3<double> const ui = body_axis(q.quat[i]), uj = body_axis(q.quat[j]);
                    auto const pr = test_harness::Pair{test_harness::brute_image(q.box.edge, 0, q.pos[i] - q.pos[j]),
                                                       ui, uj, 0.5 * q.length[i], 0.5 * q.length[j],
                                                       0.5 * (q.diam[i] + q.diam[j])};
                    if (test_harness::reference_energy(pr, kAngle) > 0)
                        min_theta = std::min(min_theta, std::atan2(norm(cross(ui, uj)), std::abs(dot(ui, uj))));
                }
        }
        return dev;
    };
    double e0 = 0, e0h = 0, th = 0, thh = 0;
    double const dev = deviation(0.01, e0, th), dev_half = deviation(0.005, e0h, thh);
    INFO("E + E_kin " << e0 << ": max deviation " << dev << " (dt 0.01), " << dev_half
                      << " (dt 0.005); smallest contact angle " << th);
    REQUIRE(e0 > 1e-3);
    CHECK(th < 0.25 * kAngle); // where the end terms carry 85 % of the energy
    CHECK(dev < 1e-3 * e0);
    // second order: halving dt cuts the error about fourfold (a non-conservative torque would
    // leave a drift that does not shrink so)
    CHECK(dev_half < 0.4 * dev);
    // the control: the paper's blend over the same angle is not conservative, and the test sees
    // it (measured: E + E_kin drifts by 5 % at either dt)
    double e0b = 0, thb = 0;
    double const dev_blend = deviation(0.01, e0b, thb, NearParallelRule::linear_theta);
    INFO("linear_theta: max deviation " << dev_blend);
    CHECK(dev_blend > 100 * dev);
}

TEST_CASE("two_point: contact records consistent with the energy; P = affine-strain derivative of E",
          "[pressure][two_point]")
{
    auto const prm = two_point_params(1.5);
    for (double strain : {0.0, 0.1})
    {
        INFO("strain " << strain);
        Packing<double> p0 = aligned_scene(300, 4, 0.55, 31, 0.25);
        p0.box.strain = strain;
        minimize::Minimizer<TestBackend> m0(make_test_backend(), p0, prm);
        auto const contacts = m0.contacts();
        Packing<double> const pk = m0.packing();
        auto const o = observables::compute_observables(pk, contacts, prm.contact.k_n);
        // records: the energy, the per-rod net forces, and the contact set of the exact geometry
        CHECK(o.energy == Approx(m0.fire_state().energy).epsilon(1e-12));
        std::vector<Vec3<double>> F, T, Fr(pk.size(), Vec3<double>{0, 0, 0});
        m0.forces(F, T);
        for (auto const& c : contacts)
        {
            Fr[std::size_t(c.i)] += c.force;
            Fr[std::size_t(c.j)] -= c.force;
        }
        double fmax = 0;
        for (std::size_t i = 0; i < F.size(); ++i)
        {
            fmax = std::max(fmax, norm(F[i] - Fr[i]));
        }
        CHECK(fmax < 1e-12);
        NearParallelRule const exact = NearParallelRule::exact;
        auto const ce = m0.contacts(&exact);
        CHECK(contacts.size() == ce.size());
        int below = 0;
        for (std::size_t k = 0; k < ce.size(); ++k)
        {
            Vec3<double> const ui = body_axis(normalized(pk.quat[std::size_t(ce[k].i)]));
            Vec3<double> const uj = body_axis(normalized(pk.quat[std::size_t(ce[k].j)]));
            below += std::atan2(norm(cross(ui, uj)), std::abs(dot(ui, uj))) < kAngle;
        }
        INFO(contacts.size() << " contacts, " << below << " below the angle");
        REQUIRE(below > 200);
        // p = -dE/dV under an affine dilation, sigma = (1/V) dE/dgamma under an affine shear
        double const V = o.volume, eps = 1e-6;
        minimize::Minimizer<TestBackend> mp(make_test_backend(), p0, prm), mm(make_test_backend(), p0, prm);
        mp.compress(eps);
        mm.compress(-eps);
        double const minus_dEdV = -(mp.fire_state().energy - mm.fire_state().energy) / (V * (1 - eps) - V * (1 + eps));
        INFO("p " << o.p << ", -dE/dV " << minus_dEdV);
        CHECK(o.p > 0);
        CHECK(minus_dEdV == Approx(o.p).epsilon(1e-5));
        minimize::Minimizer<TestBackend> sp(make_test_backend(), p0, prm), sm(make_test_backend(), p0, prm);
        sp.shear(eps);
        sm.shear(-eps);
        double const dEdg = (sp.fire_state().energy - sm.fire_state().energy) / (2 * eps);
        INFO("sigma " << o.sigma << ", (1/V) dE/dgamma " << dEdg / V);
        CHECK(dEdg / V == Approx(o.sigma).margin(1e-5 * o.p));
        // and it is not the exact geometry's (the test tells the two apart)
        auto const oe = observables::compute_observables(pk, ce, prm.contact.k_n);
        CHECK(std::abs(oe.p - o.p) > 1e-3 * o.p);
    }
}

TEST_CASE("two_point: a small packing above jamming converges", "[minimize][two_point]")
{
    auto prm = two_point_params();
    prm.contact.near_parallel.two_point_angle = 0.1;
    prm.max_steps = 200000;
    Packing<double> const start = test_harness::random_scene(160, 2, 0.70, 5);
    minimize::Minimizer<TestBackend> m(make_test_backend(), start, prm);
    auto const r = m.minimize();
    INFO(r.message << " after " << r.steps << " steps");
    REQUIRE(r.status == minimize::Status::converged);
    auto const c = m.contacts();
    auto const o = observables::compute_observables(m.packing(), c, 1.0);
    CHECK(o.z > 6.0);
    CHECK(o.p > 0);
    // force balance against an independent recount of the mean contact force
    CHECK(test_harness::force_balance_residual(m) < 1e-3);
}
