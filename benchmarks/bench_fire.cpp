// FIRE benchmark driver, compiled once per backend (omp, thrust-omp, cuda).
//
//   bench_fire steps    N alpha phi warmup timed [threads] [group] [key=value ...]
//       steps/s and pair evaluations/s after `warmup` FIRE steps from a random start
//   bench_fire converge N alpha phi max_steps [threads] [group] [key=value ...]
//       time from random start to the stopping criteria, and the packing's observables
// Options (method variants for the speed-accuracy study): policy=fire|fire2,
// precision=double|float, rule=exact|linear|smooth|miss|two_point, theta= (two_point: its angle),
// dt=, dtmax=, etol=, rtol=, ekin=, skin=, seed=, check=; lanes= (CUDA: threads per rod in the
// neighbour build, 0 = auto, 1 = one thread per rod), fuse=0|1 (CUDA: reduction and FIRE decision in one kernel),
// tfe=0|1 (CUDA: for_each through Thrust's for_each_n instead of one thread per index),
// seg=0|1 (omp: the host list build from sub-segment cells, default 1; 0: the device passes),
// cull=0|1 (skip stencil cells that cannot hold a neighbour), tip=0|1 (reject a neighbour
// candidate by its centre's distance from the backbone before the exact distance), sort=0|1
// (rods in cell order on the device; default automatic, from 1024 rods); converge only:
// then=RULE:ANGLE,... minimises again from the final packing under each rule in turn (e.g.
// then=two_point:0.03,exact: the exact geometry's minimum next to the first rule's packing;
// steps and seconds are the sums, status converged only if every stage converged; each stage's
// status, steps, z, f, p, <delta^2> and residuals in "stages").
// Prints one JSON object per run (collected by benchmarks/run_all.py and study.py).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "scpack/scpack.hpp"

#include "bench_backend.hpp"

// GB in use on the device (0 on the CPU builds, where the column only reads 0)
static double device_used_gb()
{
    long long const b = bench::device_used_bytes();
    return b < 0 ? 0.0 : double(b) / 1e9;
}

using namespace scpack;

