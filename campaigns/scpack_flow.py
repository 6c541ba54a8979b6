"""Shared parts of the scpack campaigns (campaigns/small, campaigns/paper).

A campaign is a signac project: one job per state point
(alpha, phi, seed, N, near_parallel_rule, theta_thres, min_box_over_length, backend, protocol),
and a signac-flow FlowProject with one operation, ``jam``, that writes the job's sc_jam config
(``sc_jam.json``) into the job folder and runs ``sc_jam --protocol ...`` into ``packing.h5``.

What ``jam`` records in the job document (``job.doc["jam"]``): ``status`` (the packing's
/run status, or ``failed`` / ``missing``), ``message``, ``exit_code``, ``wall_seconds``,
``started``, ``finished``, ``command`` and ``resumed`` (whether it continued a checkpoint).
A job whose run did not end converged gets ``job.doc["jam_failed"] = True``; its ``jam`` is then
no longer eligible, so ``run`` does not retry it forever. ``project.py run --retry-failed`` (or
``SCPACK_RETRY_FAILED=1``) makes failed jobs eligible again; ``project.py failed`` lists them.

Environment:
  SCPACK_SC_JAM         the sc_jam binary (default: <repo>/build/tools/sc_jam/sc_jam)
  SCPACK_THREADS        sc_jam --threads for omp / thrust-omp jobs (default 1)
  SCPACK_RETRY_FAILED   1: failed jobs are eligible again (same as --retry-failed)
  SCPACK_CAMPAIGN_ROOT  the signac project folder (default: the folder of project.py)
  SCPACK_MAX_STEPS      sc_jam run.max_steps of every job (default 400000; 10x what the
                        paper scale needs at alpha 10; more: rerun the failed jobs with a larger cap)
  SCPACK_JAM_TIMEOUT    seconds; a jam running longer is ended and recorded as failed
                        (status "timeout", exit code 124); default: no limit
"""

import datetime
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent

PACKING = "packing.h5"
CONFIG = "sc_jam.json"
LOG = "sc_jam.log"
SUMMARY = "sc_jam.summary.json"

# The keys a campaign's state point has; init.py files build their points with make_statepoint.
STATEPOINT_KEYS = (
    "alpha",
    "phi",
    "seed",
    "N",
    "near_parallel_rule",
    "theta_thres",
    "min_box_over_length",
    "backend",
    "protocol",
)
# A key only the two_point rule's points have (its parameter, the config's name), so that the
# ids of the blend campaigns stay as they were
RULE_KEYS = {"two_point": ("two_point_angle",)}
# Keys only ladder points have (sc_jam's pressure.targets, and protocol.dgamma_rel): phi is
# then the start of the ladder, and the job writes one packing per rung (rung_files)
LADDER_KEYS = ("ladder", "dgamma_rel")


def make_statepoint(*, alpha, phi, seed, N, near_parallel_rule="smooth_theta", theta_thres=0.1,
                    min_box_over_length=3.0, backend="omp", protocol="bulk,shear", two_point_angle=None,
                    ladder=None, dgamma_rel=None):
    """One state point, with every key (floats rounded so that ids are reproducible).

    two_point_angle: the two_point rule's parameter (contact.two_point_angle; sc_jam's default
    when None), a key of two_point points only; other rules refuse it.
    ladder: sc_jam's pressure.targets ("1e-2:1e-6:2"): the job jams at phi, then walks the
    ladder, one packing file per rung; dgamma_rel: protocol.dgamma_rel of its protocols.
    """
    rule = str(near_parallel_rule)
    extra = {}
    if ladder is not None:
        ladder_targets(ladder)  # refuse a bad ladder here, not in the job
        extra["ladder"] = str(ladder)
        if dgamma_rel is not None:
            extra["dgamma_rel"] = float(dgamma_rel)
    if rule == "two_point":
        extra["two_point_angle"] = float(0.1 if two_point_angle is None else two_point_angle)
    elif two_point_angle is not None:
        raise ValueError(f"make_statepoint: two_point_angle={two_point_angle!r} is the two_point rule's "
                         f"parameter, not {rule!r}'s")
    return extra | {
        "alpha": float(alpha),
        "phi": round(float(phi), 6),
        "seed": int(seed),
        "N": int(N),
        "near_parallel_rule": rule,
        "theta_thres": float(theta_thres),
        "min_box_over_length": float(min_box_over_length),
        "backend": str(backend),
        "protocol": str(protocol),
    }


