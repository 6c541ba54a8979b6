#!/usr/bin/env python3
"""Accuracy against real spherocylinders (issue 16 item 2, ensemble part): every near-parallel
rule and parameter, several seeds per scene, the error measured against the exact geometry
rather than against a tighter run of the same rule.

    python3 benchmarks/accuracy.py run   --bench build-gpu/benchmarks/bench_fire_cuda --out acc.jsonl
                                         [--alphas 4,10,20,40] [--seeds 1,2,3,4,5] [--budget S] [--skip done.jsonl]
                                         [--scene ALPHA:N:PHI ...] [--variants "linear 0.1,exact"]
    python3 benchmarks/accuracy.py table --in acc.jsonl --md benchmarks/accuracy_table.md [--png acc.png]

`run`: bench_fire converge once per (scene, variant, seed), one JSON line each; bench_fire
prints the packing's exact-geometry diagnostics beside the model's observables
(observables/exact_geometry.hpp). `table`: per scene and variant, the ensemble means of z, f,
p and <delta^2> with their standard errors over seeds, the per-packing exact-geometry
numbers (|E_model - E_exact| / E_exact, the exact residuals), and the distance of the means
from the reference: two_point extrapolated linearly in its angle to 0 from its two smallest
angles (every seed converged), or the exact rule where it converged on every seed. `--png`
(matplotlib) draws time to converge against that distance (p), with seed-to-seed error bars,
one panel per alpha.
"""
import argparse
import json
import math
import subprocess
import sys
import time

# (alpha, N, phi): the study scenes (benchmarks/study.py) plus the default scene at alpha 4
SCENES = [(4, 1024, 0.65), (10, 3072, 0.45), (20, 3072, 0.25), (40, 6144, 0.13)]
VARIANTS = {
    "linear 0.1": {"rule": "linear", "theta": "0.1"},  # the paper's blend, the default
    "linear 0.05": {"rule": "linear", "theta": "0.05"},
    "linear 0.02": {"rule": "linear", "theta": "0.02"},
    "smooth 0.1": {"rule": "smooth", "theta": "0.1"},
    "miss 0.1": {"rule": "miss", "theta": "0.1"},
    "miss 0.03": {"rule": "miss", "theta": "0.03"},
    "two_point 0.1": {"rule": "two_point", "theta": "0.1"},
    "two_point 0.03": {"rule": "two_point", "theta": "0.03"},
    "two_point 0.01": {"rule": "two_point", "theta": "0.01"},
    "two_point 0.003": {"rule": "two_point", "theta": "0.003"},
    "exact": {"rule": "exact"},
}
# extrapolation of two_point to a vanishing angle: its two smallest angles
TWO_POINT_REF = ["two_point 0.003", "two_point 0.01"]
QUANTITIES = ["z", "f", "p", "mean_sq_overlap"]


def run(a):
    t0 = time.time()
    seeds = [int(x) for x in a.seeds.split(",")]
    # --scene replaces the study scenes (a small ensemble on a CPU); --variants picks some
    scenes = [tuple(float(v) if i != 1 else int(v) for i, v in enumerate(sc.split(":"))) for sc in a.scene] or SCENES
    for name in a.variants:
        if name not in VARIANTS:
            sys.exit(f"accuracy.py: --variants: unknown variant {name!r} (known: {', '.join(VARIANTS)})")
    variants = {k: v for k, v in VARIANTS.items() if not a.variants or k in a.variants}
    alphas = {float(x) for x in a.alphas.split(",")} if a.alphas else None
    done = set()
    for path in a.skip:
        for line in open(path):
            if line.strip():
                r = json.loads(line)
                done.add((r["variant"], r["alpha"], r["seed"]))
    with open(a.out, "a") as out:
        for name, opts in variants.items():  # variant-major: a budget cut loses whole variants
            for alpha, n, phi in scenes:
                if alphas and alpha not in alphas:
                    continue
                for seed in seeds:
                    if (name, alpha, seed) in done:
                        continue
                    if a.budget and time.time() - t0 > a.budget:
                        print("budget spent", file=sys.stderr)
                        return
                    kv = [f"{k}={v}" for k, v in opts.items()] + [f"seed={seed}"]
                    cmd = [a.bench, "converge", str(n), str(alpha), str(phi), str(a.max_steps)] + kv
                    p = subprocess.run(cmd, capture_output=True, text=True)
                    line = p.stdout.strip().splitlines()[-1] if p.stdout.strip() else "{}"
                    r = json.loads(line) if line.startswith("{") else {"error": p.stderr[-300:]}
                    r.update(variant=name, alpha=alpha, seed=seed, scene=f"alpha={alpha} N={n} phi={phi}")
                    out.write(json.dumps(r) + "\n")
                    out.flush()
                    print(name, alpha, seed, r.get("status"), r.get("steps"), r.get("energy_rel_error"),
                          file=sys.stderr)


