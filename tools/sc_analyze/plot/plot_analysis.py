#!/usr/bin/env python3
"""Figures of an sc_analyze JSON (tools/sc_analyze/README.md documents the JSON).

    python plot_analysis.py analysis.json --plot DIR [--quiet]

Writes into DIR, for each figure whose data are in the JSON, NAME.png and NAME.pdf:

  phi_alpha       the (alpha, phi) state points coloured by z, with phi = 4/alpha and
                  phi = (1 + (alpha^2/4) / (alpha + 2/3))^-1
  end_fraction    z_e/z vs alpha (per packing, and the per-alpha mean +- its error) with the
                  random baseline 1/(1 + alpha)
  pressure        p vs z, and p vs dz (log-log) with the fitted p = prefactor dz^t per alpha
  f_dz            f vs dz with the fitted line f = f_0 + slope dz per alpha, and f_0(alpha)
                  with its error and the fitted f_0 = prefactor alpha^-x
  overlap         <delta^2> vs dz (log-log)
  moduli          K, mu and mu alpha^2 vs dz (log-log), with their standard errors
  collapse        the fitted scaling collapses: alpha^b <delta^2> and alpha^b_K K_hat_s vs
                  dz alpha^a, alpha^b mu vs dz, with (a, b) +- their bootstrap errors from the JSON
  dos             D(omega) per alpha (log-log), one curve per distance-to-jamming group
  mode_weights    the bin-averaged sliding, rotation and transverse weights of the modes vs omega
                  (these two only where packings have /response/spectrum: plot_spectrum.py)

One colour per alpha throughout. A figure (or a panel) whose data are missing is skipped with a
note on stderr, not an error. DIR/plotted.json records every array drawn (x, y, errors, and
the path of each point's packing), so that check_plot.py can compare it with the JSON.
Exit codes: 0 written (possibly with notes), 2 the JSON is unreadable or not an sc_analyze file.
"""

import argparse
import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# plot_spectrum.py lies beside this file, wherever this one is run from
if str(Path(__file__).resolve().parent) not in sys.path:
    sys.path.insert(0, str(Path(__file__).resolve().parent))
import plot_spectrum  # noqa: E402

FIGURES = ("phi_alpha", "end_fraction", "pressure", "f_dz", "overlap", "moduli", "collapse", "dos", "mode_weights")


def _num(x):
    """A JSON number as float (null -> nan)."""
    return float("nan") if x is None else float(x)


def _finite(*xs):
    return all(x is not None and math.isfinite(x) for x in xs)


class Recorder:
    """Keeps what was drawn: figure -> series name -> {x, y, xerr, yerr, paths}."""

    def __init__(self):
        self.data = {}
        self.notes = []

    def add(self, fig, name, x, y, yerr=None, paths=None, xerr=None):
        rec = {"x": [float(v) for v in x], "y": [float(v) for v in y]}
        if yerr is not None:
            rec["yerr"] = [None if not math.isfinite(v) else float(v) for v in yerr]
        if xerr is not None:
            rec["xerr"] = [None if not math.isfinite(v) else float(v) for v in xerr]
        if paths is not None:
            rec["paths"] = list(paths)
        self.data.setdefault(fig, {})[name] = rec

    def note(self, msg):
        self.notes.append(msg)


def alpha_colors(alphas):
    cmap = plt.get_cmap("viridis")
    alphas = sorted(set(alphas))
    n = max(len(alphas) - 1, 1)
    return {a: cmap(0.9 * i / n) for i, a in enumerate(alphas)}


def packings_by_alpha(doc):
    groups = {}
    for p in doc.get("packings", []):
        groups.setdefault(round(float(p["alpha"]), 6), []).append(p)
    return dict(sorted(groups.items()))


def _tidy_log_axes(fig):
    """Plain tick labels (0.6, 2, 0.01) on log axes; minor labels too where an axis spans
    less than a decade (otherwise matplotlib labels such axes 6x10^-1 or not at all)."""
    from matplotlib.ticker import FuncFormatter, NullFormatter

    fmt = FuncFormatter(lambda v, _: f"{v:g}")
    for ax in fig.axes:
        for axis, scale, lim in ((ax.xaxis, ax.get_xscale(), ax.get_xlim()), (ax.yaxis, ax.get_yscale(), ax.get_ylim())):
            if scale != "log" or lim[0] <= 0:
                continue
            axis.set_major_formatter(fmt)
            axis.set_minor_formatter(fmt if lim[1] / lim[0] < 10 else NullFormatter())
            axis.set_tick_params(which="minor", labelsize=7)


