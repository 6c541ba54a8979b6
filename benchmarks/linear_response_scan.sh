#!/usr/bin/env bash
# Linear response against N (docs/linear_response.md; benchmarks/RESULTS_physics.md "Linear response
# against N"): per packing, the quasistatic protocols (bulk, shear: 8 strain steps each, a
# minimisation per step), the Hessian's moduli (sparse assembly + LU) and the dense spectrum,
# each timed by sc_jam itself (--json), with K and mu from both methods and the zero-mode count
# beside its prediction. One JSON line per packing in OUT_DIR/scan.jsonl, then a table.
#   bash benchmarks/linear_response_scan.sh BUILD_DIR OUT_DIR ALPHA PHI THREADS N...
# e.g. ... build /tmp/scan 4 0.66 1 320 640 1024
# MIN_BOX=2.1 relaxes scene.min_box_over_length (default 3) for long rods, where 3 l_max would
# need N > 4096 (the dense solver's limit): MIN_BOX=2.1 ... 20 0.30 1 1500. PROTOCOLS=hessian,spectrum
# leaves the quasistatic ones out (their columns then read -).
set -euo pipefail
sc_jam=$(realpath "${1:-build}")/tools/sc_jam/sc_jam
out=$2 alpha=$3 phi=$4 threads=$5
shift 5
mkdir -p "$out"
for n in "$@"; do
  cfg="$out/a${alpha}_n${n}.json"
  printf '{"scene":{"n":%s,"alpha":%s,"large_fraction":0,"phi":%s,"seed":1%s},"contact":{"near_parallel_rule":"smooth_theta"},"protocol":{"both_signs":true}}' \
    "$n" "$alpha" "$phi" "${MIN_BOX:+,\"min_box_over_length\":$MIN_BOX}" > "$cfg"
  "$sc_jam" "$cfg" --protocol "${PROTOCOLS:-bulk,shear,hessian,spectrum}" -o "$out/a${alpha}_n${n}.h5" -t "$threads" --json --quiet \
    | python3 -c 'import json,sys; r=json.load(sys.stdin); r["alpha"]=float(sys.argv[1]); print(json.dumps(r))' "$alpha" \
    | tee -a "$out/scan.jsonl"
done
python3 - "$out/scan.jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
print("| alpha | N | dofs | p | z | quasistatic s (bulk + shear) | K quasistatic | K Hessian | mu quasistatic | mu Hessian | Hessian s | spectrum s | zero modes (predicted) | negative | softest other |omega^2| |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    q, h = r["response"], r["response"]["hessian"]
    s = q.get("spectrum") or {"dofs": 5 * r["N"], "wall_seconds": float("nan"), "zero_modes": "-",
                              "predicted_zero_modes": "-", "negative_modes": "-", "softest_nonzero": float("nan")}
    b, sh = q.get("bulk"), q.get("shear")
    qs = f"{b['wall_seconds'] + sh['wall_seconds']:.1f}" if b and sh else "-"
    kq = f"{b['K']:.5g} +- {b['K_err']:.1g}" if b else "-"
    mq = f"{sh['mu']:.5g} +- {sh['mu_err']:.1g}" if sh else "-"
    print(f"| {r['alpha']:g} | {r['N']} | {s['dofs']} | {r['p']:.3g} | {r['z']:.3f} | "
          f"{qs} | {kq} | {h['K']:.5g} | {mq} | {h['mu']:.5g} | {h['wall_seconds']:.2f} | {s['wall_seconds']:.1f} | "
          f"{s['zero_modes']} ({s['predicted_zero_modes']}) | {s['negative_modes']} | {s['softest_nonzero']:.2g} |")
PY
