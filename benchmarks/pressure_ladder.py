#!/usr/bin/env python3
"""Pressure-ladder benchmark: sc_jam runs a ladder of target pressures per seed (docs/pressure_target.md)
and this script tabulates, per rung, the steps, seconds, trials, phi, z, dz and whether the
rung's packing converged, as a markdown table (stdout and <out>/table.md), the raw numbers
(<out>/ladder.json) and a figure of dz and steps against p (<out>/ladder.png).

    .venv/bin/python benchmarks/pressure_ladder.py --alpha 10 --n 1024 --seeds 1 2 3 4 \\
        --ladder 1e-2:1e-7:2 --phi 0.48 --threads 2 --out benchmarks/data/ladder_a10

Each seed is one sc_jam process (its rung files stay in <out>/seedS/); a seed already done
(its summary JSON present) is not run again, so an interrupted benchmark continues.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time

try:
    import h5py  # the rungs' /run status; without it (a bare GPU machine) the status is not read
except ImportError:
    h5py = None


RUNG_LINE = re.compile(r"sc_jam: rung (\d+) p (\S+) \(target (\S+)\) phi (\S+) z (\S+) dz (\S+): (\d+) trials, "
                       r"(\d+) steps, (\S+) s -> (\S+)")


def partial_seed(d):
    """The rungs a seed's sc_jam.log reports so far (a run still going or cut off): no summary."""
    rungs = []
    for line in open(os.path.join(d, "sc_jam.log")):
        m = RUNG_LINE.match(line.strip())
        if m:
            k, p, t, phi, z, dz, trials, steps, sec, out = m.groups()
            rungs.append({"target": float(t), "reached": True, "p": float(p), "phi": float(phi), "z": float(z),
                          "dz": float(dz), "trials": int(trials), "steps": int(steps), "wall_seconds": float(sec),
                          "output": out, "status": "converged (from the log)"})
    return {"rungs": rungs, "steps": sum(r["steps"] for r in rungs), "wall_seconds": sum(r["wall_seconds"] for r in rungs),
            "exit": None, "stderr": "partial: the run had not ended", "partial": True}