def _save(fig, outdir, name, written):
    _tidy_log_axes(fig)
    for ext in ("png", "pdf"):
        path = Path(outdir) / f"{name}.{ext}"
        fig.savefig(path, dpi=120 if ext == "png" else None, bbox_inches="tight")
        written.append(str(path))
    plt.close(fig)


def _select(pk, x_of, y_of, log_x=False, log_y=False):
    """(x, y, paths) of the packings whose x_of and y_of are finite numbers (> 0 on a log axis);
    a packing that lacks a field (or divides by zero) is left out."""
    xs, ys, paths = [], [], []
    for p in pk:
        try:
            x, y = x_of(p), y_of(p)
        except (KeyError, TypeError, ZeroDivisionError):
            continue
        if _finite(x, y) and (not log_x or x > 0) and (not log_y or y > 0):
            xs.append(x), ys.append(y), paths.append(p["path"])
    return xs, ys, paths


def _plot_packings(ax, rec, figure, series, sel, color, label=None, **style):
    """Draw one alpha's packings (a _select result) and record them; True when there were any."""
    x, y, paths = sel
    if not x:
        return False
    ax.plot(x, y, style.pop("fmt", "o"), color=color, label=label, **style)
    rec.add(figure, series, x, y, paths=paths)
    return True


def _errorbar(ax, x, y, yerr, color, label, marker="o", xerr=None):
    yerr_arr = None if yerr is None else np.array([0.0 if not math.isfinite(v) else v for v in yerr])
    xerr_arr = None if xerr is None else np.array([0.0 if not math.isfinite(v) else v for v in xerr])
    if (yerr_arr is not None and np.any(yerr_arr > 0)) or (xerr_arr is not None and np.any(xerr_arr > 0)):
        ax.errorbar(x, y, yerr=yerr_arr, xerr=xerr_arr, fmt=marker, color=color, label=label, capsize=3, ms=5)
    else:
        ax.plot(x, y, marker, color=color, label=label, ms=5)


def fig_phi_alpha(doc, rec, colors, outdir, written):
    pk = doc.get("packings", [])
    pts = [(p["alpha"], p["phi"], p["z"], p["path"]) for p in pk if _finite(p.get("alpha"), p.get("phi"), p.get("z"))]
    if not pts:
        rec.note("phi_alpha: skipped (no packing with alpha, phi and z)")
        return
    a, phi, z, paths = (list(t) for t in zip(*pts))
    fig, ax = plt.subplots(figsize=(6, 4.5))
    sc = ax.scatter(a, phi, c=z, cmap="plasma", s=40, edgecolors="k", linewidths=0.5, zorder=3)
    fig.colorbar(sc, ax=ax, label="z")
    rec.add("phi_alpha", "points", a, phi, paths=paths)
    rec.data["phi_alpha"]["points"]["z"] = [float(v) for v in z]
    amin, amax = max(min(a) * 0.7, 0.5), max(a) * 1.4
    grid = np.geomspace(amin, amax, 200)
    ax.plot(grid, np.minimum(4.0 / grid, 1.0), "k--", label=r"$\phi = 4/\alpha$")
    ax.plot(grid, 1.0 / (1.0 + (grid**2 / 4.0) / (grid + 2.0 / 3.0)), "k:",
            label=r"$\phi = [1 + (\alpha^2/4)/(\alpha + 2/3)]^{-1}$")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"aspect ratio $\alpha$")
    ax.set_ylabel(r"$\phi$")
    ax.set_ylim(min(phi) * 0.7, min(1.0, max(phi) * 1.3))
    ax.legend(fontsize=8)
    ax.set_title("state points")
    _save(fig, outdir, "phi_alpha", written)


