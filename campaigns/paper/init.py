#!/usr/bin/env python3
"""State points of the paper campaign (backend cuda; not run on the CPU machines).

    python init.py --list     # print the state points and the box check, create nothing
    python init.py            # create the jobs (SCPACK_CAMPAIGN_ROOT=DIR: the project in DIR)
    python init.py --alphas 10,20,40 --seeds 1    # only those jobs (a first slice)
    python init.py --fixed-phi                    # the earlier campaign at 5 fixed phi per alpha

By default a job is a pressure ladder (docs/pressure_target.md): alpha x seed, started at
PHI_J (1 + 0.35) (above jamming; the search compresses where p is below the first target),
targets LADDER (two per decade down to 1e-7), one packing per rung, the protocols at every
rung with protocol.dgamma_rel = 0.01 (docs/moduli.md). No phi_J guess decides how close to
jamming a packing is: the pressure does. N as below, from the start phi and 10 % above it
(the room a first compression may need).

The fixed-phi campaign:
alpha 10, 15, 20, 30, 40; phi from near jamming to far above: phi_J(alpha) * (1 + eps) with
eps in EPS, phi_J an estimate (PHI_J below: ~4/alpha for long rods, the alpha = 10 value under
the small campaign's measurement that phi = 0.44 is still dz ~ 1.6 above jamming) to be
refined by a first pass; 4 seeds; N per alpha the smallest of N_CHOICES whose box is at least
3 rod lengths (the paper's rule, scene.min_box_over_length = 3) at the largest phi. Where even
the largest N of the range does not reach 3 (alpha 30 and 40 at the denser points), N is that
largest value and min_box_over_length is lowered to the ratio reached (rounded down to 0.05),
which --list prints; use N 8192+ there to keep 3.
"""

import argparse
import math
import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import scpack_flow  # noqa: E402

ALPHAS = [10.0, 15.0, 20.0, 30.0, 40.0]
PHI_J = {10.0: 0.40, 15.0: 0.29, 20.0: 0.225, 30.0: 0.155, 40.0: 0.118}
EPS = [0.02, 0.05, 0.10, 0.20, 0.35]
SEEDS = [1, 2, 3, 4]
LADDER = "1e-3:1e-7:2"
LADDER_START_EPS = 0.35
LADDER_DGAMMA_REL = 1e-2
N_CHOICES = [3072, 4096, 6144]
RULE = "smooth_theta:0.1"


def choose_n(alpha, phis):
    for n in N_CHOICES:
        if all(scpack_flow.box_over_length(alpha, phi, n) >= 3.0 and scpack_flow.min_image_ok(alpha, phi, n)
               for phi in phis):
            return n, 3.0
    n = N_CHOICES[-1]
    ratio = min(scpack_flow.box_over_length(alpha, phi, n) for phi in phis)
    return n, math.floor(ratio * 20) / 20


def statepoints(alphas=ALPHAS, seeds=SEEDS, rule=scpack_flow.rule_keys(RULE), fixed_phi=False):
    points = []
    if not fixed_phi:
        for alpha in alphas:
            phi = round(PHI_J[alpha] * (1 + LADDER_START_EPS), 4)
            n, min_box = choose_n(alpha, [phi, phi * 1.1])
            for seed in seeds:
                points.append(scpack_flow.make_statepoint(alpha=alpha, phi=phi, seed=seed, N=n,
                                                          min_box_over_length=min_box, backend="cuda",
                                                          protocol="bulk,shear", ladder=LADDER,
                                                          dgamma_rel=LADDER_DGAMMA_REL, **rule))
        return points
    for alpha in alphas:
        phis = [round(PHI_J[alpha] * (1 + e), 4) for e in EPS]
        n, min_box = choose_n(alpha, phis)
        for phi in phis:
            for seed in seeds:
                points.append(scpack_flow.make_statepoint(alpha=alpha, phi=phi, seed=seed, N=n,
                                                          min_box_over_length=min_box, backend="cuda",
                                                          protocol="bulk,shear", **rule))
    return points


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    scpack_flow.add_rule_argument(ap, RULE)
    ap.add_argument("--list", action="store_true", help="print the state points and create nothing")
    ap.add_argument("--fixed-phi", action="store_true", help="the earlier campaign at 5 fixed phi per alpha")
    ap.add_argument("--alphas", help="comma-separated subset of " + ",".join(f"{a:g}" for a in ALPHAS))
    ap.add_argument("--seeds", help="comma-separated subset of " + ",".join(map(str, SEEDS)))
    args = ap.parse_args()
    alphas = [float(a) for a in args.alphas.split(",")] if args.alphas else ALPHAS
    seeds = [int(s) for s in args.seeds.split(",")] if args.seeds else SEEDS
    bad = [a for a in alphas if a not in ALPHAS] + [s for s in seeds if s not in SEEDS]
    if bad:
        ap.error(f"not in the campaign: {bad} (alphas {ALPHAS}, seeds {SEEDS})")
    points = statepoints(alphas, seeds, scpack_flow.rule_keys(args.rule), args.fixed_phi)
    if args.list:
        for sp in points:
            r = scpack_flow.box_over_length(sp["alpha"], sp["phi"], sp["N"])
            print(f"alpha {sp['alpha']:4g}  phi {sp['phi']:.4f}  seed {sp['seed']}  N {sp['N']:5d}  "
                  f"edge/l_max {r:.2f}  min_box {sp['min_box_over_length']:.2f}  {sp['backend']}")
        print(f"{len(points)} state points")
        return
    import signac

    project = signac.init_project(os.environ.get("SCPACK_CAMPAIGN_ROOT", str(HERE)))
    for sp in points:
        project.open_job(sp).init()
    print(f"{project.path}: {len(points)} state points, {len(project)} jobs in the workspace")


if __name__ == "__main__":
    main()
