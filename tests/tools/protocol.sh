#!/usr/bin/env bash
# sc_jam's quasistatic protocols end to end: jam + bulk,shear in one run; --from on the written
# packing gives the same series and fits bit for bit (same backend and threads) and leaves the
# input untouched; the linear response and the spectrum from the same start; bad --from inputs
# exit 2 with a message naming the file and write nothing.
set -u
sc_jam=$1 work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
# the C1 weight: this scene's linear blend floors above the response tolerance (docs/moduli.md)
printf '{"scene":{"n":128,"alpha":2,"large_fraction":0,"phi":0.75},"contact":{"near_parallel_rule":"smooth_theta"}}' > cfg.json

"$sc_jam" cfg.json --protocol bulk,shear -o jam.h5 -t 1 > jam.txt 2>&1 || fail "jam + protocols exit $? ($(cat jam.txt))"
grep -q "bulk: K " jam.txt || fail "summary lacks K: $(cat jam.txt)"
grep -q "shear: mu " jam.txt || fail "summary lacks mu"
for d in bulk/K bulk/K_err bulk/K_s bulk/K_s_err bulk/n_fit bulk/p bulk/P shear/mu shear/mu_err shear/mu_s shear/sigma shear/strain; do
  h5ls "jam.h5/response/$d" > /dev/null 2>&1 || fail "jam.h5 lacks /response/$d"
done
sum_before=$(md5sum jam.h5)
"$sc_jam" --from jam.h5 --protocol bulk,shear -o from.h5 -t 1 --json > from.json 2> from.err || fail "--from exit $? ($(cat from.err))"
[[ "$(md5sum jam.h5)" == "$sum_before" ]] || fail "--from modified its input"
grep -q '"K":' from.json || fail "--from summary lacks K: $(cat from.json)"
for g in bulk shear; do
  for d in strain p p_s sigma sigma_s P P_side z z_s N_c made broken steps status residual_force; do
    h5diff jam.h5 from.h5 "/response/$g/$d" "/response/$g/$d" > /dev/null || fail "/response/$g/$d differs between the run and --from"
  done
done
for d in bulk/K bulk/K_err bulk/K_s shear/mu shear/mu_err shear/mu_s; do
  h5diff jam.h5 from.h5 "/response/$d" "/response/$d" > /dev/null || fail "/response/$d differs between the run and --from"
done
# the packing itself is the input's
h5diff jam.h5 from.h5 /particles /particles > /dev/null || fail "--from output's /particles differ from the input's"

# the linear response (docs/linear_response.md): --protocol hessian alone and beside the series.
# Its K and mu must match the quasistatic fits of the same packing (independent methods: 1 % or
# 3 of the fit's errors), the series must be bit for bit those without it, and the Hessian's
# minimisation must have converged.
"$sc_jam" --from jam.h5 --protocol hessian -o hes.h5 -t 1 > hes.txt 2>&1 || fail "--protocol hessian exit $? ($(cat hes.txt))"
grep -q "hessian: K " hes.txt || fail "summary lacks the hessian line: $(cat hes.txt)"
for d in K K_s mu mu_s K_affine mu_affine residual_bulk residual_shear asymmetry status fire_steps dofs; do
  h5ls "hes.h5/response/hessian/$d" > /dev/null 2>&1 || fail "hes.h5 lacks /response/hessian/$d"
done
h5ls hes.h5/response/bulk > /dev/null 2>&1 && fail "--protocol hessian wrote a bulk series"
"$sc_jam" --from jam.h5 --protocol bulk,shear,hessian -o all.h5 -t 1 > all.txt 2>&1 || fail "bulk,shear,hessian exit $?"
for g in bulk shear; do
  for d in strain p sigma steps; do
    h5diff jam.h5 all.h5 "/response/$g/$d" "/response/$g/$d" > /dev/null || fail "/response/$g/$d changes beside hessian"
  done
done
h5diff hes.h5 all.h5 /response/hessian/K /response/hessian/K > /dev/null || fail "hessian K differs with the series beside it"
val() { h5dump -d "$2" "$1" 2>/dev/null | awk '/\(0\):/ {print $2; exit}'; }
awk -v k="$(val hes.h5 /response/hessian/K)" -v kq="$(val jam.h5 /response/bulk/K)" -v e="$(val jam.h5 /response/bulk/K_err)" \
    -v m="$(val hes.h5 /response/hessian/mu)" -v mq="$(val jam.h5 /response/shear/mu)" -v me="$(val jam.h5 /response/shear/mu_err)" \
    -v r="$(val hes.h5 /response/hessian/residual_bulk)" -v st="$(val hes.h5 /response/hessian/status)" 'BEGIN {
  d = k - kq; if (d < 0) d = -d; dm = m - mq; if (dm < 0) dm = -dm
  ok = (k > 0 && d <= 0.01 * kq + 3 * e && dm <= 0.01 * mq + 3 * me && r < 1e-10 && st == 0)
  printf "%s  hessian K %s vs %s +- %s, mu %s vs %s +- %s, residual %s, status %s\n", ok ? "ok  " : "FAIL", k, kq, e, m, mq, me, r, st
  exit !ok }' || fail "hessian moduli against the quasistatic fits"
expect_bad_twice() { "$sc_jam" --from jam.h5 --protocol hessian,hessian -o twice.h5 -t 1 > /dev/null 2> twice.err; }
expect_bad_twice; [[ $? -eq 2 ]] && grep -q "hessian given twice" twice.err && [[ ! -e twice.h5 ]] || fail "hessian,hessian: $(cat twice.err)"

