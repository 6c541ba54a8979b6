#!/usr/bin/env bash
# --threads takes effect on the thrust-omp backend: the run has exactly that many threads
# (counted in /proc while it runs, against an OMP_NUM_THREADS that says otherwise), and its
# --json summary and the file's provenance report the same count.
set -u
sc_jam=$1 work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
command -v h5dump > /dev/null || { echo "FAIL: h5dump (hdf5-tools) not found"; exit 1; }
printf '{"scene":{"n":128,"alpha":2,"large_fraction":0,"phi":0.75}}' > cfg.json
fails=0

# run THREADS OMP_NUM_THREADS: sc_jam -t THREADS; sets rc and most (the most threads seen)
run() {
  OMP_NUM_THREADS=$2 "$sc_jam" cfg.json --backend thrust-omp --threads "$1" --json --output "t$1.h5" > "t$1.json" &
  local pid=$! n
  most=0
  # OpenMP's worker threads live from the first parallel launch to the exit
  while kill -0 $pid 2> /dev/null; do
    n=$(ls /proc/$pid/task 2> /dev/null | wc -l)
    ((n > most)) && most=$n
    sleep 0.01
  done
  wait $pid
  rc=$?
}

check() {
  local t=$1 env_threads=$2
  run "$t" "$env_threads"
  local json prov
  json=$(grep -o '"threads":[0-9]*' "t$t.json")
  prov=$(h5dump -a /provenance/threads "t$t.h5" 2> /dev/null | grep -o '(0): [0-9]*')
  if [[ $rc -ne 0 ]]; then echo "FAIL -t $t: exit code $rc"; fails=$((fails + 1))
  elif [[ $most -ne $t ]]; then echo "FAIL -t $t (OMP_NUM_THREADS=$env_threads): the run had $most threads"; fails=$((fails + 1))
  elif [[ "$json" != "\"threads\":$t" ]]; then echo "FAIL -t $t: summary says $json"; fails=$((fails + 1))
  elif [[ "$prov" != "(0): $t" ]]; then echo "FAIL -t $t: provenance threads $prov"; fails=$((fails + 1))
  else echo "ok   -t $t (OMP_NUM_THREADS=$env_threads): $most threads, summary $json, provenance $prov"; fi
}

check 1 2
check 2 1
[[ $fails -eq 0 ]]
