// sc_jam's configuration: one table of keys drives parsing, validation, the default config,
// its documentation (--print-default-config, --help) and the README's reference table.

#include "scpack/geometry/near_parallel_rule_name.hpp"
#include "config.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "backends.hpp"
#include "scpack/geometry/spherocylinder.hpp"

namespace scjam
{
namespace
{

using json = nlohmann::ordered_json;
using scpack::geometry::NearParallelRule;

enum class Type
{
    integer,
    real,
    string,
    boolean
};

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

struct Key
{
    char const* section;
    char const* name;
    Type type;
    json def;
    char const* doc;
    std::function<void(Settings&, json const&)> set;
    std::function<json(Settings const&)> get;
    std::string path() const { return std::string(section) + "." + name; }
};

char const* rule_name(NearParallelRule r) { return scpack::geometry::to_string(r); }

// protocol.run: "bulk", "shear" or both, comma-separated, each once ("" none).
std::string protocols_string(std::vector<scpack::box::Deformation> const& v)
{
    std::string out;
    for (auto d : v)
        out += (out.empty() ? "" : ",") + std::string(scpack::box::to_string(d));
    return out;
}

std::vector<scpack::box::Deformation> parse_protocols(std::string const& text, std::string const& field)
{
    std::vector<scpack::box::Deformation> v;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ','))
    {
        item.erase(0, item.find_first_not_of(" "));
        item.erase(item.find_last_not_of(" ") + 1);
        scpack::box::Deformation d{};
        if (item == "bulk")
            d = scpack::box::Deformation::bulk;
        else if (item == "shear")
            d = scpack::box::Deformation::shear;
        else
            throw ConfigError(field + " = \"" + text + "\": unknown protocol \"" + item + "\" (known: bulk, shear)");
        if (std::find(v.begin(), v.end(), d) != v.end())
            throw ConfigError(field + " = \"" + text + "\": " + item + " given twice");
        v.push_back(d);
    }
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
        [](Settings& s, json const& v) { s.FIELD = static_cast<decltype(s.FIELD)>(v.get<long long>()); },           \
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
            s.set_params([&](auto& p) { p.FIELD = static_cast<decltype(p.FIELD)>(v.get<long long>()); });          \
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
            [](Settings const& s) { return json(rule_name(s.params.contact.near_parallel.rule)); }},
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
            "quasistatic protocols after the jam, comma-separated: bulk (K, K_s) and/or shear (mu, mu_s); empty: "
            "none (--protocol overrides)",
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
        Key{"protocol", "both_signs", Type::boolean, json(),
            "also strain by -dgamma from the same start and fit both branches (the central estimate)",
            [](Settings& s, json const& v) { s.protocol.both_signs = v.get<bool>(); },
            [](Settings const& s) { return json(s.protocol.both_signs); }},
        INT("protocol", "max_steps_per_step",
            "FIRE step cap of each step's minimisation; a step reaching it is recorded not_converged (>= 1)",
            protocol.max_steps_per_step),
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

