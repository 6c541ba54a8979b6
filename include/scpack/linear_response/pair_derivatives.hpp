#pragma once
// One contact and its first derivatives, by running the pair's registered rule
// (contact/pair_rules.hpp) on forward-mode dual numbers (core/dual.hpp). Host code.
//
// The nine inputs of a pair (i, j), at the packing's configuration plus:
//   0-2  Delta = u_i - u_j, the relative displacement of the centres (lab frame)
//   3-4  omega_i: turns of rod i about its turn axes a_i1, a_i2 (turn_axes below)
//   5-6  omega_j: the same for rod j
//   7    the bulk strain of the protocols: R -> (1 - gamma)^(1/3) R, dV/V = -gamma
//   8    the shear strain of the protocols: x -> x + gamma y
// (box/deformation.hpp). A turn omega about a moves the axis by omega a x u; the rule sees the
// axis u + sum omega_k a_k x u, which equals the turned unit axis to first order, all that a
// first derivative reads. The rule's force, its torques on i and j, its energy and the pair's
// separation come back as duals: value and derivative with respect to each input. Nothing of the
// rule is written twice: its derivatives are those of the code that applies it.

#include <cmath>

#include "scpack/box/periodic_box.hpp"
#include "scpack/contact/contact_params.hpp"
#include "scpack/contact/pair_contact.hpp"
#include "scpack/contact/pair_rules.hpp"
#include "scpack/core/dual.hpp"
#include "scpack/core/vec.hpp"
#include "scpack/core/views.hpp"

namespace scpack::linear_response
{

constexpr int kPairInputs = 9;
using PairDual = Dual<kPairInputs>;

enum PairInput : int
{
    in_delta = 0,   // 0, 1, 2: x, y, z
    in_turn_i = 3,  // 3, 4
    in_turn_j = 5,  // 5, 6
    in_bulk = 7,
    in_shear = 8,
};

// The two axes a rod turns about (its rotational degrees of freedom; the spin about u is none):
// unit, normal to u and to each other, a2 = u x a1. A fixed choice per axis, so that the
// stiffness matrix is reproducible.
struct TurnAxes
{
    Vec3<double> a1, a2;
};

inline TurnAxes turn_axes(Vec3<double> u)
{
    Vec3<double> const e = std::abs(u.x) < 0.9 ? Vec3<double>{1, 0, 0} : Vec3<double>{0, 1, 0};
    Vec3<double> a1 = cross(u, e);
    a1 = (1.0 / norm(a1)) * a1;
    return {a1, cross(u, a1)};
}

struct PairDerivatives
{
    Vec3<PairDual> force;    // on i (the force on j is its negative)
    Vec3<PairDual> torque_i; // about R_i
    Vec3<PairDual> torque_j; // about R_j
    Vec3<PairDual> sep;      // R_ij, the centre separation of the interacting images
    PairDual energy;
};

namespace detail
{
inline Vec3<PairDual> constant(Vec3<double> v) { return {PairDual(v.x), PairDual(v.y), PairDual(v.z)}; }

// u + w1 (a1 x u) + w2 (a2 x u), with a1 x u = -a2 and a2 x u = a1
inline Vec3<PairDual> turned_axis(Vec3<double> u, TurnAxes const& t, int first_input)
{
    PairDual const w1 = PairDual::variable(0, first_input), w2 = PairDual::variable(0, first_input + 1);
    return constant(u) - w1 * constant(t.a2) + w2 * constant(t.a1);
}
} // namespace detail

// The contact between rods i and j (i < j) whose centre separation at the packing is R0
// (a contact record's com_sep), under the rule registered for prm's near-parallel rule.
// Returns false when the rule finds no contact there.
inline bool pair_derivatives(Vec3<double> R0, Vec3<double> ui, Vec3<double> uj, TurnAxes const& ti,
                             TurnAxes const& tj, double hi, double hj, double di, double dj,
                             contact::ContactParams<double> const& prm, PairDerivatives& out)
{
    using D = PairDual;
    // the affine map of the protocols to first order, then the relative displacement
    D const gb = D::variable(0, in_bulk), gs = D::variable(0, in_shear);
    D const scale = D(1) - gb / D(3); // (1 - gamma)^(1/3)
    Vec3<D> R{scale * D(R0.x) + gs * D(R0.y), scale * D(R0.y), scale * D(R0.z)};
    for (int c = 0; c < 3; ++c)
        R[c] += D::variable(0, in_delta + c);
    out.sep = R;

    // Two rods alone in a box too large to wrap: rod 0 at R, rod 1 at the origin, so the rule's
    // minimum image is R itself and its canonical pair is (0, 1), as (i, j) in the packing.
    Vec3<D> pos[2] = {R, detail::constant({0, 0, 0})};
    Vec3<D> axis[2] = {detail::turned_axis(ui, ti, in_turn_i), detail::turned_axis(uj, tj, in_turn_j)};
    D half[2] = {D(hi), D(hj)};
    D diam[2] = {D(di), D(dj)};
    ParticleView<D> view{pos, nullptr, axis, nullptr, nullptr, nullptr, nullptr, nullptr, diam, half, nullptr};
    box::PeriodicBox<D> box;
    box.edge = D(1e30);
    box.strain = D(0);
    contact::ContactParams<D> p;
    p.k_n = D(prm.k_n);
    p.c_n = D(0);
    p.near_parallel.rule = prm.near_parallel.rule;
    p.near_parallel.theta_thres = D(prm.near_parallel.theta_thres);
    p.near_parallel.two_point_angle = D(prm.near_parallel.two_point_angle);
    D const dij = contact::pair_contact_distance(diam[0], diam[1]);

    bool touching = false;
    contact::with_pair_rule(prm.near_parallel.rule, [&](auto rule) {
        using Rule = decltype(rule);
        contact::PairContact<D> ci, cj;
        if (!Rule::template evaluate<false>(view, 0, 1, dij, box, p, ci) ||
            !Rule::template evaluate<false>(view, 1, 0, dij, box, p, cj))
            return;
        touching = true;
        out.force = ci.force;
        out.torque_i = ci.torque;
        out.torque_j = cj.torque;
        out.energy = ci.energy;
    });
    return touching;
}

} // namespace scpack::linear_response
