// The table of sc_jam's config keys (config_keys.hpp).

#include "config_keys.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "json_integer.hpp"
#include "scpack/geometry/near_parallel_rule_name.hpp"

namespace scjam::config_detail
{
namespace
{

using scpack::geometry::NearParallelRule;

} // namespace

char const* type_name(Type t)
{
    switch (t)
    {
    case Type::integer: return "integer";
    case Type::real: return "number";
    case Type::string: return "string";
    case Type::boolean: return "boolean";
    }
    return "?";
}

// protocol.run: "bulk", "shear", "hessian", "spectrum", comma-separated, each once ("" none).
std::string protocols_string(ProtocolList const& v)
{
    std::string out;
    for (auto d : v.quasistatic)
        out += (out.empty() ? "" : ",") + std::string(scpack::box::to_string(d));
    if (v.hessian)
        out += (out.empty() ? "" : ",") + std::string("hessian");
    if (v.spectrum)
        out += (out.empty() ? "" : ",") + std::string("spectrum");
    return out;
}

ProtocolList parse_protocols(std::string const& text, std::string const& field)
{
    ProtocolList v;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ','))
    {
        item.erase(0, item.find_first_not_of(" "));
        item.erase(item.find_last_not_of(" ") + 1);
        if (item == "hessian" || item == "spectrum")
        {
            bool& on = item == "hessian" ? v.hessian : v.spectrum;
            if (on)
                throw ConfigError(field + " = \"" + text + "\": " + item + " given twice");
            on = true;
            continue;
        }
        scpack::box::Deformation d{};
        if (item == "bulk")
            d = scpack::box::Deformation::bulk;
        else if (item == "shear")
            d = scpack::box::Deformation::shear;
        else
            throw ConfigError(field + " = \"" + text + "\": unknown protocol \"" + item +
                              "\" (known: bulk, shear, hessian, spectrum)");
        if (std::find(v.quasistatic.begin(), v.quasistatic.end(), d) != v.quasistatic.end())
            throw ConfigError(field + " = \"" + text + "\": " + item + " given twice");
        v.quasistatic.push_back(d);
    }
    return v;
}

// pressure.targets: "" (none), a descending comma-separated list ("1e-3" or "1e-2,1e-3,1e-4"),
// or a ladder "FROM:TO:PER_DECADE" (FROM > TO > 0; targets FROM 10^(-k/PER_DECADE) down to TO,
// TO included when it falls on the grid within 1e-9 of a step).
std::string targets_string(std::vector<double> const& v)
{
    std::ostringstream os;
    os.precision(17);
    for (std::size_t k = 0; k < v.size(); ++k)
        os << (k ? "," : "") << v[k];
    return os.str();
}

std::vector<double> parse_targets(std::string const& text, std::string const& field)
{
    auto bad = [&](std::string const& why) -> std::vector<double> {
        throw ConfigError(field + " = \"" + text + "\": " + why);
    };
    auto number = [&](std::string item, char const* what) {
        item.erase(0, item.find_first_not_of(" "));
        item.erase(item.find_last_not_of(" ") + 1);
        std::size_t used = 0;
        double v = 0;
        try
        {
            v = std::stod(item, &used);
        }
        catch (std::exception const&)
        {
            used = 0;
        }
        if (item.empty() || used != item.size())
            bad(std::string(what) + " \"" + item + "\" is not a number");
        if (!std::isfinite(v) || !(v > 0))
            bad(std::string(what) + " " + item + " must be finite and > 0");
        return v;
    };
    std::vector<double> v;
    if (text.find_first_not_of(" ") == std::string::npos)
        return v;
    if (text.find(':') != std::string::npos)
    {
        std::vector<std::string> parts;
        std::stringstream in(text);
        std::string item;
        while (std::getline(in, item, ':'))
            parts.push_back(item);
        if (parts.size() != 3)
            return bad("a ladder is FROM:TO:PER_DECADE, e.g. 1e-2:1e-7:2");
        double const from = number(parts[0], "FROM"), to = number(parts[1], "TO"), per = number(parts[2], "PER_DECADE");
        if (!(from > to))
            return bad("FROM must be above TO (a ladder descends)");
        if (per != std::floor(per) || per > 100)
            return bad("PER_DECADE must be an integer in [1, 100]");
        double const span = std::log10(from / to) * per; // steps from FROM to TO
        if (span > 1000)
            return bad("more than 1000 rungs");
        long long const n = (long long)std::floor(span + 1e-9);
        for (long long k = 0; k <= n; ++k)
            v.push_back(from * std::pow(10.0, -double(k) / per));
        return v;
    }
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ','))
    {
        double const x = number(item, "target");
        if (!v.empty() && !(x < v.back()))
            return bad("targets must descend (a ladder goes towards jamming): " + item + " after " +
                       targets_string({v.back()}));
        v.push_back(x);
    }
    if (v.size() > 1000)
        return bad("more than 1000 rungs");
    return v;
}

