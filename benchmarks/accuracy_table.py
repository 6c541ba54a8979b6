#!/usr/bin/env python3
"""The analysis of benchmarks/accuracy.py's runs (`accuracy.py table`, described there): per scene the
reference, the ensemble statistics of every variant and their paired distances from it, the in-basin
shifts of the annealed variants, the issue's target per variant and scene, and the chart."""
import json
import math
import sys

from accuracy import ANNEALED_REF, BASELINE, ORDER, QUANTITIES, VARIANTS

def mean_err(v):
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, float("nan")
    return m, math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1) / len(v))


def load(path):
    """(scene, variant) -> {seed: row}, the last line of a seed winning; scene -> alpha."""
    by, alpha = {}, {}
    for line in open(path):
        if line.strip():
            r = json.loads(line)
            if r.get("error", "").startswith("stopped"):  # cut by the budget: not a run of the ensemble
                continue
            if "then" in VARIANTS.get(r["variant"], {}) and "status" in r and not r.get("stages"):
                r = {**r, "status": "error", "error": "bench_fire without then= (an older build): not annealed"}
            if r.get("stages"):  # annealed: the packing is the last stage's, and so is its status
                r["status_all_stages"], r["status"] = r.get("status"), r["stages"][-1]["status"]
            by.setdefault((r["scene"], r["variant"]), {})[r["seed"]] = r
            alpha[r["scene"]] = float(r["alpha"])
    return by, alpha


def converged_everywhere(rows):
    return rows and all(r.get("status") == "converged" for r in rows.values())


def usable(r, tol):
    """A reference run: converged, or (tol > 0) stopped by the cap or a stall with both residuals <= tol:
    the reference's runs reach their cap long after their z and p have settled (accuracy_cpu_here.md)."""
    return r.get("status") == "converged" or (tol > 0 and r.get("status") in ("not_converged", "stalled")
                                               and max(float(r["residual_force"]), float(r["residual_torque"])) <= tol)


def usable_everywhere(rows, tol):
    return rows and len(rows) >= 2 and all(usable(r, tol) for r in rows.values())


def capped_note(rows_list, tol):
    k = sum(r.get("status") != "converged" for rows in rows_list for r in rows.values())
    return f"; {k} capped run(s) with residuals <= {tol:g} included" if k else ""


def extrapolate(t1, v1, t2, v2, mode):
    """Linear in the angle through (t1, v1) and (t2, v2), t1 < t2, at 0 (mode smallest: v1)."""
    return v1 if mode == "smallest" else v1 - (v2 - v1) * t1 / (t2 - t1)


def reference_candidates(by, scene, mode, tol=0.0):
    """name -> (per seed {q: value}, where it comes from), in the order of preference: exact where it
    converged on every seed; two_point's direct runs at its two smallest angles that converged on every
    seed, extrapolated to 0; the annealed two_point's last two stages, extrapolated to 0. With tol > 0,
    "converged" also takes the capped runs whose residuals are below tol (usable)."""
    out = {}
    ex = by.get((scene, "exact"))
    if converged_everywhere(ex) and len(ex) >= 2:
        out["exact"] = ({s: {q: float(r[q]) for q in QUANTITIES} for s, r in ex.items()}, "exact", ["exact"])
    tp = sorted((float(VARIANTS[v]["theta"]), by[(scene, v)], v) for v in VARIANTS
                if v.startswith("two_point ") and "then" not in VARIANTS[v]
                and usable_everywhere(by.get((scene, v)), tol))
    if len(tp) >= 2:
        (t1, r1, n1), (t2, r2, n2) = tp[0], tp[1]
        out["direct"] = ({s: {q: extrapolate(t1, float(r1[s][q]), t2, float(r2[s][q]), mode) for q in QUANTITIES}
                          for s in r1 if s in r2},
                         f"two_point {t1:g}" + ("" if mode == "smallest" else f", {t2:g} extrapolated to 0")
                         + capped_note([r1] if mode == "smallest" else [r1, r2], tol),
                         [n1] if mode == "smallest" else [n1, n2])
    an = by.get((scene, ANNEALED_REF))
    # the stage before the last enters the extrapolation too: converged, or below tol where it says
    before_last = lambda st: st["status"] == "converged" or (tol > 0 and "residual_force" in st and max(
        float(st["residual_force"]), float(st["residual_torque"])) <= tol)
    if usable_everywhere(an, tol) and all(len(r["stages"]) >= 2 and before_last(r["stages"][-2]) for r in an.values()):
        ang = [float(x.split(":")[1]) for x in VARIANTS[ANNEALED_REF]["then"].split(",")][-2:]
        out["annealed"] = ({s: {q: extrapolate(ang[1], float(r["stages"][-1][q]), ang[0], float(r["stages"][-2][q]),
                                               mode) for q in QUANTITIES} for s, r in an.items()},
                           f"{ANNEALED_REF}: stages {ang[1]:g}" + ("" if mode == "smallest" else
                                                                  f", {ang[0]:g} extrapolated to 0")
                           + capped_note([an], tol), [ANNEALED_REF])
    return out


