#!/usr/bin/env python3
"""Accuracy against real spherocylinders (issue 16): every near-parallel rule and parameter,
several seeds per scene, the error measured against the exact geometry rather than against a
tighter run of the same rule.

    python3 benchmarks/accuracy.py run   --bench build-gpu/benchmarks/bench_fire_cuda --out acc.jsonl
                                         [--jobs K] [--alphas 4,10,20,40] [--seeds 1,2,3] [--budget S]
                                         [--max-steps N] [--timeout S] [--threads T] [--skip done.jsonl]
                                         [--scene ALPHA:N:PHI ...] [--variants "linear 0.1,exact"] [--dry-run]
    python3 benchmarks/accuracy.py table --in acc.jsonl --md acc.md [--png acc.png] [--sigma 2]
                                         [--ref auto|exact|direct|annealed] [--extrapolate linear|smallest]
                                         [--ref-residual R]

`run`: bench_fire converge once per (scene, variant, seed), one JSON line each: bench_fire's
line (FIRE `steps`, the minimisation's `seconds`, the model's observables and the packing's
exact-geometry diagnostics, observables/exact_geometry.hpp) plus `wall` (seconds of the whole
process, measured here), `jobs` (K) and `running` (processes running when this one started).
K processes run at once (--jobs): at N 1024-6144 a GPU step is launch-latency bound, and
processes sharing the card slow each other, so wall seconds depend on K; FIRE steps do not
(the trajectory is the same), so the cost axis of the table and the chart is steps, with
wall seconds beside them. Order: variants from cheap to expensive (ORDER), and within a
variant seed by seed over every scene, so a --budget cut (no run starts after S seconds, and
a running one is stopped at S + 10) leaves complete ensembles of the cheap variants at every
alpha; --max-steps caps each run (`not_converged`), --timeout stops a stalled one, and
--ref-max-steps gives the reference's runs (two_point below 0.1 rad; each stage of an annealed
variant) a cap of their own: they need several times the blend's steps.

`table` (benchmarks/accuracy_table.py): per scene and variant, the ensemble means of z, f, p and
<delta^2> with their standard errors over seeds, steps and wall seconds, the per-packing
exact-geometry numbers (|E_model - E_exact| / E_exact, the exact residuals), and the distance of
the means from the reference with its standard error. Reference (--ref auto: the first of these
that converged on every seed): `exact`; two_point's direct runs at its two smallest angles,
extrapolated linearly in the angle to 0 (--extrapolate smallest: the smallest as it is); the
annealed two_point (ANNEALED_REF: two_point 0.1's packing minimised again at 0.03, then 0.01),
its last two stages extrapolated to 0 (--ref-residual R: a reference run that reached its cap
with both residuals below R counts as converged). Every candidate's means are listed. Distances are paired
by seed (every variant starts from the same random packing of a seed), so their error is the
seed-to-seed standard error of the per-seed differences. The annealed variants also give, paired
with the direct run of their first rule, the in-basin shift: how far a rule's own packings move
when relaxed towards the exact geometry. Then the issue's target per variant and scene (steps
within 1.5x those of linear 0.1, energy error < 0.1 %, z and p within --sigma standard errors of
the reference) and, per scene, the fastest variant meeting it. `--png` (matplotlib) draws steps
to converge against |p - p_ref| / p_ref, |z - z_ref| and the energy error, seed-to-seed error
bars on both axes, one column per scene.
"""
import argparse
import json
import signal
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

