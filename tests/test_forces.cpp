// Contact forces and torques against central finite differences of the energy
// E = sum k delta^2 / 2, computed here by an independent all-pairs sum (brute-force minimum
// image over the lattice images, exact closest points). Exact geometry throughout
// (NearParallelRule::exact): the blend is not conservative (docs/conventions.md, "Contact geometry").
//
// Conventions checked: F_i = -dE/dR_i; for a rotation of rod i by eps about the lab axis e,
// u_i -> R(eps e) u_i (i.e. q -> exp(eps/2 e) q), dE/deps = -tau_i . e.
#include "catch_compat.hpp"

#include <cmath>
#include <vector>

#include "harness/gradient_check.hpp"
#include "harness/random_geometry.hpp"
#include "harness/scenes.hpp"
#include "harness/test_backend.hpp"
#include "scpack/scpack.hpp"

using namespace scpack;
using geometry::NearParallelRule;

using test_harness::random_unit;
using test_harness::brute_image;

namespace
{
using test_harness::Rods;
using test_harness::to_packing;

double pair_energy(Rods const& s, int i, int j)
{
    Vec3<double> const r0 = brute_image(s.L, s.gamma, s.pos[i] - s.pos[j]);
    auto const c = geometry::closest_points_exact(r0, s.axis[i], s.half[i], s.axis[j], s.half[j]);
    double const dij = 0.5 * (s.diam[i] + s.diam[j]);
    double const dist = std::sqrt(c.dist2);
    return dist < dij ? 0.5 * (dij - dist) * (dij - dist) : 0.0;
}

double energy(Rods const& s)
{
    double e = 0;
    for (std::size_t i = 0; i < s.pos.size(); ++i)
        for (std::size_t j = i + 1; j < s.pos.size(); ++j)
            e += pair_energy(s, int(i), int(j));
    return e;
}

// Contacting pairs well away from the kinks of the exact distance (crossing, parallel).
bool well_conditioned(Rods const& s, int& contacts)
{
    contacts = 0;
    for (std::size_t i = 0; i < s.pos.size(); ++i)
        for (std::size_t j = i + 1; j < s.pos.size(); ++j)
        {
            Vec3<double> const r0 = brute_image(s.L, s.gamma, s.pos[i] - s.pos[j]);
            auto const c = geometry::closest_points_exact(r0, s.axis[i], s.half[i], s.axis[j], s.half[j]);
            double const dij = 0.5 * (s.diam[i] + s.diam[j]);
            double const dist = std::sqrt(c.dist2);
            if (dist >= dij)
                continue;
            ++contacts;
            if (dist < 0.05 || dij - dist < 1e-3)
                return false;
            if (s.half[i] > 0 && s.half[j] > 0 && norm(cross(s.axis[i], s.axis[j])) < 0.05)
                return false;
        }
    return true;
}

// n rods with centres in a cube of side `spread` around `centre`, well-conditioned contacts.
Rods random_cluster(init::SplitMix64& g, int n, Vec3<double> centre, double spread, double L, double gamma)
{
    int const min_contacts = n == 2 ? 1 : n;
    while (true)
    {
        Rods s;
        s.L = L;
        s.gamma = gamma;
        for (int i = 0; i < n; ++i)
        {
            s.pos.push_back(centre + Vec3<double>{spread * (g.uniform() - 0.5), spread * (g.uniform() - 0.5),
                                                  spread * (g.uniform() - 0.5)});
            s.axis.push_back(random_unit(g));
            s.diam.push_back(g.uniform() < 0.5 ? 1.0 : 1.4);
            s.half.push_back(i == 0 ? 0.0 : 0.5 * (1 + 2 * g.uniform())); // rod 0 a sphere
        }
        int contacts = 0;
        if (well_conditioned(s, contacts) && contacts >= min_contacts)
            return s;
    }
}

minimize::MinimizeParams<double> exact_params()
{
    minimize::MinimizeParams<double> prm;
    prm.contact.near_parallel.rule = NearParallelRule::exact;
    return prm;
}
} // namespace

TEST_CASE("pair force and torques are -grad E (pair_geometry, finite differences)", "[forces]")
{
    init::SplitMix64 g(31);
    box::PeriodicBox<double> box;
    box.edge = 50;
    geometry::NearParallelParams<double> np;
    np.rule = NearParallelRule::exact;
    int tested = 0;
    while (tested < 400)
    {
        Rods s = random_cluster(g, 2, {0, 0, 0}, 2.5, 50, 0);
        s.half[0] = g.uniform() < 0.2 ? 0.0 : 0.5 + 2 * g.uniform();
        s.half[1] = g.uniform() < 0.2 ? 0.0 : 0.5 + 2 * g.uniform();
        int contacts = 0;
        if (!well_conditioned(s, contacts) || contacts != 1)
            continue;
        ++tested;
        contact::PairGeometry<double> gij, gji;
        double const dij = contact::pair_contact_distance(s.diam[0], s.diam[1]);
        REQUIRE(contact::pair_geometry(0, 1, s.pos.data(), s.axis.data(), s.half.data(), dij, box, np, gij));
        REQUIRE(contact::pair_geometry(1, 0, s.pos.data(), s.axis.data(), s.half.data(), dij, box, np, gji));
        contact::ContactParams<double> cp;
        cp.k_n = 1.0;
        auto const cij = contact::harmonic_contact<false>(cp, gij, dij, s.axis[0], 0.0);
        auto const cji = contact::harmonic_contact<false>(cp, gji, dij, s.axis[1], 0.0);
        double const fn_ij = cij.magnitude;
        Vec3<double> const fij = cij.force, fji = cji.force;
        // repulsive: along the centre-to-centre side of the contact, n from j to i
        REQUIRE(fn_ij > 0);
        REQUIRE(dot(fij, gij.r) > 0);
        // Newton's third law, bit for bit (canonical evaluation order)
        REQUIRE(fij.x == -fji.x);
        REQUIRE(fij.y == -fji.y);
        REQUIRE(fij.z == -fji.z);
        REQUIRE(gij.s_i == gji.s_j);
        REQUIRE(gij.s_j == gji.s_i);
        std::vector<Vec3<double>> const F = {fij, fji};
        std::vector<Vec3<double>> const T = {cij.torque, cji.torque};
        test_harness::check_gradients(s, F, T, [](Rods const& r) { return energy(r); });
        // a sphere feels no torque, and no rod a torque about its own axis
        for (int k = 0; k < 2; ++k)
        {
            if (s.half[k] == 0)
                REQUIRE(norm(T[k]) == 0.0);
            REQUIRE(std::abs(dot(T[k], s.axis[k])) < 1e-14);
        }
    }
}