// The policies' own names (Policy::name), so that the config and the code cannot disagree.
char const* policy_name(FirePolicy p)
{
    return p == FirePolicy::fire2 ? scpack::minimize::Fire2<double>::name : scpack::minimize::Fire<double>::name;
}

bool parse_policy(std::string const& s, FirePolicy& p)
{
    for (FirePolicy c : {FirePolicy::fire, FirePolicy::fire2})
        if (s == policy_name(c))
        {
            p = c;
            return true;
        }
    return false;
}

#define REAL(SEC, NAME, DOC, FIELD)                                                                              \
    Key{SEC, NAME, Type::real, json(), DOC, [](Settings& s, json const& v) { s.FIELD = v.get<double>(); },       \
        [](Settings const& s) { return json(double(s.FIELD)); }}
#define INT(SEC, NAME, DOC, FIELD)                                                                               \
    Key{SEC, NAME, Type::integer, json(), DOC,                                                                     \
        [](Settings& s, json const& v) { s.FIELD = integer_in_range<decltype(s.FIELD)>(v, SEC, NAME); },              \
        [](Settings const& s) { return json(static_cast<long long>(s.FIELD)); }}
// A field of MinimizeParams that both policies share (FIELD relative to it): set in both.
#define PREAL(SEC, NAME, DOC, FIELD)                                                                             \
    Key{SEC, NAME, Type::real, json(), DOC,                                                                        \
        [](Settings& s, json const& v) {                                                                              \
            s.set_params([&](auto& p) { p.FIELD = static_cast<decltype(p.FIELD)>(v.get<double>()); });             \
        },                                                                                                            \
        [](Settings const& s) { return json(double(s.params.FIELD)); }}
#define PINT(SEC, NAME, DOC, FIELD)                                                                              \
    Key{SEC, NAME, Type::integer, json(), DOC,                                                                     \
        [](Settings& s, json const& v) {                                                                              \
            auto const x = integer_in_range<decltype(s.params.FIELD)>(v, SEC, NAME);                                 \
            s.set_params([&](auto& p) { p.FIELD = static_cast<decltype(p.FIELD)>(x); });                             \
        },                                                                                                            \
        [](Settings const& s) { return json(static_cast<long long>(s.params.FIELD)); }}

