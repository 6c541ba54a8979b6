// Neighbour list (cell grid + Verlet list with skin, rebuilt on the device during FIRE):
// the contacts the engine finds must be exactly those of an all-pairs O(N^2) search written
// here (brute-force minimum image over the lattice images, closest points, the same
// near-parallel rule), after construction, after many FIRE steps with rebuilds, and in a
// Lees-Edwards (tilted) box; the per-rod forces must equal an all-pairs force sum.
#include "catch_compat.hpp"

#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "harness/scenes.hpp"
#include "harness/test_backend.hpp"
#include "scpack/scpack.hpp"

using namespace scpack;

namespace
{
using test_harness::brute_image;

struct AllPairs
{
    std::set<std::pair<int, int>> pairs;
    std::set<std::pair<int, int>> marginal; // |r| within 1e-9 of d_ij: either answer is right
    std::vector<Vec3<double>> force, torque;
};

AllPairs all_pairs(Packing<double> const& p, contact::ContactParams<double> const& cp)
{
    std::size_t const n = p.size();
    AllPairs out;
    out.force.assign(n, {0, 0, 0});
    out.torque.assign(n, {0, 0, 0});
    std::vector<Vec3<double>> axis(n);
    for (std::size_t i = 0; i < n; ++i)
        axis[i] = body_axis(normalized(p.quat[i]));
    double const L = p.box.edge, g = p.box.strain;
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j)
        {
            Vec3<double> const r0 = brute_image(L, g, p.pos[i] - p.pos[j]);
            double const hi = 0.5 * p.length[i], hj = 0.5 * p.length[j];
            double const dij = 0.5 * (p.diam[i] + p.diam[j]);
            if (norm(r0) > hi + hj + dij + 1e-9)
                continue;
            auto const c = geometry::closest_approach(r0, axis[i], hi, axis[j], hj, cp.near_parallel);
            double const dist = std::sqrt(c.dist2);
            if (std::abs(dist - dij) < 1e-9)
                out.marginal.insert({int(i), int(j)});
            if (dist >= dij)
                continue;
            out.pairs.insert({int(i), int(j)});
            Vec3<double> const nrm = geometry::contact_normal(c.r, dist, axis[i], axis[j]);
            Vec3<double> const f = (cp.k_n * (dij - dist)) * nrm;
            out.force[i] += f;
            out.force[j] -= f;
            out.torque[i] += cross(c.s * axis[i], f);
            out.torque[j] -= cross(c.t * axis[j], f);
        }
    return out;
}

template <class M> void compare_with_all_pairs(M& m, char const* stage)
{
    INFO(stage);
    Packing<double> const p = m.packing();
    AllPairs const ref = all_pairs(p, m.params().contact);
    auto const contacts = m.contacts();
    std::set<std::pair<int, int>> found;
    for (auto const& c : contacts)
    {
        REQUIRE(c.i < c.j);
        REQUIRE(found.insert({c.i, c.j}).second); // each pair once
    }
    REQUIRE(ref.pairs.size() > p.size() / 4); // a scene with contacts to find
    std::size_t missing = 0, extra = 0;
    for (auto const& q : ref.pairs)
        if (!found.count(q) && !ref.marginal.count(q))
            ++missing;
    for (auto const& q : found)
        if (!ref.pairs.count(q) && !ref.marginal.count(q))
            ++extra;
    INFO("all-pairs contacts " << ref.pairs.size() << ", engine " << found.size());
    CHECK(missing == 0);
    CHECK(extra == 0);
    std::vector<Vec3<double>> F, T;
    m.forces(F, T);
    double fmax = 0, df = 0, dt = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        fmax = std::max(fmax, norm(ref.force[i]));
        df = std::max(df, norm(F[i] - ref.force[i]));
        dt = std::max(dt, norm(T[i] - ref.torque[i]));
    }
    INFO("max |F| " << fmax << ", max |dF| " << df << ", max |dtau| " << dt);
    CHECK(df < 1e-10 * (1 + fmax));
    CHECK(dt < 1e-10 * (1 + fmax) * p.max_length());
}

// largest displacement of a backbone point between two configurations (same box)
double max_backbone_move(Packing<double> const& a, Packing<double> const& b)
{
    double m = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
    {
        Vec3<double> const dr = a.box.min_image(a.pos[i] - b.pos[i]);
        Vec3<double> const du = body_axis(normalized(a.quat[i])) - body_axis(normalized(b.quat[i]));
        m = std::max(m, norm(dr) + 0.5 * double(a.length[i]) * norm(du));
    }
    return m;
}