def reference(by, scene, mode, which="auto", tol=0.0):
    """(per seed {q: value}, where it comes from, the variants it is made of), and all candidates."""
    cands = reference_candidates(by, scene, mode, tol)
    pick = next(iter(cands), None) if which == "auto" else which if which in cands else None
    if pick is None:
        why = "no candidate" if which == "auto" else f"--ref {which}: not"
        return (None, f"none ({why} converged on every seed: exact; two_point at two angles; {ANNEALED_REF})",
                []), cands
    return cands[pick], cands


def scene_stats(by, scene, ref):
    """variant -> ensemble statistics of its converged runs, and paired distances from ref."""
    stats = {}
    for (sc, name), rows in by.items():
        if sc != scene:
            continue
        ok = {s: r for s, r in rows.items() if r.get("status") == "converged"}
        st = {"runs": len(rows), "converged": len(ok), "all": len(ok) == len(rows),
              "jobs": max(int(r.get("jobs", 1)) for r in rows.values())}
        if ok:
            for q in QUANTITIES + ["steps", "wall", "seconds", "energy_rel_error", "exact_residual_force",
                                   "exact_residual_torque"]:
                st[q] = mean_err([float(r[q]) for r in ok.values()])
            common = [s for s in ok if ref and s in ref]
            if common:
                st["seeds_paired"] = len(common)
                for q in QUANTITIES:
                    st["d_" + q] = mean_err([float(ok[s][q]) - ref[s][q] for s in common])
                    r0 = abs(mean_err([ref[s][q] for s in common])[0])
                    st["rel_" + q] = abs(st["d_" + q][0]) / r0 if r0 > 0 else float("nan")
        stats[name] = st
    return stats


def meets_target(st, base, sigma):
    """The issue's target for one variant on one scene: (verdict, reasons it fails)."""
    why = []
    if not st.get("all"):
        why.append(f"converged {st['converged']}/{st['runs']}")
    if "steps" in st and base and "steps" in base and st["steps"][0] > 1.5 * base["steps"][0]:
        why.append(f"steps {st['steps'][0] / base['steps'][0]:.2f}x")
    if "energy_rel_error" in st and st["energy_rel_error"][0] >= 1e-3:
        why.append(f"dE/E {100 * st['energy_rel_error'][0]:.2g} %")
    for q in ("z", "p"):
        if st.get("made_of_ref"):
            why.append(f"{q}: the reference is made of it")
        elif "d_" + q not in st:
            why.append(f"{q}: no reference")
        elif not abs(st["d_" + q][0]) <= sigma * st["d_" + q][1]:  # a nan error (one seed) fails
            d, e = st["d_" + q]
            why.append(f"{q} {abs(d) / e:.1f} se off" if e > 0 else f"{q} off by {d:+.3g} (one seed or no spread)")
    return not why, why


def fmt(st, q, digits=3):
    if q not in st:
        return "-"
    m, e = st[q]
    return f"{m:.{digits}g} +- {e:.2g}" if e == e else f"{m:.{digits}g}"


