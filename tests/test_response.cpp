// The quasistatic protocols (protocol/quasistatic_response.hpp) against closed forms: a
// face-centred cubic crystal of equal spheres with harmonic overlaps deforms affinely under
// both deformations (every sphere is a centre of symmetry, so the net force on each stays
// zero), so its stress after each step follows from the 12 nearest-neighbour vectors alone.
// No Eigen here: this file also runs on CUDA.
#include <cmath>
#include <vector>

#include "catch_compat.hpp"
#include "harness/scenes.hpp"
#include "harness/test_backend.hpp"
#include "scpack/minimize/minimizer.hpp"
#include "scpack/protocol/quasistatic_response.hpp"

using namespace scpack;

namespace
{

constexpr double kSpacing = 0.98; // nearest-neighbour distance a: overlap d - a = 0.02
constexpr int kCells = 3;         // 3^3 cubic cells, 108 spheres

// The 12 nearest-neighbour vectors of the undeformed crystal.
std::vector<Vec3<double>> fcc_neighbours(double a)
{
    std::vector<Vec3<double>> v;
    double const h = a / std::sqrt(2.0);
    for (int s1 : {-1, 1})
        for (int s2 : {-1, 1})
        {
            v.push_back({s1 * h, s2 * h, 0});
            v.push_back({s1 * h, 0, s2 * h});
            v.push_back({0, s1 * h, s2 * h});
        }
    return v;
}

// P_ab of the crystal with every neighbour vector mapped by F: (N / V) (1/2) sum_12 k (d - r) r_a r_b / r.
void crystal_stress(double const F[3][3], double volume_per_sphere, double P[3][3])
{
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            P[a][b] = 0;
    for (auto const& r0 : fcc_neighbours(kSpacing))
    {
        double const x0[3] = {r0.x, r0.y, r0.z};
        double r[3] = {0, 0, 0};
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                r[a] += F[a][b] * x0[b];
        double const len = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
        double const f = 1.0 * (1.0 - len) / len; // k_n = 1, d = 1
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                P[a][b] += 0.5 * f * r[a] * r[b] / volume_per_sphere;
    }
}

minimize::MinimizeParams<double> response_params()
{
    minimize::MinimizeParams<double> prm;
    prm.contact.near_parallel.rule = geometry::NearParallelRule::exact;
    return protocol::response_minimize_params(prm, 1e-6);
}

} // namespace

// The C1 near-parallel weight: at this scene the paper's linear blend floors at residuals of
// ~2e-4 (benchmarks/RESULTS_physics.md, moduli), far above what a modulus needs.
inline minimize::MinimizeParams<double> smooth_rule()
{
    minimize::MinimizeParams<double> prm;
    prm.contact.near_parallel.rule = geometry::NearParallelRule::smooth_theta;
    return prm;
}

