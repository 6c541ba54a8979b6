"""A packing file that sc_jam wrote (format ``scpack-packing``, version 1), read into numpy.

Every group of the file becomes a `Record` keyed by its dataset names, with its HDF5
attributes in ``.attrs``: ``p.observables.z``, ``p.run.attrs['status']``,
``p.response.shear.mu``. The layout is docs/file_format.md; nothing is
renamed, so a dataset's path in the file is its path here. On top of that, the numbers a user
asks for first (centres, axes, diameters, lengths, the box matrix, per-rod contact counts and
end contacts) are properties of `Packing`.

Units (docs/units.md): lengths in the small cap diameter d, energies in k_n d^2, forces in
k_n d, pressures and moduli in k_n / d, time in sqrt(m / k_n).
"""

from __future__ import annotations

import json
import os

import h5py
import numpy as np

from .errors import ScpackError
from .packing_check import check
from .record import Record, from_json, plain

FORMAT = "scpack-packing"
FORMAT_VERSION = 1


def read_group(group: h5py.Group, name: str = "") -> Record:
    """Every dataset and sub-group of `group`, strings as str, scalars as Python numbers."""
    items, units = {}, {}
    for key, obj in group.items():
        if obj is None:  # h5py's answer for a soft or external link to nothing
            raise ValueError(f"{group.name.rstrip('/')}/{key}: a link to nothing")
        if isinstance(obj, h5py.Group):
            items[key] = read_group(obj, key)
            continue
        items[key] = read_dataset(obj)
        if "units" in obj.attrs:
            units[key] = plain(obj.attrs["units"])
    attrs = {k: plain(v) for k, v in group.attrs.items()}
    return Record(items, attrs, name or group.name, units)


def read_dataset(ds: h5py.Dataset):
    # h5py hands variable-length strings over as bytes; sc_jam writes them as UTF-8
    if h5py.check_string_dtype(ds.dtype) is not None:
        value = ds.asstr()[()]
        return value if ds.shape == () else np.asarray(value, dtype=object)
    value = ds[()]
    return plain(value) if ds.shape == () else value