def table(a):
    by, alpha_of = load(a.inp)
    scenes = sorted(alpha_of, key=lambda s: (alpha_of[s], s))
    if not scenes:
        sys.exit(f"accuracy.py table: {a.inp} holds no finished run (runs cut by the budget are left out)")
    head = ("| variant | conv. | FIRE steps | x linear 0.1 | wall s (jobs) | dE/E_exact | exact res. F | "
            "exact res. tau | " + " | ".join(f"{q}: mean +- se (dist. +- se)" for q in QUANTITIES) + " |")
    lines = [f"Cost: FIRE steps (the same under any --jobs); wall seconds of the whole process beside them, "
             f"measured with `jobs` processes at once. Errors: seed-to-seed standard errors; distances paired "
             f"by seed. Target: steps <= 1.5x {BASELINE}'s, dE/E_exact < 0.1 %, |z - z_ref| and |p - p_ref| "
             f"within {a.sigma:g} standard errors.", ""]
    chart, verdicts, sources = {}, {}, {}
    for scene in scenes:
        (ref, source, made_of), cands = reference(by, scene, a.extrapolate, a.ref, a.ref_residual)
        stats = scene_stats(by, scene, ref)
        sources[scene] = source.split(" (")[0]
        base = stats.get(BASELINE)
        means = lambda rf: ", ".join(f"{q} = {fmt({q: mean_err([r[q] for r in rf.values()])}, q, 5)}"
                                     for q in QUANTITIES)
        lines += [f"### {scene}", "", f"Reference: {source}" + (f" ({len(ref)} seeds): {means(ref)}" if ref else "")]
        lines += [f"- candidate {k}, {c[1]} ({len(c[0])} seeds): {means(c[0])}" for k, c in cands.items()]
        lines += ["", head, "|---" * (8 + len(QUANTITIES)) + "|"]
        for name in [v for v in ORDER if v in stats]:
            st = stats[name]
            if name in made_of:  # its distance is the extrapolation's own step, not an independent test
                st["made_of_ref"] = True
            ratio = f"{st['steps'][0] / base['steps'][0]:.2f}" if base and "steps" in base and "steps" in st else "-"
            cells = [f"{fmt(st, q, 5)} ({fmt(st, 'd_' + q)})" for q in QUANTITIES]
            lines.append(f"| {name}{' (ref.)' if name in made_of else ''} | {st['converged']}/{st['runs']} | {fmt(st, 'steps')} | {ratio} | "
                         f"{fmt(st, 'wall')} ({st['jobs']}) | {fmt(st, 'energy_rel_error')} | "
                         f"{fmt(st, 'exact_residual_force')} | {fmt(st, 'exact_residual_torque')} | "
                         + " | ".join(cells) + " |")
            verdicts[(scene, name)] = meets_target(st, base, a.sigma)
            if "steps" in st:
                chart.setdefault(scene, []).append((name, st))
        lines += ["", f"(ref.): the reference is made of this variant, so its distance is not an independent test.", ""]
        lines += basin_lines(by, scene)
    lines += target_lines(scenes, verdicts, chart)
    open(a.md, "w").write("\n".join(lines) + "\n")
    print("\n".join(target_lines(scenes, verdicts, chart)))
    if a.png:
        draw(chart, a.png, sources)


def basin_lines(by, scene):
    """The annealed variants: per seed, the annealed packing's z, p minus its first rule's packing (the
    direct run of that rule on the same seed: the same trajectory), stage by stage."""
    out = []
    for name in [v for v in ORDER if "then" in VARIANTS[v] and (scene, v) in by]:
        first = next((v for v in VARIANTS if "then" not in VARIANTS[v] and
                      {k: x for k, x in VARIANTS[v].items()} == {k: x for k, x in VARIANTS[name].items() if k != "then"}),
                     None)
        if not first or (scene, first) not in by:
            continue
        start = {s: r for s, r in by[(scene, first)].items() if r.get("status") == "converged"}
        rows = {s: r for s, r in by[(scene, name)].items() if s in start and r.get("stages")}
        if not rows:
            continue
        out.append(f"In-basin shift, {name} against {first} ({len(rows)} seeds, paired):")
        for k, stage in enumerate(VARIANTS[name]["then"].split(",")):
            ok = [s for s, r in rows.items() if len(r["stages"]) > k and r["stages"][k]["status"] == "converged"]
            if ok:
                cells = [f"d{q} = {fmt({q: mean_err([r['stages'][k][q] - float(start[s][q]) for s, r in rows.items() if s in ok])}, q)}"
                         for q in QUANTITIES]
                out.append(f"- after {stage} ({len(ok)} converged): " + ", ".join(cells))
        out.append("")
    return out


