#!/usr/bin/env bash
# The small campaign in one command (campaigns/README.md): create its jobs (pressure
# ladders: alpha 4, 6, 10 x 2 seeds; --fixed-phi: the earlier 18 fixed-phi jobs), jam and respond
# (bulk, shear) every packing with sc_jam, analyse them with sc_analyze and draw the figures.
#   bash campaigns/small/run.sh [--parallel P] [--fixed-phi]     (default P: the core count)
# Run it again after an interruption: finished jobs are skipped, a job with a checkpoint resumes
# from it. Writes campaigns/small/workspace/ and campaigns/small/results/ (analysis.json,
# summary.txt, plots/); SCPACK_CAMPAIGN_ROOT=DIR puts both in DIR instead. Exit 1 when a job
# failed (project.py failed lists them; the analysis then uses the rest).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
py="${SCPACK_PYTHON:-$repo/.venv/bin/python}"
[ -x "$py" ] || { echo "run.sh: no $py: run scripts/bootstrap.sh first (it makes .venv)" >&2; exit 2; }
parallel=$(nproc)
init_args=()
while [ $# -gt 0 ]; do
  case $1 in
    --parallel) parallel="${2:?run.sh: --parallel needs a number}"; shift 2;;
    --fixed-phi) init_args+=(--fixed-phi); shift;;
    *) echo "run.sh: unknown option $1 (--parallel P, --fixed-phi)" >&2; exit 2;;
  esac
done
t0=$(date +%s)
"$py" "$here/init.py" "${init_args[@]}"
"$py" "$here/project.py" run --parallel "$parallel"
status=0
"$py" "$here/project.py" failed || status=1
bash "$here/analyze.sh"
echo "run.sh: $(( $(date +%s) - t0 )) s; results in ${SCPACK_CAMPAIGN_ROOT:-$here}/results"
exit $status
