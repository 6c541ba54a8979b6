// The stiffness matrix and the affine terms of the linear response (linear_response/) against
// independent computations: central differences of the forces and torques that the pair rules
// apply (an all-pairs loop, harness/pair_sum.hpp), central differences of the stress
// observables under the protocols' own affine maps (box/deformation.hpp), and the closed forms
// of the fcc crystal.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "catch_compat.hpp"
#include "harness/pair_sum.hpp"
#include "harness/random_geometry.hpp"
#include "harness/scenes.hpp"
#include "scpack/box/deformation.hpp"
#include "scpack/geometry/near_parallel_rule_name.hpp"
#include "scpack/linear_response/hessian_moduli.hpp"
#include "scpack/linear_response/stiffness.hpp"
#include "scpack/observables/contact_stats.hpp"

using namespace scpack;
using test_harness::Rods;

namespace
{
using V3 = Vec3<double>;
using geometry::NearParallelRule;

V3 in_plane(double theta) { return {std::cos(theta), std::sin(theta), 0}; }
V3 unit(V3 v) { return (1.0 / norm(v)) * v; }

// Small scenes, each a few rods in a 20-edge box, whose contacts cover one geometry each.
struct Scene
{
    std::string name;
    Rods rods;
};

std::vector<Scene> scenes()
{
    std::vector<Scene> out;
    auto crossing = [](double theta, double gap, double shift) {
        Rods s;
        s.pos = {{5, 5, 5}, {5 + shift, 5.2, 5 + gap}};
        s.axis = {{1, 0, 0}, in_plane(theta)};
        s.diam = {1, 1};
        s.half = {2, 1.5};
        return s;
    };
    // side contacts across the theta range, through the blends' windows (0.1 rad, and
    // lateral_miss's ~0.06) down to nearly parallel
    for (double th : {1.2, 0.4, 0.08, 0.03, 0.004})
        out.push_back({"side, theta " + std::to_string(th), crossing(th, 0.9, 0.3)});
    {
        // nearly parallel, the projections overlapping in part
        Rods s = crossing(0.02, 0.85, 2.4);
        out.push_back({"parallel, partial overlap", s});
    }
    {
        // an end cap on a side (T) and an end cap on an end cap, tilted
        Rods s;
        s.pos = {{5, 5, 5}, {5.5, 5.3, 5 + 0.92 + 1.0}, {5 + 2 + 0.95 + 1.2, 5.1, 5.2}};
        s.axis = {{1, 0, 0}, unit({0.1, 0.05, 1}), unit({1, 0.3, -0.2})};
        s.diam = {1, 1, 1.4};
        s.half = {2, 1.0, 1.2};
        out.push_back({"end on side, end on end", s});
    }
    {
        // a pair across the periodic boundary, three rods, one of them a sphere (l = 0)
        Rods s;
        s.pos = {{0.3, 10, 10}, {19.6, 10.4, 10.6}, {0.6, 10.2, 11.3}};
        s.axis = {unit({0.2, 1, 0.1}), unit({-0.5, 0.8, 0.3}), {0, 0, 1}};
        s.diam = {1, 1.4, 1};
        s.half = {1.5, 1.0, 0.0};
        out.push_back({"across the boundary, with a sphere", s});
    }
    {
        // a sheared (Lees-Edwards) box, the pair across the y face
        Rods s;
        s.gamma = 0.13;
        s.pos = {{6, 0.2, 7}, {6 + 0.13 * 20 - 0.4, 19.5, 7.3}}; // its image across y sits at x + gamma L
        s.axis = {unit({1, 0.2, 0.1}), unit({0.3, 1, -0.2})};
        s.diam = {1, 1};
        s.half = {1.8, 1.2};
        out.push_back({"Lees-Edwards", s});
    }
    return out;
}

contact::ContactParams<double> params_of(NearParallelRule r)
{
    contact::ContactParams<double> p;
    p.k_n = 1.7;
    p.near_parallel.rule = r;
    p.near_parallel.theta_thres = 0.1;
    p.near_parallel.two_point_angle = 0.1;
    return p;
}

// Q_i = (F_i, tau_i . a_1, tau_i . a_2) of every rod, from the all-pairs loop.
Eigen::VectorXd generalized_forces(Packing<double> const& pk, std::vector<V3> const& axis,
                                   std::vector<linear_response::TurnAxes> const& t, contact::ContactParams<double> const& prm)
{
    auto const s = test_harness::pair_sum(pk, axis, prm);
    Eigen::VectorXd Q(5 * long(pk.size()));
    for (std::size_t i = 0; i < pk.size(); ++i)
    {
        for (int c = 0; c < 3; ++c)
            Q[5 * long(i) + c] = s.force[i][c];
        Q[5 * long(i) + 3] = dot(s.torque[i], t[i].a1);
        Q[5 * long(i) + 4] = dot(s.torque[i], t[i].a2);
    }
    return Q;
}

// -dQ/dq by central differences: translations along x, y, z; turns about a_1, a_2 (Rodrigues).
Eigen::MatrixXd stiffness_by_differences(Packing<double> const& pk, contact::ContactParams<double> const& prm, double h)
{
    std::vector<V3> const axis = test_harness::axes_of(pk);
    std::vector<linear_response::TurnAxes> t;
    for (auto const& u : axis)
        t.push_back(linear_response::turn_axes(u));
    long const n = 5 * long(pk.size());
    Eigen::MatrixXd H(n, n);
    for (std::size_t i = 0; i < pk.size(); ++i)
        for (int k = 0; k < 5; ++k)
        {
            Packing<double> a = pk, b = pk;
            std::vector<V3> ua = axis, ub = axis;
            if (k < 3)
            {
                a.pos[i][k] += h;
                b.pos[i][k] -= h;
            }
            else
            {
                V3 const e = k == 3 ? t[i].a1 : t[i].a2;
                ua[i] = test_harness::rodrigues(axis[i], e, h);
                ub[i] = test_harness::rodrigues(axis[i], e, -h);
            }
            H.col(5 * long(i) + k) = -(generalized_forces(a, ua, t, prm) - generalized_forces(b, ub, t, prm)) / (2 * h);
        }
    return H;
}

observables::PackingObservables observe(Packing<double> const& pk, contact::ContactParams<double> const& prm)
{
    auto const s = test_harness::pair_sum(pk, test_harness::axes_of(pk), prm);
    return observables::compute_observables(pk, s.records, prm.k_n);
}

// The packing after the protocols' affine step (deformation.hpp: the box and the centres).
Packing<double> deformed(Packing<double> pk, box::Deformation kind, double g)
{
    box::AffineStep<double> const step{kind, g};
    pk.box = step.apply(pk.box);
    for (auto& r : pk.pos)
        r = kind == box::Deformation::bulk ? box::affine_compress(r, step.scale()) : box::affine_shear(r, g);
    return pk;
}

double stress(observables::PackingObservables const& o, int s)
{
    double const v[4] = {o.p, o.p_s, o.sigma, o.sigma_s};
    return v[s];
}

NearParallelRule const kRules[] = {NearParallelRule::exact, NearParallelRule::linear_theta, NearParallelRule::smooth_theta,
                                   NearParallelRule::lateral_miss, NearParallelRule::two_point};
} // namespace

