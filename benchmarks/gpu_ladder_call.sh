#!/usr/bin/env bash
# Issue 24's GPU step in ONE device call: the paper campaign on pressure ladders
# (campaigns/paper/init.py: alpha 10-40 x seeds, each job a ladder 1e-3 .. 1e-7, two rungs
# per decade, the protocols at every rung) on CUDA through signac-flow, as far as the time
# allows, then sc_analyze over every rung written and compare_paper.py; one bundle.
#   bash benchmarks/gpu_ladder_call.sh      (run's timeout_s 600; carry [".whl"]: the signac
#   wheels, see gpu_session.sh's `paper` step for how they are made)
# END (s from the start, default 540): when the campaign must have ended. PAPER_ALPHAS: the
# waves (gpu_session.sh); PAPER_JOB_TIMEOUT (s, 420): a ladder running longer is ended, its
# rungs written so far stay and are analysed. PAPER_PARALLEL (5): jobs sharing the GPU.
# LADDER_DIRECT="10:3072:0.54 40:6144:0.1593": instead, bare ladders (no protocols) per alpha.
set -uo pipefail
OUT=${OUT:-/tmp/out}; mkdir -p "$OUT"
S=$(date +%s); END=${END:-540}
since() { echo $(( $(date +%s) - S )); }
export PYTHONUNBUFFERED=1
TARGETS="sc_jam sc_analyze" bash benchmarks/gpu_session.sh probe || exit 1
echo "== build and probe done at $(since) s"
if [ -n "${LADDER_DIRECT:-}" ]; then
  # LADDER_DIRECT="ALPHA:N:PHI ...": sc_jam ladders without protocols, side by side on the GPU,
  # through benchmarks/pressure_ladder.py (the cost per rung at paper scale; a rung not reached
  # prints its trials); then nothing else
  for spec in $LADDER_DIRECT; do IFS=: read -r a n phi <<< "$spec"
    timeout $(( END - $(since) - 20 )) python3 benchmarks/pressure_ladder.py --alpha "$a" --n "$n" --phi "$phi" \
      --seeds ${LADDER_SEEDS:-1} --ladder "${LADDER:-1e-3:1e-7:2}" --backend cuda --sc-jam build-gpu/tools/sc_jam/sc_jam \
      --min-box-over-length 2.2 --out "/tmp/ladder_a$a" > "$OUT/ladder_a$a.txt" 2>&1 &
  done
  wait
  for spec in $LADDER_DIRECT; do a=${spec%%:*}; echo "== alpha $a"; cat "$OUT/ladder_a$a.txt"
    cat /tmp/ladder_a$a/seed*/sc_jam.log > "$OUT/ladder_a${a}_log.txt" 2>/dev/null; cat "$OUT/ladder_a${a}_log.txt"
    cp /tmp/ladder_a$a/ladder.json "$OUT/ladder_a$a.json" 2>/dev/null; done
  REBUILD=0 bash benchmarks/gpu_session.sh bundle
  exit 0
fi
DEADLINE=$(( END - $(since) )) PAPER_JOB_TIMEOUT=${PAPER_JOB_TIMEOUT:-420} PAPER_PARALLEL=${PAPER_PARALLEL:-5} \
  PAPER_ALPHAS="${PAPER_ALPHAS:-10,20,40@1 15,30@1 10,20,40@2}" REBUILD=0 bash benchmarks/gpu_session.sh paper
echo "== paper ladders ended at $(since) s"
# the rungs each job reached (a ladder cut by the time keeps its rungs before)
find /tmp/paper/workspace -name 'packing.rung*.h5' | sed 's|.*/workspace/||' | sort > "$OUT/paper_rungs.txt"
echo "rung files: $(wc -l < "$OUT/paper_rungs.txt")"
[ -f "$OUT/paper_analysis.json" ] && python3 campaigns/compare_paper.py "$OUT/paper_analysis.json" --md "$OUT/paper_comparison.md"
REBUILD=0 bash benchmarks/gpu_session.sh bundle
echo "== all done at $(since) s"