# (alpha, N, phi): the study scenes (benchmarks/study.py) plus the default scene's alpha 4
SCENES = [(4, 1024, 0.65), (10, 3072, 0.45), (20, 3072, 0.25), (40, 6144, 0.13)]
VARIANTS = {
    "linear 0.1": {"rule": "linear", "theta": "0.1"},  # the paper's blend, the default
    "linear 0.05": {"rule": "linear", "theta": "0.05"},
    "linear 0.02": {"rule": "linear", "theta": "0.02"},
    "linear 0.2": {"rule": "linear", "theta": "0.2"},
    "linear 0.3": {"rule": "linear", "theta": "0.3"},
    "smooth 0.1": {"rule": "smooth", "theta": "0.1"},
    "miss 0.1": {"rule": "miss", "theta": "0.1"},
    "miss 0.03": {"rule": "miss", "theta": "0.03"},
    "two_point 0.1": {"rule": "two_point", "theta": "0.1"},
    "two_point 0.03": {"rule": "two_point", "theta": "0.03"},
    "two_point 0.01": {"rule": "two_point", "theta": "0.01"},
    "two_point 0.003": {"rule": "two_point", "theta": "0.003"},
    "exact": {"rule": "exact"},
    # annealed: the first rule's packing minimised again under two_point at 0.03, then 0.01 (bench_fire
    # then=): the same basin, so the shift from the first rule's packing of the same seed is that
    # rule's bias on its own packings, free of packing-to-packing noise; and the stages' values,
    # extrapolated to 0, are the reference where the direct runs at small angles hit the cap
    "two_point 0.1>0.03>0.01": {"rule": "two_point", "theta": "0.1", "then": "two_point:0.03,two_point:0.01"},
    "linear 0.1>two_point 0.03>0.01": {"rule": "linear", "theta": "0.1", "then": "two_point:0.03,two_point:0.01"},
}
ANNEALED_REF = "two_point 0.1>0.03>0.01"
# run order, cheap to expensive (RESULTS.md "Speed against accuracy", RESULTS_physics.md "Near-parallel rules": the blends at 0.1 converge in about the default's
# steps, two_point takes more as its angle falls, exact mostly runs to the cap), except that
# two_point's two largest angles and the annealed variants, what the reference needs, come
# before the blends that ran to the cap or took 3x the steps in the study (miss 0.1 in 3 of 7
# scenes, linear 0.3, linear 0.02 in 2)
ORDER = ["linear 0.1", "smooth 0.1", "linear 0.05", "linear 0.2", "two_point 0.1", "two_point 0.03", ANNEALED_REF,
         "linear 0.1>two_point 0.03>0.01", "miss 0.1", "linear 0.3", "linear 0.02", "miss 0.03", "two_point 0.01",
         "exact", "two_point 0.003"]
assert set(ORDER) == set(VARIANTS), "every variant has its place in the run order"
BASELINE = "linear 0.1"  # the target's cost yardstick: the paper's blend at theta_thres = 0.1
QUANTITIES = ["z", "f", "p", "mean_sq_overlap"]


def parse_scene(text):
    try:
        alpha, n, phi = text.split(":")
        return float(alpha), int(n), float(phi)
    except ValueError:
        sys.exit(f"accuracy.py: --scene {text!r}: expected ALPHA:N:PHI, e.g. 4:1024:0.65")


def scene_name(alpha, n, phi):
    return f"alpha={alpha:g} N={n} phi={phi:g}"


def is_reference_variant(name):
    """two_point below its default angle, direct or annealed: what the reference comes from (slow to converge)."""
    v = VARIANTS[name]
    return "then" in v or (v["rule"] == "two_point" and float(v["theta"]) < 0.1)


def jobs_in_order(a):
    """(variant, scene, seed) in the run order: variant by variant (ORDER), seed by seed, scene by scene."""
    seeds = [int(x) for x in a.seeds.split(",")]
    scenes = [parse_scene(s) for s in a.scene] or SCENES
    if a.alphas:
        keep = {float(x) for x in a.alphas.split(",")}
        scenes = [s for s in scenes if s[0] in keep]
    for name in a.variants:
        if name not in VARIANTS:
            sys.exit(f"accuracy.py: --variants: unknown variant {name!r} (known: {', '.join(VARIANTS)})")
    names = [v for v in ORDER if not a.variants or v in a.variants]
    return [(name, sc, seed) for name in names for seed in seeds for sc in scenes]