TEST_CASE("stiffness matrix: -dQ/dq of every rule equals central differences of its forces and torques",
          "[linear_response]")
{
    for (NearParallelRule rule : kRules)
        for (Scene const& sc : scenes())
        {
            INFO("rule " << geometry::to_string(rule) << ", scene " << sc.name);
            auto const prm = params_of(rule);
            Packing<double> const pk = test_harness::to_packing(sc.rods);
            auto const ps = test_harness::pair_sum(pk, test_harness::axes_of(pk), prm);
            REQUIRE(!ps.records.empty());
            auto const sys = linear_response::stiffness_system(pk, ps.records, prm);
            Eigen::MatrixXd const H = Eigen::MatrixXd(sys.H);
            Eigen::MatrixXd const Hfd = stiffness_by_differences(pk, prm, 1e-6);
            double const scale = Hfd.cwiseAbs().maxCoeff();
            double const err = (H - Hfd).cwiseAbs().maxCoeff();
            INFO("max |H| " << scale << ", max |H - H_fd| " << err << ", contacts " << ps.records.size());
            CHECK(scale > 0.1);
            CHECK(err <= 1e-7 * (1 + scale)); // measured: 2e-10 to 5e-9
        }
}

TEST_CASE("stiffness matrix: symmetric for the conservative rules, not for the location blends", "[linear_response]")
{
    // a scene far from force balance: symmetry must hold at any configuration for an energy
    // gradient (turn axes normal to the rod make the rotations' curvature term symmetric)
    Rods s;
    init::SplitMix64 g(7);
    for (int k = 0; k < 14; ++k)
    {
        s.pos.push_back({4 * g.uniform(), 4 * g.uniform(), 4 * g.uniform()});
        s.axis.push_back(test_harness::random_unit(g));
        s.diam.push_back(k % 2 ? 1.0 : 1.4);
        s.half.push_back(1.0 + g.uniform());
    }
    s.pos.push_back(s.pos[0] + V3{0.1, 0.2, 0.9}); // a near-parallel partner for rod 0
    s.axis.push_back(test_harness::rodrigues(s.axis[0], unit(cross(s.axis[0], V3{0, 0, 1})), 0.03));
    s.diam.push_back(1.0);
    s.half.push_back(1.2);
    Packing<double> const pk = test_harness::to_packing(s);
    for (NearParallelRule rule : kRules)
    {
        auto const prm = params_of(rule);
        auto const ps = test_harness::pair_sum(pk, test_harness::axes_of(pk), prm);
        double const a = linear_response::asymmetry(linear_response::stiffness_system(pk, ps.records, prm).H);
        INFO("rule " << geometry::to_string(rule) << ": contacts " << ps.records.size() << ", asymmetry " << a);
        REQUIRE(ps.records.size() > 20);
        if (rule == NearParallelRule::exact || rule == NearParallelRule::two_point)
            CHECK(a < 1e-13);
        else
            CHECK(a > 1e-6);
    }
}