TEST_CASE("two spheres: force k delta along the line of centres (analytic)", "[forces]")
{
    Rods s;
    s.pos = {{10.3, 10, 10}, {10, 10, 10}};
    s.axis = {{0, 0, 1}, {1, 0, 0}};
    s.diam = {1.0, 1.4};
    s.half = {0, 0};
    auto prm = exact_params();
    prm.contact.k_n = 2.0;
    minimize::Minimizer<TestBackend> m(make_test_backend(), to_packing(s), prm);
    std::vector<Vec3<double>> F, T;
    m.forces(F, T);
    double const delta = 1.2 - 0.3;
    CHECK(F[0].x == Approx(2.0 * delta).epsilon(1e-14)); // repulsive: pushes i (at +x) to +x
    CHECK(F[1].x == Approx(-2.0 * delta).epsilon(1e-14));
    CHECK(std::abs(F[0].y) + std::abs(F[0].z) == 0.0);
    CHECK(m.fire_state().energy == Approx(0.5 * 2.0 * delta * delta).epsilon(1e-14));
}

TEST_CASE("per-rod force and torque sums are -grad E on small periodic clusters", "[forces]")
{
    init::SplitMix64 g(77);
    struct Scene
    {
        char const* name;
        Vec3<double> centre;
        double gamma;
        bool crosses;
    };
    for (Scene const sc : {Scene{"inside the box", {10, 10, 10}, 0.0, false},
                           Scene{"across the corner", {0.2, 19.9, 0.1}, 0.0, true},
                           Scene{"across the corner, Lees-Edwards gamma = 0.2", {0.3, 0.1, 19.8}, 0.2, true},
                           Scene{"across the corner, Lees-Edwards gamma = -0.3", {19.7, 0.2, 0.0}, -0.3, true}})
    {
        for (int n : {3, 4, 6})
        {
            INFO(sc.name << ", " << n << " rods");
            Rods const s = random_cluster(g, n, sc.centre, 2.2, 20, sc.gamma);
            minimize::Minimizer<TestBackend> m(make_test_backend(), to_packing(s), exact_params());
            std::vector<Vec3<double>> F, T;
            m.forces(F, T);
            REQUIRE(F.size() == std::size_t(n));
            // the engine's energy is the same sum
            double const e = energy(s);
            REQUIRE(e > 0);
            CHECK(m.fire_state().energy == Approx(e).epsilon(1e-12));
            test_harness::check_gradients(s, F, T, [](Rods const& r) { return energy(r); });
            // isolated cluster: zero net force, and zero net torque about a common origin
            // (unwrapped centres: every interacting image pair is the cluster's own separation)
            Vec3<double> net_f{0, 0, 0}, net_t{0, 0, 0};
            for (int i = 0; i < n; ++i)
            {
                net_f += F[i];
                net_t += T[i] + cross(s.pos[i] - sc.centre, F[i]);
            }
            CHECK(norm(net_f) < 1e-12);
            CHECK(norm(net_t) < 1e-11);
            if (!sc.crosses)
            {
                // about the lab origin with the engine's own (wrapped) centres
                Packing<double> const p = m.packing();
                Vec3<double> t0{0, 0, 0};
                for (int i = 0; i < n; ++i)
                    t0 += T[i] + cross(p.pos[i], F[i]);
                CHECK(norm(t0) < 1e-10);
            }
        }
    }
}

TEST_CASE("two rods through the engine: f_ji = -f_ij bit for bit", "[forces]")
{
    init::SplitMix64 g(5);
    for (int k = 0; k < 50; ++k)
    {
        Rods s = random_cluster(g, 2, {0.1, 0.1, 0.1}, 2.0, 20, 0.1);
        minimize::Minimizer<TestBackend> m(make_test_backend(), to_packing(s), exact_params());
        std::vector<Vec3<double>> F, T;
        m.forces(F, T);
        REQUIRE(F[0].x == -F[1].x);
        REQUIRE(F[0].y == -F[1].y);
        REQUIRE(F[0].z == -F[1].z);
    }
    // exactly parallel coincident backbones (degenerate normal): still antisymmetric and finite
    Rods s;
    s.pos = {{5, 5, 5}, {5.5, 5, 5}};
    s.axis = {{1, 0, 0}, {1, 0, 0}};
    s.diam = {1, 1};
    s.half = {1, 1};
    minimize::Minimizer<TestBackend> m(make_test_backend(), to_packing(s), exact_params());
    std::vector<Vec3<double>> F, T;
    m.forces(F, T);
    CHECK(std::isfinite(norm(F[0])));
    CHECK(F[0].x == -F[1].x);
    CHECK(F[0].y == -F[1].y);
    CHECK(F[0].z == -F[1].z);
    CHECK(norm(F[0]) == Approx(1.0).epsilon(1e-12)); // full overlap delta = d
}
