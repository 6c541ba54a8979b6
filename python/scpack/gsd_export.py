"""A packing as one GSD frame (HOOMD-blue's schema, the `gsd` package), for HOOMD-blue and OVITO.

What goes where:

- ``configuration/box`` = (L, L, L, xy, 0, 0) with xy = gamma, the Lees-Edwards strain. Both
  conventions put the tilt in the second box vector: HOOMD's a2 = (xy Ly, Ly, 0) and scpack's
  a2 = (gamma L, L, 0) (include/scpack/box/periodic_box.hpp: H = L [[1, gamma, 0], [0, 1, 0],
  [0, 0, 1]], the image across a y face shifted by +gamma L along x). So xy = gamma, same sign,
  no factor.
- ``particles/position``: HOOMD's box is centred on the origin, scpack's primary cell has its
  corner there; a centre with fractional coordinates f in [0, 1) is written as H (f - 1/2).
- ``particles/orientation``: the quaternions as stored, (w, x, y, z), which is HOOMD's order;
  the body z axis is the rod axis in both.
- ``particles/types``, ``typeid``, ``type_shapes``: one type per (d, l) species, named
  ``d<d>_l<l>``, each a convex spheropolyhedron with the two vertices (0, 0, -l/2) and
  (0, 0, +l/2) and rounding radius d/2: exactly the spherocylinder. GSD's shape schema spells a
  spheropolyhedron as ``{"type": "ConvexPolyhedron", "rounding_radius": r, "vertices": ...}``
  (it has no type named ConvexSpheropolyhedron; HOOMD's hpmc ConvexSpheropolyhedron writes
  the same), and OVITO draws it as the rounded shape. A sphere (l = 0) keeps one vertex.
  ``particles/diameter`` = d.
- ``log/particles/...`` (per rod): ``contact_number``, ``end_contacts`` (0, 1 or 2: the ends
  that touch), ``end_minus`` and ``end_plus`` (0/1: a contact at the -1, +1 end),
  ``end_incidences`` (contacts at an end of this rod), ``rattler`` (0/1: no contact).
  ``log/scpack/...`` (one number each): z, z_e, z_s, f, z_c, dz, p, p_s, sigma, E_per_N, phi,
  shear_strain. Contacts are the model's (``contacts``) unless ``exact``.
- ``configuration/step`` = the FIRE steps of the jam.
"""

from __future__ import annotations

import os

import numpy as np

from .atomic import discard, publish, refuse_input, temp_beside
from .errors import MissingDependency
from .packing import Packing


def _gsd_hoomd():
    try:
        import gsd.hoomd
    except ImportError:
        raise MissingDependency("the GSD export needs the gsd package (pip install gsd; "
                                "scripts/bootstrap.sh installs it into .venv)") from None
    return gsd.hoomd


def type_name(d: float, l: float) -> str:
    return f"d{d:g}_l{l:g}"


def type_shape(d: float, l: float) -> dict:
    vertices = [[0.0, 0.0, -l / 2], [0.0, 0.0, l / 2]] if l > 0 else [[0.0, 0.0, 0.0]]
    return {"type": "ConvexPolyhedron", "rounding_radius": d / 2, "vertices": vertices}


def centred_positions(p: Packing) -> np.ndarray:
    """Centres in HOOMD's box (centred on the origin): H (f - 1/2) with f wrapped into [0, 1)."""
    return (p.fractional() - 0.5) @ p.box_matrix.T


def frame(p: Packing, exact: bool = False):
    """The packing as a gsd.hoomd.Frame (see the module's docstring for every field)."""
    hoomd = _gsd_hoomd()
    f = hoomd.Frame()
    f.configuration.step = int(p.run.get("steps", 0))
    f.configuration.dimensions = 3
    f.configuration.box = [p.edge, p.edge, p.edge, p.strain, 0.0, 0.0]
    kinds, typeid = p.species()
    f.particles.N = p.n
    f.particles.types = [type_name(d, l) for d, l in kinds]
    f.particles.type_shapes = [type_shape(d, l) for d, l in kinds]
    f.particles.typeid = typeid
    f.particles.position = centred_positions(p).astype(np.float32)
    f.particles.orientation = p.quaternion.astype(np.float32)
    f.particles.diameter = p.diameter.astype(np.float32)

    minus, plus = p.end_flags(exact)
    nc = p.contact_number(exact)
    f.log["particles/contact_number"] = nc
    f.log["particles/end_contacts"] = (minus.astype(np.int32) + plus.astype(np.int32))
    f.log["particles/end_minus"] = minus.astype(np.uint8)
    f.log["particles/end_plus"] = plus.astype(np.uint8)
    f.log["particles/end_incidences"] = p.end_incidences(exact)
    f.log["particles/rattler"] = (nc == 0).astype(np.uint8)
    obs = p.observables_exact if exact and p.observables_exact is not None else p.observables
    for key in ("z", "z_e", "z_s", "f", "z_c", "dz", "p", "p_s", "sigma", "E_per_N", "phi"):
        if key in obs:
            f.log["scpack/" + key] = np.array([obs[key]], dtype=np.float64)
    f.log["scpack/shear_strain"] = np.array([p.strain], dtype=np.float64)
    return f


def write_gsd(p: Packing, path, exact: bool = False):
    """Write the one-frame GSD file atomically (a temporary file beside `path`, renamed)."""
    hoomd = _gsd_hoomd()
    fr = frame(p, exact)
    path = os.fspath(path)
    refuse_input(p, path)
    tmp = temp_beside(path)
    try:
        with hoomd.open(tmp, mode="w") as out:
            out.append(fr)
        publish(tmp, path)
    finally:
        discard(tmp)
    return path
