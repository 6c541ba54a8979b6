"""Checks of scpack.jam / scpack.respond (the compiled core) against the files that
tests/tools/python_bindings.sh made with sc_jam in WORKDIR: jam.h5 (cfg.json, seed 7),
jam_response.h5 (the same with --protocol bulk,shear), from.h5 (sc_jam --from jam.h5), seed8.h5.

The reference is sc_jam's file as h5py reads it: every dataset and attribute, compared bit for
bit (the bytes of each number, dtypes and shapes) with the record the bindings return and with
the file their save() writes. Only what measures the clock or names the call may differ: wall
times, steps per second, the provenance's host, date and command line. Prints one line per
check; exits 1 on the first failure.
"""

import json
import os
import struct
import sys

import h5py
import numpy as np

work = sys.argv[1]
units_doc = os.path.abspath(sys.argv[2])  # docs/units.md
os.chdir(work)

import scpack  # noqa: E402

# names whose values are clocks or the caller, never the physics
VOLATILE_DATASETS = {"run/wall_seconds", "run/wall_seconds_last_session", "run/steps_per_second",
                     "response/bulk/wall_seconds", "response/shear/wall_seconds", "response/hessian/wall_seconds",
                     "response/spectrum/wall_seconds"}
VOLATILE_ATTRS = {("provenance", "host"), ("provenance", "date"), ("provenance", "command_line"),
                  ("response", "wall_seconds"), ("response", "command_line")}


def ok(cond, what):
    if not cond:
        print(f"FAIL: {what}")
        sys.exit(1)
    print(f"ok: {what}")


def without_output_path(resolved):
    """A resolved config without output.path: sc_jam stores the --output it wrote to, a packing
    jammed from Python (before save) the config's."""
    c = json.loads(resolved)
    c["output"].pop("path")
    return c


def same_value(a, b):
    """Bit-for-bit equality of two values as h5py or the bindings give them: arrays by dtype,
    shape and bytes; floats by their 8 bytes (so -0 != 0, and NaN == NaN); ints and str by value."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
    if isinstance(a, np.generic):
        a = a.item()
    if isinstance(b, np.generic):
        b = b.item()
    if isinstance(a, bytes):
        a = a.decode()
    if isinstance(b, bytes):
        b = b.decode()
    if type(a) is not type(b):
        return False
    if isinstance(a, float):
        return struct.pack("<d", a) == struct.pack("<d", b)
    return a == b


def file_tree(path):
    """{name: value} and {(group, attr): value} of a whole HDF5 file, as h5py reads it."""
    data, attrs = {}, {}
    with h5py.File(path, "r") as f:
        for k, v in f.attrs.items():
            attrs[("", k)] = v
        def visit(name, obj):
            for k, v in obj.attrs.items():
                attrs[(name, k)] = v
            if isinstance(obj, h5py.Dataset):
                if h5py.check_string_dtype(obj.dtype) is not None:
                    data[name] = obj.asstr()[()]
                else:
                    data[name] = obj[()]
        f.visititems(visit)
    return data, attrs


class Mem(tuple):
    """record_tree's answer: a packing in memory, not a file."""


def record_tree(rec, prefix=""):
    """The same two maps of a Packing's root Record (nested Records with .attrs)."""
    return Mem(_record_tree(rec, prefix))


def _record_tree(rec, prefix):
    data, attrs = {}, {}
    for k, v in rec.attrs.items():
        attrs[(prefix, k)] = v
    for k, v in rec.items():
        name = f"{prefix}/{k}" if prefix else k
        if isinstance(v, scpack.Record):
            d, a = _record_tree(v, name)
            data.update(d)
            attrs.update(a)
        else:
            data[name] = v
            if k in rec.units:  # a dataset's units attribute
                attrs[(name, "units")] = rec.units[k]
    return data, attrs