def target_lines(scenes, verdicts, chart):
    names = [v for v in ORDER if any((s, v) in verdicts for s in scenes)]
    out = ["### The target, per scene", "",
           "| variant | " + " | ".join(scenes) + " |", "|---" * (1 + len(scenes)) + "|"]
    for v in names:
        cells = []
        for s in scenes:
            ok, why = verdicts.get((s, v), (False, ["not run"]))
            cells.append("**met**" if ok else "; ".join(why))
        out.append(f"| {v} | " + " | ".join(cells) + " |")
    out += ["", "Per scene, the fastest variant (FIRE steps) meeting the target; else the one with the "
            "smallest energy error among those within 1.5x the baseline's steps:", ""]
    for s in scenes:
        met = [(st["steps"][0], v) for v, st in chart.get(s, []) if verdicts[(s, v)][0]]
        if met:
            out.append(f"- {s}: **{min(met)[1]}** ({min(met)[0]:.0f} steps)")
            continue
        base = dict(chart.get(s, [])).get(BASELINE)
        fast = [(st["energy_rel_error"][0], v) for v, st in chart.get(s, []) if st.get("all") and base
                and st["steps"][0] <= 1.5 * base["steps"][0]]
        out.append(f"- {s}: none meets it" + (f"; within 1.5x the steps, {min(fast)[1]} has the smallest "
                                                f"energy error ({100 * min(fast)[0]:.2g} %)" if fast else ""))
    return out


def draw(chart, png, sources):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.ticker import NullFormatter
    except ImportError:
        print(f"accuracy.py: no matplotlib here: {png} not drawn (draw it from the jsonl elsewhere)", file=sys.stderr)
        return
    rows = [("rel_p", "d_p", "|p - p_ref| / p_ref"), ("abs_z", "d_z", "|z - z_ref|"),
            ("energy_rel_error", None, "|E_model - E_exact| / E_exact")]
    scenes = sorted(chart, key=lambda s: float(s.split()[0].split("=")[1]))
    fig, axes = plt.subplots(len(rows), len(scenes), figsize=(4.2 * len(scenes), 3.3 * len(rows)), squeeze=False)
    names = [v for v in ORDER if any(v == n for s in scenes for n, _ in chart[s])]
    colour = {v: f"C{i % 10}" for i, v in enumerate(names)}
    for col, scene in enumerate(scenes):
        pts = dict(chart[scene])
        for row, (key, dkey, label) in enumerate(rows):
            ax = axes[row][col]
            for name, st in pts.items():
                x, xe = st["steps"]
                if key == "energy_rel_error":
                    y, ye = st[key]
                elif dkey in st:
                    d, ye = st[dkey]
                    y = abs(d)
                    if key == "rel_p":
                        y, ye = st["rel_p"], ye * st["rel_p"] / abs(d) if d else float("nan")
                else:
                    continue
                mk = "o" if st.get("all") else "x"  # x: some seeds did not converge (their mean is biased)
                ax.errorbar(x, y, xerr=xe if xe == xe else None, yerr=ye if ye == ye else None, fmt=mk,
                            color=colour[name], capsize=3, label=name,
                            mfc="none" if st.get("made_of_ref") and key != "energy_rel_error" else None)
            if key != "energy_rel_error" and not any(dkey in st for st in pts.values()):
                ax.text(0.5, 0.5, "no reference", transform=ax.transAxes, ha="center", color="0.4")
            if BASELINE in pts:
                ax.axvline(1.5 * pts[BASELINE]["steps"][0], color="0.5", ls="--", lw=0.8)
            if key == "energy_rel_error":
                ax.axhline(1e-3, color="0.5", ls=":", lw=0.8)
                ax.set_yscale("log")
            else:
                ax.set_yscale("symlog", linthresh=1e-4 if key == "rel_p" else 1e-3)
                ax.set_ylim(bottom=0)
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(NullFormatter())
            ax.set_xlabel("FIRE steps to converge")
            ax.set_ylabel(label)
            if row == 0:
                ax.set_title(f"{scene}\nreference: {sources.get(scene, 'none')}", fontsize=8)
    axes[-1][-1].legend(fontsize=7)
    fig.suptitle("near-parallel rules against the exact geometry; error bars: seed-to-seed standard errors\n"
                 f"dashed: 1.5x the steps of {BASELINE}; dotted: 0.1 % energy error\n"
                 "x: not every seed converged (mean of the converged ones); hollow: the reference is made of it",
                 fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
