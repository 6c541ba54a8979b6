"""Cases of python_hostile_inputs.sh: each must end within seconds, in the expected exception
with the expected words (never a hang: an alarm fails the case)."""

import os
import resource
import shutil
import signal
import sys

import h5py

import scpack
from scpack import ScpackError
from scpack.cli import main as cli

work = sys.argv[1]
os.chdir(work)
failures = 0


class Hung(Exception):
    pass


def on_alarm(_sig, _frame):
    raise Hung()


signal.signal(signal.SIGALRM, on_alarm)


def expect(name, call, kind, words):
    global failures
    signal.alarm(10)
    try:
        got = call()
        print(f"FAIL {name}: returned {got!r}, expected {kind.__name__}")
        failures += 1
    except Hung:
        print(f"FAIL {name}: still running after 10 s (a hang)")
        failures += 1
    except kind as e:
        if words in str(e):
            print(f"ok   {name}: {kind.__name__}: {e}")
        else:
            print(f"FAIL {name}: '{e}' lacks '{words}'")
            failures += 1
    except BaseException as e:  # noqa: BLE001 any other way out is a failure
        print(f"FAIL {name}: {type(e).__name__}: {str(e)[:300]}")
        failures += 1
    finally:
        signal.alarm(0)


def cli_exit(argv):
    """scpack's command line: its exit code, raised as ScpackError with what it printed."""
    import contextlib
    import io
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        rc = cli(argv)
    if rc == 2:
        raise ScpackError(err.getvalue().strip())
    return rc


# item 8: a FIFO (no writer: opening it to read would wait for ever) and a loop of links
os.mkfifo("fifo.h5")
os.symlink("loop_b.h5", "loop_a.h5")
os.symlink("loop_a.h5", "loop_b.h5")
expect("load(fifo)", lambda: scpack.load("fifo.h5"), ScpackError, "fifo.h5: is a FIFO, not a regular file")
expect("info fifo", lambda: cli_exit(["info", "fifo.h5"]), ScpackError, "is a FIFO, not a regular file")
expect("export fifo", lambda: cli_exit(["export", "fifo.h5", "--gsd", "out.gsd"]), ScpackError,
       "is a FIFO, not a regular file")
expect("load(loop)", lambda: scpack.load("loop_a.h5"), ScpackError, "loop_a.h5: a loop of symbolic links")
expect("load(missing)", lambda: scpack.load("missing.h5"), ScpackError, "missing.h5: no such file")

# item 9: 830 KB declaring 2e8 rods (a chunked dataset with no chunk written reads as zeros):
# refused before numpy allocates 4.8 GB (it was a MemoryError traceback)
shutil.copy("good.h5", "huge_n.h5")
with h5py.File("huge_n.h5", "r+") as f:
    del f["particles/position"]
    f.create_dataset("particles/position", shape=(200_000_000, 3), dtype="f8", chunks=(65536, 3))
size = os.path.getsize("huge_n.h5")
assert size < 2_000_000, size
expect("load(2e8 rods declared)", lambda: scpack.load("huge_n.h5"), ScpackError,
       "/particles/position: declares shape (200000000, 3)")

# item 9 for Python's config files: a device (read-only, refused before reading) and a FIFO
if scpack.have_core():
    expect("jam(/dev/zero)", lambda: scpack.jam("/dev/zero"), ValueError,
           "/dev/zero: the config is a character device, not a regular file")
    os.mkfifo("fifo.json")
    expect("jam(fifo)", lambda: scpack.jam("fifo.json"), ValueError, "fifo.json: the config is a FIFO")

    # item 12: save() on a full disk (a file-size limit: EFBIG) is ScpackError, not RuntimeError
    p = scpack.jam({"scene": {"n": 128, "alpha": 2, "large_fraction": 0, "phi": 0.75}}, threads=1, max_steps=50)
    old = resource.getrlimit(resource.RLIMIT_FSIZE)
    old_xfsz = signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (4096, old[1]))
    try:
        expect("save() on a full disk", lambda: p.save("full.h5"), ScpackError, "full.h5: cannot write")
    finally:
        resource.setrlimit(resource.RLIMIT_FSIZE, old)
        signal.signal(signal.SIGXFSZ, old_xfsz)
    left = sorted(n for n in os.listdir(".") if n.startswith(".full.h5") or n == "full.h5")
    if left:
        print(f"FAIL save() on a full disk left {left}")
        failures += 1
else:
    print("note: scpack._core not built: the config-file and save() cases are not run")

print(f"{failures} failures")
sys.exit(1 if failures else 0)