std::size_t edit_distance(std::string const& a, std::string const& b)
{
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i)
    {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

// Nearest known name to `word` among `candidates` (empty if nothing is close).
std::string nearest(std::string const& word, std::vector<std::string> const& candidates)
{
    std::string best;
    std::size_t bd = std::numeric_limits<std::size_t>::max();
    for (auto const& c : candidates)
    {
        std::size_t const d = edit_distance(word, c);
        if (d < bd)
        {
            bd = d;
            best = c;
        }
    }
    std::size_t const limit = std::max<std::size_t>(2, word.size() / 3);
    return bd <= limit ? best : std::string();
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

void check_type(Key const& k, json const& v)
{
    bool ok = false;
    switch (k.type)
    {
    case Type::integer:
        if (v.is_number_integer())
            ok = !(k.name == std::string("seed") && v.is_number_integer() && !v.is_number_unsigned() &&
                   v.get<long long>() < 0);
        else if (v.is_number_float())
        {
            double const d = v.get<double>();
            ok = std::isfinite(d) && d == std::floor(d) && std::abs(d) < 9.0e15;
        }
        if (!ok)
            fail(k.path(), v, std::string("must be an integer") + (k.name == std::string("seed") ? " >= 0" : ""));
        break;
    case Type::real:
        if (!v.is_number() || !std::isfinite(v.get<double>()))
            fail(k.path(), v, "must be a finite number");
        break;
    case Type::string:
        if (!v.is_string())
            fail(k.path(), v, "must be a string");
        break;
    case Type::boolean:
        if (!v.is_boolean())
            fail(k.path(), v, "must be true or false");
        break;
    }
}

json integral(json const& v)
{
    if (v.is_number_float())
        return json(static_cast<long long>(v.get<double>()));
    return v;
}

} // namespace

void validate_settings(Settings const& s)
{
    auto const& sc = s.scene;
    auto const& p = s.params;
    auto const pi = scpack::geometry::pi;
    // The scene and the minimiser's knobs are checked by the library, the one statement of each
    // range (init/random_packing.hpp, minimize/minimizer_params.hpp, the policies' Params); its
    // messages name these config keys. The policy that does not run is checked without its
    // bounds against run.dt: a run.dt fit for one policy must not be refused for the other's
    // defaults. What follows is sc_jam's own: the box rule, files, backend, protocols.
    try
    {
        scpack::init::validate(sc);
        if (s.policy == FirePolicy::fire)
        {
            p.validate();
            s.params_fire2.policy.validate_knobs();
        }
        else
        {
            s.params_fire2.validate();
            p.policy.validate_knobs();
        }
    }
    catch (scpack::Error const& e)
    {
        throw ConfigError(e.what());
    }
    if (!(s.min_box_over_length >= 0)) fail("scene.min_box_over_length", s.min_box_over_length, "must be >= 0");
    if (s.output_path.empty()) fail("output.path", s.output_path, "must not be empty");
    if (s.checkpoint_every_steps < 0) fail("checkpoint.every_steps", s.checkpoint_every_steps, "must be >= 0");
    if (s.checkpoint_every_steps % p.check_interval != 0)
        fail("checkpoint.every_steps", s.checkpoint_every_steps,
             "must be a multiple of run.check_interval = " + std::to_string(p.check_interval));
    if (!(s.checkpoint_every_seconds >= 0))
        fail("checkpoint.every_seconds", s.checkpoint_every_seconds, "must be >= 0");
    if (!find_backend(s.backend)) fail("execution.backend", s.backend, "unknown backend; available: " + backend_names());
    if (s.threads < 0) fail("execution.threads", s.threads, "must be >= 0");
    auto const& pr = s.protocol;
    if (pr.steps < 1) fail("protocol.steps", pr.steps, "must be >= 1");
    if (!(pr.dgamma > 0 && pr.dgamma <= 0.01)) fail("protocol.dgamma", pr.dgamma, "must be in (0, 0.01]");
    // sqrt(epsilon): below it the minimiser cannot resolve a residual (it refuses it too)
    if (!(pr.residual_tol >= 1.5e-8 && pr.residual_tol <= 1e-2))
        fail("protocol.residual_tol", pr.residual_tol, "must be in [1.5e-8, 1e-2]");
    if (pr.max_steps_per_step < 1) fail("protocol.max_steps_per_step", pr.max_steps_per_step, "must be >= 1");

    // box: the same edge as init::random_packing
    int const n_large = int(std::lround(sc.large_fraction * sc.n));
    double solid = 0;
    for (int i = 0; i < sc.n; ++i)
    {
        double const d = i < sc.n - n_large ? sc.d_small : sc.d_large;
        solid += scpack::geometry::sc_volume(d, sc.alpha * d);
    }
    double const edge = std::cbrt(solid / sc.phi);
    double d_max = 0;
    if (n_large < sc.n) d_max = std::max(d_max, sc.d_small);
    if (n_large > 0) d_max = std::max(d_max, sc.d_large);
    double const l_max = sc.alpha * d_max;
    double const skin = p.skin > 0 ? double(p.skin) : scpack::minimize::kSmallSkin; // automatic: at least 0.3
    double const reach = l_max + d_max + skin;
    if (!(0.5 * edge > reach))
    {
        std::ostringstream os;
        os << "box edge " << edge << " is below the minimum-image limit 2 (l_max + d_max + skin) = " << 2 * reach
           << ": use more rods or a lower phi";
        fail("scene.n", sc.n, os.str());
    }
    if (edge < s.min_box_over_length * l_max)
    {
        std::ostringstream os;
        os << "box edge " << edge << " is below scene.min_box_over_length = " << s.min_box_over_length
           << " times l_max = " << l_max << ": use more rods, or relax scene.min_box_over_length explicitly";
        fail("scene.n", sc.n, os.str());
    }
}

namespace
{

json resolved_json(Settings const& s)
{
    json j = json::object();
    for (auto const& k : keys())
        j[k.section][k.name] = k.get(s);
    return j;
}

Settings default_settings()
{
    Settings s;
    for (auto const& k : keys())
        k.set(s, k.def);
    return s;
}

} // namespace

ParsedConfig parse_config(std::string const& text, std::string const& origin)
{
    json in;
    try
    {
        in = json::parse(text);
    }
    catch (json::exception const& e) // a parse error, or a number beyond a double (out_of_range)
    {
        std::string what = e.what();
        auto const p = what.find("] ");
        throw ConfigError(origin + ": not valid JSON: " + (p == std::string::npos ? what : what.substr(p + 2)));
    }
    if (!in.is_object())
        throw ConfigError(origin + ": the config must be a JSON object, got " + show(in));
    Settings s = default_settings();
    auto const secs = sections();
    std::vector<std::string> all_paths;
    for (auto const& k : keys())
        all_paths.push_back(k.path());
    for (auto it = in.begin(); it != in.end(); ++it)
    {
        std::string const sec = it.key();
        if (sec == "_doc")
            continue;
        if (std::find(secs.begin(), secs.end(), sec) == secs.end())
        {
            std::string hint = nearest(sec, secs);
            if (hint.empty())
            {
                // a key put at the top level by mistake?
                for (auto const& k : keys())
                    if (sec == k.name)
                        hint = k.path();
            }
            throw ConfigError("unknown section \"" + sec + "\"" +
                              (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
        }
        if (!it.value().is_object())
            fail(sec, it.value(), "a section must be a JSON object");
        for (auto kt = it.value().begin(); kt != it.value().end(); ++kt)
        {
            std::string const name = kt.key();
            if (name == "_doc" || (name.size() > 5 && name.compare(name.size() - 5, 5, "__doc") == 0))
                continue;
            Key const* key = nullptr;
            std::vector<std::string> here;
            for (auto const& k : keys())
                if (sec == k.section)
                {
                    here.push_back(k.name);
                    if (name == k.name)
                        key = &k;
                }
            if (!key)
            {
                std::string hint = nearest(name, here);
                if (!hint.empty())
                    hint = sec + "." + hint;
                else
                {
                    std::vector<std::string> names;
                    for (auto const& k : keys())
                        names.push_back(k.name);
                    std::string const other = nearest(name, names);
                    for (auto const& k : keys())
                        if (!other.empty() && other == k.name)
                            hint = k.path();
                }
                throw ConfigError("unknown key \"" + sec + "." + name + "\"" +
                                  (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
            }
            check_type(*key, kt.value());
            key->set(s, key->type == Type::integer ? integral(kt.value()) : kt.value());
        }
    }
    validate_settings(s);
    ParsedConfig pc;
    pc.settings = s;
    pc.given = in.dump(2);
    pc.resolved = resolved_json(s).dump(2);
    return pc;
}

namespace
{

// A file sc_jam will write: not a directory, in a directory that exists and that this process
// may create files in (access() also says EROFS for a read-only filesystem).
void check_writable(std::string const& field, std::string const& path)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::is_directory(path, ec))
        fail(field, path, "is a directory");
    fs::path dir = fs::path(path).parent_path();
    if (dir.empty())
        dir = ".";
    if (!fs::exists(dir, ec))
        fail(field, path, "its directory does not exist");
    if (!fs::is_directory(dir, ec))
        fail(field, path, "its directory is not a directory");
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        fail(field, path, "its directory is not writable (" + std::string(std::strerror(errno)) + ")");
}

bool same_file(std::string const& a, std::string const& b)
{
    std::error_code ec;
    return a == b || std::filesystem::equivalent(a, b, ec);
}

} // namespace

void validate_paths(Settings const& s, std::string const& checkpoint_path, std::vector<std::string> const& inputs)
{
    check_writable("output.path", s.output_path);
    for (auto const& in : inputs)
        if (same_file(in, s.output_path))
            fail("output.path", s.output_path, "is an input (" + in + "): inputs are never overwritten");
    if (checkpoint_path.empty())
        return;
    check_writable("checkpoint.path", checkpoint_path);
    // (the checkpoint of --resume is an input and the checkpoint path at once: meant so)
    if (same_file(checkpoint_path, s.output_path))
        fail("checkpoint.path", checkpoint_path, "is the output file");
}

std::string resolved_config(Settings const& s) { return resolved_json(s).dump(2); }

std::string default_config(bool with_doc)
{
    json j = resolved_json(default_settings());
    if (with_doc)
    {
        j["_doc"] = "sc_jam config. Every key is optional (missing keys take these defaults); unknown keys are "
                    "errors. \"_doc\" objects and \"*__doc\" keys are ignored.";
        for (auto const& k : keys())
            j[k.section]["_doc"][k.name] = k.doc;
    }
    return j.dump(2);
}

std::string config_reference_markdown()
{
    std::ostringstream os;
    os << "| key | type | default | meaning |\n|---|---|---|---|\n";
    for (auto const& k : keys())
        os << "| `" << k.path() << "` | " << type_name(k.type) << " | `" << k.def.dump() << "` | " << k.doc << " |\n";
    return os.str();
}

std::string config_reference_text()
{
    std::ostringstream os;
    os << "Config keys (JSON object of sections; every key optional):\n";
    for (auto const& k : keys())
        os << "  " << k.path() << " (" << type_name(k.type) << ", default " << k.def.dump() << ")\n      " << k.doc
           << "\n";
    return os.str();
}

} // namespace scjam

namespace scjam
{

std::vector<scpack::box::Deformation> parse_protocol_list(std::string const& text, std::string const& field)
{
    return parse_protocols(text, field);
}

ParsedConfig parse_config_over_stored(std::string const& stored_resolved, std::string const& overrides,
                                      std::string const& origin)
{
    json merged;
    try
    {
        merged = json::parse(stored_resolved);
    }
    catch (json::exception const& e)
    {
        throw ConfigError(origin + ": the stored config is not valid JSON (" + std::string(e.what()) + ")");
    }
    if (!overrides.empty())
    {
        json o;
        try
        {
            o = json::parse(overrides);
        }
        catch (json::exception const& e)
        {
            throw ConfigError("the config given with --from is not valid JSON (" + std::string(e.what()) + ")");
        }
        if (!o.is_object())
            throw ConfigError("the config given with --from must be a JSON object");
        for (auto const& [section, value] : o.items())
            if (section != "protocol" && section != "output" && section != "execution")
                throw ConfigError(section + ": with --from only the protocol, output and execution sections may be "
                                            "given (the packing's model and run come from the file)");
        merged.merge_patch(o);
    }
    return parse_config(merged.dump(), origin);
}

} // namespace scjam