TEST_CASE("affine terms: dS/dgamma and dS/dq equal central differences of the observables", "[linear_response]")
{
    // a dense random cluster in a small box, every rule; the protocols' affine maps
    init::RandomPackingSpec spec;
    spec.n = 120, spec.alpha = 2, spec.phi = 0.5, spec.seed = 3, spec.large_fraction = 0.5;
    Packing<double> const pk = init::random_packing(spec);
    double const h = 1e-6;
    for (NearParallelRule rule : kRules)
    {
        INFO("rule " << geometry::to_string(rule));
        auto const prm = params_of(rule);
        auto const ps = test_harness::pair_sum(pk, test_harness::axes_of(pk), prm);
        auto const sys = linear_response::stiffness_system(pk, ps.records, prm);
        auto const o = observables::compute_observables(pk, ps.records, prm.k_n);
        for (int s = 0; s < 4; ++s)
            CHECK(sys.S[s] == Approx(stress(o, s)).epsilon(1e-12).margin(1e-15));
        int const kinds[2] = {linear_response::strain_bulk, linear_response::strain_shear};
        for (int kind : kinds)
        {
            box::Deformation const d = kind == linear_response::strain_bulk ? box::Deformation::bulk : box::Deformation::shear;
            auto const op = observe(deformed(pk, d, h), prm), om = observe(deformed(pk, d, -h), prm);
            for (int s = 0; s < 4; ++s)
            {
                double const fd = (stress(op, s) - stress(om, s)) / (2 * h);
                INFO("strain " << kind << ", observable " << s << ": fd " << fd << ", dual " << sys.dS_dstrain[s][kind]);
                CHECK(sys.dS_dstrain[s][kind] == Approx(fd).epsilon(1e-6).margin(1e-8));
            }
        }
        // dS/dq along a few coordinates: translations and turns of three rods
        std::vector<V3> const axis = test_harness::axes_of(pk);
        for (int i : {0, 57, 113})
            for (int k = 0; k < 5; ++k)
            {
                Packing<double> a = pk, b = pk;
                if (k < 3)
                {
                    a.pos[i][k] += h;
                    b.pos[i][k] -= h;
                }
                else
                {
                    V3 const e = k == 3 ? sys.turn_axes[i].a1 : sys.turn_axes[i].a2;
                    a.quat[i] = quat_from_axis(test_harness::rodrigues(axis[i], e, h));
                    b.quat[i] = quat_from_axis(test_harness::rodrigues(axis[i], e, -h));
                }
                auto const oa = observe(a, prm), ob = observe(b, prm);
                for (int s = 0; s < 4; ++s)
                {
                    double const fd = (stress(oa, s) - stress(ob, s)) / (2 * h);
                    INFO("rod " << i << " coordinate " << k << " observable " << s);
                    CHECK(sys.dS_dq[s][5 * i + k] == Approx(fd).epsilon(1e-5).margin(1e-8));
                }
            }
    }
}

TEST_CASE("Hessian moduli of the fcc crystal equal the closed forms (no relaxation in a Bravais lattice)",
          "[linear_response]")
{
    // The closed forms of tests/test_moduli.cpp's quasistatic check, here at zero strain:
    //   p = 2 sqrt(2) delta / a^2,  K = (2 sqrt(2) / 3) (a + 2 delta) / a^2,
    //   mu = (sqrt(2) / 2) (d - 4 delta) / a^2   (k_n = 1, d = 1, delta = d - a)
    double const a = 0.98, delta = 1.0 - a;
    Packing<double> const pk = test_harness::fcc_crystal(a, 3);
    for (NearParallelRule rule : {NearParallelRule::smooth_theta, NearParallelRule::two_point})
    {
        auto prm = params_of(rule);
        prm.k_n = 1;
        auto const ps = test_harness::pair_sum(pk, test_harness::axes_of(pk), prm);
        REQUIRE(ps.records.size() == 6 * pk.size());
        auto const m = linear_response::hessian_moduli(pk, ps.records, prm);
        CHECK(m.p == Approx(2 * std::sqrt(2.0) * delta / (a * a)).epsilon(1e-12));
        CHECK(m.K == Approx(2 * std::sqrt(2.0) / 3 * (a + 2 * delta) / (a * a)).epsilon(1e-10));
        CHECK(m.mu == Approx(std::sqrt(2.0) / 2 * (1.0 - 4 * delta) / (a * a)).epsilon(1e-10));
        CHECK(m.K_affine == Approx(m.K).epsilon(1e-10));
        CHECK(m.mu_affine == Approx(m.mu).epsilon(1e-10));
        CHECK(std::abs(m.K_s) < 1e-14); // sphere contacts are end contacts
    }
}
