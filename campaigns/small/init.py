#!/usr/bin/env python3
"""Create the state points of the small scpack campaign (one signac job each).

    python init.py            # the small campaign on pressure ladders: alpha 4, 6, 10; 2 seeds; N ~ 1000;
                              # the linear response (hessian) at every rung
    python init.py --protocol bulk,shear,hessian --backend cuda   # the same with the quasistatic
                              # protocols too, or on a GPU machine
    python init.py --fixed-phi   # the earlier campaign: alpha 4, 6, 10; 3 phi each; 2 seeds
    python init.py --tiny     # a CI-sized campaign (alpha 2 and 4, N 256-384, 3 phi, one seed), < 1 min
    python init.py --list     # print the state points, create nothing

SCPACK_TINY=1 is the same as --tiny; SCPACK_CAMPAIGN_ROOT=DIR puts the project (its workspace/)
in DIR instead of this folder. Running it again adds only the state points that are missing.

The box rule. sc_jam requires the cubic edge to be at least scene.min_box_over_length times the
longest cylinder length alpha * 1.4 (the paper's 3). At alpha 4 N = 1000 and at alpha 6
N = 1080 meet it at every phi here (edge / l_max >= 3.0). At alpha 10 it would need N ~ 2100 (twice the time), so
the small campaign runs N = 1100 with min_box_over_length = 2.2 (edge / l_max = 2.31-2.47; N =
1000 fails sc_jam's minimum-image limit at phi 0.51): a
finite-size compromise for a quick campaign, recorded in the state point; campaigns/paper keeps
3. The tiny campaign relaxes it to 2.0 (alpha 4, N 384: edge / l_max ~ 2.8); its N is the
smallest that passes sc_jam's minimum-image limit edge / 2 > l_max + d_max + skin.
"""

import argparse
import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import scpack_flow  # noqa: E402

RULE = "smooth_theta:0.1"  # docs/moduli.md: smooth_theta

# alpha: (N, min_box_over_length, phi values). phi_J (N = 1000, smooth_theta, measured): see
# campaigns/README.md; the phi are chosen above it, from moderately close to far above.
SMALL = {
    4.0: (1000, 3.0, [0.64, 0.67, 0.71]),
    6.0: (1080, 3.0, [0.56, 0.60, 0.64]),
    10.0: (1100, 2.2, [0.44, 0.47, 0.51]),
}
SMALL_SEEDS = [1, 2]

TINY = {
    2.0: (256, 2.0, [0.72, 0.74, 0.76]),
    4.0: (384, 2.0, [0.66, 0.68, 0.70]),
}
TINY_SEEDS = [1]


# Ladders (docs/pressure_target.md): alpha: (N, min_box_over_length, start phi, ladder). No
# phi_J guess: the start only has to be above jamming (p above the first target, else the
# search compresses) and inside the box rule; each rung is a packing at a target pressure, two
# per decade from the first target down to 1e-6. alpha 10's first target is 3e-3: p = 1e-2
# needs phi ~ 0.52 there, near N = 1100's minimum-image limit.
LADDER = {
    4.0: (1000, 3.0, 0.70, "1e-2:1e-6:2"),
    6.0: (1080, 3.0, 0.62, "1e-2:1e-6:2"),
    10.0: (1100, 2.2, 0.50, "3e-3:1e-6:2"),
}
LADDER_DGAMMA_REL = 1e-2  # protocol.dgamma_rel: the strain step follows p / K_aff (docs/moduli.md)
# The response at every rung: the linear response (docs/linear_response.md), one sparse solve
# per rung; the quasistatic protocols' steps stop converging near jamming (issue 24's
# measurements: 100,000-step caps from p ~ 3e-4 on). --protocol bulk,shear,hessian adds them.
LADDER_PROTOCOL = "hessian"


def statepoints(tiny, rule=scpack_flow.rule_keys(RULE), fixed_phi=False, protocol=LADDER_PROTOCOL, backend="omp"):
    if not tiny and not fixed_phi:
        points = []
        for alpha, (N, min_box, phi, ladder) in LADDER.items():
            assert scpack_flow.box_over_length(alpha, phi, N) >= min_box, (alpha, phi, N)
            assert scpack_flow.min_image_ok(alpha, phi, N), ("minimum image", alpha, phi, N)
            for seed in SMALL_SEEDS:
                points.append(scpack_flow.make_statepoint(alpha=alpha, phi=phi, seed=seed, N=N,
                                                          min_box_over_length=min_box, backend=backend,
                                                          protocol=protocol, ladder=ladder,
                                                          dgamma_rel=LADDER_DGAMMA_REL, **rule))
        return points
    table, seeds = (TINY, TINY_SEEDS) if tiny else (SMALL, SMALL_SEEDS)
    points = []
    for alpha, (N, min_box, phis) in table.items():
        for phi in phis:
            ratio = scpack_flow.box_over_length(alpha, phi, N)
            assert ratio >= min_box, (alpha, phi, N, ratio, min_box)
            assert scpack_flow.min_image_ok(alpha, phi, N), ("minimum image", alpha, phi, N)
            for seed in seeds:
                points.append(scpack_flow.make_statepoint(alpha=alpha, phi=phi, seed=seed, N=N,
                                                          min_box_over_length=min_box, backend="omp",
                                                          protocol="bulk,shear", **rule))
    return points


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tiny", action="store_true", default=os.environ.get("SCPACK_TINY", "") not in ("", "0"),
                    help="the CI-sized campaign (also SCPACK_TINY=1)")
    scpack_flow.add_rule_argument(ap, RULE)
    ap.add_argument("--fixed-phi", action="store_true", help="the earlier campaign at fixed phi (3 per alpha)")
    ap.add_argument("--list", action="store_true", help="print the state points and create nothing")
    ap.add_argument("--protocol", default=LADDER_PROTOCOL,
                    help=f"the ladders' protocols at every rung (default {LADDER_PROTOCOL}; e.g. bulk,shear,hessian)")
    ap.add_argument("--backend", default="omp", help="the ladders' sc_jam backend (omp; cuda on a GPU machine)")
    ap.add_argument("--alphas", default=None, help="only these alphas, comma-separated (e.g. 6,10)")
    args = ap.parse_args()
    points = statepoints(args.tiny, scpack_flow.rule_keys(args.rule), args.fixed_phi, args.protocol, args.backend)
    if args.alphas:
        keep = {float(a) for a in args.alphas.split(",")}
        points = [sp for sp in points if sp["alpha"] in keep]
    if args.list:
        for sp in points:
            print(sp)
        print(f"{len(points)} state points")
        return
    import signac

    root = os.environ.get("SCPACK_CAMPAIGN_ROOT", str(HERE))
    project = signac.init_project(root)
    new = 0
    for sp in points:
        job = project.open_job(sp)
        if job not in project:
            new += 1
        job.init()
    print(f"{project.path}: {len(points)} state points ({new} new), {len(project)} jobs in the workspace")


if __name__ == "__main__":
    main()
