"""A picture of a packing with OVITO's Python module (``ovito``, PyPI) and its Tachyon ray
tracer: a CPU renderer, no display and no GPU.

The rods are drawn as OVITO's spherocylinders: per rod ``Radius`` = d/2, ``Aspherical Shape``
= (d/2, d/2, l) (OVITO reads x as the radius and z as the cylinder length) and ``Orientation``
= (x, y, z, w), OVITO's order of our (w, x, y, z) quaternion, whose body z axis is the rod
axis. These are the values OVITO's own GSD reader gives the file that `scpack export` writes.

Colours: ``contacts`` maps the contact number of each rod through viridis with a colour bar;
``ends`` shows rods with no end, one end or both ends in contact. Rattlers (rods with no
contact) are magenta in both.

OVITO 3.10 and later start a Vulkan instance even for the Tachyon renderer; without a Vulkan
loader (Debian: libvulkan1, with mesa-vulkan-drivers for lavapipe, the CPU driver) the render
fails, and this module says so.
"""

from __future__ import annotations

import os

import numpy as np

from .atomic import discard, publish, refuse_input, temp_beside
from .errors import MissingDependency
from .packing import Packing

RATTLER = (1.0, 0.0, 1.0)
END_COLORS = ((0.55, 0.65, 0.8), (1.0, 0.7, 0.1), (0.8, 0.1, 0.1))  # no end, one end, both ends in contact
END_LABELS = ("none", "one", "both", "rattler")


def _ovito():
    try:
        import ovito  # noqa: F401  (the import starts OVITO's core)
        from ovito import data, modifiers, pipeline, vis
    except ImportError:
        raise MissingDependency("pictures need OVITO's Python module (pip install ovito; "
                                "scripts/bootstrap.sh installs it into .venv)") from None
    return data, modifiers, pipeline, vis


def data_collection(p: Packing, exact: bool = False):
    """The packing as an OVITO DataCollection: cell, rods as spherocylinders, and the per-rod
    properties Contact Number, End Contacts (0, 1, 2) and Rattler (0/1)."""
    data, _, _, vis = _ovito()
    dc = data.DataCollection()
    H = p.box_matrix
    cell = dc.create_cell(np.column_stack([H, np.zeros(3)]), pbc=(True, True, True))
    cell.vis.line_width = 0.004 * p.edge
    cell.vis.rendering_color = (0.2, 0.2, 0.2)
    parts = dc.create_particles(count=p.n)
    parts.create_property("Position", data=p.fractional() @ H.T)
    parts.create_property("Orientation", data=p.quaternion[:, [1, 2, 3, 0]])
    r = p.diameter / 2
    parts.create_property("Radius", data=r)
    parts.create_property("Aspherical Shape", data=np.column_stack([r, r, p.length]))
    minus, plus = p.end_flags(exact)
    nc = p.contact_number(exact)
    parts.create_property("Contact Number", data=nc)
    parts.create_property("End Contacts", data=minus.astype(np.int32) + plus.astype(np.int32))
    parts.create_property("Rattler", data=(nc == 0).astype(np.int32))
    parts.vis.shape = vis.ParticlesVis.Shape.Spherocylinder
    return dc


def render_png(p: Packing, path, color: str = "contacts", size=(800, 600), exact: bool = False,
               ambient_occlusion: bool = True):
    """Render `p` into the PNG `path` (written atomically: a temporary file beside it, renamed)."""
    if color not in ("contacts", "ends"):
        raise ValueError(f"color = {color!r}: expected 'contacts' or 'ends'")
    refuse_input(p, os.fspath(path))
    data, modifiers, pipeline, vis = _ovito()
    dc = data_collection(p, exact)
    parts = dc.particles_
    nc = np.asarray(dc.particles["Contact Number"])
    n_r = int((nc == 0).sum())
    pl = pipeline.Pipeline(source=pipeline.StaticSource(data=dc))
    overlays = []
    if color == "contacts":
        lo, hi = int(nc[nc > 0].min()) if (nc > 0).any() else 0, int(nc.max())
        cc = modifiers.ColorCodingModifier(property="Contact Number", start_value=lo, end_value=max(hi, lo + 1),
                                           gradient=modifiers.ColorCodingModifier.Viridis())
        pl.modifiers.append(cc)
        overlays.append(vis.ColorLegendOverlay(modifier=cc, title="contacts", alignment=_align("right"),
                                               orientation=_vertical(), format_string="%.0f", legend_size=0.4,
                                               font_size=0.08, label_size=0.8, text_color=(0, 0, 0)))
        # rattlers over the colour map
        pl.modifiers.append(modifiers.ExpressionSelectionModifier(expression="Rattler"))
        pl.modifiers.append(modifiers.AssignColorModifier(color=RATTLER))
        caption = f"N {p.n}, z {p.observables.get('z', float('nan')):.3f}, {n_r} rattlers (magenta)"
    else:
        # a typed property, so that the legend lists the classes with their colours
        ends = np.asarray(dc.particles["End Contacts"]).copy()
        ends[nc == 0] = 3
        prop = parts.create_property("Ends In Contact", data=ends)
        for k, (label, rgb) in enumerate(zip(END_LABELS, END_COLORS + (RATTLER,))):
            prop.types.append(data.ParticleType(id=k, name=label, color=rgb))
        parts.create_property("Color", data=np.asarray(END_COLORS + (RATTLER,))[ends])
        overlays.append(vis.ColorLegendOverlay(property="particles/Ends In Contact", title="ends in contact",
                                               alignment=_align("right"), orientation=_vertical(), legend_size=0.3,
                                               font_size=0.08, label_size=0.8, text_color=(0, 0, 0)))
        caption = f"N {p.n}, f {p.observables.get('f', float('nan')):.3f}, {n_r} rattlers"
    overlays.append(vis.TextLabelOverlay(text=caption, alignment=_align("top_left"), font_size=0.04,
                                         text_color=(0, 0, 0)))
    pl.add_to_scene()
    try:
        vp = vis.Viewport(type=vis.Viewport.Type.Perspective, camera_dir=(-1.0, -0.75, -0.55))
        vp.zoom_all(size=size)
        vp.overlays.extend(overlays)
        path = os.fspath(path)
        tmp = temp_beside(path, ".png")  # OVITO picks the format by the suffix
        try:
            vp.render_image(size=size, filename=tmp, background=(1.0, 1.0, 1.0),
                            renderer=vis.TachyonRenderer(ambient_occlusion=ambient_occlusion, antialiasing=True))
            publish(tmp, path)
        except RuntimeError as e:
            raise MissingDependency(f"OVITO could not render: {str(e).splitlines()[0]} (on Debian: apt-get install "
                                    "libvulkan1 mesa-vulkan-drivers; scripts/bootstrap.sh does)") from None
        finally:
            discard(tmp)
    finally:
        pl.remove_from_scene()
    return path


def _vertical():
    from ovito.qt_compat import QtCore

    return QtCore.Qt.Orientation.Vertical


def _align(where: str):
    from ovito.qt_compat import QtCore

    a = QtCore.Qt.AlignmentFlag
    return {"right": a.AlignRight | a.AlignVCenter, "top_left": a.AlignLeft | a.AlignTop}[where]
