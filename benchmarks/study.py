#!/usr/bin/env python3
"""Speed against accuracy: method variants on fixed scenes, against a tight reference.

    python3 benchmarks/study.py run   --bench build/benchmarks/bench_fire_cuda --out study.jsonl
                                      [--quick] [--alphas 20,40] [--seeds 1,2] [--budget S] [--skip done.jsonl]
    python3 benchmarks/study.py chart --in study.jsonl --png benchmarks/study.png --md benchmarks/study_table.md

`run` minimises every scene once per variant (bench_fire converge, one JSON line each) and once
with the reference: the default method with tolerances far tighter, in double precision. The
default runs on every seed (the seed-to-seed spread), the rest on the first; --budget stops
starting runs after S seconds (variant-major order), --skip continues an earlier run.
`chart` (needs matplotlib) computes the errors of E/N, p, z and f against the reference of the
same scene, writes a markdown table, and draws time against error per scene with the Pareto
front and the default marked.
"""
import argparse
import json
import subprocess
import sys

DEFAULT = {}
REFERENCE = {"etol": "1e-10", "rtol": "1e-7", "ekin": "1e-18"}
# one factor at a time around the default (include/scpack defaults, docs/config_reference.md)
VARIANTS = {
    "default": {},
    "exact": {"rule": "exact"},
    "theta=0.02": {"theta": "0.02"},
    "theta=0.05": {"theta": "0.05"},
    "theta=0.2": {"theta": "0.2"},
    "theta=0.3": {"theta": "0.3"},
    "smooth 0.1": {"rule": "smooth", "theta": "0.1"},
    "miss 0.1": {"rule": "miss", "theta": "0.1"},
    "dt=0.01/0.1": {"dt": "0.01", "dtmax": "0.1"},
    "dt=0.02/0.4": {"dtmax": "0.4"},
    "fire2": {"policy": "fire2"},
    "loose tol": {"etol": "1e-5", "rtol": "1e-2"},
    "tight tol": {"etol": "1e-8", "rtol": "1e-5"},
    "float": {"precision": "float"},
    "skin=0.15": {"skin": "0.15"},
    "skin=0.8": {"skin": "0.8"},
    "skin=0.3": {"skin": "0.3"},  # the default before the automatic skin (0.8 where the box allows)
}
QUICK = ["default", "exact", "theta=0.02", "theta=0.3", "dt=0.02/0.4", "fire2", "loose tol", "float", "skin=0.8"]
# The full study in priority order: with --budget, what runs first survives a cut.
PRIORITY = ["default", "fire2", "skin=0.8", "exact", "theta=0.02", "theta=0.3", "smooth 0.1", "miss 0.1",
            "dt=0.01/0.1", "dt=0.02/0.4", "tight tol", "loose tol", "float", "skin=0.15", "skin=0.3",
            "theta=0.05", "theta=0.2"]


def scenes(quick, alphas=None):
    # (alpha, N, phi): phi at three distances above jamming (benchmarks/RESULTS.md, scan)
    s = [(10, 3072, 0.40), (10, 3072, 0.45), (10, 3072, 0.52),
         (20, 3072, 0.22), (20, 3072, 0.25), (20, 3072, 0.29),
         (40, 6144, 0.115), (40, 6144, 0.13), (40, 6144, 0.15)]
    if alphas:
        s = [x for x in s if x[0] in alphas]
    return [x for x in s if x[2] in (0.45, 0.25, 0.13)] if quick else s


