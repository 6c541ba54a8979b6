#!/usr/bin/env python3
"""Our campaign's numbers beside the paper's: one markdown table from sc_analyze's JSON.

    python campaigns/compare_paper.py results/analysis.json [--md results/comparison.md]

Every "ours" number is either a field of the analysis (sc_analyze's fits, with their errors and
the packings behind them) or, where sc_analyze has no such fit, a line fitted here to its
per-packing numbers by the same least squares (`fit` below; marked "(here)"): the plateau K_0 ~
alpha^-y through the lowest-dz packing of each alpha, the slope of K vs dz, the mean of
mu alpha^2 / dz, and z_e/z ~ alpha^-w. The paper's numbers are the ones its text states (it
gives no error bars); where it gives none, the cell says what it shows instead.
"""

import argparse
import json
import math
import sys


def fit(xs, ys):
    """Least-squares line y = c + m x: (m, m_err, c, n); m_err None below 3 points."""
    n = len(xs)
    if n < 2:
        return None
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    if sxx == 0:
        return None
    m = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    c = my - m * mx
    err = None
    if n > 2:
        ss = sum((y - c - m * x) ** 2 for x, y in zip(xs, ys))
        err = math.sqrt(ss / (n - 2) / sxx)
    return m, err, c, n


def pm(v, e, digits=3):
    if v is None:
        return "-"
    s = f"{v:.{digits}g}"
    return s + (f" ± {e:.2g}" if e is not None else " (no error: 2 points)")


def K_of(p):
    """The packing's K as sc_analyze uses it (K_used: the quasistatic fit, or the Hessian's)."""
    return (p.get("K_used") or {}).get("value")


def mu_of(p):
    return (p.get("mu_used") or {}).get("value")


