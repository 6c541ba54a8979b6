"""`load(path)`: whatever scpack wrote, recognised by its content, not its name."""

from __future__ import annotations

import errno
import json
import os
import signal
import stat
import time

import h5py

from . import analysis, packing
from .errors import ScpackError
from .record import plain


def load(path):
    """A packing file of sc_jam (`Packing`) or the JSON of sc_analyze (`Analysis`).

    Anything else raises `ScpackError` naming the file and why: no such file, a checkpoint
    (a run's state, for sc_jam --resume), an HDF5 or JSON file that scpack did not write, a packing with
    a missing dataset or a wrong shape.
    """
    p = os.fspath(path)
    why = _not_regular(p)
    if why:
        raise ScpackError(f"{p}: {why}")
    if h5py.is_hdf5(p):
        return _load_hdf5(p)
    with open(p, "rb") as f:
        head = f.read(1 << 16).lstrip()
    if head.startswith(b"{"):
        try:
            with open(p, encoding="utf-8") as f:
                data = json.load(f)
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            raise ScpackError(f"{p}: not valid JSON ({e})") from None
        try:
            return analysis.read_analysis(p, data)
        except ScpackError as e:
            raise ScpackError(f"{e}; not an HDF5 file either") from None
    raise ScpackError(f"{p}: not an HDF5 file (or truncated before its superblock), nor JSON: "
                      "not a packing file of sc_jam or the output of sc_analyze")


def _not_regular(p: str) -> str:
    """Why `p` is not a regular file to read, or "" (symbolic links followed): a FIFO would
    block h5py.is_hdf5 and open() for ever, waiting for a writer (as tools/sc_jam/atomic_file.hpp,
    not_regular_file)."""
    try:
        mode = os.stat(p).st_mode
    except FileNotFoundError:
        return "no such file"
    except OSError as e:
        if e.errno == errno.ELOOP:
            return "a loop of symbolic links, no file"
        if e.errno == errno.ENOTDIR:
            return "no such file"
        return e.strerror or str(e)
    if stat.S_ISREG(mode):
        return ""
    if stat.S_ISDIR(mode):
        return "a folder, not a file"
    what = ("a character device" if stat.S_ISCHR(mode) else "a block device" if stat.S_ISBLK(mode)
            else "a FIFO" if stat.S_ISFIFO(mode) else "a socket" if stat.S_ISSOCK(mode) else "something else")
    return f"is {what}, not a regular file"


def max_dataset_bytes(file_bytes: int) -> float:
    """The most bytes one dataset of a file of `file_bytes` may take in memory (as sc_jam's
    h5util.hpp): 16 times the file plus 1 MiB, at most 16 GiB. A dataset declared larger is
    refused unread (an 830 KB file declaring 2e8 rods ended in numpy's MemoryError)."""
    return min(16.0 * file_bytes + (1 << 20), 16.0 * (1 << 30))


def _declared_bytes(obj) -> float:
    n = 1.0
    for d in obj.shape or ():
        n *= float(d)
    return n * float(obj.dtype.itemsize)


def _check_sizes(p: str, f: h5py.File):
    """Every dataset's declared size against the file's (before any is read)."""
    limit = max_dataset_bytes(os.path.getsize(p))
    found = []

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and obj.shape is not None and _declared_bytes(obj) > limit:
            found.append((name, obj))
            return True  # stops the walk
        return None
    f.visititems(visit)
    if found:
        name, obj = found[0]
        raise ScpackError(f"{p}: /{name}: declares shape {obj.shape} ({_declared_bytes(obj):.0f} bytes), more than "
                          f"a file of {os.path.getsize(p)} bytes can hold (at most {limit:.0f})")


def _read_all(p: str):
    """Read every attribute and dataset of the file, as load and its checks would."""
    limit = max_dataset_bytes(os.path.getsize(p))
    with h5py.File(p, "r") as f:
        def visit(_name, obj):
            for key in obj.attrs:
                obj.attrs[key]
            if isinstance(obj, h5py.Dataset) and (obj.shape is None or _declared_bytes(obj) <= limit):
                obj[()]  # larger: _check_sizes refuses it unread
        for key in f.attrs:
            f.attrs[key]
        f.visititems(visit)


def _probe(p: str):
    """HDF5 trusts a file's metadata: a damaged one can crash it (a segmentation fault) or make it
    spin for minutes (docs/hostile_files.md, "the probe"). A forked child reads the whole file
    first; a crash or a hang there is refused as a damaged file, and the caller is never hurt.
    Where there is no fork (not POSIX), the file is read without the probe."""
    if not hasattr(os, "fork"):
        return
    limit = 20.0 + os.path.getsize(p) / 20e6  # as sc_jam's probe: 20 s plus a second per 20 MB
    pid = os.fork()
    if pid == 0:  # the child: read, then leave at once (no cleanup of the parent's state)
        code = 0
        try:
            _read_all(p)
        except BaseException:  # noqa: BLE001 an error is the parent's to report, cleanly
            code = 3
        os._exit(code)
    deadline = time.monotonic() + limit
    while True:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            break
        if time.monotonic() > deadline:
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            raise ScpackError(f"{p}: HDF5 did not finish reading it in {limit:.0f} s (a damaged file)")
        time.sleep(0.005)
    if os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        raise ScpackError(f"{p}: HDF5 crashed reading it ({signal.strsignal(sig) or sig}): a damaged file")


def _load_hdf5(p: str):
    _probe(p)
    try:
        f = h5py.File(p, "r")
    except OSError as e:
        raise ScpackError(f"{p}: cannot be opened as HDF5, truncated or damaged ({e})") from None
    # h5py on a damaged file that did not crash it (the probe's child may have failed cleanly on
    # the same read: that is this process's to report), from the format attribute on: OSError,
    # KeyError, ValueError, TypeError, and RuntimeError for a damaged symbol table or attribute
    # header (tests/tools/fuzz_python.py found them)
    with f:
        try:
            _check_sizes(p, f)
            return _read_packing(p, f)
        except (OSError, KeyError, ValueError, TypeError, RuntimeError) as e:
            raise ScpackError(f"{p}: cannot be read, a damaged file ({type(e).__name__}: {e})") from None


def _read_packing(p: str, f: h5py.File):
    fmt = plain(f.attrs.get("format"))
    if fmt is None:
        raise ScpackError(f"{p}: an HDF5 file without a 'format' attribute: not a file sc_jam wrote")
    if fmt == "scpack-checkpoint":
        raise ScpackError(f"{p}: an sc_jam checkpoint (the state of a run, for --resume), not a packing: "
                          f"continue the run with 'sc_jam --resume {p}', or load the packing file it wrote")
    if fmt != packing.FORMAT:
        raise ScpackError(f"{p}: format '{fmt}', not {packing.FORMAT}: not a packing file of sc_jam")
    return packing.read_packing(p, f)