namespace
{
struct Options
{
    std::map<std::string, std::string> kv;
    double num(std::string const& k, double def) const
    {
        auto it = kv.find(k);
        return it == kv.end() ? def : std::atof(it->second.c_str());
    }
    std::string str(std::string const& k, std::string const& def) const
    {
        auto it = kv.find(k);
        return it == kv.end() ? def : it->second;
    }
};

// rule=/theta= (or a then= stage's RULE:ANGLE) into the contact parameters; two_point's
// parameter is its own (contact.two_point_angle), and theta= sets it for that rule
template <class Params> void set_rule(Params& prm, std::string const& rule, double theta)
{
    using geometry::NearParallelRule;
    prm.contact.near_parallel.rule = rule == "exact"       ? NearParallelRule::exact
                                     : rule == "smooth"    ? NearParallelRule::smooth_theta
                                     : rule == "miss"      ? NearParallelRule::lateral_miss
                                     : rule == "two_point" ? NearParallelRule::two_point
                                                           : NearParallelRule::linear_theta;
    prm.contact.near_parallel.theta_thres = decltype(prm.contact.near_parallel.theta_thres)(theta);
    prm.contact.near_parallel.two_point_angle = prm.contact.near_parallel.theta_thres;
}

template <class Real, class Policy>
int run(std::string const& mode, init::RandomPackingSpec const& spec, long long warmup, long long timed,
        long long max_steps, int threads, int group, Options const& o)
{
    double const mem0 = device_used_gb();
    auto const make_backend = [&] {
        Backend b(threads);
#if defined(SCPACK_BENCH_THRUST)
        b.set_group_size(group);
        b.set_tile_lanes(int(o.num("lanes", 0)));
        b.set_fuse_reductions(o.num("fuse", 1) != 0);
        b.set_thrust_for_each(o.num("tfe", 0) != 0);
#endif
        return b;
    };
    Backend be = make_backend();
    auto const packing = init::random_packing<Real>(spec);
    minimize::MinimizeParams<Real, Policy> prm;
    if (max_steps > 0)
        prm.max_steps = max_steps;
    std::string const rule = o.str("rule", "linear");
    using geometry::NearParallelRule;
    set_rule(prm, rule, o.num("theta", double(prm.contact.near_parallel.theta_thres)));
    prm.dt = Real(o.num("dt", double(prm.dt)));
    prm.policy.dt_max = Real(o.num("dtmax", double(prm.policy.dt_max)));
    prm.energy_rel_tol = Real(o.num("etol", double(prm.energy_rel_tol)));
    prm.residual_tol = Real(o.num("rtol", double(prm.residual_tol)));
    prm.ekin_tol = Real(o.num("ekin", double(prm.ekin_tol)));
    prm.skin = Real(o.num("skin", double(prm.skin)));
    prm.check_interval = int(o.num("check", prm.check_interval));
    // the library leaves warnings to its caller (MinimizeParams::precision_warning)
    if (std::string const w = prm.precision_warning(); !w.empty())
        std::fprintf(stderr, "bench_fire: warning: %s\n", w.c_str());
    using clock = std::chrono::steady_clock;
    auto const t_setup = clock::now();
    minimize::Minimizer<Backend, Real, Policy> m(be, packing, prm);
    m.set_cell_culling(o.num("cull", 1) != 0);
    m.set_segment_cells(o.num("seg", 1) != 0);
    m.set_tip_prefilter(o.num("tip", 1) != 0);
    if (o.kv.count("sort")) // default: automatic (cell order from Minimizer::kSortMinRods rods)
        m.set_rod_order(o.num("sort", 0) != 0 ? decltype(m)::RodOrder::cell_sorted : decltype(m)::RodOrder::as_given);
    char const* prec = sizeof(Real) == 4 ? "float" : "double";
    if (mode == "steps")
    {
        m.run_steps(warmup);
        be.synchronize();
        long long const entries = m.neighbor_entries();
        long long const rebuilds0 = m.rebuilds();
        auto const t0 = clock::now();
        m.run_steps(timed);
        auto const fs1 = m.fire_state(); // reads device state: synchronises
        double const secs = std::chrono::duration<double>(clock::now() - t0).count();
        long long const entries1 = m.neighbor_entries();
        double const mem = device_used_gb() - mem0;
        auto const c = m.contacts();
        std::printf("{\"mode\":\"steps\",\"backend\":\"%s\",\"device\":\"%s\",\"threads\":%d,\"group\":%d,"
                    "\"precision\":\"%s\",\"n\":%d,\"alpha\":%g,\"phi\":%g,\"box\":%g,\"grid\":%d,\"steps\":%lld,"
                    "\"lanes\":%d,\"fuse\":%d,\"tfe\":%d,\"cull\":%d,\"tip\":%d,\"seg\":%d,\"sorted\":%d,\"skin\":%g,\"seconds\":%.6g,\"steps_per_s\":%.6g,\"us_per_step\":%.4g,\"pair_evals_per_s\":%.6g,"
                    "\"list_entries\":%lld,\"contacts\":%zu,\"rebuilds\":%lld,\"rebuilds_timed\":%lld,"
                    "\"e_per_n\":%.6e,\"max_force\":%.3e,\"device_gb\":%.3f}\n",
                    Backend::name().c_str(), be.device().c_str(), be.threads(), group, prec, spec.n, spec.alpha,
                    spec.phi, double(m.box().edge), m.grid().n[0], timed, int(o.num("lanes", 0)), int(o.num("fuse", 1)),
                    int(o.num("tfe", 0)), int(o.num("cull", 1)), int(o.num("tip", 1)), int(o.num("seg", 1)),
                    int(m.cell_sorted_layout()), double(m.params().skin), secs, double(timed) / secs,
                    secs / double(timed) * 1e6, 0.5 * double(entries + entries1) * double(timed) / secs, entries,
                    c.size(), m.rebuilds(), m.rebuilds() - rebuilds0, double(fs1.energy) / spec.n, std::sqrt(double(fs1.max_force2)), mem);
    }
    else
    {
        auto r = m.minimize();
        // then=: the later stages, each from the packing the one before ended with
        using M = minimize::Minimizer<Backend, Real, Policy>;
        std::unique_ptr<M> later;
        M* cur = &m;
        auto status = r.status;
        std::string stages;
        for (std::string rest = o.str("then", ""); !rest.empty();)
        {
            std::string const stage = rest.substr(0, rest.find(','));
            rest = rest.find(',') == std::string::npos ? "" : rest.substr(rest.find(',') + 1);
            auto prm_s = prm;
            std::size_t const colon = stage.find(':');
            set_rule(prm_s, stage.substr(0, colon),
                     colon == std::string::npos ? 0.0 : std::atof(stage.substr(colon + 1).c_str()));
            // a backend of its own: copies of a CUDA backend share its cache of step graphs, keyed by
            // the Verlet list's generation, which a new Minimizer's list starts again from 0, so on
            // a copy of `be` this stage would replay graphs captured on the last one's arrays
            later = std::make_unique<M>(make_backend(), cur->packing(), prm_s); // read before the reset
            cur = later.get();
            cur->set_cell_culling(o.num("cull", 1) != 0);
            cur->set_segment_cells(o.num("seg", 1) != 0);
            cur->set_tip_prefilter(o.num("tip", 1) != 0);
            auto const rs = cur->minimize();
            auto const os = observables::compute_observables(cur->packing(), cur->contacts(), 1.0);
            char obs[256];
            std::snprintf(obs, sizeof obs,
                          ",\"z\":%.6f,\"f\":%.6f,\"p\":%.10e,\"mean_sq_overlap\":%.10e,\"residual_force\":%.3e,"
                          "\"residual_torque\":%.3e}",
                          os.z, os.f, os.p, os.mean_sq_overlap, rs.residual_force, rs.residual_torque);
            stages += std::string(stages.empty() ? "" : ",") + "{\"stage\":\"" + stage + "\",\"status\":\"" +
                      minimize::to_string(rs.status) + "\",\"steps\":" + std::to_string(rs.steps) + obs;
            if (status == minimize::Status::converged)
                status = rs.status; // the first stage that did not converge names the outcome
            long long const steps = r.steps + rs.steps, rebuilds = r.rebuilds + rs.rebuilds, resets = r.resets + rs.resets;
            double const secs = r.wall_seconds + rs.wall_seconds;
            r = rs;
            r.steps = steps, r.rebuilds = rebuilds, r.resets = resets, r.wall_seconds = secs;
            r.steps_per_second = double(steps) / secs;
        }
        r.status = status;
        double const total = std::chrono::duration<double>(clock::now() - t_setup).count();
        auto const c = cur->contacts();
        auto const fin = cur->packing();
        auto const o_model = observables::compute_observables(fin, c, 1.0);
        NearParallelRule const exact = NearParallelRule::exact;
        auto const ce = cur->contacts(&exact);
        auto const o_exact = observables::compute_observables(fin, ce, 1.0);
        auto const xg = observables::exact_geometry_diagnostics(fin, ce, o_model, o_exact);
        std::printf("{\"mode\":\"converge\",\"backend\":\"%s\",\"device\":\"%s\",\"threads\":%d,\"precision\":\"%s\","
                    "\"policy\":\"%s\",\"rule\":\"%s\",\"theta\":%g,\"dt\":%g,\"dtmax\":%g,\"etol\":%g,\"rtol\":%g,"
                    "\"skin\":%g,\"n\":%d,\"alpha\":%g,\"phi\":%g,\"seed\":%llu,\"status\":\"%s\",\"steps\":%lld,"
                    "\"seconds\":%.6g,\"total_seconds\":%.6g,\"steps_per_s\":%.6g,\"e_per_n\":%.10e,"
                    "\"e_per_n_exact\":%.10e,\"residual_force\":%.3e,\"residual_torque\":%.3e,\"z\":%.6f,\"z_e\":%.6f,"
                    "\"f\":%.6f,\"dz\":%.6f,\"p\":%.10e,\"p_s\":%.10e,\"rattlers\":%lld,\"rebuilds\":%lld,"
                    "\"resets\":%lld,",
                    Backend::name().c_str(), be.device().c_str(), be.threads(), prec, Policy::name, rule.c_str(),
                    double(prm.contact.near_parallel.theta_thres), double(prm.dt), double(prm.policy.dt_max),
                    double(prm.energy_rel_tol), double(prm.residual_tol), double(cur->params().skin), spec.n, spec.alpha,
                    spec.phi, (unsigned long long)spec.seed, minimize::to_string(r.status), r.steps,
                    r.wall_seconds, total, r.steps_per_second, o_model.energy_per_particle,
                    o_exact.energy_per_particle, r.residual_force, r.residual_torque, o_model.z, o_model.z_e,
                    o_model.f, o_model.dz, o_model.p, o_model.p_s, o_model.rattlers, r.rebuilds, r.resets);
        // the packing seen in the exact geometry (observables/exact_geometry.hpp)
        std::printf("\"energy_rel_error\":%.6e,\"exact_residual_force\":%.4e,\"exact_residual_torque\":%.4e,"
                    "\"z_exact\":%.6f,\"f_exact\":%.6f,\"p_exact\":%.10e,\"mean_sq_overlap\":%.10e,"
                    "\"mean_sq_overlap_exact\":%.10e,\"stages\":[%s]}\n",
                    xg.energy_rel_error, xg.residual_force, xg.residual_torque, o_exact.z, o_exact.f, o_exact.p,
                    o_model.mean_sq_overlap, o_exact.mean_sq_overlap, stages.c_str());
    }
    return 0;
}
} // namespace