def run_seed(args, seed, out):
    d = os.path.join(out, f"seed{seed}")
    os.makedirs(d, exist_ok=True)
    summary = os.path.join(d, "summary.json")
    if os.path.exists(summary):
        return json.load(open(summary))
    if args.collect:
        return partial_seed(d) if os.path.exists(os.path.join(d, "sc_jam.log")) else None
    cfg = {
        "scene": {"n": args.n, "alpha": args.alpha, "phi": args.phi, "seed": seed,
                  "min_box_over_length": args.min_box_over_length},
        "pressure": {"targets": args.ladder},
        "output": {"path": os.path.join(d, "packing.h5")},
        "checkpoint": {"every_steps": 0},
        "contact": {"near_parallel_rule": args.rule},
        "execution": {"backend": args.backend},
    }
    if args.protocol:
        cfg["protocol"] = {"run": args.protocol, "dgamma_rel": args.dgamma_rel}
    if args.large_fraction is not None:
        cfg["scene"]["large_fraction"] = args.large_fraction
    cpath = os.path.join(d, "config.json")
    json.dump(cfg, open(cpath, "w"), indent=1)
    t0 = time.time()
    log = os.path.join(d, "sc_jam.log")  # stderr as it comes: the rung lines, the failure
    with open(log, "w") as err:
        r = subprocess.run([args.sc_jam, cpath, "--json", "--threads", str(args.threads)], stdout=subprocess.PIPE,
                           stderr=err, text=True)
    wall = time.time() - t0
    stderr = open(log).read().strip()
    if r.returncode not in (0, 3):
        sys.stderr.write(stderr + "\n")
        raise SystemExit(f"sc_jam failed for seed {seed} (exit {r.returncode})")
    s = json.loads(r.stdout.strip().splitlines()[-1])
    s["exit"] = r.returncode
    s["stderr"] = stderr
    s["process_seconds"] = wall
    for rung in s["rungs"]:
        rung["status"] = None
        if rung["reached"] and h5py is None:
            rung["status"] = "converged" if r.returncode == 0 else "unknown (no h5py)"
        elif rung["reached"]:
            with h5py.File(rung["output"], "r") as f:
                rung["status"] = f["run"].attrs["status"]
                if isinstance(rung["status"], bytes):
                    rung["status"] = rung["status"].decode()
                rung["residual_force"] = float(f["run/residual_force"][()])
                rung["trial_steps"] = [int(x) for x in f["pressure/trial_steps"][:]]
                rung["trial_verdict"] = [int(x) for x in f["pressure/trial_verdict"][:]]
    json.dump(s, open(summary, "w"), indent=1)
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--alpha", type=float, default=10)
    ap.add_argument("--n", type=int, default=1024)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4])
    ap.add_argument("--ladder", default="1e-2:1e-7:2")
    ap.add_argument("--phi", type=float, default=0.48, help="start phi, safely above jamming")
    ap.add_argument("--large-fraction", type=float, default=None)
    ap.add_argument("--min-box-over-length", type=float, default=2.0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--backend", default="omp")
    ap.add_argument("--protocol", default="", help="protocols at every rung (bulk,shear), with --dgamma-rel")
    ap.add_argument("--dgamma-rel", type=float, default=1e-2)
    ap.add_argument("--rule", default="smooth_theta", help="contact.near_parallel_rule (the campaigns' smooth_theta)")
    ap.add_argument("--sc-jam", default="build/tools/sc_jam/sc_jam")
    ap.add_argument("--out", required=True)
    ap.add_argument("--collect", action="store_true",
                    help="run nothing: tabulate what the seeds wrote so far (a seed still running or cut off: the "
                         "rungs its sc_jam.log reports, marked partial)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    runs = {seed: run_seed(args, seed, args.out) for seed in args.seeds}
    runs = {k: v for k, v in runs.items() if v is not None}
    json.dump({"args": vars(args), "runs": runs}, open(os.path.join(args.out, "ladder.json"), "w"), indent=1)

    lines = [f"alpha {args.alpha:g}, N {args.n}, seeds {' '.join(map(str, args.seeds))}, ladder {args.ladder}, "
             f"start phi {args.phi}, {args.rule}, {args.threads} OpenMP threads",
             "",
             "| target p | seeds reached | converged | p/target (min-max) | phi (mean) | z (mean) | dz (min-max) "
             "| trials (mean) | steps per rung (mean, max) | s per rung (mean) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    targets = []
    for s in runs.values():
        for r in s["rungs"]:
            if r["target"] not in targets:
                targets.append(r["target"])
    for t in targets:
        rs = [r for s in runs.values() for r in s["rungs"] if r["target"] == t]
        ok = [r for r in rs if r["reached"]]
        conv = [r for r in ok if str(r["status"]).startswith("converged")]
        if not ok:
            lines.append(f"| {t:.3g} | 0/{len(runs)} | - | - | - | - | - | - | - | - |")
            continue
        mean = lambda k: sum(r[k] for r in ok) / len(ok)
        lines.append(
            f"| {t:.3g} | {len(ok)}/{len(runs)} | {len(conv)}/{len(ok)} | "
            f"{min(r['p'] / t for r in ok):.3f}-{max(r['p'] / t for r in ok):.3f} | {mean('phi'):.5f} | "
            f"{mean('z'):.3f} | {min(r['dz'] for r in ok):.3f} to {max(r['dz'] for r in ok):.3f} | "
            f"{mean('trials'):.1f} | {mean('steps'):.0f}, {max(r['steps'] for r in ok)} | "
            f"{mean('wall_seconds'):.1f} |")
    total_steps = sum(s["steps"] for s in runs.values())
    total_s = sum(s["wall_seconds"] for s in runs.values())
    lines += ["", f"all seeds: {total_steps} FIRE steps, {total_s:.0f} s (the first jam included where a seed "
              f"ended; not in partial seeds' sums); exit codes {[s['exit'] for s in runs.values()]}"]
    for seed, s in runs.items():
        if s.get("partial"):
            lines.append(f"seed {seed}: partial (the run had not ended; {len(s['rungs'])} rungs so far)")
        elif s["stderr"] and "not reached" in s["stderr"]:
            lines.append(f"seed {seed}: {s['stderr'].splitlines()[-1]}")
    table = "\n".join(lines)
    open(os.path.join(args.out, "table.md"), "w").write(table + "\n")
    print(table)

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.6))
    for seed, s in runs.items():
        ok = [r for r in s["rungs"] if r["reached"]]
        ax[0].plot([r["p"] for r in ok], [r["dz"] for r in ok], "o-", ms=3, label=f"seed {seed}")
        ax[1].plot([r["p"] for r in ok], [r["steps"] for r in ok], "o-", ms=3)
    for a in ax:
        a.set_xscale("log")
        a.set_xlabel("p")
    ax[0].axhline(0, color="k", lw=0.5)
    ax[0].set_ylabel("dz = z - z_c")
    ax[1].set_yscale("log")
    ax[1].set_ylabel("FIRE steps per rung")
    ax[0].legend(fontsize=7)
    fig.suptitle(f"pressure ladder: alpha {args.alpha:g}, N {args.n}")
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "ladder.png"), dpi=120)


if __name__ == "__main__":
    main()