def mean_err(v):
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, float("nan")
    s2 = sum((x - m) ** 2 for x in v) / (len(v) - 1)
    return m, math.sqrt(s2 / len(v))


def table(a):
    rows = [json.loads(l) for l in open(a.inp) if l.strip()]
    by = {}
    for r in rows:
        by.setdefault((r["alpha"], r["variant"]), []).append(r)
    stats = {}
    for key, rs in by.items():
        ok = [r for r in rs if r.get("status") == "converged"]
        st = {"runs": len(rs), "converged": len(ok)}
        if ok:
            for q in QUANTITIES + ["seconds", "steps", "energy_rel_error", "exact_residual_force",
                                   "exact_residual_torque"]:
                st[q] = mean_err([float(r[q]) for r in ok])
        stats[key] = st
    lines = ["| alpha | variant | converged | seconds | steps | dE/E_exact | exact res. F | exact res. tau | "
             + " | ".join(f"{q} (dist. from ref.)" for q in QUANTITIES) + " |",
             "|---|---|---|---|---|---|---|---|" + "---|" * len(QUANTITIES)]
    chart = {}
    for alpha in sorted({k[0] for k in stats}):
        ref = reference(stats, alpha)
        for name in VARIANTS:
            st = stats.get((alpha, name))
            if not st or "z" not in st:
                continue
            cells = []
            for q in QUANTITIES:
                m, e = st[q]
                d = f"{m - ref[q][0]:+.3g} +- {math.hypot(e, ref[q][1]):.2g}" if ref else "-"
                cells.append(f"{m:.5g} +- {e:.2g} ({d})")
            fmt = lambda q: f"{st[q][0]:.3g}"
            lines.append(f"| {alpha:g} | {name} | {st['converged']}/{st['runs']} | {fmt('seconds')} | {fmt('steps')} | "
                         f"{fmt('energy_rel_error')} | {fmt('exact_residual_force')} | {fmt('exact_residual_torque')} | "
                         + " | ".join(cells) + " |")
            if ref:
                chart.setdefault(alpha, []).append((name, st["seconds"][0], abs(st["p"][0] - ref["p"][0]),
                                                    math.hypot(st["p"][1], ref["p"][1])))
    open(a.md, "w").write("\n".join(lines) + "\n")
    if a.png:
        draw(chart, a.png)


def reference(stats, alpha):
    """two_point extrapolated to angle 0 from its two smallest angles, or exact if it always converged."""
    ex = stats.get((alpha, "exact"))
    if ex and ex["converged"] == ex["runs"] and "z" in ex:
        return {q: ex[q] for q in QUANTITIES}
    pts = [(float(VARIANTS[n]["theta"]), stats.get((alpha, n))) for n in TWO_POINT_REF]
    if any(s is None or s["converged"] < s["runs"] or "z" not in s for _, s in pts):
        return None
    (t1, s1), (t2, s2) = pts
    ref = {}
    for q in QUANTITIES:
        (m1, e1), (m2, e2) = s1[q], s2[q]
        c = t1 / (t1 - t2)  # linear in the angle, evaluated at 0
        ref[q] = (m1 + (m2 - m1) * c, math.hypot((1 - c) * e1, c * e2))
    return ref


def draw(chart, png):
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(chart), figsize=(4.5 * len(chart), 4), squeeze=False)
    for ax, (alpha, pts) in zip(axes[0], sorted(chart.items())):
        for name, secs, dist, err in pts:
            ax.errorbar(secs, dist, yerr=err, fmt="o", capsize=3, label=name)
        ax.set_xscale("log")
        ax.set_yscale("symlog", linthresh=1e-6)
        ax.set_xlabel("seconds to converge")
        ax.set_ylabel("|p - p_ref| (seed-to-seed error bars)")
        ax.set_title(f"alpha = {alpha:g}")
    axes[0][-1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=150)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--bench", required=True)
    r.add_argument("--out", required=True)
    r.add_argument("--alphas", default="")
    r.add_argument("--seeds", default="1,2,3,4,5")
    r.add_argument("--max-steps", type=int, default=2000000)
    r.add_argument("--budget", type=float, default=0)
    r.add_argument("--skip", action="append", default=[])
    r.add_argument("--scene", action="append", default=[], help="ALPHA:N:PHI, repeatable; replaces the study scenes")
    r.add_argument("--variants", type=lambda s: [v.strip() for v in s.split(",") if v.strip()], default=[])
    t = sub.add_parser("table")
    t.add_argument("--in", dest="inp", required=True)
    t.add_argument("--md", required=True)
    t.add_argument("--png", default="")
    a = ap.parse_args()
    run(a) if a.cmd == "run" else table(a)


if __name__ == "__main__":
    main()