def fig_end_fraction(doc, rec, colors, outdir, written):
    groups = packings_by_alpha(doc)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    drew = False
    for a, pk in groups.items():
        sel = _select(pk, lambda p: a, lambda p: p["z_e"] / p["z"])
        drew |= _plot_packings(ax, rec, "end_fraction", f"packings alpha={a:g}", sel, colors[a], fmt=".", alpha=0.5, ms=6)
    means = [(g["alpha"], g["end_fraction"]) for g in doc.get("by_alpha", [])
             if g.get("end_fraction") and _finite(g["end_fraction"].get("mean"))]
    for a, ef in means:
        _errorbar(ax, [a], [ef["mean"]], [_num(ef.get("err"))], colors.get(round(a, 6), "k"), f"α = {a:g}", "s")
        rec.add("end_fraction", f"mean alpha={a:g}", [a], [ef["mean"]], yerr=[_num(ef.get("err"))],
                paths=ef.get("paths"))
        drew = True
    if not drew:
        plt.close(fig)
        rec.note("end_fraction: skipped (no packing with z > 0)")
        return
    alphas = list(groups)
    grid = np.geomspace(max(min(alphas) * 0.7, 0.3), max(alphas) * 1.4, 100)
    ax.plot(grid, 1.0 / (1.0 + grid), "k--", label=r"random: $1/(1+\alpha)$")
    ax.set_xscale("log")
    ax.set_xlabel(r"$\alpha$")
    ax.set_ylabel(r"$z_e / z$")
    ax.legend(fontsize=8)
    ax.set_title("share of end contacts")
    _save(fig, outdir, "end_fraction", written)


def _fit_by_alpha(doc, key):
    return {round(float(g["alpha"]), 6): g.get(key) or {} for g in doc.get("by_alpha", [])}


def fig_pressure(doc, rec, colors, outdir, written):
    groups = packings_by_alpha(doc)
    fits = _fit_by_alpha(doc, "pressure_power_law")
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    drew = False
    for a, pk in groups.items():
        label = f"α = {a:g}"
        sel = _select(pk, lambda p: p["z"], lambda p: p["p"], log_y=True)
        drew |= _plot_packings(ax1, rec, "pressure", f"p_vs_z alpha={a:g}", sel, colors[a], label)
        sel = _select(pk, lambda p: p["dz"], lambda p: p["p"], log_x=True, log_y=True)
        if _plot_packings(ax2, rec, "pressure", f"p_vs_dz alpha={a:g}", sel, colors[a], label):
            x = sel[0]
            fit = fits.get(a, {})
            if _finite(fit.get("t"), fit.get("prefactor")):
                g = np.geomspace(min(x) / 1.2, max(x) * 1.2, 50)
                t_err = _num(fit.get("t_err"))
                ax2.plot(g, fit["prefactor"] * g ** fit["t"], "-", color=colors[a],
                         label=f"  t = {fit['t']:.2f} ± {t_err:.2f}")
                rec.add("pressure", f"fit alpha={a:g}", [fit["t"]], [fit["prefactor"]], yerr=[t_err])
            else:
                rec.note(f"pressure: no fit drawn at alpha {a:g} ({fit.get('reason', 'no fit in the JSON')})")
    if not drew:
        plt.close(fig)
        rec.note("pressure: skipped (no packing with p > 0)")
        return
    for ax in (ax1, ax2):
        ax.set_yscale("log")
        ax.set_ylabel("p")
        ax.legend(fontsize=8)
    ax1.set_xlabel("z")
    ax2.set_xscale("log")
    ax2.set_xlabel(r"$\Delta z = z - z_c$")
    ax1.set_title("pressure vs contact number")
    ax2.set_title(r"$p = p_0\, \Delta z^{t}$")
    _save(fig, outdir, "pressure", written)


