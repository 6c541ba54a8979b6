#pragma once
// A packing at a target pressure (docs/pressure_target.md): change the volume affinely and
// isotropically, minimise at fixed box, and repeat until the minimum's pressure p is within
// rel_tol of the target. The result is a minimum at fixed box like any jam, so every
// observable and modulus is defined as for a fixed-phi packing. A descending list of targets
// (a pressure ladder) is the same search run once per rung, each from the rung before.
//
//   PressureTarget<M> search(m, params);    // m: a Minimizer holding the start packing
//   for (double p : {1e-3, 1e-4, 1e-5})
//       TargetResult r = search.reach(p);   // m now holds the packing at p
//
// The search, per target (the rules and their measurements: docs/pressure_target.md): every
// trial starts from `hi`, the minimum above the target nearest to it, scaled affinely to the
// trial's phi; the next phi comes from a line p(phi) (interpolation in a bracket, else the line
// through `hi` and a denser minimum, else the affine bulk modulus' step), clamped in ln phi and
// bisected inside a bracket; a trial whose energy falls below what a minimum at the target has
// ends early as "below"; a bracket narrower than min_bracket is a jump of p (a rearrangement).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "scpack/core/error.hpp"
#include "scpack/minimize/status.hpp"
#include "scpack/observables/affine_bulk_modulus.hpp"
#include "scpack/observables/contact_stats.hpp"
#include "scpack/protocol/pressure_target_params.hpp"

