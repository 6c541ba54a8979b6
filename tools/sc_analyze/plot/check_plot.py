#!/usr/bin/env python3
"""Check plot_analysis.py's output against the analysis it drew.

    python check_plot.py analysis.json DIR [--require FIG,FIG,...]

- Every array in DIR/plotted.json must be the analysed numbers: each drawn point is looked up
  in analysis.json by its packing's path (or its alpha for per-alpha fits) and recomputed here
  independently (z_e/z, p, dz, f, <delta^2>, K, mu, mu alpha^2, the fits' parameters, the
  collapses' rescaled points from their a and b, each density-of-states curve's D and mode
  weights at its bins' centres), to 1e-12 relative.
- Every point the JSON allows is drawn: the count of packings with p > 0 and dz > 0, every
  bin with D > 0 of every density-of-states group, etc.
- Every PNG listed exists, decodes, and is not blank (pixel variance > 0); every PDF exists and
  starts with %PDF. --require names figures that must exist (default: none; the CI test asks
  for phi_alpha, end_fraction, pressure, f_dz, overlap).
Prints one line per check group and exits 1 on any failure.
"""

import argparse
import json
import math
import sys
from pathlib import Path


def close(a, b, rtol=1e-12):
    if a is None or b is None:
        return a is None and b is None
    if math.isnan(a) and math.isnan(b):
        return True
    return abs(a - b) <= rtol * max(abs(a), abs(b), 1e-300)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("analysis")
    ap.add_argument("plotdir")
    ap.add_argument("--require", default="", help="comma-separated figures that must have been drawn")
    args = ap.parse_args(argv)
    doc = json.load(open(args.analysis))
    plotted = json.load(open(Path(args.plotdir) / "plotted.json"))
    figs = plotted["figures"]
    by_path = {p["path"]: p for p in doc["packings"]}
    by_alpha = {round(float(g["alpha"]), 6): g for g in doc["by_alpha"]}
    errors = []
    checked = 0

    def expect(fig, series, got, want, what):
        nonlocal checked
        checked += 1
        if not close(got, want):
            errors.append(f"{fig}/{series}: {what}: plotted {got!r}, analysis {want!r}")

    def alpha_of(series):
        return round(float(series.split("alpha=")[1].split(" ")[0]), 6)

    dos = doc.get("density_of_states") or {}

    def check_spectrum_series(fig, series, rec):
        """dos: "D alpha=A group=I" is group I's D at the bins with D > 0, at the bin centres;
        mode_weights: "KEY alpha=A group=I" its weight KEY at the bins that have modes."""
        key, i = series.split(" ")[0], int(series.split("group=")[1])
        groups = dos.get("groups", [])
        if i >= len(groups) or round(float(groups[i]["alpha"]), 6) != alpha_of(series):
            errors.append(f"{fig}/{series}: no such group in density_of_states")
            return
        g, centres = groups[i], dos["omega_centres"]
        ys = g["D"] if fig == "dos" else g.get(key)
        if ys is None:
            errors.append(f"{fig}/{series}: no {key} in the group")
            return
        keep = [b for b, y in enumerate(ys) if y is not None and (fig != "dos" or y > 0)]
        if len(keep) != len(rec["x"]):
            errors.append(f"{fig}/{series}: {len(rec['x'])} points drawn, the group has {len(keep)}")
            return
        for n, b in enumerate(keep):
            expect(fig, series, rec["x"][n], centres[b], f"omega of bin {b}")
            expect(fig, series, rec["y"][n], ys[b], f"value of bin {b}")
            if fig == "dos":
                e = g["D_err"][b]
                got = rec["yerr"][n]
                expect(fig, series, float("nan") if got is None else got, float("nan") if e is None else e,
                       f"error of bin {b}")
        if fig == "dos" and rec.get("group_paths") != g["paths"]:
            errors.append(f"{fig}/{series}: the group's paths differ")

    # per-packing quantities, recomputed from the packing's record
    per_packing = {
        ("phi_alpha", "points"): lambda p: (p["alpha"], p["phi"]),
        ("end_fraction", "packings"): lambda p: (p["alpha"], p["z_e"] / p["z"]),
        ("pressure", "p_vs_z"): lambda p: (p["z"], p["p"]),
        ("pressure", "p_vs_dz"): lambda p: (p["dz"], p["p"]),
        ("f_dz", "f_vs_dz"): lambda p: (p["dz"], p["f"]),
        ("overlap", "alpha"): lambda p: (p["dz"], p["mean_sq_overlap"]),
        ("moduli", "K"): lambda p: (p["dz"], p["K_used"]["value"]),
        ("moduli", "mu"): lambda p: (p["dz"], p["mu_used"]["value"]),
        ("moduli", "mu_alpha2"): lambda p: (p["dz"], p["mu_used"]["value"] * p["alpha"] ** 2),
    }
    errs_of = {"K": lambda p: p["K_used"]["err"], "mu": lambda p: p["mu_used"]["err"],
               "mu_alpha2": lambda p: (p["mu_used"]["err"] or float("nan")) * p["alpha"] ** 2}
    for fig, series_map in figs.items():
        for series, rec in series_map.items():
            key = (fig, series.split(" ")[0] if fig != "overlap" else "alpha")
            if key in per_packing:
                if "paths" not in rec or len(rec["paths"]) != len(rec["x"]):
                    errors.append(f"{fig}/{series}: points without their packing paths")
                    continue
                for i, path in enumerate(rec["paths"]):
                    p = by_path.get(path)
                    if p is None:
                        errors.append(f"{fig}/{series}: {path} is not a packing of the analysis")
                        continue
                    if "alpha=" in series and round(p["alpha"], 6) != alpha_of(series):
                        errors.append(f"{fig}/{series}: {path} has alpha {p['alpha']}")
                    x, y = per_packing[key](p)
                    expect(fig, series, rec["x"][i], x, f"x of {path}")
                    expect(fig, series, rec["y"][i], y, f"y of {path}")
                    if key[1] in errs_of and "yerr" in rec:
                        e = errs_of[key[1]](p)
                        e = float("nan") if e is None else e
                        got = rec["yerr"][i]
                        expect(fig, series, float("nan") if got is None else got, e, f"error of {path}")
                if fig == "phi_alpha":
                    for i, path in enumerate(rec["paths"]):
                        expect(fig, series, rec["z"][i], by_path[path]["z"], f"z colour of {path}")
            elif fig == "end_fraction" and series.startswith("mean"):
                ef = by_alpha[alpha_of(series)]["end_fraction"]
                expect(fig, series, rec["y"][0], ef["mean"], "mean z_e/z")
                expect(fig, series, rec["yerr"][0] if rec["yerr"][0] is not None else float("nan"),
                       ef["err"] if ef["err"] is not None else float("nan"), "its error")
            elif fig == "pressure" and series.startswith("fit"):
                law = by_alpha[alpha_of(series)]["pressure_power_law"]
                expect(fig, series, rec["x"][0], law["t"], "exponent t")
                expect(fig, series, rec["y"][0], law["prefactor"], "prefactor")
            elif fig == "f_dz" and series.startswith("line"):
                f0 = by_alpha[alpha_of(series)]["f0"]
                expect(fig, series, rec["x"][0], f0["f0"], "f_0")
                expect(fig, series, rec["y"][0], f0["slope"], "slope")
            elif fig == "f_dz" and series == "f0_vs_alpha":
                for i, a in enumerate(rec["x"]):
                    f0 = by_alpha[round(a, 6)]["f0"]
                    expect(fig, series, rec["y"][i], f0["f0"], f"f_0 at alpha {a}")
                    e = f0["f0_err"] if f0["f0_err"] is not None else float("nan")
                    expect(fig, series, rec["yerr"][i] if rec["yerr"][i] is not None else float("nan"), e,
                           f"f_0 error at alpha {a}")
            elif fig == "f_dz" and series == "f0_power_law":
                law = doc["across_alpha"]["f0_power_law"]
                expect(fig, series, rec["x"][0], law["x"], "x")
                expect(fig, series, rec["y"][0], law["prefactor"], "prefactor")
            elif fig == "collapse":
                name = series.split(" ")[1] if series.startswith("exponents") else series.split(" ")[0]
                c = doc["across_alpha"]["collapses"].get(name)
                if c is None or not c.get("ok"):
                    errors.append(f"{fig}/{series}: no such collapse in the analysis")
                    continue
                if series.startswith("exponents"):
                    expect(fig, series, rec["x"][0], c["a"], "a")
                    expect(fig, series, rec["y"][0], c["b"], "b")
                    continue
                al = alpha_of(series)
                for i, path in enumerate(rec.get("paths", [])):
                    p = by_path.get(path)
                    if p is None or path not in c["paths"]:
                        errors.append(f"{fig}/{series}: {path} is not a packing of this collapse")
                        continue
                    q = {"overlap": lambda p: p["mean_sq_overlap"], "K_hat_s": lambda p: p["K_hat_s"],
                         "mu_alpha2": lambda p: p["mu_used"]["value"]}[name](p)
                    expect(fig, series, rec["x"][i], p["dz"] * p["alpha"] ** c["a"], f"x of {path}")
                    expect(fig, series, rec["y"][i], q * p["alpha"] ** c["b"], f"y of {path}")
            elif fig in ("dos", "mode_weights"):
                check_spectrum_series(fig, series, rec)
            else:
                errors.append(f"{fig}/{series}: unknown series")

    # completeness: every packing the JSON has for a figure is drawn
    def count(fig, prefix):
        return sum(len(r["x"]) for s, r in figs.get(fig, {}).items() if s.startswith(prefix))

    pk = doc["packings"]
    want = {
        ("phi_alpha", "points"): len(pk),
        ("pressure", "p_vs_dz"): sum(1 for p in pk if p["p"] > 0 and p["dz"] > 0),
        ("f_dz", "f_vs_dz"): len(pk),
        ("overlap", "alpha"): sum(1 for p in pk if p["dz"] > 0 and p["mean_sq_overlap"] > 0),
        ("moduli", "K "): sum(1 for p in pk if p.get("K_used") and p["K_used"]["value"] is not None
                              and p["K_used"]["value"] > 0 and p["dz"] > 0),
        ("moduli", "mu "): sum(1 for p in pk if p.get("mu_used") and p["mu_used"]["value"] is not None
                               and p["mu_used"]["value"] > 0 and p["dz"] > 0),
        ("pressure", "fit"): sum(1 for g in doc["by_alpha"] if g["pressure_power_law"].get("t") is not None),
        ("f_dz", "line"): sum(1 for g in doc["by_alpha"] if g["f0"].get("f0") is not None),
    }
    for name, c in doc["across_alpha"].get("collapses", {}).items():
        if c.get("ok"):
            want[("collapse", name + " ")] = len(c["paths"])
    # every density-of-states group drawn once in dos and thrice (one per weight) in mode_weights
    for fig, per_group in (("dos", 1), ("mode_weights", 3)):
        drawn = len(figs.get(fig, {}))
        expected = per_group * sum(1 for g in dos.get("groups", []) if any(d and d > 0 for d in g["D"]))
        checked += 1
        if drawn != expected:
            errors.append(f"{fig}: {drawn} curves drawn, the analysis has {expected}")
    for (fig, prefix), n in want.items():
        got = count(fig, prefix)
        checked += 1
        if got != n:
            errors.append(f"{fig}: {got} points drawn for '{prefix.strip()}', the analysis has {n}")

    # the image files
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    import numpy as np

    images = 0
    for name in plotted["files"]:
        path = Path(args.plotdir) / name
        if not path.is_file():
            errors.append(f"{name}: listed but missing")
            continue
        if name.endswith(".png"):
            img = mpimg.imread(path)
            if img.size == 0 or float(np.var(img[..., :3])) <= 0.0:
                errors.append(f"{name}: blank image (pixel variance 0)")
            images += 1
        elif name.endswith(".pdf") and not path.read_bytes().startswith(b"%PDF"):
            errors.append(f"{name}: not a PDF")
    for fig in filter(None, args.require.split(",")):
        if f"{fig}.png" not in plotted["files"] or f"{fig}.pdf" not in plotted["files"]:
            errors.append(f"{fig}: required figure not drawn")

    print(f"check_plot: {checked} numbers compared, {images} PNG(s) checked, {len(plotted['notes'])} note(s)")
    for e in errors:
        print(f"check_plot: FAIL {e}")
    print("check_plot: ok" if not errors else f"check_plot: {len(errors)} failure(s)")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