def run(a):
    """The reference on the first seed, the default on every seed (the seed-to-seed spread of
    the default is the noise floor of every "error"), the other variants on the first seed;
    variant-major order, so a --budget cut loses the least important variants on every scene
    rather than whole scenes."""
    import time
    t_start = time.time()
    names = QUICK if a.quick else PRIORITY
    seeds = [int(x) for x in a.seeds.split(",")]
    alphas = [float(x) for x in a.alphas.split(",")] if a.alphas else None
    sc = scenes(a.quick, alphas)
    jobs = [("reference", x, seeds[0]) for x in sc]
    jobs += [("default", x, sd) for sd in seeds for x in sc]
    jobs += [(name, x, seeds[0]) for name in names if name != "default" for x in sc]
    done = set()
    for path in a.skip:
        for l in open(path):
            if l.strip():
                r = json.loads(l)
                if "skipped" not in r.get("error", ""):
                    done.add((r["variant"], r["scene"], r.get("seed", 1)))
    for name, (alpha, n, phi), seed in jobs:
        scene = "alpha=%g phi=%g N=%d" % (alpha, phi, n)
        if (name, scene, seed) in done:
            continue
        if a.budget and time.time() - t_start > a.budget:
            d = {"error": "skipped: --budget %ds spent" % a.budget}
        else:
            opts = dict(REFERENCE if name == "reference" else VARIANTS[name])
            opts["seed"] = str(seed)
            cap = a.max_steps * (2 if name == "reference" else 1)  # the tight reference needs more
            cmd = [a.bench, "converge", str(n), str(alpha), str(phi), str(cap)]
            if a.threads:
                cmd.append(str(a.threads))
            cmd += ["%s=%s" % kv for kv in opts.items()]
            try:
                p = subprocess.run(cmd, capture_output=True, text=True, timeout=a.timeout)
                line = next((l for l in p.stdout.splitlines() if l.startswith("{")), None)
                d = json.loads(line) if line else {"error": p.stderr[-300:]}
            except subprocess.TimeoutExpired:
                d = {"error": "timeout"}
            d["cmd"] = " ".join(cmd)
        d.update({"variant": name, "scene": scene, "seed": seed})
        print(json.dumps(d), flush=True)
        with open(a.out, "a") as f:
            f.write(json.dumps(d) + "\n")


