#pragma once
// The pressure search's knobs and records (protocol/pressure_target.hpp): its parameters, the
// verdict of each trial minimisation, a trial, and the result for one target.

#include <string>
#include <vector>

#include "scpack/core/error.hpp"
#include "scpack/minimize/status.hpp"

namespace scpack::protocol
{

struct PressureTargetParams
{
    double rel_tol = 0.02;          // |p - target| <= rel_tol target ends the search (in (0, 0.5])
    int max_trials = 40;            // minimisations per target before it is given up (>= 1)
    double max_ln_phi_step = 0.05;  // the largest change of ln phi in one trial (in (0, 0.5])
    double below_energy_factor = 0.1; // the early "below" verdict (header comment), in (0, 1)
    double phi_min = 1e-3;          // no trial below this volume fraction (> 0)
    long long max_steps_per_trial = 2000000; // FIRE step cap of each minimisation (>= 1)
    // a bracket [phi_lo, phi_hi] narrower than this times phi_hi with no minimum at the target
    // ends the search as a jump (TargetResult::jump): p is not continuous there
    double min_bracket = 1e-6;

    void validate() const
    {
        SCPACK_REQUIRE(rel_tol > 0 && rel_tol <= 0.5, "PressureTarget: rel_tol must be in (0, 0.5]");
        SCPACK_REQUIRE(max_trials >= 1, "PressureTarget: max_trials must be >= 1");
        SCPACK_REQUIRE(max_ln_phi_step > 0 && max_ln_phi_step <= 0.5,
                       "PressureTarget: max_ln_phi_step must be in (0, 0.5]");
        SCPACK_REQUIRE(below_energy_factor > 0 && below_energy_factor < 1,
                       "PressureTarget: below_energy_factor must be in (0, 1)");
        SCPACK_REQUIRE(phi_min > 0, "PressureTarget: phi_min must be > 0");
        SCPACK_REQUIRE(max_steps_per_trial >= 1, "PressureTarget: max_steps_per_trial must be >= 1");
        SCPACK_REQUIRE(min_bracket > 0 && min_bracket < 0.01, "PressureTarget: min_bracket must be in (0, 0.01)");
    }
};

// What one trial minimisation found.
enum class TrialVerdict
{
    reached,     // converged with p within the tolerance
    above,       // converged, p above the target
    below,       // converged, p below the target (jammed)
    unjammed,    // the minimiser's energy floor: no contacts left to speak of
    below_early, // E fell below what a minimum at the target has (header comment)
    unconverged, // step cap or stall: p is not that of a minimum
};

inline char const* to_string(TrialVerdict v)
{
    switch (v)
    {
    case TrialVerdict::reached: return "reached";
    case TrialVerdict::above: return "above";
    case TrialVerdict::below: return "below";
    case TrialVerdict::unjammed: return "unjammed";
    case TrialVerdict::below_early: return "below_early";
    case TrialVerdict::unconverged: return "unconverged";
    }
    return "unknown";
}

struct Trial
{
    double phi = 0, p = 0, energy = 0, z = 0, dz = 0;
    double k_affine = 0; // affine bulk modulus dp/d(ln phi) of the minimum (0 unless converged)
    long long steps = 0; // FIRE steps of this trial's minimisation
    minimize::Status status = minimize::Status::not_converged;
    TrialVerdict verdict = TrialVerdict::unconverged;
};

struct TargetResult
{
    double target = 0;
    bool reached = false;
    // not reached because p jumps across the target: the bracket narrowed to min_bracket with
    // minima above and below (a rearrangement); the minimiser then holds the minimum just above
    // the target (the last trial record), a packing a ladder can write and go on from
    bool jump = false;
    std::string message;
    std::vector<Trial> trials;          // in order; the last is the packing the minimiser holds
    minimize::MinimizeResult last;      // the last trial's minimisation
    long long steps = 0;                // FIRE steps of all trials
    double wall_seconds = 0;
};

// The search's memory (protocol/pressure_target.hpp). A converged trial; its state (for
// restore) is kept only while it may be a trial's base (prune): a ladder of many trials at
// N = 1e6 must not hold a packing per trial.
template <class Packing, class State> struct SearchMinimum
{
    Trial trial;
    int id = 0, base = -1; // this minimum's number; that of the minimum its trial started from
    bool has_state = false;
    Packing packing{};
    State state{};
    minimize::MinimizeResult result{}; // its minimisation's record
};

// A phi where the minimum's p is known to be below `p_bound` (0: unjammed).
struct SearchBelow
{
    double phi = 0, p_bound = 0;
    int base = -1; // the minimum the trial started from
};

} // namespace scpack::protocol