def fig_f_dz(doc, rec, colors, outdir, written):
    groups = packings_by_alpha(doc)
    fits = _fit_by_alpha(doc, "f0")
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    drew = False
    for a, pk in groups.items():
        sel = _select(pk, lambda p: p["dz"], lambda p: p["f"])
        if not _plot_packings(ax1, rec, "f_dz", f"f_vs_dz alpha={a:g}", sel, colors[a], f"α = {a:g}"):
            continue
        x = sel[0]
        drew = True
        fit = fits.get(a, {})
        if _finite(fit.get("f0"), fit.get("slope")):
            g = np.linspace(0.0, max(x) * 1.1, 50)
            ax1.plot(g, fit["f0"] + fit["slope"] * g, "-", color=colors[a])
            rec.add("f_dz", f"line alpha={a:g}", [fit["f0"]], [fit["slope"]])
        else:
            rec.note(f"f_dz: no f_0 line at alpha {a:g} ({fit.get('reason', 'no fit in the JSON')})")
    if not drew:
        plt.close(fig)
        rec.note("f_dz: skipped (no packing with f and dz)")
        return
    ax1.set_xlabel(r"$\Delta z$")
    ax1.set_ylabel("f")
    ax1.set_xlim(left=0)
    ax1.legend(fontsize=8)
    ax1.set_title(r"$f = f_0 + s\, \Delta z$")
    f0s = [(a, f["f0"], _num(f.get("f0_err"))) for a, f in fits.items() if _finite(f.get("f0"))]
    if f0s:
        for a, f0, err in f0s:
            _errorbar(ax2, [a], [f0], [err], colors.get(a, "k"), f"α = {a:g}", "s")
        rec.add("f_dz", "f0_vs_alpha", [t[0] for t in f0s], [t[1] for t in f0s], yerr=[t[2] for t in f0s])
        law = (doc.get("across_alpha") or {}).get("f0_power_law") or {}
        if _finite(law.get("x"), law.get("prefactor")):
            g = np.geomspace(min(t[0] for t in f0s) / 1.2, max(t[0] for t in f0s) * 1.2, 50)
            ax2.plot(g, law["prefactor"] * g ** (-law["x"]), "k-",
                     label=f"$f_0 \\propto \\alpha^{{-x}}$, x = {law['x']:.2f} ± {_num(law.get('x_err')):.2f}")
            rec.add("f_dz", "f0_power_law", [law["x"]], [law["prefactor"]], yerr=[_num(law.get("x_err"))])
        else:
            rec.note(f"f_dz: no f_0(alpha) power law ({law.get('reason', 'not in the JSON')})")
        ax2.set_xscale("log")
        ax2.set_yscale("log")
        ax2.legend(fontsize=8)
    else:
        ax2.text(0.5, 0.5, "no fitted f_0", ha="center", va="center", transform=ax2.transAxes)
        rec.note("f_dz: f_0(alpha) panel empty (no alpha with a fitted f_0)")
    ax2.set_xlabel(r"$\alpha$")
    ax2.set_ylabel(r"$f_0$")
    ax2.set_title(r"$f_0(\alpha)$")
    _save(fig, outdir, "f_dz", written)


def fig_overlap(doc, rec, colors, outdir, written):
    groups = packings_by_alpha(doc)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    drew = False
    for a, pk in groups.items():
        sel = _select(pk, lambda p: p["dz"], lambda p: p["mean_sq_overlap"], log_x=True, log_y=True)
        drew |= _plot_packings(ax, rec, "overlap", f"alpha={a:g}", sel, colors[a], f"α = {a:g}")
    if not drew:
        plt.close(fig)
        rec.note("overlap: skipped (no packing with dz > 0 and <delta^2> > 0)")
        return
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$\Delta z$")
    ax.set_ylabel(r"$\langle \delta^2 \rangle$")
    ax.legend(fontsize=8)
    ax.set_title("mean squared overlap")
    _save(fig, outdir, "overlap", written)


def fig_moduli(doc, rec, colors, outdir, written):
    groups = packings_by_alpha(doc)
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    # the modulus each packing contributes (K_used, mu_used: the quasistatic fit, or the Hessian's
    # where the series did not converge or was not run; docs/analysis.md)
    panels = [("K", "K_used", "value", 0), ("mu", "mu_used", "value", 0), ("mu_alpha2", "mu_used", "value", 2)]
    drew_any = False
    for ax, (name, section, key, power) in zip(axes, panels):
        drew = False
        for a, pk in groups.items():
            sel = [p for p in pk if p.get(section) and _finite(p[section].get(key), p.get("dz"))
                   and p["dz"] > 0 and p[section][key] > 0]
            if not sel:
                continue
            scale = a**power
            x = [p["dz"] for p in sel]
            y = [p[section][key] * scale for p in sel]
            err = [_num(p[section].get("err")) * scale for p in sel]
            _errorbar(ax, x, y, err, colors[a], f"α = {a:g}")
            rec.add("moduli", f"{name} alpha={a:g}", x, y, yerr=err, paths=[p["path"] for p in sel])
            drew = drew_any = True
        label = {"K": "K", "mu": r"$\mu$", "mu_alpha2": r"$\mu\, \alpha^2$"}[name]
        if drew:
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.legend(fontsize=8)
        else:
            ax.text(0.5, 0.5, f"no {name}", ha="center", va="center", transform=ax.transAxes)
            rec.note(f"moduli: panel {name} empty (no packing with {name} > 0 and dz > 0)")
        ax.set_xlabel(r"$\Delta z$")
        ax.set_ylabel(label)
        ax.set_title(label + r" vs $\Delta z$")
    if not drew_any:
        plt.close(fig)
        rec.note("moduli: skipped (no packing with a fitted K or mu)")
        return
    _save(fig, outdir, "moduli", written)