def differences(want, got, only=None, saved=True):
    """Names where two (data, attrs) pairs differ, the volatile ones left out; `only`: a prefix;
    saved=False: a record in memory, whose config/resolved may name another output.path."""
    (wd, wa), (gd, ga) = want, got
    keep = (lambda n: n.startswith(only)) if only else (lambda n: True)
    out = []
    for n in sorted(set(wd) | set(gd)):
        if not keep(n) or n in VOLATILE_DATASETS:
            continue
        if n not in wd or n not in gd:
            out.append(f"{n}: only in {'the file' if n in wd else 'the bindings'}")
        elif n == "config/resolved" and not saved:
            if without_output_path(wd[n]) != without_output_path(gd[n]):
                out.append(f"{n}: differs (beyond output.path)")
        elif not same_value(wd[n], gd[n]):
            out.append(f"{n}: differs")
    for n in sorted(set(wa) | set(ga), key=str):
        if not keep(n[0]) or n in VOLATILE_ATTRS:
            continue
        if n not in wa or n not in ga:
            out.append(f"{n[0]}@{n[1]}: only in {'the file' if n in wa else 'the bindings'}")
        elif not same_value(wa[n], ga[n]):
            out.append(f"{n[0]}@{n[1]}: differs")
    return out


def equal(want, got, what, only=None, least=0):
    d = differences(want, got, only, saved=not isinstance(got, Mem))
    n = len([k for k in want[0] if not only or k.startswith(only)])
    ok(not d and n >= least, f"{what}: {n} datasets bit for bit" + (f" (first differences: {d[:5]})" if d else ""))


def save(packing, name):
    """packing.save(name) in py/: the same relative name as sc_jam's --output, which the stored
    config records; returns the file's path."""
    os.makedirs("py", exist_ok=True)
    os.chdir("py")
    try:
        packing.save(name)
    finally:
        os.chdir("..")
    return os.path.join("py", name)


jam_file = file_tree("jam.h5")
resp_file = file_tree("jam_response.h5")
from_file = file_tree("from.h5")

# --- units: every numeric dataset of sc_jam's files has one, and it is docs/units.md's ----------
with open(units_doc, encoding="utf-8") as f:
    documented = {line.split("|")[1].strip().strip("`") for line in f
                  if line.startswith("| `") and line.count("|") >= 4}
for fname, (data, attrs), least in (("jam_response.h5", resp_file, 150), ("from.h5", from_file, 150),
                                    ("ckpt.h5", file_tree("ckpt.h5"), 20)):
    numeric = [n for n, v in data.items() if not isinstance(v, str)]
    missing = [n for n in numeric if (n, "units") not in attrs]
    unknown = sorted({str(attrs[(n, "units")]) for n in numeric if (n, "units") in attrs} - documented)
    ok(not missing and not unknown and len(numeric) >= least,
       f"{fname}: all {len(numeric)} numeric datasets have units, each a unit of docs/units.md"
       + (f" (without: {missing[:5]}; not in docs/units.md: {unknown})" if missing or unknown else ""))

# --- the comparison can fail: another seed's packing differs in the physics ------------------
p = scpack.jam("cfg.json", threads=1)
d = differences(file_tree("seed8.h5"), record_tree(p.root), saved=False)
ok(any(x.startswith("particles/position") for x in d) and any(x.startswith("run/steps") for x in d),
   f"seed 8's file differs from seed 7's jam ({len(d)} items, positions and steps among them)")

# --- jam: the record and the saved file are sc_jam's ---------------------------------------
ok(isinstance(p, scpack.Packing) and p.status == "converged" and p.response is None, "jam(cfg.json): a converged Packing")
equal(jam_file, record_tree(p.root), "jam(cfg.json) == sc_jam cfg.json", least=60)
equal(jam_file, file_tree(save(p, "jam.h5")), "jam(...).save() == sc_jam's file", least=60)
with open("cfg.json") as f:
    p_dict = scpack.jam(json.load(f), threads=1)
equal(jam_file, record_tree(p_dict.root), "jam(dict) == sc_jam cfg.json", least=60)
ok(p.units["observables/p"] == "k_n / d" and p.units["particles/position"] == "d" and p.units == scpack.load("jam.h5").units,
   f"Packing.units: {len(p.units)} datasets, the loaded file's the same")
ok(p.observables.N == 128 and p.run.steps > 0 and p.position.shape == (128, 3) and p.contacts.i.dtype == np.int32,
   f"the Packing's numbers: N {p.observables.N}, {p.run.steps} steps, z {p.observables.z:.4g}")

