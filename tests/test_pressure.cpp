// Pressure tensor of observables::compute_observables against
//   (a) an independent all-pairs sum P_ab = (1/V) sum_{k<l} f^a_kl R^b_kl written here
//       (R_kl: centre separation of the interacting images, from a brute-force image search);
//   (b) the energy route, on an UNminimised overlapping configuration with exact geometry:
//       p = -dE/dV under an affine dilation (centres and box scaled, orientations fixed), and
//       sigma = -P_xy = (1/V) dE/dgamma under an affine Lees-Edwards shear x += dgamma y.
//
// Why (b) holds exactly for the exact geometry: r_kl = R_kl + s u_k - t u_l with (s, t) the
// minimiser of |r|; by the envelope theorem d|r|/d(parameter) is the explicit derivative at
// fixed (s, t) (also for clamped s, t: the constraint set does not move). With E = sum k d^2/2,
// f_kl = k delta n_kl:
//   dilation R_kl -> lambda R_kl, V = lambda^3 V0:
//       dE/dlambda = -sum f.R  =>  -dE/dV = (1/3V) sum f.R = tr P / 3 = p.
//   shear R_kl -> R_kl + dgamma R^y_kl e_x (the Lees-Edwards image moves with the strain):
//       dE/dgamma = -sum f^x R^y = -V P_xy  =>  sigma = -P_xy = (1/V) dE/dgamma,
//   positive when shearing costs energy (a stable packing resists positive strain). Note the
//   index order: P_xy = sum f^x R^y, not f^y R^x (P is not symmetric for rods away from
//   mechanical equilibrium, so the test tells the two apart).
#include "catch_compat.hpp"

#include <cmath>
#include <vector>

#include "harness/test_backend.hpp"
#include "harness/scenes.hpp"
#include "scpack/scpack.hpp"

using namespace scpack;
using geometry::NearParallelRule;

namespace
{
using test_harness::brute_image;

struct Reference
{
    double P[3][3] = {}, P_side[3][3] = {};
    double energy = 0;
    long long contacts = 0;
};

// From the definition, over all pairs; "side": neither s_k nor s_l at its rod's end.
Reference reference_sums(Packing<double> const& p, contact::ContactParams<double> const& cp)
{
    Reference ref;
    std::size_t const n = p.size();
    std::vector<Vec3<double>> axis(n);
    for (std::size_t i = 0; i < n; ++i)
        axis[i] = body_axis(normalized(p.quat[i]));
    double const V = p.box.edge * p.box.edge * p.box.edge;
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j)
        {
            Vec3<double> const R = brute_image(p.box.edge, p.box.strain, p.pos[i] - p.pos[j]);
            double const hi = 0.5 * p.length[i], hj = 0.5 * p.length[j];
            double const dij = 0.5 * (p.diam[i] + p.diam[j]);
            if (norm(R) > hi + hj + dij)
                continue;
            auto const c = geometry::closest_approach(R, axis[i], hi, axis[j], hj, cp.near_parallel);
            double const dist = std::sqrt(c.dist2);
            if (dist >= dij)
                continue;
            Vec3<double> const nrm = geometry::contact_normal(c.r, dist, axis[i], axis[j]);
            Vec3<double> const f = (cp.k_n * (dij - dist)) * nrm;
            bool const side = std::abs(c.s) < hi - 1e-9 && std::abs(c.t) < hj - 1e-9;
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                {
                    ref.P[a][b] += f[a] * R[b] / V;
                    if (side)
                        ref.P_side[a][b] += f[a] * R[b] / V;
                }
            ref.energy += 0.5 * cp.k_n * (dij - dist) * (dij - dist);
            ++ref.contacts;
        }
    return ref;
}

Packing<double> overlapping_scene(double strain, std::uint64_t seed)
{
    init::RandomPackingSpec s;
    s.n = 300;
    s.alpha = 4;
    s.phi = 0.55; // edge ~ 15.5: half of it above l_max + d_max + skin = 7.3, also at gamma 0.1
    s.seed = seed;
    Packing<double> p = init::random_packing(s);
    p.box.strain = strain;
    return p;
}

minimize::MinimizeParams<double> params(NearParallelRule rule)
{
    minimize::MinimizeParams<double> prm;
    prm.contact.near_parallel.rule = rule;
    prm.contact.k_n = 1.5; // k_n != 1 so a missing factor shows
    return prm;
}
} // namespace