int main(int argc, char** argv)
{
    if (argc < 6)
    {
        std::fprintf(stderr, "usage: bench_fire steps|converge N alpha phi (warmup timed | max_steps) [threads] "
                             "[group] [key=value ...]\n");
        return 2;
    }
    std::string const mode = argv[1];
    init::RandomPackingSpec spec;
    spec.n = std::atoi(argv[2]);
    spec.alpha = std::atof(argv[3]);
    spec.phi = std::atof(argv[4]);
    int ai = 5;
    long long warmup = 0, timed = 0, max_steps = 0;
    if (mode == "steps")
    {
        warmup = std::atoll(argv[ai++]);
        timed = std::atoll(argv[ai++]);
    }
    else
        max_steps = std::atoll(argv[ai++]);
    Options o;
    int positional[2] = {0, 8};
    int np = 0;
    for (; ai < argc; ++ai)
    {
        std::string a = argv[ai];
        auto eq = a.find('=');
        if (eq == std::string::npos)
        {
            if (np < 2)
                positional[np++] = std::atoi(a.c_str());
        }
        else
            o.kv[a.substr(0, eq)] = a.substr(eq + 1);
    }
    spec.seed = std::uint64_t(o.num("seed", 1));
    int const threads = positional[0], group = positional[1];
    bool const fl = o.str("precision", "double") == "float";
    bool const f2 = o.str("policy", "fire") == "fire2";
    try
    {
        if (fl && f2)
            return run<float, minimize::Fire2<float>>(mode, spec, warmup, timed, max_steps, threads, group, o);
        if (fl)
            return run<float, minimize::Fire<float>>(mode, spec, warmup, timed, max_steps, threads, group, o);
        if (f2)
            return run<double, minimize::Fire2<double>>(mode, spec, warmup, timed, max_steps, threads, group, o);
        return run<double, minimize::Fire<double>>(mode, spec, warmup, timed, max_steps, threads, group, o);
    }
    catch (std::exception const& e)
    {
        std::fprintf(stderr, "bench_fire: %s\n", e.what());
        return 1;
    }
}
