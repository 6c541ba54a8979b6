#!/usr/bin/env python3
"""Check sc_analyze's spectrum outputs against a computation of this script's own.

    python spectrum_check.py analysis.json [--hand DIR]

Reads every analysed packing's /response/spectrum back with h5py (paths as the JSON gives them,
relative to the current folder) and recomputes with numpy, not with sc_analyze's code:

- per packing: zero modes (|omega2| <= zero_threshold), negative modes, whether the zero modes
  match the prediction, the stable non-zero modes and their histogram on the grid;
- the grid: edges 10^(k/10), from the bin of the smallest stable omega to that of the largest;
- the groups (alpha, half-decade of dz; dz <= 0 apart), D(omega) as the mean over a group's
  packings of counts / (modes * width), its normalisation sum(D width) = 1, its standard error,
  and the mode weights averaged over every mode of a bin;
- with --hand DIR, what the hand fixtures (tests/analyze/spectra.hpp) must show: hand1's
  mismatch and negative mode, hand2 left out for its unconverged minimisation.
Prints one line per failure and a count; exit 1 on any failure.
"""

import argparse
import json
import math
import sys

import h5py
import numpy as np

BINS_PER_DECADE, DZ_GROUPS_PER_DECADE = 10, 2
failures = []


def fail(msg):
    failures.append(msg)
    print("FAIL", msg)


def same(got, want, what, rtol=1e-12, atol=0.0):
    """got (JSON, null = NaN) equals want (numpy) elementwise."""
    got = np.array([np.nan if g is None else g for g in np.atleast_1d(got)], dtype=float)
    want = np.atleast_1d(np.asarray(want, dtype=float))
    if got.shape != want.shape:
        return fail(f"{what}: {got.size} values, expected {want.size}")
    bad = ~(np.isclose(got, want, rtol=rtol, atol=atol) | (np.isnan(got) & np.isnan(want)))
    if bad.any():
        i = int(np.argmax(bad))
        fail(f"{what}: element {i} is {got[i]!r}, expected {want[i]!r}")


def grid_index(x, per_decade):
    """k with 10^(k/per_decade) <= x < 10^((k+1)/per_decade), the edges deciding."""
    k = math.floor(math.log10(x) * per_decade)
    while x < 10 ** (k / per_decade):
        k -= 1
    while x >= 10 ** ((k + 1) / per_decade):
        k += 1
    return k