def rows(an):
    out = []
    packs = an.get("packings", [])
    by_alpha = an.get("by_alpha", [])
    alphas = [g["alpha"] for g in by_alpha]
    n_used = len(packs)
    out.append(("packings analysed", f"{n_used} at alpha " + ", ".join(f"{a:g}" for a in alphas),
                "alpha 10-40, several phi; N not stated per alpha", ""))

    f0 = an.get("across_alpha", {}).get("f0_power_law", {})
    out.append(("f_0 ~ alpha^-x: x", pm(f0.get("x"), f0.get("x_err")) + f" ({f0.get('n', 0)} alphas)",
                "2 (the line of its Fig. 3C inset)", "sc_analyze `across_alpha.f0_power_law`"))
    for g in by_alpha:
        f = g.get("f0", {})
        out.append((f"f_0 at alpha {g['alpha']:g}", pm(f.get("f0"), f.get("f0_err")) + f" ({f.get('n', 0)} packings)",
                    "read off its Fig. 3C inset only", "`by_alpha[].f0`"))

    col = an.get("across_alpha", {}).get("collapses", {})
    paper = {"overlap": ("a = 3, b = 3", "<delta^2> alpha^b vs dz alpha^a"),
             "K_hat_s": ("a = 3, b_K = 0.9", "K_hat_s alpha^b vs dz alpha^a"),
             "mu_alpha2": ("b = 2 (mu alpha^2 = dz)", "mu alpha^b vs dz, a fixed 0")}
    for key, (pv, what) in paper.items():
        c = col.get(key, {})
        if c.get("ok"):
            a = "a fixed 0" if c.get("a_fixed") else "a = " + pm(c.get("a"), c.get("a_err"), 2)
            b = "b = " + pm(c.get("b"), c.get("b_err"), 2)
            edge = ", a at the search edge" if c.get("a_at_edge") else ""
            ours = f"{a}, {b} ({c.get('points', 0)} packings, {c.get('groups', 0)} alphas{edge})"
        else:
            ours = "no collapse: " + str(c.get("reason", "not computed"))
        if c.get("ok") and c.get("rms_log_residual") is not None:
            ours += f"; rms log residual {c['rms_log_residual']:.3g} over {c.get('overlapping_points', 0)} overlapping points"
        q = c.get("at_paper_exponents")
        if q:
            at = (f"rms log residual {q['rms_log_residual']:.3g} over {q.get('overlapping_points', 0)} overlapping points"
                  if q.get("ok") else "undefined: " + str(q.get("reason", "")))
            ours += f"; at the paper's a = {q['a']:g}, b = {q['b']:g}: {at}"
        ranges = c.get("dz_range") or []
        if ranges:
            ours += "; dz covered: " + ", ".join(
                f"alpha {r['alpha']:g}: {r['dz_min']:.3g}-{r['dz_max']:.3g} ({r['packings']})" for r in ranges)
        out.append((f"collapse {what}", ours, pv, f"`across_alpha.collapses.{key}`"))

    for g in by_alpha:
        t = g.get("pressure_power_law", {})
        out.append((f"p ~ dz^t at alpha {g['alpha']:g}: t", pm(t.get("t"), t.get("t_err")) + f" ({t.get('n', 0)} packings)",
                    "t shifts from ~1.5 to ~1 (alpha 40: p ~ dz)", "`by_alpha[].pressure_power_law`"))

    # K near jamming: the plateau K_0 ~ alpha^-3 (-2.9); K = 0.0015 dz far above
    k0 = []
    for g in by_alpha:
        # K > 0 only: a packing at the edge of its stability (a jump rung) can have K <= 0
        ps = [p for p in packs if round(p["alpha"], 6) == round(g["alpha"], 6) and (K_of(p) or 0) > 0
              and p.get("dz") is not None]
        if ps:
            low = min(ps, key=lambda p: p["dz"])
            k0.append((g["alpha"], K_of(low), low["dz"]))
            out.append((f"K at the lowest dz, alpha {g['alpha']:g}", f"{K_of(low):.3g} at dz {low['dz']:.2f}"
                        f" ({low['K_used']['source']})",
                        "plateau K_0, read off its Fig. 6A only", "packings[].K_used (here)"))
    if len(k0) >= 2:
        r = fit([math.log(a) for a, _, _ in k0], [math.log(k) for _, k, _ in k0])
        if r:
            out.append(("K_0 ~ alpha^-y through those: y", pm(-r[0], r[1]) + f" ({r[3]} alphas)",
                        "y ≈ 3 (2.9)", "(here)"))
    withk = [p for p in packs if K_of(p) is not None and p.get("dz") is not None]
    if len(withk) >= 2:
        r = fit([p["dz"] for p in withk], [K_of(p) for p in withk])
        if r:
            out.append(("slope of K vs dz, all packings", pm(r[0], r[1]) + f" ({r[3]} packings)",
                        "0.0015 (its line K = 0.0015 dz, large dz)", "(here)"))
    withmu = [p for p in packs if mu_of(p) is not None and (p.get("dz") or 0) > 0]
    if withmu:
        v = [mu_of(p) * p["alpha"] ** 2 / p["dz"] for p in withmu]
        m = sum(v) / len(v)
        e = (math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1) / len(v)) if len(v) > 1 else None)
        out.append(("mean of mu alpha^2 / dz", pm(m, e) + f" ({len(v)} packings)", "1 (its line mu alpha^2 = dz)", "(here)"))
    ze = [(g["alpha"], g["end_fraction"]["mean"]) for g in by_alpha
          if g.get("end_fraction", {}).get("mean") and g["alpha"] > 0]
    if len(ze) >= 2:
        r = fit([math.log(a) for a, _ in ze], [math.log(v) for _, v in ze])
        if r:
            out.append(("z_e/z ~ alpha^-w: w", pm(-r[0], r[1]) + f" ({r[3]} alphas)",
                        "≈ 2 (random cap area: 1)", "`by_alpha[].end_fraction` (here)"))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("analysis")
    ap.add_argument("--md", help="write the table there as well as to stdout")
    a = ap.parse_args()
    try:
        with open(a.analysis) as f:
            an = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"compare_paper.py: {a.analysis}: {e}")
    if an.get("format") != "scpack-analysis":
        sys.exit(f"compare_paper.py: {a.analysis}: format {an.get('format')!r}, expected 'scpack-analysis'")
    lines = ["| quantity | ours | paper | source of ours |", "|---|---|---|---|"]
    lines += [f"| {q} | {o} | {p} | {s} |" for q, o, p, s in rows(an)]
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if a.md:
        with open(a.md, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