namespace scpack::protocol
{

template <class M> class PressureTarget
{
  public:
    // `on_check` runs after every check window of every minimisation (the caller's signal
    // handling; it must not change the state).
    PressureTarget(M& m, PressureTargetParams params, std::function<void(M&)> on_check = {})
        : m_(m), prm_(params), on_check_(std::move(on_check))
    {
        prm_.validate();
    }

    // Search for `target`; the minimiser ends holding the last trial's packing (the one at the
    // target when reached). The first call minimises the state held first (trial 0, at the
    // start's phi). Throws scpack::Error for a target that is not finite and > 0.
    TargetResult reach(double target)
    {
        SCPACK_REQUIRE(std::isfinite(target) && target > 0, "PressureTarget: the target must be finite and > 0");
        auto const t0 = std::chrono::steady_clock::now();
        TargetResult res;
        res.target = target;
        target_ = target;
        long long const steps0 = m_.fire_state().step;
        if (!started_)
        {
            started_ = true;
            res.trials.push_back(minimise_here(0.0, -1));
        }
        else if (Minimum const* held = nearest_minimum(); held && held->has_state && within(held->trial.p))
        {
            restore(*held); // a minimum already at this target (a repeated or close rung)
            res.trials.push_back(held->trial);
            res.trials.back().steps = 0;
            res.trials.back().verdict = TrialVerdict::reached;
        }
        while (res.trials.empty() || res.trials.back().verdict != TrialVerdict::reached)
        {
            if (!res.trials.empty() && res.trials.back().verdict == TrialVerdict::unconverged)
            {
                std::ostringstream os;
                os << "the trial at phi " << res.trials.back().phi << " ended " << minimize::to_string(last_.status)
                   << " (" << last_.message << ")";
                res.message = os.str();
                break;
            }
            if (int(res.trials.size()) >= prm_.max_trials)
            {
                res.message = "no minimum within the tolerance after " + std::to_string(prm_.max_trials) + " trials";
                break;
            }
            std::optional<double> const phi = next_phi(res.message);
            if (!phi)
                break;
            if (repeats(*phi))
            {
                std::ostringstream os;
                os << "the next trial, at phi " << *phi << " from the same minimum, would repeat one already made";
                res.message = os.str();
                break;
            }
            try
            {
                res.trials.push_back(trial_at(*phi));
            }
            catch (Error const& e)
            {
                // the box cannot take that phi (the minimum image, for a small N): hold the base again
                Minimum const* b = base();
                if (b)
                    restore(*b);
                std::ostringstream os;
                os << "no trial at phi " << *phi << ": " << e.what();
                res.message = os.str();
                if (res.trials.empty() && b) // the record of the packing held (no trial ran)
                {
                    res.trials.push_back(b->trial);
                    res.trials.back().steps = 0;
                    res.trials.back().verdict = judge(b->trial);
                }
                break;
            }
        }
        if (jump_)
        {
            // hold the minimum just above the target, and record it as the last trial
            jump_ = false;
            Minimum const* h = hi();
            if (h && h->has_state)
            {
                restore(*h);
                res.jump = true;
                res.trials.push_back(h->trial);
                res.trials.back().steps = 0;
                last_ = h->result;
            }
        }
        res.reached = !res.trials.empty() && res.trials.back().verdict == TrialVerdict::reached;
        if (res.reached)
            res.message = "p within the tolerance of the target";
        res.last = last_;
        res.steps = m_.fire_state().step - steps0;
        res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return res;
    }

  private:
    using Minimum = SearchMinimum<decltype(std::declval<M&>().packing()), decltype(std::declval<M&>().resume_state())>;
    using Below = SearchBelow;

    bool within(double p) const { return std::abs(p - target_) <= prm_.rel_tol * target_; }

    // Whether a trial at `phi` from the next base was made already (the same minimisation again:
    // a search that no longer learns anything).
    bool repeats(double phi) const
    {
        Minimum const* b = base();
        int const from = b ? b->id : -1;
        for (auto const& x : made_)
            if (x.second == from && std::abs(x.first - phi) <= 1e-12 * phi)
                return true;
        return false;
    }

    TrialVerdict judge(Trial const& t) const
    {
        if (t.status == minimize::Status::unjammed)
            return TrialVerdict::unjammed;
        if (t.status != minimize::Status::converged)
            return TrialVerdict::unconverged;
        if (within(t.p))
            return TrialVerdict::reached;
        return t.p > target_ ? TrialVerdict::above : TrialVerdict::below;
    }

    // Minimise the state held now (fresh FIRE state, the trial's step cap), judge the result
    // and remember it. `early_energy` > 0 ends the minimisation as below_early once E < it.
    Trial minimise_here(double early_energy, int base_id)
    {
        m_.reset_fire();
        long long const before = m_.fire_state().step;
        m_.set_max_steps(before + prm_.max_steps_per_trial);
        bool early = false;
        auto check = [&](M& mm) {
            if (on_check_)
                on_check_(mm);
            if (early_energy > 0 && double(mm.fire_state().energy) < early_energy)
            {
                early = true;
                mm.end_after_this_check(minimize::Status::not_converged,
                                        "E fell below what a minimum at the target pressure has");
            }
        };
        last_ = m_.minimize({}, check);
        auto const packing = m_.packing();
        auto const contacts = m_.contacts();
        double const k_n = double(m_.params().contact.k_n);
        auto const o = observables::compute_observables(packing, contacts, k_n);
        Trial t;
        t.phi = o.phi, t.p = o.p, t.energy = o.energy, t.z = o.z, t.dz = o.dz;
        if (last_.status == minimize::Status::converged)
            t.k_affine = observables::affine_bulk_modulus(contacts, double(packing.box.volume()), o.p, k_n);
        t.steps = last_.steps - before;
        t.status = last_.status;
        t.verdict = early ? TrialVerdict::below_early : judge(t);
        if (t.status == minimize::Status::converged && t.p > 0)
            minima_.push_back({t, next_id_++, base_id, true, packing, m_.resume_state(), last_});
        else if (t.verdict == TrialVerdict::unjammed || t.verdict == TrialVerdict::below_early)
            belows_.push_back({t.phi, t.verdict == TrialVerdict::unjammed ? 0.0 : target_, base_id});
        return t;
    }

    void restore(Minimum const& x) { m_.restore(x.packing, x.state); }

    // The minimum whose p is nearest the target from above (the base of every trial).
    // The base of the next trial when it is above the target: the stateful minimum with p above
    // the target nearest to it. Only a minimum with its state kept can be a base, and the
    // bounds below the target count only for trials from it (below_of): an older minimum
    // nearer the target whose state was pruned must not be `hi` (measured: with it as `hi`, the
    // bound from the real base was ignored and one trial repeated 39 times, alpha 40).
    Minimum const* hi() const
    {
        Minimum const* h = nullptr;
        for (auto const& x : minima_)
            if (x.has_state && x.trial.p > target_ && (!h || x.trial.p < h->trial.p))
                h = &x;
        return h;
    }
    Minimum const* nearest_minimum() const
    {
        Minimum const* b = nullptr;
        for (auto const& x : minima_)
            if (!b || std::abs(std::log(x.trial.p / target_)) < std::abs(std::log(b->trial.p / target_)))
                b = &x;
        return b;
    }

    // A trial at `phi`, from hi() (else from the densest minimum, else the state held), scaled
    // affinely there.
    Trial trial_at(double phi)
    {
        Minimum const* base = this->base();
        double phi_now = m_.packing().volume_fraction();
        if (base)
            restore(*base), phi_now = base->trial.phi;
        m_.compress(typename M::Scalar(1.0 - phi_now / phi)); // dV/V = phi_now / phi - 1
        double early = 0;
        if (Minimum const* h = hi())
            early = prm_.below_energy_factor * (h->trial.energy / (h->trial.p * h->trial.p)) * target_ * target_;
        made_.emplace_back(phi, base ? base->id : -1);
        Trial t = minimise_here(early, base ? base->id : -1);
        prune();
        return t;
    }

    // The state a trial starts from: the stateful minimum with p above the target nearest to
    // it, else the densest stateful minimum.
    Minimum const* base() const
    {
        Minimum const* b = nullptr;
        for (auto const& x : minima_)
            if (x.has_state && x.trial.p > target_ && (!b || x.trial.p < b->trial.p))
                b = &x;
        if (!b)
            for (auto const& x : minima_)
                if (x.has_state && (!b || x.trial.phi > b->trial.phi))
                    b = &x;
        return b;
    }

    // Keep the states of the next base and of the newest minimum (the rung just reached, or the
    // packing the minimiser holds): with descending targets no other can be a base again
    // before a newer minimum replaces it.
    void prune()
    {
        Minimum const* keep = base();
        for (std::size_t k = 0; k + 1 < minima_.size(); ++k)
            if (&minima_[k] != keep && minima_[k].has_state)
            {
                minima_[k].has_state = false;
                minima_[k].packing = {};
                minima_[k].state = {};
            }
    }

    // Whether a result below the target, from a trial that started at minimum `base`, bounds
    // the search from `h`: only when it started there. Near jamming the minimum depends on the
    // path: a large decompression from an earlier, denser base can fall into a collapsed state
    // at a phi where the branch followed from `h` is still above the target (measured: p 3e-6
    // against 3.8e-4 at the same phi, alpha 4, N 256), so such a bound would close the bracket
    // on the wrong side.
    static bool below_of(int base, Minimum const* h) { return !h || base == h->id; }

    // The next trial's phi (header comment), or none with `why` when the search must stop.
    std::optional<double> next_phi(std::string& why) const
    {
        double const step = prm_.max_ln_phi_step;
        Minimum const* h = hi();
        // lo: the densest state known to be below the target (p = 0 unless a minimum)
        struct Point
        {
            double phi = 0, p = 0;
        };
        std::optional<Point> lo;
        for (auto const& x : minima_)
            if (x.trial.p < target_ && below_of(x.base, h) && (!h || x.trial.phi < h->trial.phi) &&
                (!lo || x.trial.phi > lo->phi))
                lo = Point{x.trial.phi, x.trial.p};
        for (auto const& b : belows_)
            if (b.p_bound <= target_ && below_of(b.base, h) && (!h || b.phi < h->trial.phi) && (!lo || b.phi > lo->phi))
                lo = Point{b.phi, 0.0};
        std::optional<double> phi;
        if (!h)
        {
            // nothing above the target yet: compress from the densest state known
            double base = lo ? lo->phi : m_.packing().volume_fraction();
            for (auto const& x : minima_)
                base = std::max(base, x.trial.phi);
            phi = base * std::exp(step);
        }
        else
        {
            double const hp = h->trial.phi;
            if (lo && lo->p > 0)
                phi = lo->phi + (target_ - lo->p) / (h->trial.p - lo->p) * (hp - lo->phi);
            else
            {
                // the denser minimum with the higher p nearest to hi: with hi, a line p(phi) to
                // extrapolate (a minimum at lower phi with higher p lies on another branch: a
                // collapsed trial, whose line would point the wrong way)
                Minimum const* second = nullptr;
                for (auto const& x : minima_)
                    if (x.trial.p > h->trial.p && x.trial.phi > hp && (!second || x.trial.p < second->trial.p))
                        second = &x;
                if (second)
                    phi = hp - (h->trial.p - target_) * (second->trial.phi - hp) / (second->trial.p - h->trial.p);
                else if (h->trial.k_affine > 0)
                    phi = hp * std::exp(-(h->trial.p - target_) / h->trial.k_affine);
            }
            double const floor_phi = hp * std::exp(-step);
            if (lo)
            {
                double const l = lo->phi, w = hp - l;
                if (!(w > prm_.min_bracket * hp))
                {
                    std::ostringstream os;
                    os.precision(8);
                    os << "p jumps across the target: from " << lo->p << " at phi " << l << " to " << h->trial.p
                       << " at phi " << hp << " (a bracket of " << w / hp << " relative, below min_bracket), a "
                       << "rearrangement; held: the minimum above the target";
                    why = os.str();
                    jump_ = true;
                    return std::nullopt;
                }
                if (!phi || !(*phi > l + 0.02 * w && *phi < hp - 0.02 * w))
                    phi = std::sqrt(l * hp); // geometric bisection
            }
            else
            {
                if (!phi || !(*phi < hp))
                    phi = floor_phi;
                // states below found from the minimum `hi` came from: no bound for `hi` (path
                // dependence) but a hint, so a closer `hi` does not restart its bracket from afar
                double hint = 0;
                for (auto const& x : minima_)
                    if (x.base == h->base && x.trial.p < target_ && x.trial.phi < hp)
                        hint = std::max(hint, x.trial.phi);
                for (auto const& b : belows_)
                    if (b.base == h->base && b.p_bound <= target_ && b.phi < hp)
                        hint = std::max(hint, b.phi);
                if (h->base >= 0 && hint > 0 && *phi < hint)
                    phi = std::sqrt(hint * hp);
            }
            phi = std::max(*phi, floor_phi);
        }
        if (*phi < prm_.phi_min)
        {
            std::ostringstream os;
            os << "the next trial's phi " << *phi << " is below the limit phi_min = " << prm_.phi_min;
            why = os.str();
            return std::nullopt;
        }
        return phi;
    }

    M& m_;
    PressureTargetParams prm_;
    std::function<void(M&)> on_check_;
    bool started_ = false;
    mutable bool jump_ = false; // next_phi (const) found p jumping across the target
    double target_ = 0;
    std::vector<Minimum> minima_; // every converged trial with p > 0, with its state
    std::vector<Below> belows_;   // every trial that unjammed or ended below early
    int next_id_ = 0;
    std::vector<std::pair<double, int>> made_; // (phi, base id) of every trial made
    minimize::MinimizeResult last_{};
};

} // namespace scpack::protocol
