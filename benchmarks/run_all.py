#!/usr/bin/env python3
"""Run the scpack FIRE benchmarks and print a table (standard library only).

    python3 benchmarks/run_all.py --build build [--suite cpu|gpu|scan|all] [--out results.jsonl]

Suites
  cpu   FIRE steps/s on the OpenMP backend for N = 512 ... 6144, alpha = 10, 20, 40, at 1 and
        all threads, plus the time to converge of a paper-scale packing (N = 3072, alpha = 10).
  gpu   gpu-steps + gpu-cpu + gpu-converge (each fits one 600 s device call):
        gpu-steps     CUDA steps/s, pair evaluations/s and device memory, N = 3072 ... 1e6,
                      alpha = 10, 20, 40; the one-thread-per-rod build and skin 0.8 beside it
        gpu-cpu       the OpenMP backend on all cores of the same host
        gpu-converge  time from random start to the criterion, CUDA (and OpenMP once)
  gpu-core  the headline rows of gpu-steps only (fits beside the build and the tests)
  gpu-fuse  one-thread-per-index launches against Thrust's for_each_n (tfe=1), same call
  gpu-scale cost per step against N from 1e4 to 1e6, and rods in cell order against as given
  gpu-tip   the neighbour build's tip prefilter (default) against none (tip=0), same call, and
            rods in cell order at N 6144 (sort=1; measured when the default sorted only from
            32,768 rods; it now sorts from 1024, so these rows repeat the default)
  scan  time to converge (and z, dz, p) over phi near jamming, to place "near jamming".
Each run is one bench_fire process printing one JSON line; all lines go to --out.
"""
import argparse
import json
import os
import subprocess
import sys
import time

# "near jamming": phi chosen from the scan suite and the study (benchmarks/RESULTS.md); jammed,
# small dz. alpha 10 was 0.40 until the study found that scene unjammed (E = 0) at its minimum;
# earlier H100 rows (RESULTS.md's history in git) were measured at 0.40.
NEAR_JAMMING = {10: 0.45, 20: 0.24, 40: 0.13}


def run(binary, args, timeout):
    cmd = [binary] + [str(a) for a in args]
    t0 = time.time()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"cmd": " ".join(cmd), "error": "timeout %ds" % timeout}
    for line in p.stdout.splitlines():
        if line.startswith("{"):
            d = json.loads(line)
            d["cmd"] = " ".join(cmd)
            d["wall"] = time.time() - t0
            return d
    return {"cmd": " ".join(cmd), "error": (p.stderr or p.stdout)[-300:]}


def fits(n, alpha, phi):
    """Minimum-image check of the library (half the edge above l_max + d_max + skin)."""
    import math
    vs = lambda d: math.pi / 6 * d ** 3 + math.pi / 4 * d * d * alpha * d
    solid = n / 2 * (vs(1.0) + vs(1.4))
    edge = (solid / phi) ** (1 / 3)
    return edge / 2 > alpha * 1.4 + 1.4 + 0.3


