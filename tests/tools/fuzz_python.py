"""A seeded mutation fuzz loop over the Python reader, `scpack.load`, for a fixed time.

    fuzz_python.py SECONDS SEED WORKDIR GOOD.h5 [MORE.h5 ...]   (CASE=K in the environment: case K only)

Each case takes one of the good files (a packing with its response, a checkpoint) and spoils it
in one of two ways: its bytes (bits flipped, bytes and 8-byte words overwritten with random or
telling values, blocks cut, copied or repeated, a truncation at a random offset: as sc_fuzz,
fuzz.cpp), or its structure through h5py (a dataset or group deleted; a dataset replaced by one
of another type, shape or values; a group or a dataset where the other was, a dangling soft or
external link; an attribute deleted or given another type; the stored config spoiled); then
`scpack.load` reads it, in this process, as a user's script would. Pass: every call returns a Packing whose accessors work, or raises
`ScpackError` (the package's one error for bad input, python/scpack/errors.py). Anything else
fails: another exception (kept as WORKDIR/fail-K.h5 with its traceback's last line), a case
still running after 60 s (a hang), or a crash, which ends the process: WORKDIR/current names
the case and WORKDIR/case.h5 is its file. Case K of a seed is the same file on every machine.
Exit 0 if no case failed.
"""

import os
import random
import shutil
import signal
import sys
import time
import traceback

import h5py
import numpy as np

import scpack
from scpack import ScpackError

WORDS = [0, (1 << 64) - 1, 1 << 63, (1 << 63) - 1, 0xFFFFFFFF, 1 << 32, 8, 0x7FF8000000000000, 0x7FF0000000000000]


def offset(rng, n):
    """Half the time in the first 4 KiB (the superblock and the root group's metadata)."""
    return rng.randrange(max(1, min(n, 4096) if rng.random() < 0.5 else n))


def mutate_bytes(rng, b: bytearray) -> str:
    kind = rng.randrange(7)
    at = offset(rng, len(b))
    if kind == 0:
        for _ in range(rng.randint(1, 8)):
            b[offset(rng, len(b))] ^= 1 << rng.randrange(8)
        return "flip"
    if kind == 1:
        n = rng.randint(1, 16)
        b[at:at + n] = bytes(rng.randrange(256) for _ in range(len(b[at:at + n])))
        return "bytes"
    if kind == 2:
        w = rng.choice(WORDS).to_bytes(8, "little")
        b[at:at + 8] = w[:len(b[at:at + 8])]
        return "word"
    if kind == 3:
        del b[at:]
        return "truncate"
    if kind == 4:
        del b[at:at + rng.randint(1, 64)]
        return "cut"
    if kind == 5:
        src, n = rng.randrange(max(1, len(b))), rng.randint(1, 64)
        block = b[src:src + n][:max(0, len(b) - at)]
        b[at:at + len(block)] = block
        return "copy"
    b[at:at] = b[at:at + rng.randint(1, 32)]
    return "repeat"


def replacement(rng, ds: h5py.Dataset):
    """Another dataset for `ds`: another type, shape or values."""
    shape, kind = ds.shape, rng.randrange(9)
    if kind == 0:
        return "string", "not a number"
    if kind == 1:
        return "empty", np.zeros((0,) + shape[1:], dtype=ds.dtype if ds.dtype.kind in "iuf" else float)
    if kind == 2:
        return "row short", np.zeros((max(0, shape[0] - 1),) + shape[1:]) if shape else np.zeros(2)
    if kind == 3:
        return "extra axis", np.zeros(shape + (2,))
    if kind == 4:
        return "nan", np.full(shape, rng.choice([np.nan, np.inf, -np.inf, 1e308, -1.0, 0.0]))
    if kind == 5:
        return "bool", np.ones(shape, dtype=bool)
    if kind == 6:
        return "complex", np.ones(shape, dtype=complex)
    if kind == 7:
        return "huge index", np.full(shape, rng.choice([2**31 - 1, -(2**31), 2**62]), dtype=np.int64)
    return "compound", np.zeros(shape, dtype=[("a", "f8"), ("b", "i4")])


