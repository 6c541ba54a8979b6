"""`Record`: one HDF5 group (or JSON object) as a dict that also answers attribute access.

sc_jam's groups grow new datasets over time; a dict keyed by the dataset names keeps every one
of them without a class per group, and attribute access (``p.observables.z``) keeps notebooks
short. HDF5 attributes of the group live apart, in ``.attrs``.
"""

from __future__ import annotations

import numpy as np


class Record(dict):
    """Datasets (or sub-groups) as items and attributes; the group's HDF5 attributes in ``attrs``;
    each dataset's ``units`` attribute in ``units`` (``p.observables.units["p"] == "k_n / d"``;
    the texts are docs/units.md's; empty for a file written before sc_jam wrote them)."""

    def __init__(self, items=(), attrs=None, name: str = "", units=None):
        super().__init__(items)
        self.attrs = dict(attrs or {})
        self.name = name
        self.units = dict(units or {})

    def __getattr__(self, key):
        try:
            return self[key]
        except KeyError:
            raise AttributeError(f"{self.name or 'record'} has no item '{key}' (items: {', '.join(self)})") from None

    def __dir__(self):
        return list(super().__dir__()) + [k for k in self if k.isidentifier()]

    def __repr__(self):
        inner = ", ".join(f"{k}={_short(v)}" for k, v in self.items())
        return f"Record({self.name!r}: {inner})"


def _short(v):
    if isinstance(v, np.ndarray):
        return f"array{v.shape}<{v.dtype}>" if v.size > 6 else np.array2string(v, separator=",", threshold=6)
    if isinstance(v, Record):
        return f"Record({v.name!r})"
    if isinstance(v, str) and len(v) > 40:
        return repr(v[:37] + "...")
    return repr(v)


def plain(value):
    """A numpy scalar as the Python number it holds, bytes as str; arrays and the rest unchanged.

    h5py gives numpy scalars (``np.float64(0.5)`` in numpy 2's repr) and bytes for fixed-length
    strings; a user reading a packing wants ``0.5`` and ``'converged'``.
    """
    if isinstance(value, bytes):
        return value.decode("utf-8")
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray) and value.dtype.kind in "SO" and value.ndim == 0:
        return plain(value[()])
    return value


def from_json(value, name: str = ""):
    """A parsed JSON value with every object turned into a Record (lists kept, None kept)."""
    if isinstance(value, dict):
        return Record({k: from_json(v, k) for k, v in value.items()}, name=name)
    if isinstance(value, list):
        return [from_json(v, name) for v in value]
    return value