// A switch that must not change the lists: the same list sizes, the same rebuilds and the
// same trajectory bit for bit, with and without it (which also covers pairs in the skin
// shell, which a comparison of contacts cannot see).
template <class SwitchOff>
void require_same_run(init::RandomPackingSpec const& s, minimize::MinimizeParams<double> const& prm, long long steps,
                      SwitchOff switch_off)
{
    using M = minimize::Minimizer<TestBackend>;
    M on(make_test_backend(), init::random_packing(s), prm), off(make_test_backend(), init::random_packing(s), prm);
    switch_off(off);
    REQUIRE(on.neighbor_entries() == off.neighbor_entries());
    long long const r_on = on.rebuilds(), r_off = off.rebuilds(); // off rebuilt once more, when set
    on.run_steps(steps);
    off.run_steps(steps);
    REQUIRE(on.rebuilds() - r_on > 0);
    REQUIRE(on.rebuilds() - r_on == off.rebuilds() - r_off);
    REQUIRE(on.neighbor_entries() == off.neighbor_entries());
    REQUIRE(test_harness::bit_identical(on.packing(), off.packing()));
}

void run_scene(init::RandomPackingSpec const& spec, long long steps, bool cell_sorted = false)
{
    Packing<double> const p0 = init::random_packing(spec);
    minimize::MinimizeParams<double> prm;
    prm.skin = 0.3; // fixed: the step counts below are calibrated so that rods move more than it
    using M = minimize::Minimizer<TestBackend>;
    M m(make_test_backend(), p0, prm);
    if (cell_sorted) // device slots permuted; contacts and forces must come back in p0's order
        m.set_rod_order(M::RodOrder::cell_sorted);
    REQUIRE(m.pair_reach() < m.box().max_min_image_reach());
    compare_with_all_pairs(m, "after construction");
    m.run_steps(steps);
    Packing<double> const p1 = m.packing();
    double const moved = max_backbone_move(p0, p1);
    INFO("largest backbone move " << moved << " (skin " << prm.skin << ")");
    REQUIRE(moved > prm.skin); // the list must have been rebuilt on the way
    compare_with_all_pairs(m, "after FIRE steps with rebuilds");
    m.shear(0.27);
    compare_with_all_pairs(m, "after an affine shear to gamma = 0.27 (tilted cell grid)");
    m.run_steps(steps / 2);
    compare_with_all_pairs(m, "after FIRE steps in the sheared box");
}
} // namespace

TEST_CASE("neighbour list finds every contact: alpha = 4, bidisperse", "[neighbors]")
{
    init::RandomPackingSpec s;
    s.n = 500;
    s.alpha = 4;
    s.phi = 0.65; // jammed; edge ~ 17.4: 0.48 of it above l_max + d_max + skin = 7.3 at gamma 0.27
    s.seed = 3;
    run_scene(s, 400);
}

TEST_CASE("neighbour list finds every contact: a grid of 5+ cells a side (cell culling on)", "[neighbors]")
{
    // BuildVerlet skips stencil cells too far from a rod's backbone only where the stencil is
    // full (>= 5 cells in every direction); the scenes above have smaller grids.
    init::RandomPackingSpec s;
    s.n = 1000;
    s.alpha = 4;
    s.phi = 0.65; // edge ~ 21.9: 6 cells of >= 7.3 / 2 a side, 5 along x at gamma = 0.27
    s.seed = 5;
    minimize::MinimizeParams<double> prm;
    prm.skin = 0.3;
    minimize::Minimizer<TestBackend> probe(make_test_backend(), init::random_packing(s), prm);
    probe.shear(0.27);
    REQUIRE(probe.grid().full_stencil());
    run_scene(s, 400);
    // Culling must drop no list entry, also none in the skin shell (which the contact
    // comparison above cannot see).
    require_same_run(s, prm, 300, [](auto& m) { m.set_cell_culling(false); });
}

TEST_CASE("the tip prefilter drops no list entry: alpha = 10, the same lists and run bit for bit", "[neighbors]")
{
    // BuildVerlet::near rejects j when j's centre is h_j + cut or more from i's backbone.
    // Long rods are where it rejects most; the contacts must still be the all-pairs ones.
    init::RandomPackingSpec s;
    s.n = 400;
    s.alpha = 10;
    s.d_small = s.d_large = 1.0; // l = 10: edge ~ 23.7 at phi 0.25, half of it above 11.3
    s.phi = 0.25;
    s.seed = 8;
    minimize::MinimizeParams<double> prm;
    prm.skin = 0.3;
    run_scene(s, 60);
    require_same_run(s, prm, 300, [](auto& m) { m.set_tip_prefilter(false); });
}

