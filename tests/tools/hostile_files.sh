#!/usr/bin/env bash
# The readers' bad-input table: every hostile file of hostile_files.cpp (a good packing or
# checkpoint spoiled in one way) given to each reader that must refuse it: sc_jam --from,
# sc_jam --resume, sc_analyze, and Python's scpack.load (through `scpack info`, all files in
# one Python process: hostile_python.py; with <repo>/.venv/bin/python, else its rows are
# skipped with a note). Each must exit 2 (no signal, no other code) with one line
# naming the file and the dataset or attribute at fault, and write nothing. The table is
# printed; its cases are documented in docs/hostile_files.md (checked here).
#   hostile_files.sh SC_JAM SC_ANALYZE HOSTILE_FILES DOC WORKDIR SEED
set -u
sc_jam=$1 sc_analyze=$2 hostile=$3 doc=$4 work=$5 seed=$6
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0 rows=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# the good files: a packing with /response/bulk, and a checkpoint of the same run
printf '{"scene":{"n":128,"alpha":2,"large_fraction":0,"phi":0.75,"seed":3},"checkpoint":{"every_steps":500,"keep":true,"path":"good.ckpt"},"protocol":{"steps":4}}' > cfg.json
"$sc_jam" cfg.json --protocol bulk --output good.h5 --quiet --threads 1 || { echo "FAIL: the good run"; exit 1; }
"$hostile" good.h5 good.ckpt files "$seed" || { echo "FAIL: hostile_files"; exit 1; }

# Python's reader: all its files at once, the results in python/ID.rc and python/ID.err
here="$(cd "$(dirname "$0")" && pwd)"
py="$(cd "$here/../.." && pwd)/.venv/bin/python"
python_reader=no
if [ -x "$py" ] && "$py" -c 'import scpack, h5py, numpy' 2> /dev/null; then
  python_reader=yes
  cp files/cases.tsv good_case.tsv && printf 'good\tp\t\t\n' >> good_case.tsv && cp good.h5 files/good.h5
  "$py" "$here/hostile_python.py" good_case.tsv files python || fail "hostile_python.py"
  rm -f files/good.h5
else
  echo "note: $py with scpack, h5py, numpy is missing: the scpack.load rows are skipped"
fi

# READER FILE: run it, stdout/stderr to run.out/run.err; $rc
read_with() {
  rm -f out.h5 out.json
  case $1 in
    f) timeout 60 "$sc_jam" --from "$2" --protocol bulk --output out.h5 --quiet --threads 1 ;;
    r) timeout 60 "$sc_jam" --resume "$2" --output out.h5 --quiet --threads 1 --max-steps 20000 ;;
    a) timeout 60 "$sc_analyze" "$2" --output out.json --quiet ;;
    p) local id; id=$(basename "$2" .h5)   # read by hostile_python.py above
       cat "python/$id.err" >&2 2> /dev/null || echo "no result of hostile_python.py for $id" >&2
       return_rc=$(cat "python/$id.rc" 2> /dev/null || echo 1) ;;
  esac > run.out 2> run.err
  rc=$?
  if [[ $1 == p ]]; then rc=$return_rc; fi
}
name() { case $1 in f) echo "sc_jam --from" ;; r) echo "sc_jam --resume" ;; a) echo sc_analyze ;; p) echo scpack.load ;; esac; }

# the good files are read: the test can tell good from bad
good_readers="f:good.h5 r:good.ckpt a:good.h5"
[[ $python_reader == yes ]] && good_readers+=" p:good.h5"
for rf in $good_readers; do
  read_with "${rf%%:*}" "${rf#*:}"
  [[ $rc -eq 0 ]] || fail "$(name "${rf%%:*}") on the good ${rf#*:}: exit $rc ($(head -2 run.err))"
done

printf '%-26s %-16s %-4s %s\n' "file" "reader" "exit" "the line"
while IFS=$'\t' read -r id readers expect what; do
  file=files/$id.h5
  for ((k = 0; k < ${#readers}; k++)); do
    r=${readers:k:1}
    [[ $r == p && $python_reader == no ]] && continue
    rows=$((rows + 1))
    read_with "$r" "$file"
    # sc_analyze: the "skipped" line is the one (then "no usable packing")
    if [[ $r == a ]]; then line=$(grep -v 'no usable packing' run.err); else line=$(cat run.err); fi
    bad=
    if (( rc > 128 )); then bad="killed by signal $((rc - 128))"
    elif [[ $rc -ne 2 ]]; then bad="exit $rc, expected 2"
    elif [[ $(printf '%s\n' "$line" | wc -l) -ne 1 ]]; then bad="not one line"
    elif [[ $line != *"$file"* ]]; then bad="the line does not name $file"
    elif [[ $line != *"$expect"* ]]; then bad="the line does not name '$expect'"
    elif [[ -e out.h5 || -e out.json ]] || compgen -G '.*.tmp.*' > /dev/null; then bad="a file was written"
    fi
    printf '%-26s %-16s %-4s %s\n' "$id" "$(name "$r")" "$rc" "${bad:+FAIL ($bad): }$(head -c 300 <<< "$line")"
    [[ -z $bad ]] || fail "$id, $(name "$r") ($what): $bad"
  done
done < files/cases.tsv

# the documented table is the generator's
missing=$(grep -v -x -F -f "$doc" <("$hostile" --markdown) || true)
[[ -z $missing ]] || fail "$doc lacks these lines of hostile_files --markdown:"$'\n'"$missing"

echo "$rows file-reader cases (seed $seed), $fails failure(s)"
(( rows >= 40 )) || fail "fewer than 40 cases"
[[ $fails -eq 0 ]]