def chart(a):
    rows = [json.loads(l) for l in open(a.inp) if l.strip()]
    by = {}  # (scene, seed) -> variant -> row
    for r in rows:
        by.setdefault((r["scene"], r.get("seed", 1)), {})[r["variant"]] = r
    lines = ["| scene | seed | variant | status | steps | time (s) | err E/N | err p | err z | err f | res F | res tau |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    pts, spread = {}, {}
    defaults = {}
    for (scene, seed), vs in by.items():
        d = vs.get("default")
        if d and "error" not in d and d.get("status") == "converged":
            defaults.setdefault(scene, []).append(d)
    for scene, rs in defaults.items():
        # seed-to-seed spread of the default method: the scale below which a variant's "error"
        # is packing-to-packing variation (another minimum), not the method's
        if len(rs) > 1:
            spread[scene] = max(max(abs(x["e_per_n"] - y["e_per_n"]) / max(y["e_per_n"], 1e-300),
                                    abs(x["p"] - y["p"]) / max(y["p"], 1e-300)) for x in rs for y in rs if x is not y)
    # Runs from before the automatic skin (benchmarks/data/study_h100.jsonl): their "default" ran
    # at skin 0.3, and the current default (0.8 where the box allows) is their "skin=0.8" run.
    # Relabel so the red point is the current default; the seed-to-seed spread above stays that
    # of the runs as made (two minima of one method).
    for (scene, seed), vs in by.items():
        d, s8 = vs.get("default"), vs.get("skin=0.8")
        if d and s8 and "error" not in d and "error" not in s8 and d.get("skin") != s8.get("skin"):
            old_default = vs.pop("default")
            vs["default"] = vs.pop("skin=0.8")
            vs.setdefault("skin=0.3", old_default)
    for (scene, seed), vs in sorted(by.items()):
        ref = vs.get("reference")
        if not ref or "error" in ref:
            continue
        for name, r in vs.items():
            if "error" in r or name == "reference":
                continue
            eE = abs(r["e_per_n"] - ref["e_per_n"]) / max(ref["e_per_n"], 1e-300)
            ep = abs(r["p"] - ref["p"]) / max(ref["p"], 1e-300)
            ez = abs(r["z"] - ref["z"])
            ef = abs(r["f"] - ref["f"])
            err = max(eE, ep)
            ok = r["status"] == "converged"
            label = name if seed == 1 else "%s (seed %d)" % (name, seed)
            if ref["status"] == "converged":  # an unjammed reference (E = 0) has no relative error
                pts.setdefault(scene, []).append((label, r["seconds"], err, ok))
            lines.append("| %s | %d | %s | %s | %d | %.3g | %.2e | %.2e | %.3f | %.3f | %.1e | %.1e |" % (
                scene, seed, name, r["status"], r["steps"], r["seconds"], eE, ep, ez, ef,
                r["residual_force"], r["residual_torque"]))
    if spread:
        lines += ["", "| scene | seed-to-seed spread of the default (max rel. diff of E/N, p) |", "|---|---|"]
        lines += ["| %s | %.2e |" % (k, v) for k, v in sorted(spread.items())]
    open(a.md, "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import matplotlib.ticker
    except ImportError:
        print("matplotlib missing: table only", file=sys.stderr)
        return
    k = len(pts)
    cols = min(3, k)
    fig, axes = plt.subplots((k + cols - 1) // cols, cols, figsize=(5 * cols, 4 * ((k + cols - 1) // cols)),
                             squeeze=False)
    for ax, (scene, p) in zip(axes.flat, sorted(pts.items())):
        for name, t, e, ok in sorted(p, key=lambda q: q[0].startswith("default")):  # the default on top
            e = max(e, 1e-12)
            dflt = name.startswith("default")
            ax.scatter(t, e, marker="o" if ok else "x", color="C3" if dflt else "C0", s=40 if dflt else 20,
                       zorder=4 if dflt else 3)
            ax.annotate(name, (t, e), fontsize=6, xytext=(2, 2), textcoords="offset points")
        # Pareto front of converged variants: no other is both faster and more accurate
        conv = sorted([(t, max(e, 1e-12)) for _, t, e, ok in p if ok])
        front, best = [], float("inf")
        for t, e in conv:
            if e < best:
                front.append((t, e))
                best = e
        if front:
            ax.step([f[0] for f in front], [f[1] for f in front], where="post", color="C2", lw=1)
        if scene in spread:
            ax.axhline(max(spread[scene], 1e-12), color="0.5", ls="--", lw=0.8)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_title(scene, fontsize=9)
        ax.set_xlabel("time to converge (s)")
        ax.set_ylabel("max rel. error of E/N, p vs reference")
    for ax in list(axes.flat)[k:]:
        ax.axis("off")
    fig.suptitle("speed vs accuracy (o converged, x not; red: default; green: Pareto front; "
                 "dashed: seed-to-seed spread)", fontsize=10)
    fig.tight_layout()
    fig.savefig(a.png, dpi=72)


def main():
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--bench", required=True)
    r.add_argument("--out", default="study.jsonl")
    r.add_argument("--quick", action="store_true")
    r.add_argument("--threads", type=int, default=0)
    r.add_argument("--max-steps", type=int, default=400000)
    r.add_argument("--timeout", type=int, default=240)
    r.add_argument("--seeds", default="1", help="comma-separated seeds (reference and default on each)")
    r.add_argument("--alphas", default="", help="comma-separated subset of alpha = 10, 20, 40")
    r.add_argument("--budget", type=int, default=0, help="stop starting runs after this many seconds")
    r.add_argument("--skip", action="append", default=[], help="jsonl of runs already done (repeatable)")
    c = sub.add_parser("chart")
    c.add_argument("--in", dest="inp", required=True)
    c.add_argument("--png", default="benchmarks/study.png")
    c.add_argument("--md", default="benchmarks/study_table.md")
    a = ap.parse_args()
    run(a) if a.cmd == "run" else chart(a)


if __name__ == "__main__":
    main()