TEST_CASE("the tip prefilter keeps a neighbour whose tip points at the backbone", "[neighbors]")
{
    // The bound's tight case: j stands on i's backbone (a T), its lower tip a gap g above i,
    // so j's centre is h_j + g from i's backbone while the backbones are g apart. Within the
    // skin (d < g < d + skin) i and j list each other without touching; beyond it they do not.
    auto entries = [](double gap, bool prefilter)
    {
        Packing<double> p;
        p.box.edge = 20;
        p.diam = {1, 1};
        p.length = {6, 8};
        double const c = std::sqrt(0.5);
        p.quat = {Quat<double>{c, 0, c, 0}, Quat<double>{c, -c, 0, 0}}; // axes x and y
        p.pos = {Vec3<double>{10, 10, 10}, Vec3<double>{11, 10 + 4 + gap, 10}};
        minimize::MinimizeParams<double> prm;
        prm.skin = 0.3;
        REQUIRE(body_axis(p.quat[0]).x == Approx(1.0));
        REQUIRE(body_axis(p.quat[1]).y == Approx(1.0));
        minimize::Minimizer<TestBackend> m(make_test_backend(), p, prm);
        m.set_tip_prefilter(prefilter);
        REQUIRE(m.contacts().empty());
        return m.neighbor_entries();
    };
    for (bool on : {true, false})
    {
        INFO("prefilter " << on);
        CHECK(entries(1 + 0.99 * 0.3, on) == 2);
        CHECK(entries(1 + 1.01 * 0.3, on) == 0);
    }
}

TEST_CASE("neighbour list finds every contact: rods in cell order on the device", "[neighbors]")
{
    init::RandomPackingSpec s;
    s.n = 1000;
    s.alpha = 4;
    s.phi = 0.65;
    s.seed = 6;
    run_scene(s, 400, /*cell_sorted=*/true);
}

TEST_CASE("neighbour list finds every contact: long rods alpha = 20", "[neighbors]")
{
    init::RandomPackingSpec s;
    s.n = 500;
    s.alpha = 20;
    s.d_small = s.d_large = 1.0; // monodisperse: l = 20
    s.phi = 0.09; // edge ~ 44.9 ~ 2 rod lengths: 0.48 of it above l + d + skin = 21.3 at gamma 0.27
    s.seed = 4;
    run_scene(s, 30); // unjammed: most contacts are gone after ~ 100 steps
}

TEST_CASE("automatic skin: 0.8 where the minimum image allows it, else 0.3; a given skin is kept",
          "[neighbors]")
{
    minimize::MinimizeParams<double> prm; // skin 0: automatic
    {
        // phi 0.3: edge ~ 22, half of it far above l_max + d_max + 0.8 = 7.8
        minimize::Minimizer<TestBackend> m(make_test_backend(), test_harness::random_scene(500, 4, 0.3, 5), prm);
        REQUIRE(m.params().skin == 0.8);
        REQUIRE(m.pair_reach() < m.box().max_min_image_reach());
    }
    {
        // a box between the two limits: l_max + d_max + 0.3 < edge / 2 < l_max + d_max + 0.8
        Packing<double> p = test_harness::random_scene(200, 4, 0.3, 5);
        double const base = 1.4 * 4 + 1.4;
        p.box.edge = 2 * (base + 0.55);
        for (auto& r : p.pos)
            r = p.box.wrap(r);
        minimize::Minimizer<TestBackend> m(make_test_backend(), p, prm);
        REQUIRE(m.params().skin == 0.3);
        minimize::MinimizeParams<double> given = prm;
        given.skin = 0.5;
        minimize::Minimizer<TestBackend> g(make_test_backend(), p, given);
        REQUIRE(g.params().skin == 0.5);
    }
}

TEST_CASE("cell culling keeps a neighbour in the skin shell at a cell corner", "[neighbors]")
{
    // The tightest case of the culling bound: j sits at the corner of its cell nearest to i,
    // with i on the cell's diagonal through that corner, so j's cell centre is exactly
    // |x_i - x_j| + circumradius from i. A pair inside the skin but not in contact is seen only
    // in the list (not in the contacts), so count the list entries: i lists j and j lists i.
    Packing<double> p;
    p.box.edge = 10;
    p.diam = {1, 1};
    p.length = {0, 0}; // spheres: the backbone is the centre
    p.quat = {Quat<double>{1, 0, 0, 0}, Quat<double>{1, 0, 0, 0}};
    minimize::MinimizeParams<double> prm;
    prm.skin = 0.3;
    auto const grid = neighbor::make_cell_grid(p.box, 1.0 + prm.skin); // reach = l + d + skin
    REQUIRE(grid.full_stencil());
    double const a = p.box.edge / grid.n[0];
    Vec3<double> const corner{4 * a, 4 * a, 4 * a};
    Vec3<double> const u{1 / std::sqrt(3.0), 1 / std::sqrt(3.0), 1 / std::sqrt(3.0)};
    double const gap = 1.0 + 0.9 * prm.skin; // beyond contact, inside the skin
    p.pos = {corner - (gap - 1e-9) * u, corner + 1e-9 * u};
    minimize::Minimizer<TestBackend> m(make_test_backend(), p, prm);
    REQUIRE(m.grid().n[0] == grid.n[0]);
    REQUIRE(m.contacts().empty());
    REQUIRE(m.neighbor_entries() == 2);
}
