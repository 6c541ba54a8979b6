"""The checks `scpack.load` makes of a packing file before it reads it (docs/hostile_files.md):
what `Packing` hands out must be there, of the right shape and type, with sane values."""

from __future__ import annotations

import json

import h5py
import numpy as np

from .errors import ScpackError
from .record import plain


# Datasets a packing must have, with their shapes ("N" rods, "M" contacts, an int a fixed width).
_REQUIRED = {
    "particles/position": ("N", 3),
    "particles/quaternion": ("N", 4),
    "particles/diameter": ("N",),
    "particles/length": ("N",),
    "box/edge": (),
    "box/shear_strain": (),
    "contacts/i": ("M",),
    "contacts/j": ("M",),
    "contacts/end_i": ("M",),
    "contacts/end_j": ("M",),
    "contacts/overlap": ("M",),
    "contacts/force": ("M", 3),
    "contacts/com_separation": ("M", 3),
}
_OPTIONAL = {"particles/axis": ("N", 3)}  # checked where present
# the exact geometry's contacts (contact_set(exact=True)): where the group is, as contacts, its own M
_EXACT = {"contacts_exact/" + k.split("/")[1]: tuple("M_exact" if w == "M" else w for w in shape)
          for k, shape in _REQUIRED.items() if k.startswith("contacts/")}
_INTEGERS = {g + "/" + k for g in ("contacts", "contacts_exact") for k in ("i", "j", "end_i", "end_j")}
_FINITE = ("particles/position", "particles/quaternion", "particles/axis", "particles/diameter", "particles/length",
           "box/edge", "box/shear_strain") + tuple(g + "/" + k for g in ("contacts", "contacts_exact")
                                                   for k in ("overlap", "force", "com_separation"))
_GROUPS = ("particles", "box", "contacts", "observables", "run")
_OPTIONAL_GROUPS = ("contacts_exact", "observables_exact", "model", "config", "provenance", "response")
# per step of a response series: (S,) or (S, 3, 3), S = len(strain)
_SERIES = ("strain", "p", "p_s", "sigma", "sigma_s", "P", "P_side", "z", "z_e", "z_s", "f", "dz", "E", "volume",
           "edge", "box_strain", "N_c", "made", "broken", "steps", "residual_force", "residual_torque", "status",
           "branch")
# sc_jam writes unit quaternions and axes to double precision; 1e-6 allows another writer's
# rounding and still refuses a spoiled row (as sc_jam's own reader, tools/sc_jam/input.cpp)
_UNIT_TOL = 1e-6