def add_rule_argument(ap, default):
    """--rule for an init.py: RULE or RULE:PARAM (PARAM: theta_thres, or two_point_angle for two_point)."""
    ap.add_argument("--rule", default=default,
                    help=f"near-parallel rule of every point, RULE[:PARAM] (default {default}; e.g. two_point:0.03)")


def rule_keys(text):
    """make_statepoint's rule keywords from --rule's RULE[:PARAM]."""
    rule, _, param = text.partition(":")
    if rule not in ("exact", "linear_theta", "smooth_theta", "lateral_miss", "two_point"):
        raise SystemExit(f"--rule: unknown near-parallel rule {rule!r} in {text!r}")
    try:
        value = float(param) if param else None
    except ValueError:
        raise SystemExit(f"--rule: parameter {param!r} of {text!r} is not a number")
    if value is None:
        return {"near_parallel_rule": rule}
    return {"near_parallel_rule": rule, ("two_point_angle" if rule == "two_point" else "theta_thres"): value}


def ladder_targets(text):
    """The targets of sc_jam's pressure.targets syntax: "1e-4", "1e-2,1e-3" or FROM:TO:PER_DECADE."""
    from math import floor, log10

    if ":" in text:
        f, t, per = (float(x) for x in text.split(":"))
        n = int(floor(log10(f / t) * per + 1e-9))
        return [f * 10 ** (-k / per) for k in range(n + 1)]
    v = [float(x) for x in text.split(",")]
    if any(b >= a for a, b in zip(v, v[1:])) or any(not x > 0 for x in v):
        raise ValueError(f"ladder {text!r}: targets must be > 0 and descend")
    return v


def rung_files(sp):
    """The packing files of a job: packing.h5, or for a ladder of R > 1 rungs packing.rungKK.h5."""
    if "ladder" not in sp:
        return [PACKING]
    n = len(ladder_targets(sp["ladder"]))
    if n == 1:
        return [PACKING]
    return [f"{PACKING[:-3]}.rung{k:02d}.h5" for k in range(n)]


def box_over_length(alpha, phi, N, d_small=1.0, d_large=1.4, large_fraction=0.5):
    """Box edge over the longest cylinder length alpha * d_large for N rods at phi (sc_jam's rule)."""
    from math import pi

    def vol(d):
        return pi / 6 * d**3 + pi / 4 * d**2 * (alpha * d)

    vbar = (1 - large_fraction) * vol(d_small) + large_fraction * vol(d_large)
    edge = (N * vbar / phi) ** (1.0 / 3.0)
    return edge / (alpha * d_large) if alpha > 0 else float("inf")


def min_image_ok(alpha, phi, N, d_large=1.4, skin=0.3):
    """sc_jam's minimum-image limit edge / 2 > l_max + d_max + skin (with the smallest automatic skin)."""
    edge = box_over_length(alpha, phi, N) * alpha * d_large
    return edge / 2 > alpha * d_large + d_large + skin


def sc_jam_config(sp):
    """The sc_jam config of a state point (missing keys take sc_jam's defaults)."""
    return {
        "scene": {
            "n": sp["N"],
            "alpha": sp["alpha"],
            "phi": sp["phi"],
            "seed": sp["seed"],
            "min_box_over_length": sp["min_box_over_length"],
        },
        "contact": {"near_parallel_rule": sp["near_parallel_rule"], "theta_thres": sp["theta_thres"]}
        | {k: sp[k] for k in RULE_KEYS.get(sp["near_parallel_rule"], ()) if k in sp},
        "execution": {"backend": sp["backend"]},
        # a campaign's step cap, not a state-point key: a jam that needs more is recorded as
        # not_converged (a failed job) instead of holding a worker for an hour (measured:
        # alpha 4, phi 0.67, seed 2, N 1000 ran 1.36 million steps, 55 min, unconverged)
        "run": {"max_steps": max_steps()},
        "protocol": {"run": sp["protocol"]} | ({"dgamma_rel": sp["dgamma_rel"]} if "dgamma_rel" in sp else {}),
        "output": {"path": PACKING},
    } | ({"pressure": {"targets": sp["ladder"]}} if "ladder" in sp else {})


def max_steps():
    return int(os.environ.get("SCPACK_MAX_STEPS", "400000"))


