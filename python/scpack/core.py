"""Jam and deform packings from Python: `jam(config)` and `respond(packing)` call sc_jam's own
code (the compiled module ``scpack._core``, built with the C++ tools when pybind11 is found),
so the numbers are those `sc_jam` writes for the same config, seed and thread count, bit for bit.

    p = scpack.jam({"scene": {"n": 128, "alpha": 2, "phi": 0.75, "seed": 5}}, threads=1)
    p.position, p.observables.z, p.run.steps          # the same names as scpack.load's
    r = scpack.respond(p, protocols=("bulk", "shear"))
    r.response.shear.mu, r.response.bulk.p             # the fits and the series
    r.save("packing.h5")                               # the file sc_jam writes

The result is a `Packing`, the class `scpack.load` returns, with every group of the file sc_jam
would write (its provenance names this call instead of a command line). A bad config raises
ValueError with sc_jam's message, which names the key; a run that diverged raises RuntimeError;
Ctrl-C stops a run at its next check window (KeyboardInterrupt).
"""

from __future__ import annotations

import errno
import json
import os
import stat
import warnings

from .errors import ScpackError
from .packing import Packing
from .record import Record


class MissingCore(ScpackError, ImportError):
    """scpack._core was not built (no pybind11 when the C++ tools were built)."""


_core_module = None


def _core():
    """The compiled module, imported on first use so that load/export/render work without it."""
    global _core_module
    if _core_module is None:
        # libgomp reads its spin setting once, as it loads: bound it as sc_jam does (docs/sc_jam.md,
        # Threads), unless the caller chose; a run's numbers do not depend on it
        if "GOMP_SPINCOUNT" not in os.environ and "OMP_WAIT_POLICY" not in os.environ:
            os.environ["GOMP_SPINCOUNT"] = "1000"
        try:
            from . import _core as m
        except ImportError as e:
            raise MissingCore("scpack was built without the compiled core (scpack._core): jam and respond need it; "
                              "build the C++ tools with pybind11 in the venv (scripts/bootstrap.sh does), "
                              f"then import again ({e})") from None
        _core_module = m
    return _core_module


def have_core() -> bool:
    """Whether scpack._core is built and imports."""
    try:
        _core()
        return True
    except MissingCore:
        return False


def default_config(with_doc: bool = False) -> dict:
    """sc_jam's complete default config (``sc_jam --print-default-config``), as a dict."""
    return json.loads(_core().default_config(with_doc))


def _config_text(config) -> tuple[str, str]:
    """(JSON text, origin for messages) of a dict, a path to a JSON file, or None (the default scene)."""
    if config is None:
        return "{}", "built-in default"
    if isinstance(config, dict):
        return json.dumps(config), "config"
    if isinstance(config, (str, os.PathLike)):
        path = os.fspath(config)
        return _read_config_file(path), path
    raise TypeError(f"config: a dict, a path to a JSON file or None, not {type(config).__name__}")


MAX_CONFIG_BYTES = 4 << 20  # as sc_jam (tools/sc_jam/config.hpp, kMaxConfigBytes)


def _read_config_file(path: str) -> str:
    """A config file's text: a regular file of at most MAX_CONFIG_BYTES, checked on the opened
    file before it is read (/dev/zero was read until memory ran out, a FIFO until its writer
    closed it; opened without blocking, it is refused at once)."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as e:
        why = "a loop of symbolic links" if e.errno == errno.ELOOP else e.strerror
        raise ValueError(f"{path}: cannot read the config file ({why})") from None
    with os.fdopen(fd, "rb") as f:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            what = ("a directory" if stat.S_ISDIR(st.st_mode) else "a character device" if stat.S_ISCHR(st.st_mode)
                    else "a FIFO" if stat.S_ISFIFO(st.st_mode) else "not a regular file")
            raise ValueError(f"{path}: the config is {what}, not a regular file")
        if st.st_size > MAX_CONFIG_BYTES:
            raise ValueError(f"{path}: the config file is {st.st_size} bytes, more than the {MAX_CONFIG_BYTES} a "
                             "config may have")
        data = f.read(MAX_CONFIG_BYTES + 1)
    if len(data) > MAX_CONFIG_BYTES:
        raise ValueError(f"{path}: the config file is more than the {MAX_CONFIG_BYTES} bytes a config may have")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ValueError(f"{path}: the config file is not UTF-8 text ({e})") from None


def _protocols(protocols) -> str:
    if protocols is None:
        return ""
    if isinstance(protocols, str):
        return protocols
    return ",".join(protocols)


def _int(value, name: str, default: int, least: int = 0) -> int:
    if value is None:
        return default
    if isinstance(value, bool) or not isinstance(value, int) or value < least:
        raise ValueError(f"{name} = {value!r}: must be an integer >= {least}")
    return value


def _record(group, name: str) -> Record:
    """The module's (items, attrs, units) triples as nested Records, as packing.read_group makes them."""
    items, attrs, units = group
    out = {}
    for key, value in items.items():
        out[key] = _record(value, key) if isinstance(value, tuple) else value
    return Record(out, attrs, name, units)


