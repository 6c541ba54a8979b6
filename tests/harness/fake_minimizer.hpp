// A stand-in for Minimizer in the pressure search's tests (tests/test_pressure_search.cpp): no
// dynamics, a model of minima. A state is (phi, phi_J): its minimum at phi has p = K (phi - phi_J)
// (0 below phi_J: unjammed) and E = c p^2. Path dependence near jamming, as measured on the engine
// (docs/pressure_target.md): a trial that decompresses its base by more than `collapse` in ln phi
// falls onto a softer branch, phi_J + shift.
#pragma once
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scpack/contact/contact_record.hpp"
#include "scpack/minimize/status.hpp"
#include "scpack/packing.hpp"

struct FakeMinimizer
{
    using Scalar = double;
    struct Contact { double k_n = 1; };
    struct Params { Contact contact; } prm;
    struct Fire { long long step = 0; double energy = 0; };
    struct State { double phi_j = 0, base_phi = 0, energy = 0, p = 0; }; // energy, p: restored with the state

    double K = 1, c = 1000, collapse = 1e9, shift = 0;
    // a rearrangement: below phi = jump_at the minimum falls onto the branch phi_J = jump_to
    // (p jumps down across the gap between the two branches)
    double jump_at = 0, jump_to = 0;
    scpack::Packing<double> pk;
    State st;
    Fire fs;
    double p_now = 0;
    long long steps_per_min = 1000;
    int minimisations = 0;
    std::optional<std::pair<scpack::minimize::Status, std::string>> end_;

    FakeMinimizer(double phi, double phi_j)
    {
        pk.pos = {{0, 0, 0}, {1, 0, 0}};
        pk.quat = {scpack::Quat<double>{1, 0, 0, 0}, scpack::Quat<double>{1, 0, 0, 0}};
        pk.diam = {1, 1};
        pk.length = {2, 2};
        pk.box.edge = std::cbrt(pk.solid_volume() / phi);
        st = {phi_j, phi};
    }
    Params const& params() const { return prm; }
    Fire fire_state() const { return fs; }
    void reset_fire() {}
    void set_max_steps(long long) {}
    void end_after_this_check(scpack::minimize::Status s, std::string w) { end_.emplace(s, std::move(w)); }
    double phi() const { return pk.volume_fraction(); }
    void compress(double dgamma) { pk.box.edge *= std::cbrt(1 - dgamma); }
    scpack::Packing<double> packing() const { return pk; }
    State resume_state() const { State s = st; s.base_phi = phi(); s.energy = fs.energy; s.p = p_now; return s; }
    void restore(scpack::Packing<double> const& p, State const& s) { pk = p, st = s, fs.energy = s.energy, p_now = s.p; }

    scpack::minimize::MinimizeResult minimize(std::function<void(scpack::minimize::Progress const&)> const&,
                                              std::function<void(FakeMinimizer&)> const& check)
    {
        ++minimisations;
        double phi_j = st.phi_j;
        if (std::log(st.base_phi / phi()) > collapse)
            phi_j += shift; // the softer branch
        if (phi() < jump_at)
            phi_j = std::max(phi_j, jump_to);
        double const p_end = std::max(0.0, K * (phi() - phi_j));
        double const e0 = fs.energy > 0 ? fs.energy : c * 1e-2;
        double const e_end = c * p_end * p_end;
        scpack::minimize::MinimizeResult r;
        // ten check windows, E falling geometrically from its start to the minimum's (or to 0)
        for (int w = 1; w <= 10; ++w)
        {
            fs.step += steps_per_min / 10;
            double const t = w / 10.0;
            fs.energy = e_end > 0 ? e0 * std::pow(e_end / e0, t) : e0 * std::pow(1e-30, t);
            p_now = std::sqrt(fs.energy / c);
            if (check)
                check(*this);
            if (end_)
            {
                r.status = end_->first, r.message = end_->second, end_.reset();
                r.steps = fs.step;
                st = {phi_j, st.base_phi, 0, 0};
                return r;
            }
        }
        p_now = p_end;
        st = {phi_j, phi(), 0, 0};
        r.status = p_end > 0 ? scpack::minimize::Status::converged : scpack::minimize::Status::unjammed;
        r.steps = fs.step;
        return r;
    }

    // one contact whose virial is 3 V p_now and whose energy k delta^2 / 2 is E
    std::vector<scpack::contact::ContactRecord<double>> contacts() const
    {
        if (!(p_now > 0))
            return {};
        scpack::contact::ContactRecord<double> r{};
        r.i = 0, r.j = 1, r.end_i = 0, r.end_j = 0;
        double const V = pk.box.volume();
        r.normal = {1, 0, 0};
        r.com_sep = {1, 0, 0};
        r.force = {3 * V * p_now, 0, 0};
        r.overlap = std::sqrt(2 * c * p_now * p_now / prm.contact.k_n);
        return {r};
    }
};
