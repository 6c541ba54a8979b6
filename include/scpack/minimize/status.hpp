#pragma once
// Outcome of a minimisation, its progress reports, and the numbers every packing records (docs/conventions.md, "Stopping rules and statuses").

#include <cmath>
#include <string>

namespace scpack::minimize
{

enum class Status
{
    converged,     // paper's criterion and the force/torque residual criterion met
    unjammed,      // E / N fell below the energy floor
    not_converged, // step cap reached
    stalled,       // time step collapsed, or the paper's criterion holds but residuals do not drop
    diverged,      // non-finite or exploding energy (time step far too large, for instance)
};

inline char const* to_string(Status s)
{
    switch (s)
    {
    case Status::converged: return "converged";
    case Status::unjammed: return "unjammed";
    case Status::not_converged: return "not_converged";
    case Status::stalled: return "stalled";
    case Status::diverged: return "diverged";
    }
    return "unknown";
}

// Progress report at each check.
struct Progress
{
    long long step;
    double energy_per_particle;
    double ekin_per_particle;
    double max_force;
    double dt;
    double elapsed;
};

struct MinimizeResult
{
    Status status = Status::not_converged;
    std::string message;
    long long steps = 0;
    double energy = 0;           // final E (model geometry)
    double ekin = 0;             // final kinetic energy (before any FIRE zeroing)
    double max_force = 0;        // max_i |F_i|
    double max_torque = 0;       // max_i |tau_i|
    double mean_contact_force = 0;
    double residual_force = 0;   // max |F| / mean contact force
    double residual_torque = 0;  // max |tau| / (mean contact force * lever)
    double dt = 0;               // final FIRE time step
    long long resets = 0;        // FIRE P <= 0 events
    long long rebuilds = 0;      // neighbour-list rebuilds
    double wall_seconds = 0;
    double steps_per_second = 0;
};

// The residuals from the largest force and torque (squared) and the contacts' force sum:
// infinite where there is a force but no contact to measure it against.
inline void set_residuals(MinimizeResult& res, double max_force2, double max_torque2, long long contacts,
                          double force_sum, double lever)
{
    res.max_force = std::sqrt(max_force2);
    res.max_torque = std::sqrt(max_torque2);
    res.mean_contact_force = contacts > 0 ? force_sum / double(contacts) : 0.0;
    double const fc = res.mean_contact_force;
    res.residual_force = fc > 0 ? res.max_force / fc : INFINITY;
    res.residual_torque = fc > 0 && lever > 0 ? res.max_torque / (fc * lever) : (res.max_torque > 0 ? INFINITY : 0.0);
    if (fc <= 0)
        res.residual_force = res.max_force > 0 ? INFINITY : 0.0;
}

} // namespace scpack::minimize