def check(path: str, f: h5py.File):
    """Refuse a packing file that is not whole and sane, as sc_jam's and sc_analyze's readers do
    (docs/hostile_files.md): a missing group or dataset, a wrong shape or type, NaN/Inf in the rods,
    the box or the contacts, non-unit quaternions or axes, diameters <= 0, lengths < 0, no rods,
    contact indices out of range, a stored config that is not JSON, a response series of unequal
    lengths. The message is one line, "PATH: /DATASET: why"."""

    def fail(where, why):
        raise ScpackError(f"{path}: /{where}: {why}")

    for g in _GROUPS:
        if g not in f or not isinstance(f[g], h5py.Group):
            fail(g, "missing group")
    for g in _OPTIONAL_GROUPS:
        if g in f and not isinstance(f[g], h5py.Group):
            fail(g, "a dataset, not a group")
    contact_sets = ["contacts"]
    checked = list(_REQUIRED.items()) + list(_OPTIONAL.items())
    if "contacts_exact" in f:
        contact_sets.append("contacts_exact")
        checked += list(_EXACT.items())
    sizes = {}
    values = {}
    for name, want in checked:
        if name not in f:
            if name in _OPTIONAL:
                continue
            fail(name, "missing")
        ds = f[name]
        if not isinstance(ds, h5py.Dataset):
            fail(name, "a group, not a dataset")
        kind = ds.dtype.kind
        if name in _INTEGERS and kind not in "iu":
            fail(name, f"{ds.dtype}, expected integers")
        if kind not in "iuf":
            fail(name, f"{ds.dtype}, expected numbers")
        shape = ds.shape
        bad = len(shape) != len(want)
        for got, w in zip(shape, want):
            if isinstance(w, str):
                bad |= sizes.setdefault(w, got) != got
            else:
                bad |= got != w
        if bad:
            expected = "(" + ", ".join(str(sizes.get(w, w)) if isinstance(w, str) else str(w) for w in want) + ")"
            fail(name, f"shape {shape}, expected {expected if want else 'a scalar'}")
        values[name] = ds[()]
    for name in _FINITE:
        if name in values:
            v = np.asarray(values[name], dtype=float)
            if not np.isfinite(v).all():
                k = int(np.flatnonzero(~np.isfinite(v.reshape(-1)))[0])
                fail(name, f"non-finite value at element {k}")
    n = sizes["N"]
    if n < 1:
        fail("particles/position", "0 rods (a packing has at least one)")
    for name in ("particles/quaternion", "particles/axis"):
        if name in values:
            norm = np.linalg.norm(values[name], axis=1)
            off = np.flatnonzero(~(np.abs(norm - 1) <= _UNIT_TOL))
            if off.size:
                fail(name, f"row {int(off[0])} has norm {norm[off[0]]:.6g}, not 1")
    for name, test, say in (("particles/diameter", lambda v: v > 0, "not > 0"),
                            ("particles/length", lambda v: v >= 0, "not >= 0")):
        off = np.flatnonzero(~test(values[name]))
        if off.size:
            fail(name, f"row {int(off[0])} is {values[name][off[0]]:g}, {say}")
    if not values["box/edge"] > 0:
        fail("box/edge", f"{values['box/edge']}, not > 0")
    for g in contact_sets:
        for key in ("i", "j"):
            idx = values[g + "/" + key]
            if idx.size and (idx.min() < 0 or idx.max() >= n):
                fail(g + "/" + key, f"an index outside [0, {n})")
        for key in ("end_i", "end_j"):
            e = values[g + "/" + key]
            if e.size and not np.isin(e, (-1, 0, 1)).all():
                fail(g + "/" + key, "a value outside {-1, 0, 1}")
    status = f["run"].attrs.get("status")
    if not isinstance(plain(status), str):
        fail("run", "no status attribute (a string)" if status is None else "status attribute not a string")
    if "config/resolved" in f:
        ds = f["config/resolved"]
        if not isinstance(ds, h5py.Dataset) or h5py.check_string_dtype(ds.dtype) is None or ds.shape != ():
            fail("config/resolved", "not a scalar string")
        try:
            if not isinstance(json.loads(ds.asstr()[()]), dict):
                fail("config/resolved", "not a JSON object")
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            fail("config/resolved", f"not valid JSON ({e})")
    if "response" in f:
        for kind, g in f["response"].items():
            if not isinstance(g, h5py.Group):
                continue
            where = f"response/{kind}"
            if kind == "spectrum":  # the vibrational modes: per-mode columns, and scalars
                modes = 5 * n
                for key, ds in g.items():
                    if not isinstance(ds, h5py.Dataset) or ds.dtype.kind not in "iuf":
                        fail(f"{where}/{key}", "not numbers")
                    if key == "omega2" or key.startswith("weight_"):
                        if ds.shape != (modes,):
                            fail(f"{where}/{key}", f"shape {ds.shape}, expected ({modes},) (5 per rod)")
                        if not np.isfinite(ds[()]).all():
                            fail(f"{where}/{key}", "non-finite value")
                    elif ds.shape != ():
                        fail(f"{where}/{key}", "not a number")
                if "omega2" not in g:
                    fail(where + "/omega2", "missing")
                continue
            if kind == "hessian":  # the linear response: scalars, no series (docs/linear_response.md)
                for key, ds in g.items():
                    if not isinstance(ds, h5py.Dataset) or ds.shape != () or ds.dtype.kind not in "iuf":
                        fail(f"{where}/{key}", "not a number (the linear response holds scalars)")
                continue
            if "strain" not in g or not isinstance(g["strain"], h5py.Dataset) or len(g["strain"].shape) != 1:
                fail(where + "/strain", "missing or not a series (S)")
            steps = g["strain"].shape[0]
            for key in _SERIES:
                if key not in g:
                    continue
                ds = g[key]
                want = (steps, 3, 3) if key in ("P", "P_side") else (steps,)
                if not isinstance(ds, h5py.Dataset) or ds.dtype.kind not in "iuf" or ds.shape != want:
                    got = ds.shape if isinstance(ds, h5py.Dataset) else "a group"
                    fail(f"{where}/{key}", f"shape {got}, expected {want} (S = {steps} steps of strain)")
            strain = g["strain"][()]
            if strain.dtype.kind not in "iuf" or not np.isfinite(strain).all():
                fail(where + "/strain", "non-finite value" if strain.dtype.kind in "iuf" else "not numbers")