TEST_CASE("fcc crystal: p and sigma after every step equal the affine closed form", "[response]")
{
    Packing<double> const crystal = test_harness::fcc_crystal(kSpacing, kCells);
    double const v0 = crystal.box.volume() / double(crystal.size());
    minimize::Minimizer<TestBackend> m(make_test_backend(), crystal, response_params());
    protocol::ResponseParams rp; // 8 steps of 1e-5
    protocol::QuasistaticResponse<decltype(m)> r(m, rp);
    for (auto kind : {box::Deformation::bulk, box::Deformation::shear})
    {
        INFO(box::to_string(kind));
        protocol::ResponseSeries const s = r.run(kind);
        REQUIRE(s.steps.size() == std::size_t(rp.steps + 1));
        for (std::size_t k = 0; k < s.steps.size(); ++k)
        {
            INFO("step " << k);
            auto const& st = s.steps[k];
            double const gamma = double(k) * rp.dgamma;
            // the deformation gradient of k steps
            double const sc = std::pow(std::cbrt(1.0 - rp.dgamma), double(k));
            double F[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
            double v = v0;
            if (kind == box::Deformation::bulk)
            {
                F[0][0] = F[1][1] = F[2][2] = sc;
                v = v0 * sc * sc * sc;
            }
            else
                F[0][1] = gamma;
            double P[3][3];
            crystal_stress(F, v, P);
            double const p = (P[0][0] + P[1][1] + P[2][2]) / 3;
            CHECK(st.status == minimize::Status::converged);
            CHECK(st.strain == Approx(gamma).margin(1e-15));
            CHECK(st.contacts == 6 * long(crystal.size()));
            CHECK(st.p == Approx(p).epsilon(1e-6));
            CHECK(st.sigma == Approx(-P[0][1]).margin(1e-6 * p));
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                    CHECK(st.P[a][b] == Approx(P[a][b]).margin(1e-6 * p));
            CHECK(st.made == 0);
            CHECK(st.broken == 0);
            CHECK(st.z == Approx(12.0));
        }
        // the stress a modulus is read from moves with the strain
        double const d1 = s.stress(1) - s.stress(0);
        CHECK(d1 > 0);
    }
}

TEST_CASE("device deformation: centres map affinely and wrap across the Lees-Edwards faces", "[response][box]")
{
    Packing<double> const p0 = test_harness::random_scene(200, 2, 0.3, 4);
    minimize::Minimizer<TestBackend> m(make_test_backend(), p0, {});
    Packing<double> const before = m.packing();
    double const g = 0.2;
    m.deform(box::Deformation::shear, g);
    Packing<double> const after = m.packing();
    double const L = before.box.edge;
    REQUIRE(after.box.strain == Approx(g).margin(1e-15));
    REQUIRE(after.box.edge == L);
    for (std::size_t i = 0; i < before.size(); ++i)
    {
        Vec3<double> const r = before.pos[i];
        // expected: x + g y, then back into [g y, g y + L) along x (the sheared cell's row at y)
        double x = r.x + g * r.y;
        double const lo = g * r.y;
        x -= L * std::floor((x - lo) / L); // (a no-op: fractional coordinates are kept)
        CHECK(after.pos[i].x == Approx(x).margin(1e-12));
        CHECK(after.pos[i].y == Approx(r.y).margin(1e-12));
        CHECK(after.pos[i].z == Approx(r.z).margin(1e-12));
        CHECK(norm(after.vel[i]) == 0); // a deformation leaves the rods at rest
    }
    // a rod crossing the y boundary reappears shifted by gamma L in x: the image of a point at
    // y = L + e is the point at y = e with x - g L
    Vec3<double> const top{1.0, L + 0.25, 2.0};
    Vec3<double> const w = m.box().wrap(top);
    double xw = 1.0 - g * L;
    xw -= L * std::floor((xw - g * 0.25) / L);
    CHECK(w.y == Approx(0.25).margin(1e-12));
    CHECK(w.x == Approx(xw).margin(1e-12));
}

TEST_CASE("disordered packing: shearing by -dgamma changes the stress the opposite way", "[response]")
{
    init::RandomPackingSpec spec;
    spec.n = 128, spec.alpha = 2, spec.large_fraction = 0, spec.phi = 0.75, spec.seed = 1;
    auto prm = protocol::response_minimize_params(smooth_rule(), 1e-6);
    minimize::Minimizer<TestBackend> m(make_test_backend(), init::random_packing(spec), prm);
    REQUIRE(m.minimize().status == minimize::Status::converged);
    protocol::ResponseParams rp;
    rp.steps = 2;
    rp.both_signs = true;
    protocol::QuasistaticResponse<decltype(m)> r(m, rp);
    for (auto kind : {box::Deformation::bulk, box::Deformation::shear})
    {
        INFO(box::to_string(kind));
        protocol::ResponseSeries const s = r.run(kind);
        REQUIRE(s.steps.size() == 5);
        REQUIRE(s.branch[1] == 1);
        REQUIRE(s.branch[3] == -1);
        double const up = s.stress(1) - s.stress(0), down = s.stress(3) - s.stress(0);
        INFO("stress change +dgamma " << up << ", -dgamma " << down);
        CHECK(up > 0);
        CHECK(down < 0);
        CHECK(-down == Approx(up).epsilon(0.1)); // linear response: the same size
        CHECK(s.steps[3].strain == Approx(-rp.dgamma));
    }
}