def mutate_structure(rng, path: str) -> str:
    with h5py.File(path, "r+") as f:
        names = []
        f.visit(names.append)
        objects = ["/"] + names
        kind = rng.randrange(6)
        name = rng.choice(names)
        if kind == 0:
            del f[name]
            return f"delete {name}"
        if kind == 1:
            datasets = [n for n in names if isinstance(f[n], h5py.Dataset)]
            name = rng.choice(datasets)
            what, data = replacement(rng, f[name])
            del f[name]
            f[name] = data
            return f"{what} {name}"
        if kind == 2:
            del f[name]
            link = rng.randrange(4)
            if link == 0:
                f[name] = h5py.SoftLink("/no/such/thing")
            elif link == 1:
                f[name] = h5py.ExternalLink("missing.h5", "/x")
            elif link == 2:
                f.create_group(name)
            else:
                f[name] = np.zeros(3)
            return f"{('soft link', 'external link', 'group', 'dataset')[link]} for {name}"
        if kind in (3, 4):
            obj = f[rng.choice(objects)] if kind == 3 else f
            keys = list(obj.attrs)
            key = rng.choice(keys) if keys and rng.random() < 0.8 else rng.choice(["format", "format_version", "status"])
            if key in obj.attrs and rng.random() < 0.3:
                del obj.attrs[key]
                return f"attr del {obj.name}@{key}"
            value = rng.choice([7, -1, 2**40, 1.5, np.nan, True, "x", "", b"\xff\xfe", np.arange(3), np.zeros(0),
                                "scpack-packing", "scpack-checkpoint", "converged", "2"])
            obj.attrs[key] = value
            return f"attr {obj.name}@{key}={value!r}"
        if "config/resolved" in f:
            text = rng.choice(['{"scene": {"alpha": "four"}}', '{"scene": 3}', "[1, 2]", "{", '{"scene": {"alpha": null}}',
                               '{"scene": {"alpha": 1e999}}', "\udcff"])
            del f["config/resolved"]
            f["config/resolved"] = text.encode("utf-8", "surrogateescape") if rng.random() < 0.5 else text
            return f"config {text!r}"
        return "none"


def check_packing(p):
    """The accessors a user reaches for first: each must work on a packing load returned."""
    assert isinstance(p, scpack.Packing), f"load returned {type(p).__name__}, not a Packing"
    repr(p)
    n = p.n
    for a in (p.position, p.axis, p.quaternion, p.diameter, p.length):
        assert len(a) == n
    p.box_matrix, p.fractional(), p.species(), p.units, p.moduli(), p.status, p.config_resolved, p.config_given
    for exact in (False, True) if p.contacts_exact is not None else (False,):
        p.contact_number(exact), p.end_flags(exact), p.end_incidences(exact), p.rattlers(exact)


class Hang(BaseException):
    pass


def on_alarm(_sig, _frame):
    raise Hang("still running after 60 s")


def make_case(seed, k, goods, path):
    rng = random.Random(f"{seed}/{k}")
    good = rng.choice(goods)
    if rng.random() < 0.5:
        b = bytearray(open(good, "rb").read())
        what = "+".join(mutate_bytes(rng, b) for _ in range(rng.randint(1, 4)))
        open(path, "wb").write(b)
        return f"{os.path.basename(good)} {what}"
    shutil.copyfile(good, path)
    return f"{os.path.basename(good)} {mutate_structure(rng, path)}"


def main():
    seconds, seed, work, goods = float(sys.argv[1]), int(sys.argv[2]), sys.argv[3], sys.argv[4:]
    goods = [os.path.abspath(g) for g in goods]
    os.makedirs(work, exist_ok=True)
    os.chdir(work)
    only = os.environ.get("CASE")
    signal.signal(signal.SIGALRM, on_alarm)
    counts = {"accepted": 0, "refused": 0, "failed": 0, "unmade": 0}
    t0, k = time.monotonic(), int(only or 0)
    while only is not None or time.monotonic() - t0 < seconds:
        with open("current", "w") as f:
            f.write(f"{k}\n")
        try:
            what = make_case(seed, k, goods, "case.h5")
        except Exception:  # noqa: BLE001 h5py could not make this mutation: not a case
            counts["unmade"] += 1
            k += 1
            continue
        signal.alarm(60)
        try:
            check_packing(scpack.load("case.h5"))
            counts["accepted"] += 1
        except ScpackError:
            counts["refused"] += 1
        except BaseException as e:  # noqa: BLE001 anything else is a failure of the reader
            counts["failed"] += 1
            line = traceback.format_exc().strip().splitlines()[-1] if not isinstance(e, Hang) else "a hang"
            print(f"FAIL: case {k} ({what}): {type(e).__name__}: {line}")
            shutil.copyfile("case.h5", f"fail-{k}.h5")
        finally:
            signal.alarm(0)
        k += 1
        if only is not None:
            break
    cases = counts["accepted"] + counts["refused"] + counts["failed"]
    print(f"fuzz_python: {cases} cases in {time.monotonic() - t0:.1f} s (seed {seed}): {counts['accepted']} accepted, "
          f"{counts['refused']} refused with ScpackError, {counts['failed']} failed; {counts['unmade']} mutations unmade")
    return 1 if counts["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
