#!/usr/bin/env bash
# sc_jam's target pressures end to end (docs/pressure_target.md): a two-rung ladder writes one
# complete packing per rung (p within pressure.rel_tol of its target, /pressure recorded, read
# back by sc_analyze and by --from), a single target writes output.path, --from brings a rung
# to a new target, --from with --protocol alone does not run the stored search again, and bad
# targets (not positive, NaN, not descending, below pressure.phi_min) exit 2 with one line
# naming the key and nothing written.
set -u
sc_jam=$1 sc_analyze=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
# alpha 4, N 256, one diameter: the smallest box that keeps the minimum image down to jamming
printf '{"scene":{"n":256,"alpha":4,"large_fraction":0,"phi":0.64,"seed":1,"min_box_over_length":2}}' > cfg.json
# p of each rung from the JSON summary against its target (python3: only the standard library)
check_rungs() { # SUMMARY.json NRUNGS
  python3 - "$1" "$2" <<'PY' || fail "rungs of $1: see above"
import json, sys
s = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
r = s["rungs"]
assert len(r) == int(sys.argv[2]), f"{len(r)} rungs"
for x in r:
    assert x["reached"], x
    assert abs(x["p"] - x["target"]) <= 0.02 * x["target"], x
for a, b in zip(r, r[1:]):
    assert b["phi"] < a["phi"] and b["p"] < a["p"], (a, b)
PY
}

"$sc_jam" cfg.json --target-p 1e-3:1e-4:1 -o lad.h5 -t 2 --json > lad.json 2> lad.err || fail "ladder exit $? ($(cat lad.err))"
check_rungs lad.json 2
[[ -e lad.h5 ]] && fail "a ladder wrote output.path itself"
for f in lad.rung00.h5 lad.rung01.h5; do
  for d in pressure/target pressure/p pressure/phi pressure/targets pressure/trial_p pressure/trial_verdict observables/p run/steps; do
    h5ls "$f/$d" > /dev/null 2>&1 || fail "$f lacks /$d"
  done
done
"$sc_analyze" lad.rung00.h5 lad.rung01.h5 -o an.json -q || fail "sc_analyze on the rungs: exit $?"

# one target: output.path
"$sc_jam" cfg.json --target-p 6e-4 -o one.h5 -t 2 --json > one.json 2> one.err || fail "single target exit $? ($(cat one.err))"
check_rungs one.json 1
[[ -f one.h5 ]] || fail "a single target did not write output.path"

# --from a rung to a lower target; the input untouched
sum=$(md5sum lad.rung01.h5)
"$sc_jam" --from lad.rung01.h5 --target-p 5e-5 -o from.h5 -t 2 --json > from.json 2> from.err || fail "--from exit $? ($(cat from.err))"
check_rungs from.json 1
[[ "$(md5sum lad.rung01.h5)" == "$sum" ]] || fail "--from modified its input"
# --from with protocols only: a response copy, no search (the stored targets are not run again)
"$sc_jam" --from lad.rung01.h5 --protocol bulk -o resp.h5 -t 2 > resp.txt 2>&1 || fail "--from --protocol exit $? ($(cat resp.txt))"
grep -q "pressure search" resp.txt && fail "--from --protocol ran the stored search again"
h5ls resp.h5/response/bulk/K > /dev/null 2>&1 || fail "resp.h5 lacks /response/bulk/K"

expect_bad() { # NAME EXPECTED-SUBSTRING ARGS...
  local name=$1 want=$2; shift 2
  rm -f bad.h5 bad.rung*.h5
  "$sc_jam" "$@" -o bad.h5 -t 2 > bad.out 2> bad.err; local rc=$?
  if [[ $rc -ne 2 ]]; then fail "$name: exit $rc, expected 2 ($(cat bad.err))"
  elif ! grep -q -- "$want" bad.err; then fail "$name: message '$(cat bad.err)' lacks '$want'"
  elif [[ $(wc -l < bad.err) -ne 1 ]]; then fail "$name: more than one line on stderr: $(cat bad.err)"; fi
  ls bad.h5 bad.rung*.h5 > /dev/null 2>&1 && fail "$name: a file was written"
}
expect_bad zero "--target-p" cfg.json --target-p 0
expect_bad negative "--target-p" cfg.json --target-p -1e-3
expect_bad nan "--target-p" cfg.json --target-p nan
expect_bad ascending "must descend" cfg.json --target-p 1e-4,1e-3
expect_bad ladder_syntax "FROM:TO:PER_DECADE" cfg.json --target-p 1e-3:1e-4
printf '{"scene":{"n":256,"alpha":4,"large_fraction":0,"phi":0.64,"seed":1,"min_box_over_length":2},"pressure":{"targets":"1e-3,1e-3"}}' > rep.json
expect_bad repeated "pressure.targets" rep.json
printf '{"scene":{"n":256,"alpha":4,"large_fraction":0,"phi":0.64,"seed":1,"min_box_over_length":2},"pressure":{"phi_min":0.62}}' > lim.json
expect_bad phi_limit "pressure.phi_min" lim.json --target-p 1e-5

[[ $fails -eq 0 ]] && echo "pressure.sh: all passed"
exit $((fails > 0))