# (collapse name, label of the quantity, the quantity of a packing record)
COLLAPSES = (
    ("overlap", r"\langle \delta^2 \rangle", lambda p: p.get("mean_sq_overlap")),
    ("K_hat_s", r"\hat K_s", lambda p: p.get("K_hat_s")),
    ("mu_alpha2", r"\mu", lambda p: (p.get("mu_used") or {}).get("value")),
)


def _pm(v, e):
    return f"{v:.3g}" if e is None or not math.isfinite(_num(e)) else f"{v:.3g} ± {_num(e):.2g}"


def fig_collapse(doc, rec, colors, outdir, written):
    collapses = doc.get("across_alpha", {}).get("collapses", {})
    groups = packings_by_alpha(doc)
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    drew_any = False
    for ax, (name, label, quantity) in zip(axes, COLLAPSES):
        c = collapses.get(name)
        if not c or not c.get("ok"):
            why = (c or {}).get("reason", "not in the analysis")
            ax.text(0.5, 0.5, f"no collapse:\n{why}", ha="center", va="center", transform=ax.transAxes, fontsize=8)
            rec.note(f"collapse: panel {name} empty ({why})")
            continue
        a, b = float(c["a"]), float(c["b"])
        used = set(c["paths"])
        for al, pk in groups.items():
            sel = [p for p in pk if p["path"] in used]
            if not sel:
                continue
            x = [p["dz"] * al**a for p in sel]
            y = [quantity(p) * al**b for p in sel]
            ax.plot(x, y, "o", color=colors[al], label=f"α = {al:g}")
            rec.add("collapse", f"{name} alpha={al:g}", x, y, paths=[p["path"] for p in sel])
        rec.add("collapse", f"exponents {name}", [a], [b])
        drew_any = True
        ax.set_xscale("log")
        ax.set_yscale("log")
        xl = r"$\Delta z$" if c.get("a_fixed") else r"$\Delta z\, \alpha^{a}$"
        ax.set_xlabel(xl)
        ax.set_ylabel(r"$\alpha^{b}\, " + label + "$")
        title = ("a = " + (f"{a:g} (fixed)" if c.get("a_fixed") else _pm(a, c.get("a_err")))
                 + ", b = " + _pm(b, c.get("b_err")))
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=8)
    if not drew_any:
        plt.close(fig)
        rec.note("collapse: skipped (no collapse in the analysis)")
        return
    _save(fig, outdir, "collapse", written)


def plot_analysis(doc, outdir):
    """Draw every figure of an sc_analyze document into outdir; return (recorder, files written)."""
    Path(outdir).mkdir(parents=True, exist_ok=True)
    rec = Recorder()
    written = []
    colors = alpha_colors(round(float(p["alpha"]), 6) for p in doc.get("packings", []))
    for fn in (fig_phi_alpha, fig_end_fraction, fig_pressure, fig_f_dz, fig_overlap, fig_moduli, fig_collapse):
        fn(doc, rec, colors, outdir, written)
    for fn in (plot_spectrum.fig_dos, plot_spectrum.fig_mode_weights):
        fn(doc, rec, outdir, written, _save)
    out = {"source": doc.get("_source"), "figures": rec.data, "notes": rec.notes,
           "files": [Path(w).name for w in written]}
    with open(Path(outdir) / "plotted.json", "w") as f:
        json.dump(out, f, indent=1)
    return rec, written


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("analysis", help="the JSON sc_analyze wrote")
    ap.add_argument("--plot", required=True, metavar="DIR", help="folder for the PNG, PDF and plotted.json files")
    ap.add_argument("--quiet", action="store_true", help="no list of files written")
    args = ap.parse_args(argv)
    try:
        with open(args.analysis) as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        print(f"plot_analysis: cannot read {args.analysis}: {e}", file=sys.stderr)
        return 2
    if doc.get("format") != "scpack-analysis":
        print(f"plot_analysis: {args.analysis}: not an sc_analyze file (format {doc.get('format')!r})", file=sys.stderr)
        return 2
    doc["_source"] = str(args.analysis)
    rec, written = plot_analysis(doc, args.plot)
    for n in rec.notes:
        print(f"plot_analysis: note: {n}", file=sys.stderr)
    if not args.quiet:
        for w in written:
            print(f"written: {w}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
