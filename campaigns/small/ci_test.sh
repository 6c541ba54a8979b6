#!/usr/bin/env bash
# End-to-end test of the campaign tooling with the tiny campaign (campaigns/README.md):
# init, run, interrupt the flow run after the first job finished, resume, check every job done,
# one job again through signac-flow's SLURM submission (a stand-in sbatch runs the script),
# analyze (sc_analyze), plot (plot_analysis.py) and check the figures (check_plot.py).
#
#   campaigns/small/ci_test.sh SC_JAM SC_ANALYZE [WORKDIR]
#
# Python: <repo>/.venv/bin/python (scripts/bootstrap.sh makes it); without it the test is
# skipped with exit 77. WORKDIR (default: a fresh temporary folder, removed on success) holds the
# signac project; the source tree is not written to. Each sc_jam runs with one thread, one job
# at a time; SCPACK_JAM_TIMEOUT (default 120 s) ends a runaway job as failed.
set -euo pipefail
if [ $# -lt 2 ]; then echo "usage: $0 SC_JAM SC_ANALYZE [WORKDIR]" >&2; exit 2; fi
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
. "$repo/tests/tools/venv_python.sh"
require_venv ci_test signac flow h5py matplotlib numpy
export SCPACK_SC_JAM="$(realpath "$1")"
sc_analyze="$(realpath "$2")"
export SCPACK_THREADS=1 SCPACK_JAM_TIMEOUT="${SCPACK_JAM_TIMEOUT:-120}"
cleanup=0
if [ $# -ge 3 ]; then work="$3"; rm -rf "$work"; mkdir -p "$work"; else work="$(mktemp -d)"; cleanup=1; fi
export SCPACK_CAMPAIGN_ROOT="$(realpath "$work")"
cd "$SCPACK_CAMPAIGN_ROOT"
t0=$(date +%s)
fail() { echo "ci_test: FAIL: $*"; exit 1; }

# job-document numbers of the workspace: "converged failed total"
counts() {
  "$py" - <<'EOF'
import os, signac
p = signac.get_project(os.environ["SCPACK_CAMPAIGN_ROOT"])
done = sum(1 for j in p if j.doc.get("jam", {}).get("status") == "converged")
failed = sum(1 for j in p if j.doc.get("jam_failed"))
print(done, failed, len(p))
EOF
}

echo "== init (tiny)"
"$py" "$here/init.py" --tiny
read -r _ _ total < <(counts)
[ "$total" -ge 2 ] || fail "expected at least 2 jobs, got $total"

echo "== run, interrupted after the first job finished"
setsid "$py" "$here/project.py" run > run1.log 2>&1 &
runner=$!
for _ in $(seq 1 600); do
  read -r done _ _ < <(counts)
  [ "$done" -ge 1 ] && break
  kill -0 "$runner" 2>/dev/null || break
  sleep 0.2
done
kill -TERM -- "-$runner" 2>/dev/null || true   # the flow run and its sc_jam (one process group)
wait "$runner" 2>/dev/null || true
read -r done1 failed1 _ < <(counts)
echo "after the interrupt: $done1 of $total done"
[ "$done1" -ge 1 ] || { cat run1.log; fail "no job finished before the interrupt"; }
if [ "$done1" -ge "$total" ]; then echo "ci_test: note: every job finished before the interrupt (resume not exercised)"; fi
# sc_jam ends at its next check window (writing a checkpoint): give it a moment, then insist
for _ in $(seq 1 150); do pgrep -f "$SCPACK_CAMPAIGN_ROOT/workspace" >/dev/null || break; sleep 0.2; done
pgrep -f "$SCPACK_CAMPAIGN_ROOT/workspace" >/dev/null && fail "an sc_jam of the interrupted run is still alive after 30 s"
# the finished jobs' records, to see that the resume leaves them alone
"$py" -c "import os,signac,json; p=signac.get_project(os.environ['SCPACK_CAMPAIGN_ROOT']); print(json.dumps({j.id: j.doc['jam']['finished'] for j in p if j.doc.get('jam',{}).get('status')=='converged'}))" > finished1.json

echo "== resume"
"$py" "$here/project.py" run > run2.log 2>&1 || { cat run2.log; fail "the resumed run failed"; }
read -r done2 failed2 _ < <(counts)
"$py" "$here/project.py" status > status.log 2>&1 || { cat status.log; fail "project.py status failed"; }
"$py" "$here/project.py" failed || { fail "jobs failed (above)"; }
[ "$done2" -eq "$total" ] || fail "$done2 of $total jobs converged after the resume"
"$py" - <<'EOF' || fail "a job finished before the interrupt was run again"
import json, os, signac
p = signac.get_project(os.environ["SCPACK_CAMPAIGN_ROOT"])
before = json.load(open("finished1.json"))
again = [i for i, t in before.items() if p.open_job(id=i).doc["jam"]["finished"] != t]
assert not again, again
print(f"{len(before)} job(s) finished before the interrupt were not rerun")
EOF
echo "== a second run has nothing left to do"
"$py" "$here/project.py" run > run3.log 2>&1 || fail "the third run failed"
grep -q "sc_jam" run3.log && fail "the third run ran sc_jam again"

echo "== SLURM: one job submitted through signac-flow's SLURM environment to a stand-in sbatch"
# No scheduler here: `sbatch FILE` is a script that keeps FILE and runs it with bash at once
# (what a compute node would do), `squeue` reports no jobs. This tests what signac-flow renders
# (the #SBATCH header, the cd into the project, `project.py exec jam <id>`) end to end: the
# job's packing is removed, the job is submitted, and the packing it writes must equal the one
# before bit for bit (same config, seed and backend).
mkdir -p fake_slurm
cat > fake_slurm/sbatch <<'EOF'
#!/usr/bin/env bash
[ "${1:-}" = --version ] && { echo "slurm 0.0 (stand-in)"; exit 0; }
script="${@: -1}"; n=$(ls "$(dirname "$0")"/submitted_*.sh 2>/dev/null | wc -l)
cp "$script" "$(dirname "$0")/submitted_$n.sh"
bash "$script" > "$(dirname "$0")/job_$n.log" 2>&1 || { echo "stand-in sbatch: the script failed" >&2; exit 1; }
echo "Submitted batch job $((n + 1))"
EOF
printf '#!/usr/bin/env bash\nexit 0\n' > fake_slurm/squeue
chmod +x fake_slurm/sbatch fake_slurm/squeue
jid=$("$py" -c "import os,signac; p=signac.get_project(os.environ['SCPACK_CAMPAIGN_ROOT']); print(sorted(j.id for j in p)[0])")
cp "workspace/$jid/packing.h5" before_submit.h5
rm "workspace/$jid/packing.h5"
PATH="$PWD/fake_slurm:$PATH" SIGNAC_FLOW_ENVIRONMENT=DefaultSlurmEnvironment \
  "$py" "$here/project.py" submit -n 1 > submit.log 2>&1 || { cat submit.log; fail "project.py submit failed"; }
[ -f fake_slurm/submitted_0.sh ] || { cat submit.log; fail "signac-flow called no sbatch"; }
grep -q '^#SBATCH' fake_slurm/submitted_0.sh || fail "the submitted script has no #SBATCH header"
grep -v "^#" fake_slurm/submitted_0.sh | grep -q "jam.*$jid" || { cat fake_slurm/submitted_0.sh; fail "the script does not run jam on job $jid"; }
"$py" - "$jid" <<'EOF' || { cat fake_slurm/job_0.log; fail "the submitted job's packing differs from the one before"; }
import sys, h5py, numpy as np
a, b = h5py.File("before_submit.h5", "r"), h5py.File(f"workspace/{sys.argv[1]}/packing.h5", "r")
assert b["run"].attrs["status"] in (b"converged", "converged"), b["run"].attrs["status"]
for name in ("particles/position", "particles/quaternion", "contacts/force", "observables/p"):
    assert np.array_equal(a[name][()], b[name][()]), name
print("the job submitted through the stand-in sbatch wrote the same packing bit for bit")
EOF

echo "== analyze"
SCPACK_PLOT=0 bash "$here/analyze.sh" "$sc_analyze"
[ -s results/analysis.json ] || fail "no results/analysis.json"
"$py" -c "
import json; d = json.load(open('results/analysis.json'))
assert d['files']['used'] == $total, d['files']
print('analysis: %d packings, alphas %s' % (d['files']['used'], [g['alpha'] for g in d['by_alpha']]))"

echo "== plot + check"
"$py" "$repo/tools/sc_analyze/plot/plot_analysis.py" results/analysis.json --plot results/plots
"$py" "$repo/tools/sc_analyze/plot/check_plot.py" results/analysis.json results/plots \
  --require phi_alpha,end_fraction,pressure,f_dz,overlap

echo "ci_test: passed in $(( $(date +%s) - t0 )) s ($total jobs)"
cd /
[ "$cleanup" = 1 ] && rm -rf "$SCPACK_CAMPAIGN_ROOT"
exit 0