def run(a):
    t0 = time.time()
    done = set()
    for path in a.skip:  # runs that finished (any status); timeouts and crashes run again
        for line in open(path):
            if line.strip():
                r = json.loads(line)
                if "status" in r:
                    done.add((r["variant"], r["scene"], r["seed"]))
    todo = [j for j in jobs_in_order(a) if (j[0], scene_name(*j[1]), j[2]) not in done]
    if a.dry_run:  # the plan: what would run, in which order, with which cap
        for name, (alpha, n, phi), seed in todo:
            cap = a.ref_max_steps if a.ref_max_steps and is_reference_variant(name) else a.max_steps
            print(f"{name:32s} {scene_name(alpha, n, phi):28s} seed {seed}  cap {cap}")
        return
    lock, running = threading.Lock(), [0]
    live, stop = set(), []  # the bench_fire processes running; the signal that stops the run

    def on_signal(sig, _frame):  # SIGTERM/SIGINT (a timeout around us): no bench_fire outlives us
        with lock:
            stop.append(sig)
            for p in live:
                p.kill()

    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)
    out = open(a.out, "a")
    print(f"accuracy.py: {len(todo)} runs, {a.jobs} at once, budget {a.budget or 'none'} s", file=sys.stderr)

    def one(job):
        name, (alpha, n, phi), seed = job
        left = a.budget - (time.time() - t0) if a.budget else float("inf")
        if left <= 0:
            return
        cap = a.ref_max_steps if a.ref_max_steps and is_reference_variant(name) else a.max_steps
        cmd = [a.bench, "converge", str(n), f"{alpha:g}", f"{phi:g}", str(cap)]
        if a.threads:
            cmd.append(str(a.threads))
        cmd += [f"{k}={v}" for k, v in VARIANTS[name].items()] + [f"seed={seed}"]
        with lock:
            running[0] += 1
            now_running = running[0]
        t = time.time()
        with lock:
            if stop:
                return
            p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            live.add(p)
        limit = min(a.timeout, left + 10)
        try:
            stdout, stderr = p.communicate(timeout=limit)
            line = next((l for l in stdout.splitlines() if l.startswith("{")), None)
            r = json.loads(line) if line else {"error": f"exit {p.returncode}: {stderr.strip()[-300:]}"}
        except subprocess.TimeoutExpired:
            p.kill()
            p.communicate()
            # stopped by the budget, not stalled: the table leaves it out (it runs again with --skip)
            r = {"error": f"timeout after {limit:.0f} s" if limit == a.timeout else "stopped: budget spent"}
        with lock:
            live.discard(p)
            if stop:
                return  # killed by the signal: no line (it runs again with --skip)
        r.update(variant=name, scene=scene_name(alpha, n, phi), alpha=alpha, n=n, phi=phi, seed=seed,
                 wall=round(time.time() - t, 3), jobs=a.jobs, running=now_running, cmd=" ".join(cmd))
        with lock:
            running[0] -= 1
            out.write(json.dumps(r) + "\n")
            out.flush()
            print(f"{time.time() - t0:7.1f} s  {name:16s} {r['scene']:28s} seed {seed}: "
                  f"{r.get('status', r.get('error'))}, {r.get('steps', '-')} steps, {r['wall']:.1f} s wall, "
                  f"dE/E {r.get('energy_rel_error', '-')}", file=sys.stderr, flush=True)

    with ThreadPoolExecutor(max_workers=a.jobs) as pool:  # FIFO: the run order is kept
        list(pool.map(one, todo))
    if stop:
        print(f"accuracy.py: stopped by signal {stop[0]}; continue with --skip {a.out}", file=sys.stderr)
        sys.exit(128 + stop[0])
    if a.budget and time.time() - t0 > a.budget:
        print(f"accuracy.py: budget {a.budget:g} s spent; continue with --skip {a.out}", file=sys.stderr)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--bench", required=True)
    r.add_argument("--out", required=True)
    r.add_argument("--jobs", type=int, default=1, help="bench_fire processes at once (they share the GPU)")
    r.add_argument("--alphas", default="")
    r.add_argument("--seeds", default="1,2,3")
    r.add_argument("--max-steps", type=int, default=400000, help="FIRE step cap of each run")
    r.add_argument("--ref-max-steps", type=int, default=0,
                   help="FIRE step cap of the reference's runs: two_point below 0.1 rad, each stage of "
                        "an annealed variant (0: --max-steps)")
    r.add_argument("--timeout", type=float, default=120, help="seconds; a run still going is stopped")
    r.add_argument("--threads", type=int, default=0, help="OpenMP threads of each bench_fire_omp (0: its default)")
    r.add_argument("--budget", type=float, default=0, help="no run starts after this many seconds")
    r.add_argument("--skip", action="append", default=[], help="jsonl of finished runs (repeatable)")
    r.add_argument("--dry-run", action="store_true", help="print the runs in their order, run nothing")
    r.add_argument("--scene", action="append", default=[], help="ALPHA:N:PHI, repeatable; replaces the study scenes")
    r.add_argument("--variants", type=lambda s: [v.strip() for v in s.split(",") if v.strip()], default=[])
    t = sub.add_parser("table")
    t.add_argument("--in", dest="inp", required=True)
    t.add_argument("--md", required=True)
    t.add_argument("--png", default="")
    t.add_argument("--ref", choices=["auto", "exact", "direct", "annealed"], default="auto",
                   help="the reference: auto (the first of exact, direct, annealed that converged on every seed)")
    t.add_argument("--extrapolate", choices=["linear", "smallest"], default="linear",
                   help="two_point to angle 0: linear through the two smallest angles, or the smallest as it is")
    t.add_argument("--ref-residual", type=float, default=0.0,
                   help="the reference's runs that reached the cap count if both residuals are below this "
                        "(0: converged runs only)")
    t.add_argument("--sigma", type=float, default=2.0, help="z and p within this many standard errors")
    a = ap.parse_args()
    if a.cmd == "run" and a.jobs < 1:
        sys.exit(f"accuracy.py: --jobs {a.jobs}: must be >= 1")
    if a.cmd == "run":
        run(a)
    else:
        from accuracy_table import table  # the analysis, in its own file
        table(a)


if __name__ == "__main__":
    main()
