#!/usr/bin/env python3
"""Per-kernel GPU time from an Nsight Compute CSV (--metrics gpu__time_duration.sum --csv).

    python3 benchmarks/ncu_summary.py ncu.csv

Prints, per kernel name (shortened), the launches profiled and the mean and total time, so
the share of each kernel in a FIRE step can be read beside the step time of bench_fire.
"""
import csv
import re
import sys


# launchers whose first template arguments say nothing about the work
WRAPPERS = {"void", "cub", "thrust", "static_kernel", "policy_500_t", "op_wrapper_t", "long", "backends"}


def short(name):
    """The launcher and the functor it runs: 'void backends::tiled_kernel<32, BuildVerlet<double>>(...)'
    -> 'tiled_kernel/BuildVerlet'; Thrust's for_each ('cub::static_kernel<..., op_wrapper_t<long long,
    Drift<double>, ...>>') -> 'for_each/Drift'."""
    words = [w for w in re.findall(r"[A-Za-z_]\w*", name.split("(")[0]) if w not in WRAPPERS]
    words = [w for w in words if w not in ("double", "float", "int", "unsigned", "minimize", "scpack")]
    if "op_wrapper_t" in name:
        return "for_each/" + (words[0] if words else "?")
    return "/".join(words[:2]) if words else name[:60]


def main(path):
    lines = open(path, errors="replace").read().splitlines()
    start = next((i for i, l in enumerate(lines) if l.startswith('"ID"')), None)
    if start is None:
        print("no ncu table in", path, "\n" + "\n".join(lines[-8:]))
        return 1
    per = {}
    for row in csv.DictReader(lines[start:]):
        if row.get("Metric Name") != "gpu__time_duration.sum":
            continue
        v = float(row["Metric Value"].replace(",", ""))
        unit = row.get("Metric Unit", "ns")
        us = v / 1000 if unit == "nsecond" or unit == "ns" else (v if unit in ("usecond", "us") else v * 1000)
        k = short(row["Kernel Name"])
        n, t = per.get(k, (0, 0.0))
        per[k] = (n + 1, t + us)
    total = sum(t for _, t in per.values())
    print("%-48s %8s %10s %10s %6s" % ("kernel", "launches", "mean us", "total us", "share"))
    for k, (n, t) in sorted(per.items(), key=lambda kv: -kv[1][1]):
        print("%-48s %8d %10.2f %10.1f %5.1f%%" % (k[:48], n, t / n, t, 100 * t / total))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
