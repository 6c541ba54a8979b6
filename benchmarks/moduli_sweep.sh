#!/usr/bin/env bash
# The moduli table of benchmarks/RESULTS_physics.md ("Moduli"): K and mu near jamming against the
# response tolerance (dgamma 1e-5) and against dgamma (tolerance 1e-6), for the paper's blend
# and the C1 weight. One JSON line per run on stdout, then a table.
#   bash benchmarks/moduli_sweep.sh BUILD_DIR [N ALPHA PHI LARGE_FRACTION]
set -euo pipefail
B=${1:-build}/benchmarks/bench_moduli_omp
N=${2:-512}; A=${3:-4}; PHI=${4:-0.62}; LF=${5:-0.5}
out=$(mktemp)
for rule in smooth_theta linear_theta; do
  for tol in 1e-3 1e-4 1e-5 1e-6 1e-7; do "$B" "$N" "$A" "$PHI" $rule $tol 1e-5 "$LF" | tee -a "$out"; done
  for dg in 1e-6 3e-6 3e-5 1e-4; do "$B" "$N" "$A" "$PHI" $rule 1e-6 $dg "$LF" | tee -a "$out"; done
done
python3 - "$out" <<'PY'
import json, re, sys
# the driver prints nan for an error of a two-point fit: JSON's NaN for Python
rows = [json.loads(re.sub(r"-?nan", "NaN", l)) for l in open(sys.argv[1])]
print("| rule | residual_tol | dgamma | K | K err | n_fit | mu | mu err | n_fit | largest residual | FIRE steps (both) | s |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    b, s = r["bulk"], r["shear"]
    print(f"| {r['rule']} | {r['residual_tol']:g} | {r['dgamma']:g} | {b['modulus']:.6g} | {b['err']:.2g} | {b['n_fit']} | "
          f"{s['modulus']:.6g} | {s['err']:.2g} | {s['n_fit']} | {max(b['max_residual'], s['max_residual']):.1e} | "
          f"{b['fire_steps'] + s['fire_steps']} | {b['seconds'] + s['seconds']:.1f} |")
PY
rm -f "$out"
