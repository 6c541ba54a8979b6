"""The command line: ``scpack info | export | render`` (also ``python -m scpack``).

Exit codes, as sc_jam's: 0 done; 2 a bad command line or an input scpack cannot use (no such
file, a checkpoint, a foreign file; one line on stderr naming the file and why, nothing
written); 1 the work failed otherwise (a missing optional package, the renderer, a write).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys

from . import __version__
from .analysis import Analysis
from .atomic import same_file, unfit_target
from .errors import MissingDependency, ScpackError
from .files import load
from .packing import Packing


def num(x, digits: int = 6) -> str:
    """A number for people: `digits` significant digits, and never "-0" (a stress that is a
    rounding error away from zero prints as 0)."""
    if x is None:
        return "-"
    x = float(x)
    if not math.isfinite(x):
        return str(x)
    s = f"{x:.{digits}g}"
    return "0" if float(s) == 0 else s


def packing_summary(p: Packing) -> dict:
    """The headline numbers of one packing, as plain JSON types."""
    o = p.observables
    kinds, typeid = p.species()
    out = {
        "path": p.path,
        "kind": "packing",
        "status": p.status,
        "N": p.n,
        "species": [{"d": d, "l": l, "count": int((typeid == k).sum())} for k, (d, l) in enumerate(kinds)],
        "box": {"edge": p.edge, "shear_strain": p.strain, "volume": p.edge ** 3},
        "steps": p.run.get("steps"),
        "seed": p.run.get("seed"),
    }
    for key in ("N_c", "N_r", "z", "z_e", "z_s", "f", "z_c", "dz", "p", "p_s", "sigma", "sigma_s", "E_per_N",
                "mean_sq_overlap", "phi"):
        if key in o:
            out[key] = o[key] + 0.0 if isinstance(o[key], float) else o[key]  # + 0.0: no -0 in the JSON
    out["moduli"] = p.moduli()
    if p.provenance is not None:
        out["provenance"] = {k: p.provenance.attrs[k] for k in ("scpack_version", "git_revision", "backend", "threads",
                                                               "date") if k in p.provenance.attrs}
    return out


def print_packing(s: dict):
    print(f"{s['path']}: scpack packing, {s['status']}, {s['steps']} FIRE steps, seed {s['seed']}")
    sp = ", ".join(f"{x['count']} of d {num(x['d'])}, l {num(x['l'])}" for x in s["species"])
    print(f"  N {s['N']} ({sp})")
    b = s["box"]
    print(f"  box edge {num(b['edge'])}, Lees-Edwards strain {num(b['shear_strain'])}, phi {num(s.get('phi'))}")
    print(f"  N_c {s.get('N_c')}, N_r {s.get('N_r')}, z {num(s.get('z'))} (z_e {num(s.get('z_e'))}, "
          f"z_s {num(s.get('z_s'))}), f {num(s.get('f'))}, z_c {num(s.get('z_c'))}, dz {num(s.get('dz'))}")
    print(f"  p {num(s.get('p'))} (p_s {num(s.get('p_s'))}), sigma {num(s.get('sigma'))} "
          f"(sigma_s {num(s.get('sigma_s'))}), E/N {num(s.get('E_per_N'))}, <delta^2> {num(s.get('mean_sq_overlap'))}")
    m = s["moduli"]
    for key in ("K", "mu"):
        if key in m:
            print(f"  {key} {num(m[key])} +- {num(m.get(key + '_err'), 2)}, {key}_s {num(m.get(key + '_s'))} "
                  f"+- {num(m.get(key + '_s_err'), 2)}")
    if "provenance" in s:
        pv = s["provenance"]
        print(f"  written by scpack {pv.get('scpack_version')} ({pv.get('git_revision')}), {pv.get('backend')}, "
              f"{pv.get('threads')} threads, {pv.get('date')}")


def analysis_summary(a: Analysis) -> dict:
    return {
        "path": a.path,
        "kind": "analysis",
        "packings": len(a.packings),
        "skipped": len((a.files or {}).get("skipped", [])),
        "warnings": len(a.warnings),
        "by_alpha": [{"alpha": g.get("alpha"), "n_packings": g.get("n_packings"),
                      "f0": (g.get("f0") or {}).get("f0"), "t": (g.get("pressure_power_law") or {}).get("t")}
                     for g in a.by_alpha],
    }


def print_analysis(s: dict):
    print(f"{s['path']}: sc_analyze output, {s['packings']} packings ({s['skipped']} files skipped, "
          f"{s['warnings']} warnings)")
    for g in s["by_alpha"]:
        print(f"  alpha {num(g['alpha'])}: {g['n_packings']} packings, f_0 {num(g['f0'])}, p ~ dz^t with t {num(g['t'])}")


def cmd_info(args):
    obj = load(args.file)
    s = packing_summary(obj) if isinstance(obj, Packing) else analysis_summary(obj)
    if args.json:
        print(json.dumps(s, indent=1))
    elif isinstance(obj, Packing):
        print_packing(s)
    else:
        print_analysis(s)


def _packing(path) -> Packing:
    obj = load(path)
    if not isinstance(obj, Packing):
        raise ScpackError(f"{path}: an sc_analyze analysis, not a packing (export and render take packing files)")
    return obj


def _check_output(path: str, flag: str, source: str):
    """Refuse an output that cannot be written before any work (a bad command line: exit 2):
    among them the input file `source` under any name, and anything but a new name or a
    regular file."""
    why = unfit_target(path)
    if why:
        raise ScpackError(f"{flag} {path}: {why}")
    if same_file(path, source):
        raise ScpackError(f"{flag} {path}: is the input {source}: it is never overwritten")
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise ScpackError(f"{flag} {path}: a folder, not a file name")
    if not os.path.isdir(folder):
        raise ScpackError(f"{flag} {path}: no folder {folder}")
    if not os.access(folder, os.W_OK):
        raise ScpackError(f"{flag} {path}: the folder {folder} is not writable")


def cmd_export(args):
    from .gsd_export import write_gsd

    _check_output(args.gsd, "--gsd", args.file)
    p = _packing(args.file)
    write_gsd(p, args.gsd, exact=args.exact)
    if not args.quiet:
        print(f"wrote {args.gsd}: {p.n} rods, one frame")


def cmd_render(args):
    from .render_png import render_png

    _check_output(args.png, "--png", args.file)
    p = _packing(args.file)
    try:
        w, h = (int(v) for v in args.size.lower().split("x"))
        if w < 16 or h < 16:
            raise ValueError
    except ValueError:
        raise ScpackError(f"--size {args.size}: expected WIDTHxHEIGHT, each at least 16 (e.g. 800x600)") from None
    render_png(p, args.png, color=args.color, size=(w, h), exact=args.exact)
    if not args.quiet:
        print(f"wrote {args.png}: {p.n} rods coloured by {args.color}")


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="scpack", description="scpack packings from the command line: "
                                 "summaries, GSD export (HOOMD-blue, OVITO), pictures (OVITO).")
    ap.add_argument("--version", action="version", version=f"scpack {__version__}")
    sub = ap.add_subparsers(dest="command", required=True)

    a = sub.add_parser("info", help="summary of a packing file (sc_jam) or an analysis (sc_analyze JSON)")
    a.add_argument("file")
    a.add_argument("--json", action="store_true", help="print the summary as JSON")
    a.set_defaults(run=cmd_info)

    e = sub.add_parser("export", help="write a packing as one GSD frame (needs the gsd package)")
    e.add_argument("file")
    e.add_argument("--gsd", required=True, metavar="OUT.gsd")
    e.add_argument("--exact", action="store_true",
                   help="contact counts of the exact geometry (contacts_exact) instead of the model's")
    e.add_argument("-q", "--quiet", action="store_true")
    e.set_defaults(run=cmd_export)

    r = sub.add_parser("render", help="draw a packing into a PNG with OVITO's CPU renderer (needs ovito)")
    r.add_argument("file")
    r.add_argument("--png", required=True, metavar="OUT.png")
    r.add_argument("--color", choices=("contacts", "ends"), default="contacts",
                   help="contacts: contact number per rod; ends: rods with no, one or both ends in contact")
    r.add_argument("--size", default="800x600", metavar="WxH")
    r.add_argument("--exact", action="store_true", help="contacts of the exact geometry (contacts_exact)")
    r.add_argument("-q", "--quiet", action="store_true")
    r.set_defaults(run=cmd_render)
    return ap


def main(argv=None) -> int:
    args = parser().parse_args(argv)  # a bad command line: argparse's message, exit 2
    try:
        args.run(args)
    except MissingDependency as e:
        print(f"scpack: {e}", file=sys.stderr)
        return 1
    except ScpackError as e:
        print(f"scpack: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # writing the output
        print(f"scpack: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