# the spectrum (docs/linear_response.md, "Spectrum"): beside hessian at the same start, the
# Hessian's numbers unchanged by it; 5 modes per rod; on this packing (no rattlers, no rod
# without an end contact) the zero modes are the 3 translations, as the geometry predicts.
"$sc_jam" --from jam.h5 --protocol hessian,spectrum -o spec.h5 -t 1 > spec.txt 2>&1 || fail "hessian,spectrum exit $? ($(cat spec.txt))"
grep -q "spectrum: 640 modes, 3 zero (predicted 3" spec.txt || fail "summary's spectrum line: $(grep spectrum spec.txt)"
for d in omega2 weight_sliding weight_transverse weight_rotation zero_modes predicted_zero_modes negative_modes status; do
  h5ls "spec.h5/response/spectrum/$d" > /dev/null 2>&1 || fail "spec.h5 lacks /response/spectrum/$d"
done
h5ls spec.h5/response/spectrum/omega2 | grep -q "{640}" || fail "omega2 is not 5 N = 640 long: $(h5ls spec.h5/response/spectrum/omega2)"
for d in K K_s mu mu_s residual_bulk fire_steps; do
  h5diff hes.h5 spec.h5 "/response/hessian/$d" "/response/hessian/$d" > /dev/null || fail "/response/hessian/$d differs with the spectrum beside it"
done
[[ "$(val spec.h5 /response/spectrum/zero_modes)" == "$(val spec.h5 /response/spectrum/predicted_zero_modes)" ]] ||
  fail "zero modes $(val spec.h5 /response/spectrum/zero_modes) against predicted $(val spec.h5 /response/spectrum/predicted_zero_modes)"
"$sc_jam" --from jam.h5 --protocol spectrum,spectrum -o twice.h5 -t 1 > /dev/null 2> twice.err
[[ $? -eq 2 ]] && grep -q "spectrum given twice" twice.err && [[ ! -e twice.h5 ]] || fail "spectrum,spectrum: $(cat twice.err)"
printf '{"scene":{"n":5000,"alpha":2,"large_fraction":0,"phi":0.75}}' > big.json
"$sc_jam" big.json --protocol spectrum -o big.h5 -t 1 > /dev/null 2> big.err
[[ $? -eq 2 ]] && grep -q "protocol.run" big.err && grep -q "above the dense solver" big.err && [[ ! -e big.h5 ]] ||
  fail "spectrum at N 5000: $(cat big.err)"

# bad input: exit 2, one line naming the cause, nothing written
expect_bad() { # NAME EXPECTED-SUBSTRING ARGS...
  local name=$1 want=$2; shift 2
  rm -f out.h5
  "$sc_jam" "$@" -o out.h5 -t 1 > bad.out 2> bad.err; local rc=$?
  if [[ $rc -ne 2 ]]; then fail "$name: exit $rc, expected 2 ($(cat bad.err))"
  elif ! grep -q -- "$want" bad.err; then fail "$name: message '$(cat bad.err)' lacks '$want'"
  elif [[ -e out.h5 ]] || ls -A | grep -q '^\.out\.h5\.tmp'; then fail "$name: wrote a file"
  else echo "ok   $name -> $(cat bad.err)"; fi
}
expect_bad "missing file" "no such file" --from nothing.h5 --protocol bulk
head -c 3000 jam.h5 > truncated.h5
expect_bad "truncated file" "truncated.h5: cannot be opened" --from truncated.h5 --protocol bulk
h5copy -i jam.h5 -o foreign.h5 -s /particles -d /particles > /dev/null 2>&1
expect_bad "foreign HDF5 file" "not a file sc_jam wrote" --from foreign.h5 --protocol bulk
printf 'not hdf5 at all\n' > text.h5
expect_bad "not HDF5" "not an HDF5 file" --from text.h5 --protocol bulk
"$sc_jam" cfg.json -o ck.h5 -t 1 --quiet --max-steps 1000 > /dev/null 2>&1
printf '{"scene":{"n":128,"alpha":2,"large_fraction":0,"phi":0.75},"checkpoint":{"every_steps":500,"keep":true},"output":{"path":"ck.h5"}}' > ck.json
"$sc_jam" ck.json -t 1 --quiet --max-steps 1000 > /dev/null 2>&1
[[ -f ck.h5.ckpt ]] || fail "no checkpoint to test with"
expect_bad "a checkpoint" "checkpoint, not a packing" --from ck.h5.ckpt --protocol bulk
expect_bad "unknown protocol" "--protocol" --from jam.h5 --protocol bulk,stretch
printf '{"protocol":{"dgamma":-1e-5}}' > neg.json
expect_bad "negative dgamma" "protocol.dgamma" --from jam.h5 --protocol shear neg.json
printf '{"scene":{"n":64}}' > scene.json
expect_bad "a scene section with --from" "only the protocol" --from jam.h5 --protocol shear scene.json
expect_bad "no protocol" "needs --protocol" --from ck.h5 # (jam.h5 stores protocol.run: --from reuses it)
rm -f out.h5; "$sc_jam" --from jam.h5 --protocol bulk -o jam.h5 > bad.out 2> bad.err; rc=$?
[[ $rc -eq 2 && "$(md5sum jam.h5)" == "$sum_before" ]] || fail "--output onto the --from file: exit $rc, input changed?"
echo "$fails failures"
[[ $fails -eq 0 ]]