def sc_jam_binary():
    return os.environ.get("SCPACK_SC_JAM", str(REPO / "build" / "tools" / "sc_jam" / "sc_jam"))


def file_status(job, name):
    """The /run status attribute of one of the job's packing files, or None without a readable file."""
    if not job.isfile(name):
        return None
    try:
        import h5py

        with h5py.File(job.fn(name), "r") as f:
            s = f["run"].attrs["status"]
            return s.decode() if isinstance(s, bytes) else str(s)
    except Exception:  # a foreign or broken file: not done
        return None


def packing_status(job):
    """The job's status from its packing files (rung_files): the first rung's status that is not
    converged (None: a file missing or unreadable), else "converged"."""
    for name in rung_files(job.statepoint):
        st = file_status(job, name)
        if st != "converged":
            return st
    return "converged"


def converged(job):
    """Post-condition of jam: packing.h5 exists and its /run status is converged."""
    return packing_status(job) == "converged"


def retry_failed():
    return os.environ.get("SCPACK_RETRY_FAILED", "") not in ("", "0")


def not_failed(job):
    """Pre-condition of jam: the job has not failed before (or --retry-failed was given)."""
    return retry_failed() or not job.doc.get("jam_failed", False)


def failed(job):
    """Label: the last jam of this job did not end converged."""
    return bool(job.doc.get("jam_failed", False)) and not converged(job)


def _now():
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


def run_jam(job):
    """The jam operation: write sc_jam.json, run sc_jam, record the outcome in job.doc."""
    sp = job.statepoint
    config = sc_jam_config(sp)
    with open(job.fn(CONFIG), "w") as f:
        json.dump(config, f, indent=2)
        f.write("\n")

    ckpt = job.fn(PACKING + ".ckpt")
    resumed = os.path.exists(ckpt)
    for name in rung_files(sp) if not resumed else []:
        if job.isfile(name):  # a retried job: never read an old file as the new one
            os.remove(job.fn(name))
    cmd = _command(sp, job, resume=resumed)
    job.doc["jam"] = {"status": "running", "started": _now(), "command": cmd, "resumed": resumed}
    t0 = time.monotonic()
    try:
        rc = _run_child(cmd, job)
    except BaseException:  # SIGTERM / Ctrl-C: sc_jam has left a checkpoint (if it got that far)
        job.doc["jam"] = dict(job.doc["jam"], status="interrupted", finished=_now(),
                              wall_seconds=round(time.monotonic() - t0, 3))
        raise
    if resumed and rc == 2:  # a checkpoint sc_jam refused (e.g. an old format): start afresh
        os.remove(ckpt)
        resumed = False
        cmd = _command(sp, job, resume=False)
        rc = _run_child(cmd, job)
    wall = time.monotonic() - t0

    status = packing_status(job)
    message = ""
    files = [n for n in rung_files(sp) if job.isfile(n)]
    if files:
        try:
            import h5py

            with h5py.File(job.fn(files[-1]), "r") as f:
                m = f["run"].attrs.get("message", "")
                message = m.decode() if isinstance(m, bytes) else str(m)
        except Exception as e:
            message = f"unreadable packing: {e}"
    if "ladder" in sp and len(files) < len(rung_files(sp)):
        message = (_last_line(job.fn(LOG)) or message) + f" ({len(files)} of {len(rung_files(sp))} rungs written)"
    if rc == 124 and not files:
        status = "timeout"
        message = f"ended after SCPACK_JAM_TIMEOUT = {os.environ.get('SCPACK_JAM_TIMEOUT')} s"
    elif status is None:
        status = "failed"
        how = f"was killed by signal {-rc}" if rc < 0 else f"exited {rc}"
        message = _last_line(job.fn(LOG)) or f"sc_jam {how} and wrote no packing"
    elif rc == 3 and status == "converged":
        message += "; a protocol step did not converge (sc_jam exit 3, see sc_jam.log)"

    record = {
        "status": status,
        "message": message,
        "exit_code": rc,
        "wall_seconds": round(wall, 3),
        "started": job.doc["jam"]["started"],
        "finished": _now(),
        "command": cmd,
        "resumed": resumed,
    }
    job.doc["jam"] = record
    job.doc["jam_failed"] = status != "converged"
    if status != "converged":
        print(f"jam {job.id}: {status} (exit {rc}): {message}", file=sys.stderr)