// The config's keys. A key's default is the value a default Settings holds (settings.hpp:
// the library's structs, and sc_jam's own choices set there), so no default is written twice.
std::vector<Key> const& keys()
{
    static std::vector<Key> const k = [] {
    std::vector<Key> v = {
        // --- scene ---------------------------------------------------------------------------
        INT("scene", "n", "number of rods N (>= 2)", scene.n),
        REAL("scene", "alpha", "aspect ratio alpha = l/d, the same for both species (>= 0; 0: spheres)", scene.alpha),
        REAL("scene", "d_small", "cap diameter of the first species (> 0)", scene.d_small),
        REAL("scene", "d_large", "cap diameter of the second species (> 0)", scene.d_large),
        REAL("scene", "large_fraction", "number fraction of the second species, in [0, 1]", scene.large_fraction),
        REAL("scene", "phi", "target volume fraction of the random start, in (0, 1); sets the cubic box edge",
             scene.phi),
        Key{"scene", "seed", Type::integer, json(), "seed of the random start (integer >= 0, recorded)",
            [](Settings& s, json const& v) { s.scene.seed = v.get<std::uint64_t>(); },
            [](Settings const& s) { return json(s.scene.seed); }},
        REAL("scene", "min_box_over_length",
             "the paper's finite-size rule: box edge >= this times the longest cylinder length l_max; lower it to "
             "relax (the minimum-image limit edge/2 > l_max + d_max + skin is always enforced)",
             min_box_over_length),
        // --- contact -------------------------------------------------------------------------
        PREAL("contact", "k_n", "normal spring constant (> 0)", contact.k_n),
        PREAL("contact", "c_n", "normal damping (>= 0)", contact.c_n),
        Key{"contact", "near_parallel_rule", Type::string, json(),
            "near-parallel contact rule: exact | linear_theta (the paper's blend) | smooth_theta (C1 weight) | "
            "lateral_miss (threshold on (l/2) sin theta) | two_point (conservative: the energy blended towards the "
            "ends of the projected overlap, parameter contact.two_point_angle)",
            [](Settings& s, json const& v) {
                NearParallelRule r{};
                if (!scpack::geometry::from_string(v.get<std::string>(), r))
                    throw ConfigError("contact.near_parallel_rule = \"" + v.get<std::string>() +
                                      "\": must be one of " + scpack::geometry::near_parallel_rule_names());
                s.set_params([&](auto& p) { p.contact.near_parallel.rule = r; });
            },
            [](Settings const& s) { return json(scpack::geometry::to_string(s.params.contact.near_parallel.rule)); }},
        PREAL("contact", "theta_thres",
              "threshold of the near-parallel rule: radians for *_theta rules (in (0, pi/2]), a length for "
              "lateral_miss (> 0); ignored by exact and two_point",
              contact.near_parallel.theta_thres),
        PREAL("contact", "two_point_angle",
              "two_point only: the angle theta (radians, in (0, pi/2]) below which the energy moves from the exact "
              "overlap towards the overlaps at the two ends of the projected overlap interval",
              contact.near_parallel.two_point_angle),
        // --- fire ----------------------------------------------------------------------------
        Key{"fire", "policy", Type::string, json(),
            "minimiser: fire (FIRE, tuned by the fire.* keys) | fire2 (FIRE 2.0, Guenole et al. 2020, tuned by "
            "the fire2.* keys)",
            [](Settings& s, json const& v) {
                if (!parse_policy(v.get<std::string>(), s.policy))
                    throw ConfigError("fire.policy = \"" + v.get<std::string>() + "\": must be one of fire, fire2");
            },
            [](Settings const& s) { return json(policy_name(s.policy)); }},
        INT("fire", "n_min", "FIRE N_min: steps with P > 0 before dt grows (>= 0)", params.policy.n_min),
        REAL("fire", "f_inc", "FIRE dt growth factor (>= 1)", params.policy.f_inc),
        REAL("fire", "f_dec", "FIRE dt cut on P <= 0, in (0, 1)", params.policy.f_dec),
        REAL("fire", "alpha_start", "FIRE initial mixing alpha, in [0, 1)", params.policy.alpha_start),
        REAL("fire", "f_alpha", "FIRE alpha decay factor, in (0, 1]", params.policy.f_alpha),
        REAL("fire", "dt_max", "FIRE largest time step (>= run.dt)", params.policy.dt_max),
        // --- fire2 (fire.policy = fire2) -----------------------------------------------------
        INT("fire2", "n_delay",
            "FIRE 2.0 N_delay: steps with P > 0 before dt grows, and first steps without dt cuts (>= 0)",
            params_fire2.policy.n_delay),
        REAL("fire2", "f_inc", "FIRE 2.0 dt growth factor (>= 1)", params_fire2.policy.f_inc),
        REAL("fire2", "f_dec", "FIRE 2.0 dt cut on P <= 0, in (0, 1)", params_fire2.policy.f_dec),
        REAL("fire2", "alpha_start", "FIRE 2.0 initial mixing alpha, in [0, 1)",
             params_fire2.policy.alpha_start),
        REAL("fire2", "f_alpha", "FIRE 2.0 alpha decay factor, in (0, 1]",
             params_fire2.policy.f_alpha),
        REAL("fire2", "dt_max", "FIRE 2.0 largest time step (>= run.dt)",
             params_fire2.policy.dt_max),
        REAL("fire2", "dt_min",
             "FIRE 2.0 smallest time step a cut leaves (the paper's 0.02 run.dt), in (0, run.dt]",
             params_fire2.policy.dt_min),
        // --- run -----------------------------------------------------------------------------
        PREAL("run", "dt", "initial time step, units of sqrt(m/k_n) (> 0)", dt),
        PREAL("run", "mass", "mass of every rod (> 0)", mass),
        PREAL("run", "skin", "Verlet-list skin, units of length (>= 0; 0 = automatic: 0.8 where the box allows it, else 0.3)", skin),
        PINT("run", "max_steps", "step cap; reaching it ends as not_converged (>= 1)", max_steps),
        PINT("run", "check_interval", "steps between host checks = the stopping-rule window (>= 1)",
             check_interval),
        PREAL("run", "energy_rel_tol", "paper's rule: relative change of E over a window below this (> 0)",
              energy_rel_tol),
        PREAL("run", "ekin_tol", "paper's rule: E_kin/N below this (> 0)", ekin_tol),
        PREAL("run", "residual_tol",
              "max|F| and max|tau| relative to the mean contact force (times the mean half-length) below this (> 0)",
              residual_tol),
        PREAL("run", "energy_floor", "E/N below this ends as unjammed (>= 0)", energy_floor),
        PINT("run", "stall_checks", "windows meeting the paper's rule but not the residuals before stalled (>= 1)",
             stall_checks),
        PREAL("run", "dt_stall", "FIRE dt below this times run.dt ends as stalled, in (0, 1)", dt_stall),
        PREAL("run", "blowup_factor", "E above this times its start ends as diverged (> 1)", blowup_factor),
        PREAL("run", "max_move",
              "a rod moving more than this times the smallest diameter in one step ends as diverged "
              "(the time step is far too large) (> 0)",
              max_move),
        // --- output --------------------------------------------------------------------------
        Key{"output", "path", Type::string, json(), "HDF5 file of the packing (--output overrides)",
            [](Settings& s, json const& v) { s.output_path = v.get<std::string>(); },
            [](Settings const& s) { return json(s.output_path); }},
        // --- checkpoint ----------------------------------------------------------------------
        Key{"checkpoint", "path", Type::string, json(), "checkpoint file; empty: <output.path>.ckpt",
            [](Settings& s, json const& v) { s.checkpoint_path = v.get<std::string>(); },
            [](Settings const& s) { return json(s.checkpoint_path); }},
        INT("checkpoint", "every_steps",
            "checkpoint boundary every this many steps, a multiple of run.check_interval; 0: none. Results do "
            "not depend on it (resume is bit-exact)",
            checkpoint_every_steps),
        REAL("checkpoint", "every_seconds",
             "if > 0, a boundary writes the file only when this many seconds passed since the last write (>= 0)",
             checkpoint_every_seconds),
        Key{"checkpoint", "keep", Type::boolean, json(), "keep the checkpoint file after a finished run",
            [](Settings& s, json const& v) { s.checkpoint_keep = v.get<bool>(); },
            [](Settings const& s) { return json(s.checkpoint_keep); }},
        // --- execution -----------------------------------------------------------------------
        Key{"execution", "backend", Type::string, json(), "backend (--backend overrides)",
            [](Settings& s, json const& v) { s.backend = v.get<std::string>(); },
            [](Settings const& s) { return json(s.backend); }},
        INT("execution", "threads",
            "OpenMP threads of the omp and thrust-omp backends (>= 0; 0: OMP_NUM_THREADS, else the core count; "
            "--threads overrides)",
            threads),
        // --- protocol (docs/moduli.md) -------------------------------------------------------
        Key{"protocol", "run", Type::string, json(),
            "protocols after the jam, comma-separated: bulk (K, K_s) and/or shear (mu, mu_s), quasistatic; hessian "
            "(K, K_s, mu, mu_s from the linear response, docs/linear_response.md); spectrum (the vibrational modes and "
            "the zero-mode count, dense: N <= 4096); empty: none (--protocol overrides)",
            [](Settings& s, json const& v) { s.protocol.run = parse_protocols(v.get<std::string>(), "protocol.run"); },
            [](Settings const& s) { return json(protocols_string(s.protocol.run)); }},
        INT("protocol", "steps", "strain steps per protocol (>= 1)", protocol.steps),
        REAL("protocol", "dgamma", "strain per step: dV/V = -dgamma (bulk), x += dgamma y (shear), in (0, 0.01]",
             protocol.dgamma),
        REAL("protocol", "residual_tol",
             "each step's minimisation ends when max|F| and max|tau| are below this times the mean contact force "
             "(times the mean half-length); the stress error must stay well below K dgamma (docs/moduli.md), in "
             "[1.5e-8, 1e-2]",
             protocol.residual_tol),
        REAL("protocol", "dgamma_rel",
             "> 0: the strain per step follows the packing, min(protocol.dgamma, this times p / K_aff) with K_aff "
             "the affine bulk modulus, so the stress step stays the same fraction of p towards jamming; 0: "
             "protocol.dgamma everywhere (>= 0)",
             protocol.dgamma_rel),
        Key{"protocol", "both_signs", Type::boolean, json(),
            "also strain by -dgamma from the same start and fit both branches (the central estimate)",
            [](Settings& s, json const& v) { s.protocol.both_signs = v.get<bool>(); },
            [](Settings const& s) { return json(s.protocol.both_signs); }},
        INT("protocol", "max_steps_per_step",
            "FIRE step cap of each step's minimisation; a step reaching it is recorded not_converged (>= 1)",
            protocol.max_steps_per_step),
        // --- pressure (docs/pressure_target.md) ---------------------------------------------
        Key{"pressure", "targets", Type::string, json(),
            "target pressures after the jam: \"\" none (a packing at scene.phi); \"1e-4\" one packing at that p "
            "(written to output.path); a descending list \"1e-2,1e-3,1e-4\" or a ladder FROM:TO:PER_DECADE "
            "(\"1e-2:1e-7:2\"), each rung from the one before, rung k written to <output stem>.rungKK.h5 "
            "(--target-p overrides)",
            [](Settings& s, json const& v) { s.pressure.targets = parse_targets(v.get<std::string>(), "pressure.targets"); },
            [](Settings const& s) { return json(targets_string(s.pressure.targets)); }},
        REAL("pressure", "rel_tol", "a rung is reached when |p - target| <= this times the target, in (0, 0.5]",
             pressure.search.rel_tol),
        INT("pressure", "max_trials", "minimisations per target before the rung is given up (>= 1)",
            pressure.search.max_trials),
        REAL("pressure", "max_ln_phi_step", "the largest change of ln phi between trials, in (0, 0.5]",
             pressure.search.max_ln_phi_step),
        REAL("pressure", "below_energy_factor",
             "a trial ends early as below the target once E < this times E/p^2 of the nearest minimum above, "
             "times target^2, in (0, 1)",
             pressure.search.below_energy_factor),
        REAL("pressure", "phi_min", "no trial below this volume fraction; a target that needs one is not reached, in (0, 1)",
             pressure.search.phi_min),
        INT("pressure", "max_steps_per_trial", "FIRE step cap of each trial's minimisation (>= 1)",
            pressure.search.max_steps_per_trial),
    };
    Settings const defaults{};
    for (auto& key : v)
        key.def = key.get(defaults);
    return v;
    }();
    return k;
}

#undef REAL
#undef INT
#undef PREAL
#undef PINT

std::vector<std::string> sections()
{
    std::vector<std::string> s;
    for (auto const& k : keys())
        if (std::find(s.begin(), s.end(), k.section) == s.end())
            s.push_back(k.section);
    return s;
}

std::string show(json const& v)
{
    std::string s = v.dump();
    if (s.size() > 60)
        s = s.substr(0, 57) + "...";
    return s;
}

[[noreturn]] void fail(std::string const& field, json const& value, std::string const& why)
{
    throw ConfigError(field + " = " + show(value) + ": " + why);
}

} // namespace scjam::config_detail
