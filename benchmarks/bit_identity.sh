#!/usr/bin/env bash
# Same config and seed, two builds: are the packings the same bit for bit?
#   benchmarks/bit_identity.sh OLD_SC_JAM NEW_SC_JAM [WORKDIR]
# Runs the default scene (N 512, alpha 4, phi 0.65) and an alpha = 10 scene (N 1100, phi 0.47,
# seed 3) on the omp and thrust-omp backends at 1 thread with both binaries, and compares
# /particles, /contacts, /observables and /run/steps with h5diff (exact). Prints one line per
# case and the wall seconds of each run; exit 1 if any differs.
# Compared: every dataset's values, shape and type, and that each object is in both files;
# not the attributes (newer files have a `units` attribute on each dataset, which h5diff
# counts as a difference without saying so).
set -uo pipefail
# same_data A B PATH: the datasets under PATH equal in A and B
same_data() {
  local out
  out=$(h5diff -v "$1" "$2" "$3" "$3" 2>&1)
  # an object listed in one file only ("    x           /name"), a value that differs, or
  # objects h5diff cannot compare
  ! grep -q -E '^ +x +/|^ {11,}x +/|[1-9][0-9]* differences? found|[Nn]ot comparable|could not be found' <<< "$out"
}
old=$1 new=$2 work=${3:-$(mktemp -d)}
mkdir -p "$work" && cd "$work"
echo '{"scene":{"n":1100,"alpha":10,"phi":0.47,"seed":3,"min_box_over_length":2.2}}' > a10.json
fail=0
for be in omp thrust-omp; do
  for sc in default a10; do
    cfg=(); [ $sc = a10 ] && cfg=(a10.json)
    for b in old new; do
      bin=$old; [ $b = new ] && bin=$new
      t0=$(date +%s.%N)
      "$bin" "${cfg[@]}" --backend $be --threads 1 -o ${b}_${sc}_$be.h5 --quiet || { echo "$b $sc $be: sc_jam failed"; fail=1; }
      printf -v t_$b '%.1f' "$(echo "$(date +%s.%N) - $t0" | bc)"
    done
    same=yes
    for g in /particles /contacts /observables /run/steps; do
      same_data old_${sc}_$be.h5 new_${sc}_$be.h5 $g || { same="no ($g differs)"; fail=1; }
    done
    echo "$sc $be: identical: $same   wall s old $t_old, new $t_new"
  done
done
exit $fail