def _packing(jam) -> Packing:
    p = Packing(None, _record(jam.record(), "/"))
    p._source = jam
    return p


def jam(config=None, threads: int | None = None, max_steps: int | None = None, protocols=None) -> Packing:
    """A random start from `config` (a dict, a JSON file's path, or None for sc_jam's default
    scene), minimised as sc_jam minimises it, with its contacts and observables.

    threads: OpenMP threads (None: the config's execution.threads; 0: OMP_NUM_THREADS, else the
    core count), as ``sc_jam --threads``; max_steps as ``--max-steps``; protocols ("bulk",
    "shear", both, or "bulk,shear") as ``--protocol``: run after a converged jam, as sc_jam
    runs them, into ``response``. A jam that did not converge is returned with its status
    (``p.status``), its protocols not run, as sc_jam writes it with exit 3.
    """
    core = _core()
    text, origin = _config_text(config)
    cfg = core.parse_config(text, origin)
    j = core.jam(cfg, threads=_int(threads, "threads", -1), max_steps=_int(max_steps, "max_steps", 0, least=1),
                 protocols=_protocols(protocols))
    p = _packing(j)
    if p.status != "converged" and p.config_resolved["protocol"]["run"]:
        warnings.warn(f"jam: {p.status} ({p.run.attrs.get('message', '')}): the protocols were not run", stacklevel=2)
    return p


def respond(packing, protocols=("bulk", "shear"), config=None, threads: int | None = None) -> Packing:
    """The quasistatic protocols on a packing, as ``sc_jam --from PACKING --protocol ...``.

    packing: a `Packing` from `jam`, one from `scpack.load`, or the path of a packing file;
    protocols: "bulk", "shear", "hessian", "spectrum", a list of them (None: the config's
    protocol.run); config: a dict (or a
    JSON file's path) with protocol, output and execution sections only, over the packing's
    stored config; threads as for `jam`. Returns a copy of the packing with ``response`` (the
    series and their fits); its ``save(path)`` writes what sc_jam --from writes.
    """
    core = _core()
    overrides = "" if config is None else _config_text(config)[0]
    t = _int(threads, "threads", -1)
    prot = _protocols(protocols)
    source = getattr(packing, "_source", None) if isinstance(packing, Packing) else None
    if source is not None and hasattr(source, "has_response"):  # jammed here: the packing in memory
        return _packing(core.respond_jam(source, overrides=overrides, threads=t, protocols=prot))
    if isinstance(packing, Packing):
        if packing.path is None:
            raise ScpackError("respond: this packing has neither a file nor a run behind it")
        path = packing.path
    else:
        path = os.fspath(packing)
    from .files import load

    base = load(path)  # a clear ScpackError for a missing, foreign or checkpoint file
    if not isinstance(base, Packing):
        raise ScpackError(f"{path}: an sc_analyze analysis, not a packing")
    r = core.respond_file(path, overrides=overrides, threads=t, protocols=prot)
    root = Record(base.root, base.root.attrs, "/", base.root.units)
    root["response"] = _record(r.record(), "response")
    out = Packing(path, root)
    out._source = r
    return out