def table(rows, keys):
    out = [" | ".join(keys), " | ".join("---" for _ in keys)]
    for r in rows:
        cells = []
        for k in keys:
            v = r.get(k, "")
            cells.append(("%.4g" % v) if isinstance(v, float) else str(v))
        out.append(" | ".join(cells))
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--suite", default="cpu")
    ap.add_argument("--out", default="bench_results.jsonl")
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    ap.add_argument("--timeout", type=int, default=300)
    a = ap.parse_args()
    omp = os.path.join(a.build, "benchmarks", "bench_fire_omp")
    cuda = os.path.join(a.build, "benchmarks", "bench_fire_cuda")
    rows = []

    def go(binary, args, timeout=a.timeout):
        r = run(binary, args, timeout)
        rows.append(r)
        print(json.dumps(r), flush=True)
        with open(a.out, "a") as f:
            f.write(json.dumps(r) + "\n")
        return r

    steps_keys = ["backend", "threads", "n", "alpha", "phi", "group", "lanes", "fuse", "tfe", "cull", "tip", "sorted", "skin", "steps_per_s", "us_per_step",
                  "pair_evals_per_s", "list_entries", "rebuilds_timed", "device_gb", "e_per_n"]
    conv_keys = ["backend", "threads", "n", "alpha", "phi", "status", "steps", "seconds",
                 "steps_per_s", "e_per_n", "residual_force", "residual_torque", "z", "dz", "p"]

    if a.suite in ("scan",):
        for alpha, n, phis in [(10, 3072, [0.34, 0.37, 0.40, 0.43]), (20, 6144, [0.18, 0.21, 0.24, 0.27]),
                               (40, 6144, [0.09, 0.11, 0.13, 0.15])]:
            for phi in phis:
                if fits(n, alpha, phi):
                    go(cuda if os.path.exists(cuda) else omp, ["converge", n, alpha, phi, 400000])
        print(table([r for r in rows if r.get("mode") == "converge"], conv_keys))

    if a.suite in ("cpu", "all"):
        for alpha in (10, 20, 40):
            phi = NEAR_JAMMING[alpha]
            for n in (512, 1024, 2048, 3072, 6144):
                if not fits(n, alpha, phi):
                    continue
                for th in sorted({1, a.threads}):
                    go(omp, ["steps", n, alpha, phi, 1000, 1000 if n <= 2048 else 400, th])
        go(omp, ["converge", 3072, 10, NEAR_JAMMING[10], 2000000, a.threads], timeout=3000)
        print(table([r for r in rows if r.get("mode") == "steps"], steps_keys))
        print(table([r for r in rows if r.get("mode") == "converge"], conv_keys))

    # The GPU suite in three parts, each within one device call (600 s): gpu = all three.
    if a.suite in ("gpu", "gpu-steps", "all"):
        for alpha in (10, 20, 40):
            phi = NEAR_JAMMING[alpha]
            for n in (3072, 6144, 100000, 1000000):
                if not fits(n, alpha, phi):
                    continue
                warm, timed = (2000, 20000) if n <= 6144 else ((300, 2000) if n <= 100000 else (300, 300))
                go(cuda, ["steps", n, alpha, phi, warm, timed])
        # the neighbour build with one thread per rod (before the tiled build) and skin 0.8,
        # on the same scenes, same call
        for alpha, n in ((20, 6144), (10, 1000000)):
            warm, timed = (2000, 20000) if n <= 6144 else (300, 300)
            go(cuda, ["steps", n, alpha, NEAR_JAMMING[alpha], warm, timed, 0, 8, "lanes=1"])
            go(cuda, ["steps", n, alpha, NEAR_JAMMING[alpha], warm, timed, 0, 8, "skin=0.8"])
        # threads per rod in the force kernel (default 8)
        for g in (4, 16, 32):
            go(cuda, ["steps", 6144, 10, NEAR_JAMMING[10], 2000, 20000, 0, g])
        # the reduction and FIRE decision as CUB's kernels plus a one-thread kernel (unfused)
        go(cuda, ["steps", 6144, 10, NEAR_JAMMING[10], 2000, 20000, 0, 8, "fuse=0"])
        # late in the relaxation (rebuilds rare): the force pass and the step floor
        go(cuda, ["steps", 6144, 20, NEAR_JAMMING[20], 40000, 20000])
        go(cuda, ["steps", 1000000, 10, NEAR_JAMMING[10], 3000, 1000])
        print(table([r for r in rows if r.get("mode") == "steps"], steps_keys))
    # The headline rows in a few minutes (a device call that also builds and runs the tests):
    # the automatic skin (the default) beside skin 0.3 at the issue-4 target scene.
    if a.suite == "gpu-core":
        for n, alpha, warm, timed, extra in ((6144, 10, 2000, 20000, []), (3072, 20, 2000, 20000, []),
                                             (6144, 20, 2000, 20000, []), (6144, 20, 2000, 20000, ["skin=0.3"]),
                                             (6144, 20, 40000, 20000, []), (6144, 40, 2000, 20000, []),
                                             (100000, 10, 300, 2000, []), (1000000, 10, 300, 300, []),
                                             (1000000, 10, 1500, 1000, []),
                                             # every stencil cell scanned (no culling)
                                             (6144, 20, 2000, 20000, ["cull=0"]), (100000, 10, 300, 2000, ["cull=0"]),
                                             (1000000, 10, 300, 300, ["cull=0"]),
                                             # rods as given (the default sorts from 1024 rods);
                                             # a late 1e5 window for cost against N
                                             (100000, 10, 300, 2000, ["sort=0"]), (1000000, 10, 300, 300, ["sort=0"]),
                                             (100000, 10, 3000, 2000, [])):
            go(cuda, ["steps", n, alpha, NEAR_JAMMING[alpha], warm, timed] + ([0, 8] + extra if extra else []))
        print(table([r for r in rows if r.get("mode") == "steps"], steps_keys))
    if a.suite == "gpu-fuse":
        # for_each one thread per index (default) against Thrust's for_each_n (tfe=1, the
        # launches before)
        for n, alpha, warm, timed in ((6144, 10, 2000, 20000), (6144, 20, 2000, 20000), (6144, 20, 40000, 20000),
                                      (3072, 20, 2000, 20000), (6144, 40, 2000, 20000), (10000, 10, 2000, 20000)):
            for extra in ([], ["tfe=1"]):
                go(cuda, ["steps", n, alpha, NEAR_JAMMING[alpha], warm, timed, 0, 8] + extra)
        print(table([r for r in rows if r.get("mode") == "steps"], steps_keys))
    if a.suite == "gpu-scale":
        # cost against N from 1e4 to 1e6 (early and late windows) and the cell order of rods
        for n, alpha, warm, timed, variants in ((10000, 10, 2000, 20000, ([],)), (10000, 10, 20000, 20000, ([],)),
                                                (100000, 10, 300, 2000, ([], ["sort=0"])),
                                                (100000, 10, 3000, 2000, ([],)),
                                                (1000000, 10, 300, 300, ([], ["sort=0"])),
                                                (1000000, 10, 1500, 1000, ([],))):
            for extra in variants:
                go(cuda, ["steps", n, alpha, NEAR_JAMMING[alpha], warm, timed, 0, 8] + extra)
        print(table([r for r in rows if r.get("mode") == "steps"], steps_keys))
    if a.suite == "gpu-tip":
        # the prefilter's pairs alternate (on, off) so that drift in the card's clocks shows
        for n, alpha, warm, timed in ((6144, 20, 2000, 20000), (6144, 20, 40000, 20000), (6144, 10, 2000, 20000),
                                      (3072, 20, 2000, 20000), (6144, 40, 2000, 20000),
                                      (100000, 10, 300, 2000), (1000000, 10, 300, 300), (1000000, 10, 1500, 1000)):
            for extra in ([], ["tip=0"]):
                go(cuda, ["steps", n, alpha, NEAR_JAMMING[alpha], warm, timed, 0, 8] + extra)
        for warm in (2000, 40000):
            go(cuda, ["steps", 6144, 20, NEAR_JAMMING[20], warm, 20000, 0, 8, "sort=1"])
        go(cuda, ["steps", 6144, 10, NEAR_JAMMING[10], 2000, 20000, 0, 8, "sort=1"])
        print(table([r for r in rows if r.get("mode") == "steps"], steps_keys))
    if a.suite in ("gpu", "gpu-cpu", "all"):
        for alpha in (10, 20, 40):
            phi = NEAR_JAMMING[alpha]
            for n in (3072, 6144, 100000):
                if fits(n, alpha, phi) and (n <= 6144 or alpha == 10):
                    go(omp, ["steps", n, alpha, phi, 300 if n <= 6144 else 30, 300 if n <= 6144 else 30,
                             a.threads])
        print(table([r for r in rows if r.get("mode") == "steps"], steps_keys))
    if a.suite in ("gpu", "gpu-converge", "all"):
        for alpha, n in ((10, 3072), (10, 6144), (20, 3072), (20, 6144), (40, 6144), (20, 100000)):
            go(cuda, ["converge", n, alpha, NEAR_JAMMING[alpha], 400000], timeout=240)
        go(omp, ["converge", 3072, 20, NEAR_JAMMING[20], 400000, a.threads], timeout=240)
        print(table([r for r in rows if r.get("mode") == "converge"], conv_keys))
    bad = [r for r in rows if "error" in r]
    for r in bad:
        print("FAILED:", r["cmd"], r["error"], file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