def _command(sp, job, resume):
    """sc_jam's command line: a fresh run of sc_jam.json, or --resume of the job's checkpoint
    (an interrupted run continues bit-exactly with the config stored in the checkpoint)."""
    if resume:
        cmd = [sc_jam_binary(), "--resume", job.fn(PACKING + ".ckpt"), "--output", job.fn(PACKING)]
    else:
        cmd = [sc_jam_binary(), job.fn(CONFIG), "--output", job.fn(PACKING)]
    if sp["backend"] in ("omp", "thrust-omp"):
        cmd += ["--threads", os.environ.get("SCPACK_THREADS", "1")]
    if sp["protocol"]:
        cmd += ["--protocol", sp["protocol"]]
    return cmd + ["--quiet"]


def _run_child(cmd, job):
    """Run sc_jam with its output in sc_jam.log; on SIGTERM/SIGINT end the child first."""
    with open(job.fn(LOG), "a") as log:
        log.write(f"# {_now()} {' '.join(cmd)}\n")
        log.flush()
        child = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=job.path)

        def stop(signum, frame):
            child.terminate()
            try:
                child.wait(timeout=10)
            except subprocess.TimeoutExpired:
                child.kill()
            raise SystemExit(128 + signum)

        old = signal.signal(signal.SIGTERM, stop)
        timeout = float(os.environ.get("SCPACK_JAM_TIMEOUT", "0") or 0) or None
        try:
            try:
                return child.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                child.terminate()
                try:
                    child.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    child.kill()
                    child.wait()
                log.write(f"# {_now()} ended by SCPACK_JAM_TIMEOUT={timeout:g} s\n")
                return 124
        except KeyboardInterrupt:
            child.terminate()
            child.wait()
            raise
        finally:
            signal.signal(signal.SIGTERM, old)


def _last_line(path):
    try:
        lines = [l.strip() for l in open(path) if l.strip() and not l.startswith("#")]
        return lines[-1] if lines else ""
    except OSError:
        return ""


def list_failed(project, out=sys.stdout):
    """Print the failed jobs (status, exit code, message); return how many."""
    rows = []
    for job in project:
        if failed(job):
            d = job.doc.get("jam", {})
            rows.append((job.id[:8], job.sp["alpha"], job.sp["phi"], job.sp["seed"], job.sp["N"],
                         d.get("status"), d.get("exit_code"), d.get("message", "")))
    if not rows:
        print("no failed jobs", file=out)
        return 0
    print(f"{'job':8}  {'alpha':>5}  {'phi':>6}  {'seed':>4}  {'N':>5}  {'status':13}  exit  message", file=out)
    for r in sorted(rows, key=lambda r: (r[1], r[2], r[3])):
        print(f"{r[0]:8}  {r[1]:5g}  {r[2]:6.3f}  {r[3]:4d}  {r[4]:5d}  {r[5]:13}  {r[6]!s:>4}  {r[7]}", file=out)
    print("rerun them with: python project.py run --retry-failed", file=out)
    return len(rows)


def define_operations(Project):
    """Attach the labels and the jam operation to a FlowProject subclass."""

    @Project.label
    def done(job):
        return converged(job)

    @Project.label("failed")
    def failed_label(job):
        return failed(job)

    def ngpu(job):
        return 1 if job.sp["backend"] == "cuda" else 0

    def np_(job):
        return 1 if job.sp["backend"] == "cuda" else int(os.environ.get("SCPACK_THREADS", "1") or 1)

    @Project.pre(not_failed)
    @Project.post(converged)
    @Project.operation(directives={"ngpu": ngpu, "np": np_, "omp_num_threads": np_})
    def jam(job):
        """Jam the job's state point with sc_jam (and its protocols) into packing.h5."""
        run_jam(job)

    return jam


def main(Project, root):
    """Entry of project.py: our own `failed` command and --retry-failed, else signac-flow's CLI."""
    argv = sys.argv[1:]
    if "--retry-failed" in argv:
        argv.remove("--retry-failed")
        os.environ["SCPACK_RETRY_FAILED"] = "1"
    project = Project.get_project(str(root))
    if argv[:1] == ["failed"]:
        n = list_failed(project)
        sys.exit(1 if n else 0)
    sys.argv = [sys.argv[0]] + argv
    project.main()