TEST_CASE("pressure tensor equals the per-pair sum from its definition", "[pressure]")
{
    for (NearParallelRule rule : {NearParallelRule::linear_theta, NearParallelRule::exact})
        for (double strain : {0.0, 0.1})
        {
            INFO("rule " << int(rule) << " strain " << strain);
            auto const prm = params(rule);
            minimize::Minimizer<TestBackend> m(make_test_backend(), overlapping_scene(strain, 21), prm);
            Packing<double> const p = m.packing();
            auto const o = observables::compute_observables(p, m.contacts(), prm.contact.k_n);
            Reference const ref = reference_sums(p, prm.contact);
            REQUIRE(ref.contacts > 300);
            CHECK(o.contacts == ref.contacts);
            double scale = 0;
            for (auto const& row : ref.P)
                for (double v : row)
                    scale = std::max(scale, std::abs(v));
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                {
                    INFO("P[" << a << "][" << b << "]");
                    CHECK(o.pressure_tensor[a][b] == Approx(ref.P[a][b]).margin(1e-12 * scale));
                    CHECK(o.pressure_tensor_side[a][b] == Approx(ref.P_side[a][b]).margin(1e-12 * scale));
                }
            CHECK(o.p == Approx((ref.P[0][0] + ref.P[1][1] + ref.P[2][2]) / 3).epsilon(1e-12));
            CHECK(o.p > 0); // repulsive contacts push outwards
            CHECK(o.sigma == Approx(-ref.P[0][1]).margin(1e-12 * scale));
            CHECK(o.energy == Approx(ref.energy).epsilon(1e-12));
            CHECK(m.fire_state().energy == Approx(ref.energy).epsilon(1e-12));
            CHECK(o.mean_sq_overlap == Approx(2 * ref.energy / (prm.contact.k_n * double(ref.contacts))).epsilon(1e-12));
        }
}

TEST_CASE("p = -dE/dV under an affine dilation (exact geometry, unminimised)", "[pressure]")
{
    auto const prm = params(NearParallelRule::exact);
    for (double strain : {0.0, 0.1})
    {
        INFO("strain " << strain);
        Packing<double> const p0 = overlapping_scene(strain, 22);
        minimize::Minimizer<TestBackend> m0(make_test_backend(), p0, prm);
        auto const o = observables::compute_observables(m0.packing(), m0.contacts(), prm.contact.k_n);
        double const V = o.volume, eps = 1e-6;
        // compress(dg): dV/V = -dg, centres scaled by (1 - dg)^(1/3), orientations fixed
        minimize::Minimizer<TestBackend> mp(make_test_backend(), p0, prm), mm(make_test_backend(), p0, prm);
        mp.compress(eps);  // V (1 - eps)
        mm.compress(-eps); // V (1 + eps)
        double const Ep = mp.fire_state().energy, Em = mm.fire_state().energy;
        REQUIRE(mp.box().volume() == Approx(V * (1 - eps)).epsilon(1e-12));
        double const minus_dEdV = -(Ep - Em) / (V * (1 - eps) - V * (1 + eps));
        INFO("p " << o.p << ", -dE/dV " << minus_dEdV);
        CHECK(o.p > 0);
        CHECK(minus_dEdV == Approx(o.p).epsilon(1e-6));
        // the same by an explicit scaling of the centres and the box edge
        Packing<double> a = p0, b = p0;
        double const la = 1 + eps, lb = 1 - eps;
        for (auto& r : a.pos)
            r = la * r;
        for (auto& r : b.pos)
            r = lb * r;
        a.box.edge *= la;
        b.box.edge *= lb;
        minimize::Minimizer<TestBackend> ma(make_test_backend(), a, prm), mb(make_test_backend(), b, prm);
        double const dEdl = (ma.fire_state().energy - mb.fire_state().energy) / (2 * eps);
        CHECK(-dEdl / (3 * V) == Approx(o.p).epsilon(1e-6));
    }
}

TEST_CASE("sigma = -P_xy = (1/V) dE/dgamma under an affine Lees-Edwards shear", "[pressure]")
{
    auto const prm = params(NearParallelRule::exact);
    for (double strain : {0.0, 0.1})
    {
        INFO("strain " << strain);
        Packing<double> const p0 = overlapping_scene(strain, 23);
        minimize::Minimizer<TestBackend> m0(make_test_backend(), p0, prm);
        auto const o = observables::compute_observables(m0.packing(), m0.contacts(), prm.contact.k_n);
        double const V = o.volume, eps = 1e-6;
        minimize::Minimizer<TestBackend> mp(make_test_backend(), p0, prm), mm(make_test_backend(), p0, prm);
        mp.shear(eps);
        mm.shear(-eps);
        REQUIRE(mp.box().strain == Approx(strain + eps).margin(1e-15));
        double const dEdg = (mp.fire_state().energy - mm.fire_state().energy) / (2 * eps);
        double const Pxy = o.pressure_tensor[0][1], Pyx = o.pressure_tensor[1][0];
        INFO("sigma " << o.sigma << ", (1/V) dE/dgamma " << dEdg / V << ", P_xy " << Pxy << ", P_yx " << Pyx);
        double const tol = 1e-6 * std::abs(o.p);
        CHECK(dEdg / V == Approx(o.sigma).margin(tol));
        CHECK(o.sigma == -Pxy);
        // the scene tells P_xy from P_yx and sigma from -sigma
        CHECK(std::abs(Pxy - Pyx) > 100 * tol);
        CHECK(std::abs(o.sigma) > 100 * tol);
    }
}