class Packing:
    """One jammed packing: rods, box, contacts, observables, run record, config, provenance and,
    where the protocols ran, the response series and fits (``response``, else None)."""

    def __init__(self, path: str, root: Record):
        self.path = path
        self.root = root
        self.format = root.attrs.get("format")
        self.format_version = root.attrs.get("format_version")
        self.particles: Record = root["particles"]
        self.box: Record = root["box"]
        self.contacts: Record = root["contacts"]
        self.contacts_exact: Record | None = root.get("contacts_exact")
        self.observables: Record = root["observables"]
        self.observables_exact: Record | None = root.get("observables_exact")
        self.model: Record | None = root.get("model")
        self.run: Record = root["run"]
        self.config: Record | None = root.get("config")
        self.provenance: Record | None = root.get("provenance")
        self.response: Record | None = root.get("response")
        self._source = None  # scpack.jam / scpack.respond: the run behind it, which save() writes

    def save(self, path):
        """Write a packing from `scpack.jam` or `scpack.respond` as sc_jam writes it (atomically):
        the same file as ``sc_jam CONFIG`` (with ``--protocol``) or ``sc_jam --from``, but for
        the provenance's command line and the wall times. A packing loaded from a file is that file."""
        if self._source is None:
            raise ScpackError(f"{self.path}: save: only a packing from scpack.jam or scpack.respond has a run to "
                              "write (this one is already its file)")
        target = os.fspath(path)
        try:
            self._source.save(target)
        except (RuntimeError, OSError) as e:  # the core's write error (a full disk, a bad name)
            raise ScpackError(f"{target}: cannot write: {e}") from None

    def __repr__(self):
        where = repr(self.path) if self.path is not None else "(in memory)"
        z = self.observables.get("z", float("nan"))  # not checked by load: shown whatever it holds
        z = f"{z:.4g}" if _is_real(z) else repr(z)
        return f"<scpack.Packing {where}: N {self.n}, alpha {self.alpha_value:g}, status {self.status}, z {z}>"

    @property
    def units(self) -> dict:
        """The unit of every dataset that has one, by its path in the file: ``units["observables/p"]``
        is ``"k_n / d"`` (docs/units.md: lengths in d, energies in k_n d^2, time in sqrt(m / k_n);
        ``"dimensionless"`` for pure numbers and counts). Empty for a file written before sc_jam
        wrote the ``units`` attributes (the units are the same)."""
        out = {}

        def walk(rec, prefix):
            for key, unit in rec.units.items():
                out[prefix + key] = unit
            for key, value in rec.items():
                if isinstance(value, Record):
                    walk(value, prefix + key + "/")

        walk(self.root, "")
        return out

    # --- rods -------------------------------------------------------------------------------
    @property
    def n(self) -> int:
        return int(self.particles["position"].shape[0])

    @property
    def position(self) -> np.ndarray:
        """Centres (N, 3) as stored: in the primary cell of the tilted box, origin at the corner."""
        return self.particles["position"]

    @property
    def quaternion(self) -> np.ndarray:
        """Orientations (N, 4) as (w, x, y, z); the rod axis is q e_z q*."""
        return self.particles["quaternion"]

    @property
    def axis(self) -> np.ndarray:
        """Unit rod axes (N, 3): the file's ``particles/axis``, else computed from the quaternions."""
        if "axis" in self.particles:
            return self.particles["axis"]
        return axis_of(self.quaternion)

    @property
    def diameter(self) -> np.ndarray:
        return self.particles["diameter"]

    @property
    def length(self) -> np.ndarray:
        """Cylinder lengths l (the caps are extra: a rod's tip-to-tip length is l + d)."""
        return self.particles["length"]

    @property
    def alpha_value(self) -> float:
        """The aspect ratio: ``scene.alpha`` of the stored config, else the median l/d."""
        cfg = self.config_resolved  # load checks it is a JSON object, not what it holds
        scene = cfg.get("scene") if cfg is not None else None
        if isinstance(scene, dict) and _is_real(scene.get("alpha")):
            return float(scene["alpha"])
        return float(np.median(self.length / self.diameter))

    def species(self):
        """The distinct (d, l) pairs, sorted, and each rod's index into them."""
        pairs = np.stack([self.diameter, self.length], axis=1)
        kinds, typeid = np.unique(pairs, axis=0, return_inverse=True)
        return [(float(d), float(l)) for d, l in kinds], np.asarray(typeid).reshape(-1).astype(np.int32)

    # --- box --------------------------------------------------------------------------------
    @property
    def edge(self) -> float:
        return float(self.box["edge"])

    @property
    def strain(self) -> float:
        """The Lees-Edwards shear strain gamma: the tilt xy of the box."""
        return float(self.box["shear_strain"])

    @property
    def box_matrix(self) -> np.ndarray:
        """H with the box vectors as columns: a1 = (L, 0, 0), a2 = (gamma L, L, 0), a3 = (0, 0, L)."""
        L, g = self.edge, self.strain
        return np.array([[L, g * L, 0.0], [0.0, L, 0.0], [0.0, 0.0, L]])

    def fractional(self) -> np.ndarray:
        """Centres in fractional coordinates of the box, wrapped into [0, 1)."""
        f = self.position @ np.linalg.inv(self.box_matrix).T
        f -= np.floor(f)
        f[f >= 1.0] = 0.0  # floor of a tiny negative number leaves exactly 1
        return f

    # --- contacts ---------------------------------------------------------------------------
    def contact_set(self, exact: bool = False) -> Record:
        """``contacts`` (the model's near-parallel rule), or ``contacts_exact`` (exact geometry)."""
        if not exact:
            return self.contacts
        if self.contacts_exact is None:
            raise ScpackError(f"{self.path}: no contacts_exact group")
        return self.contacts_exact

    def contact_number(self, exact: bool = False) -> np.ndarray:
        """Contacts of each rod (N,), each pair counted for both of its rods."""
        c = self.contact_set(exact)
        return (np.bincount(c["i"], minlength=self.n) + np.bincount(c["j"], minlength=self.n)).astype(np.int32)

    def end_flags(self, exact: bool = False):
        """(minus, plus): per rod, whether it has a contact at its -1 end and at its +1 end."""
        c = self.contact_set(exact)
        minus = np.zeros(self.n, dtype=bool)
        plus = np.zeros(self.n, dtype=bool)
        for rods, ends in ((c["i"], c["end_i"]), (c["j"], c["end_j"])):
            minus[rods[ends < 0]] = True
            plus[rods[ends > 0]] = True
        return minus, plus

    def end_incidences(self, exact: bool = False) -> np.ndarray:
        """End contacts of each rod (N,): contacts whose point on this rod is at one of its ends."""
        c = self.contact_set(exact)
        return (np.bincount(c["i"][c["end_i"] != 0], minlength=self.n) +
                np.bincount(c["j"][c["end_j"] != 0], minlength=self.n)).astype(np.int32)

    def rattlers(self, exact: bool = False) -> np.ndarray:
        """Rods with no contact (N,) bool: the paper's rattlers, as ``observables/N_r`` counts them."""
        return self.contact_number(exact) == 0

    # --- run, config, response ----------------------------------------------------------------
    @property
    def status(self) -> str:
        return self.run.attrs.get("status", "?")

    @property
    def config_resolved(self):
        """The complete config the run used (every key), as nested Records."""
        return _json_of(self.config, "resolved")

    @property
    def config_given(self):
        """The config as the user gave it."""
        return _json_of(self.config, "given")

    def moduli(self) -> dict:
        """The fitted moduli of ``response/`` (K, K_s, mu, mu_s and their errors), and those of the
        linear response under ``"hessian"`` (a dict: K, K_s, mu, mu_s, their affine parts, the
        solves' residuals); empty without a response."""
        out = {}
        if self.response is None:
            return out
        for kind, m in (("bulk", "K"), ("shear", "mu")):
            s = self.response.get(kind)
            if not isinstance(s, Record):  # absent (or a dataset of that name: not a series)
                continue
            for key in (m, m + "_err", m + "_s", m + "_s_err"):
                if key in s:
                    out[key] = s[key]
        h = self.response.get("hessian")
        if isinstance(h, Record):
            out["hessian"] = {k: h[k] for k in ("K", "K_s", "mu", "mu_s", "K_affine", "K_s_affine", "mu_affine",
                                                "mu_s_affine", "residual_bulk", "residual_shear", "status") if k in h}
        return out


    def spectrum(self) -> dict:
        """The vibrational modes of ``response/spectrum`` (``--protocol spectrum``): ``omega2``
        (ascending, 5 per rod), ``weight_sliding``, ``weight_transverse``, ``weight_rotation``
        (numpy arrays, one value per mode), and the zero-mode count beside its prediction
        (docs/linear_response.md, "Spectrum"); empty without one."""
        s = None if self.response is None else self.response.get("spectrum")
        return dict(s.items()) if isinstance(s, Record) else {}


def _json_of(config: Record | None, key: str):
    if config is None or not isinstance(config.get(key), str):  # load checks only /config/resolved
        return None
    try:
        return from_json(json.loads(config[key]), key)
    except json.JSONDecodeError:
        return None


def _is_real(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def axis_of(q: np.ndarray) -> np.ndarray:
    """Rotate e_z by unit quaternions (w, x, y, z): the third column of the rotation matrix."""
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)], axis=1)


def read_packing(path: str, f: h5py.File) -> Packing:
    if "format_version" not in f.attrs:
        raise ScpackError(f"{path}: attribute format_version: missing")
    version = plain(f.attrs["format_version"])
    if isinstance(version, bool) or not isinstance(version, int):
        raise ScpackError(f"{path}: attribute format_version: {version!r}, not an integer")
    if version != FORMAT_VERSION:
        raise ScpackError(f"{path}: attribute format_version: {version} (this scpack reads {FORMAT_VERSION})")
    check(path, f)
    return Packing(path, read_group(f, "/"))