# --- the protocols: in the jam, on the jam's Packing, on the file -----------------------------
q = scpack.jam("cfg.json", threads=1, protocols=("bulk", "shear"))
equal(resp_file, record_tree(q.root), "jam(protocols=bulk,shear) == sc_jam --protocol bulk,shear", least=100)
r = scpack.respond(p, protocols=("bulk", "shear"), threads=1)
equal(resp_file, record_tree(r.root), "respond(jam's Packing) == sc_jam --protocol bulk,shear", least=100)
ok(p.response is None, "respond leaves its input as it was")
equal(resp_file, file_tree(save(r, "jam_response.h5")), "respond(...).save() == sc_jam's file", least=100)
s = scpack.respond("jam.h5", protocols="bulk,shear", threads=1)
equal(from_file, record_tree(s.root), "respond('jam.h5') == sc_jam --from jam.h5", least=100)
equal(from_file, file_tree(save(s, "from.h5")), "respond('jam.h5').save() == sc_jam --from's file", least=100)
ok(len(r.response.shear.sigma) == 4 and np.isfinite(r.response.shear.mu) and r.moduli()["K"] > 0,
   f"series and fits: mu {r.response.shear.mu:.4g}, K {r.response.bulk.K:.4g}")

# --- the linear response: respond(protocols="hessian,spectrum") is sc_jam --from --protocol
# hessian,spectrum, and load() reads such a file (response/hessian holds scalars, not a series;
# response/spectrum a column per mode)
h = scpack.respond("jam.h5", protocols="hessian,spectrum", threads=1)
equal(file_tree("hes.h5"), record_tree(h.root), "respond('jam.h5', hessian,spectrum) == sc_jam --from --protocol hessian,spectrum", least=100)
sp = scpack.load("hes.h5").spectrum()
ok(len(sp.get("omega2", ())) == 5 * len(h.particles.position) and sp.get("zero_modes") == sp.get("predicted_zero_modes")
   and np.array_equal(sp["omega2"], h.spectrum()["omega2"]),
   f"load('hes.h5').spectrum(): {len(sp.get('omega2', ()))} modes, {sp.get('zero_modes')} zero, predicted {sp.get('predicted_zero_modes')}")
loaded = scpack.load("hes.h5").moduli().get("hessian", {})
ok(loaded.get("K", 0) > 0 and loaded.get("K") == h.moduli()["hessian"]["K"] and loaded.get("status") == 0,
   f"load('hes.h5').moduli()['hessian']: K {loaded.get('K')}, status {loaded.get('status')}")

# --- bad input: ValueError with sc_jam's message, naming the key ------------------------------
def raises(exc, call, needle, what):
    try:
        call()
    except exc as e:
        ok(needle in str(e), f"{what}: {exc.__name__}: {e}")
        return
    except Exception as e:  # noqa: BLE001
        ok(False, f"{what}: {type(e).__name__} ({e}), expected {exc.__name__}")
    ok(False, f"{what}: no exception")


raises(ValueError, lambda: scpack.jam({"scene": {"phi": 1.2}}), "scene.phi", "scene.phi 1.2")
raises(ValueError, lambda: scpack.jam({"scene": {"alpah": 3}}), 'did you mean "scene.alpha"', "a misspelt key")
raises(ValueError, lambda: scpack.jam("cfg.json", protocols="bluk"), "protocols", "protocols 'bluk'")
raises(ValueError, lambda: scpack.jam("no_such.json"), "no_such.json", "a missing config file")
raises(ValueError, lambda: scpack.jam("cfg.json", threads=-1), "threads", "threads -1")
raises(ValueError, lambda: scpack.respond(p, config={"scene": {"n": 64}}), "scene", "respond with a scene section")
raises(scpack.ScpackError, lambda: scpack.respond("no_such.h5"), "no such file", "respond on a missing file")
raises(scpack.ScpackError, lambda: scpack.load("seed8.h5").save("x.h5"), "save", "save of a loaded packing")
ok(not os.path.exists("x.h5"), "nothing written by a refused save")
print("python_bindings: all checks passed")