def read_modes(path):
    with h5py.File(path, "r") as f:
        if "response/spectrum" not in f:
            return None
        g = f["response/spectrum"]
        return {k: g[k][()] for k in g}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("analysis")
    ap.add_argument("--hand", help="the folder of the hand spectra, whose known outcomes are checked too")
    args = ap.parse_args(argv)
    doc = json.load(open(args.analysis))
    dos = doc["density_of_states"]

    # per packing, from the file
    stable = {}  # path -> (omega of the stable non-zero modes, weights (3, m))
    used, left_out = [], {}
    for p in doc["packings"]:
        path, s = p["path"], p["spectrum"]
        g = read_modes(path)
        if g is None:
            if s is not None:
                fail(f"{path}: the file has no spectrum, the JSON has one")
            continue
        if s is None:
            fail(f"{path}: the file has a spectrum, the JSON none")
            continue
        w2, thr = g["omega2"], g["zero_threshold"]
        zero, negative = int(np.sum(np.abs(w2) <= thr)), int(np.sum(w2 < -thr))
        keep = w2 > thr
        for key, want in (("modes", w2.size), ("zero_modes", zero), ("negative_modes", negative),
                          ("nonzero_modes", int(keep.sum())), ("predicted_zero_modes", int(g["predicted_zero_modes"])),
                          ("status", int(g["status"]))):
            if s[key] != want:
                fail(f"{path}: {key} {s[key]}, expected {want}")
        if s["zero_modes_match"] != (zero == int(g["predicted_zero_modes"])):
            fail(f"{path}: zero_modes_match {s['zero_modes_match']}")
        omega = np.sqrt(w2[keep])  # sqrt(max(omega2, 0)) over the stable modes: they are all > 0
        weights = np.array([g["weight_sliding"][keep], g["weight_transverse"][keep], g["weight_rotation"][keep]])
        if omega.size:
            same(s["omega_min"], omega.min(), f"{path}: omega_min")
            same(s["omega_max"], omega.max(), f"{path}: omega_max")
        stable[path] = (omega, weights)
        if int(g["status"]) != 0 or omega.size == 0:
            left_out[path] = p
        else:
            used.append(p)

    if not stable:
        if dos is not None:
            fail("density_of_states is not null, but no packing has a spectrum")
        return report()
    if dos is None:
        return fail("density_of_states is null") or report()
    if dos["paths"] != [p["path"] for p in used]:
        fail(f"density_of_states.paths {dos['paths']}, expected {[p['path'] for p in used]}")
    for path in left_out:
        if not any(e.startswith(path + ": ") for e in dos["excluded"]):
            fail(f"{path}: not listed in density_of_states.excluded")

    # the grid, from the smallest and largest stable omega of the packings used
    lo = min(stable[p["path"]][0].min() for p in used)
    hi = max(stable[p["path"]][0].max() for p in used)
    k0, k1 = grid_index(lo, BINS_PER_DECADE), grid_index(hi, BINS_PER_DECADE) + 1
    edges = 10.0 ** (np.arange(k0, k1 + 1) / BINS_PER_DECADE)
    width = np.diff(edges)
    if (dos["first_bin"], dos["bins"], dos["omega_bins_per_decade"]) != (k0, k1 - k0, BINS_PER_DECADE):
        fail(f"grid: first_bin {dos['first_bin']}, bins {dos['bins']}, expected {k0}, {k1 - k0}")
        return report()
    same(dos["omega_edges"], edges, "omega_edges")
    same(dos["omega_centres"], np.sqrt(edges[:-1] * edges[1:]), "omega_centres")

    # each packing's histogram on the grid
    counts = {}
    for p in doc["packings"]:
        if p["path"] not in stable:
            continue
        c = np.histogram(stable[p["path"]][0], bins=edges)[0] if p["path"] not in left_out else None
        h = p["spectrum"]["histogram"]
        if c is not None:
            full = np.zeros(k1 - k0, dtype=int)
            full[h["first_bin"] - k0: h["first_bin"] - k0 + len(h["counts"])] = h["counts"]
            if not np.array_equal(full, c):
                fail(f"{p['path']}: histogram {full.tolist()}, expected {c.tolist()}")
            counts[p["path"]] = c

    # the groups, formed here
    groups = {}
    for p in used:
        dz = p["dz"]
        key = (round(p["alpha"], 6), dz > 0, grid_index(dz, DZ_GROUPS_PER_DECADE) if dz > 0 else 0)
        groups.setdefault(key, []).append(p["path"])
    keys = sorted(groups)
    if len(dos["groups"]) != len(keys):
        fail(f"{len(dos['groups'])} groups, expected {len(keys)}: {keys}")
        return report()
    for key, g in zip(keys, dos["groups"]):
        alpha, positive, j = key
        where = f"group alpha {alpha}, dz {'group ' + str(j) if positive else '<= 0'}"
        if (round(g["alpha"], 6), g["dz_positive"], g["paths"]) != (alpha, positive, groups[key]):
            fail(f"{where}: alpha {g['alpha']}, dz_positive {g['dz_positive']}, paths {g['paths']}")
            continue
        if positive:
            same([g["dz_min"], g["dz_max"]], [10 ** (j / 2), 10 ** ((j + 1) / 2)], f"{where}: dz range")
        d = np.array([counts[path] / (stable[path][0].size * width) for path in groups[key]])
        same(g["D"], d.mean(axis=0), f"{where}: D", atol=1e-14)
        same(np.sum(np.array(g["D"]) * width), 1.0, f"{where}: integral of D")
        err = d.std(axis=0, ddof=1) / math.sqrt(len(d)) if len(d) > 1 else np.full(d.shape[1], np.nan)
        same(g["D_err"], err, f"{where}: D_err", rtol=1e-9, atol=1e-12)
        pooled = np.sum([counts[path] for path in groups[key]], axis=0)
        if g["counts"] != pooled.tolist():
            fail(f"{where}: counts {g['counts']}, expected {pooled.tolist()}")
        omega = np.concatenate([stable[path][0] for path in groups[key]])
        weights = np.concatenate([stable[path][1] for path in groups[key]], axis=1)
        bins = np.digitize(omega, edges) - 1
        for row, name in enumerate(("weight_sliding", "weight_transverse", "weight_rotation")):
            mean = [weights[row][bins == b].mean() if np.any(bins == b) else np.nan for b in range(k1 - k0)]
            same(g[name], mean, f"{where}: {name}", rtol=1e-10)
        if g["negative_modes"] != sum(p["spectrum"]["negative_modes"] for p in used if p["path"] in groups[key]):
            fail(f"{where}: negative_modes {g['negative_modes']}")

    if args.hand:
        by_name = {p["path"].rsplit("/", 1)[-1]: p for p in doc["packings"] if p["path"].startswith(args.hand)}
        s0, s1 = by_name["hand0.h5"]["spectrum"], by_name["hand1.h5"]["spectrum"]
        if (s0["zero_modes"], s0["negative_modes"], s0["nonzero_modes"], s0["zero_modes_match"]) != (3, 0, 22, True):
            fail(f"hand0: {s0}")
        if (s1["zero_modes"], s1["predicted_zero_modes"], s1["negative_modes"], s1["zero_modes_match"]) != (3, 4, 1, False):
            fail(f"hand1: {s1}")
        if not any("hand2.h5: " in e and "status 2" in e for e in dos["excluded"]):
            fail("hand2: not left out for its unconverged minimisation")
        hand = [g for g in dos["groups"] if not g["dz_positive"]]
        if len(hand) != 1 or hand[0]["n_packings"] != 2 or hand[0]["modes"] != 22 + 21:
            fail(f"the hand group (alpha 2, dz <= 0): {hand}")
    return report()


def report():
    print(f"spectrum_check: {len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
