"""The spectrum figures of plot_analysis.py, from the JSON's density_of_states
(tools/sc_analyze/README.md, "density_of_states"):

  dos           D(omega) per aspect ratio (log-log), one curve per distance-to-jamming group
  mode_weights  the mean sliding, rotation and transverse weight of the modes in each omega bin,
                per aspect ratio (rows), one curve per distance-to-jamming group

Each function takes plot_analysis's recorder, output folder, list of written files and its
save function, so that this module needs nothing from plot_analysis itself. Series are named
"... group=I", I the index into density_of_states.groups, for check_plot.py to look them up.
"""

import math

import matplotlib.pyplot as plt

# (JSON key, panel title) in the order of the columns of mode_weights
WEIGHTS = (("weight_sliding", "sliding"), ("weight_rotation", "rotation"), ("weight_transverse", "transverse"))


def _groups(doc):
    """The groups of density_of_states with their index, by alpha; {} when there are none."""
    dos = doc.get("density_of_states") or {}
    by_alpha = {}
    for i, g in enumerate(dos.get("groups", [])):
        by_alpha.setdefault(round(float(g["alpha"]), 6), []).append((i, g))
    return dict(sorted(by_alpha.items()))


def _dz_key(g):
    return (bool(g["dz_positive"]), g["dz_min"] if g["dz_positive"] else 0.0)


def _dz_colors(doc):
    """One colour per distance-to-jamming group, the same in every panel: dark near jamming."""
    keys = sorted({_dz_key(g) for g in (doc.get("density_of_states") or {}).get("groups", [])})
    cmap = plt.get_cmap("plasma")
    n = max(len(keys) - 1, 1)
    return {k: cmap(0.85 * i / n) for i, k in enumerate(keys)}


def _dz_label(g):
    if not g["dz_positive"]:
        return rf"$\Delta z \leq 0$ ({g['n_packings']})"
    return rf"$\Delta z \in [{g['dz_min']:.2g}, {g['dz_max']:.2g})$ ({g['n_packings']})"


def _panels(n, width=4.5, height=4):
    ncols = min(n, 3)
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(width * ncols, height * nrows), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def fig_dos(doc, rec, outdir, written, save):
    groups = _groups(doc)
    if not groups:
        rec.note("dos: skipped (no packing with a usable /response/spectrum)")
        return
    centres = (doc["density_of_states"] or {})["omega_centres"]
    colors = _dz_colors(doc)
    fig, axes = _panels(len(groups))
    for ax, (alpha, gs) in zip(axes, groups.items()):
        for i, g in gs:
            # empty bins (D = 0) have no place on a log axis
            pts = [(c, d, e) for c, d, e in zip(centres, g["D"], g["D_err"]) if d is not None and d > 0]
            if not pts:
                rec.note(f"dos: group {i} (alpha {alpha:g}) has no bin with D > 0")
                continue
            x, y, err = (list(t) for t in zip(*pts))
            err = [float("nan") if e is None else e for e in err]
            ax.plot(x, y, "o-", ms=3, color=colors[_dz_key(g)], label=_dz_label(g))
            rec.add("dos", f"D alpha={alpha:g} group={i}", x, y, yerr=err)
            rec.data["dos"][f"D alpha={alpha:g} group={i}"]["group_paths"] = list(g["paths"])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"$\omega$ ($\sqrt{k_n/m}$)")
        ax.set_ylabel(r"$D(\omega)$")
        ax.set_title(f"α = {alpha:g}")
        ax.legend(fontsize=7, title="(packings)", title_fontsize=7)
    fig.suptitle("density of vibrational states (zero modes left out)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.96))  # rows of panels: keep each title clear of the axis above
    save(fig, outdir, "dos", written)


def fig_mode_weights(doc, rec, outdir, written, save):
    groups = _groups(doc)
    if not groups:
        rec.note("mode_weights: skipped (no packing with a usable /response/spectrum)")
        return
    centres = (doc["density_of_states"] or {})["omega_centres"]
    colors = _dz_colors(doc)
    fig, axes = plt.subplots(len(groups), len(WEIGHTS), figsize=(13, 3.6 * len(groups)), squeeze=False)
    for row, (alpha, gs) in zip(axes, groups.items()):
        for ax, (key, title) in zip(row, WEIGHTS):
            for i, g in gs:
                pts = [(c, w) for c, w in zip(centres, g[key]) if w is not None]  # null: a bin without modes
                if not pts:
                    continue
                x, y = (list(t) for t in zip(*pts))
                ax.plot(x, y, "o-", ms=3, color=colors[_dz_key(g)], label=_dz_label(g))
                rec.add("mode_weights", f"{key} alpha={alpha:g} group={i}", x, y)
            ax.set_xscale("log")
            ax.set_ylim(-0.02, 1.02)
            ax.set_xlabel(r"$\omega$")
            ax.set_ylabel(f"mean {title} weight")
            ax.set_title(f"α = {alpha:g}: {title}", fontsize=9)
        row[0].legend(fontsize=7)
    fig.suptitle("what the modes are made of: their weights on sliding, rotation, transverse motion", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.04 / len(groups)))
    save(fig, outdir, "mode_weights", written)

