"""Checks of python/scpack on the files that tests/tools/python_package.sh made in WORKDIR
(packing.h5 with response/, its checkpoint packing.h5.ckpt, analysis.json if sc_analyze ran).

Every number is compared with something computed here independently: h5py's own view of the
file, the packing's observables as sc_jam computed them in C++, a quaternion product written
out, the box matrices of the two conventions from their definitions, what gsd and OVITO read
back. Prints one line per check; exits 1 on the first failure.
"""

import hashlib
import json
import os
import shutil
import stat
import subprocess
import sys

import h5py
import numpy as np

work, repo = sys.argv[1], sys.argv[2]
os.chdir(work)
PY = sys.executable
SCPACK = os.path.join(os.path.dirname(PY), "scpack")  # the console script

import scpack  # noqa: E402
import gsd.hoomd  # noqa: E402


def ok(cond, what):
    if not cond:
        print(f"FAIL: {what}")
        sys.exit(1)
    print(f"ok: {what}")


def run(*args):
    return subprocess.run(list(args), capture_output=True, text=True)


# --- load: every dataset and attribute equals h5py's view, strings as str ---------------------
p = scpack.load("packing.h5")
ok(isinstance(p, scpack.Packing), "load(packing.h5) is a Packing")
n_checked = 0
with h5py.File("packing.h5", "r") as f:
    def compare(name, obj):
        global n_checked
        node = p.root
        for part in name.split("/"):
            node = node[part]
        if isinstance(obj, h5py.Dataset):
            if h5py.check_string_dtype(obj.dtype) is not None:
                ok(isinstance(node, str) and node == obj.asstr()[()], f"/{name}: str, equal to h5py's")
            else:
                want = obj[()]
                ok(np.array_equal(np.asarray(node), want) and np.asarray(node).shape == want.shape,
                   f"/{name}: {want.shape} equal to h5py's")
        if isinstance(obj, h5py.Dataset):  # a dataset's attributes: its units, in its group's .units
            parent = p.root
            for part in name.split("/")[:-1]:
                parent = parent[part]
            key = name.split("/")[-1]
            for k, v in obj.attrs.items():
                ok(k == "units" and isinstance(parent.units.get(key), str) and parent.units[key] == v
                   and p.units[name] == v, f"/{name}@{k} = {v!r}: in .units")
            n_checked += 1
            return
        for k, v in obj.attrs.items():
            got = node.attrs[k]
            if isinstance(v, (str, bytes)):
                ok(isinstance(got, str) and got == (v.decode() if isinstance(v, bytes) else v), f"/{name}@{k}: str")
            else:
                ok(got == v and not isinstance(got, np.generic), f"/{name}@{k}: {got!r} a Python number equal to h5py's")
        n_checked += 1

    f.visititems(compare)
    for k, v in f.attrs.items():
        ok(p.root.attrs[k] == v, f"/@{k} equal to h5py's")
ok(n_checked > 100, f"{n_checked} objects compared")

o = p.observables
ok(p.n == o.N == 128, "N")
ok(p.contact_number().sum() == 2 * o.N_c, "per-rod contact numbers sum to 2 N_c (sc_jam's count)")
ok(p.rattlers().sum() == o.N_r, "rattlers = sc_jam's N_r")
minus, plus = p.end_flags()
ok((minus & plus).sum() == o.N_ec, "rods with both ends in contact = sc_jam's N_ec")
ok(abs(p.end_incidences().sum() / (p.n - o.N_r) - o.z_e) < 1e-12, "end incidences per non-rattler = sc_jam's z_e")
with h5py.File("packing.h5", "r") as f:  # per-rod counts by a plain loop over the contacts
    counts = np.zeros(p.n, int)
    for i, j in zip(f["contacts/i"][()], f["contacts/j"][()]):
        counts[i] += 1
        counts[j] += 1
ok(np.array_equal(counts, p.contact_number()), "contact_number equals a loop over contacts/i, j")


def rotate_ez(q):  # q e_z q* by Hamilton products, written out
    def mul(a, b):
        w1, x1, y1, z1 = a
        w2, x2, y2, z2 = b
        return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                         w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])
    conj = q * np.array([1, -1, -1, -1])
    return mul(mul(q, np.array([0.0, 0, 0, 1])), conj)[1:]


axes_here = np.array([rotate_ez(q) for q in p.quaternion])
ok(np.allclose(axes_here, p.axis, atol=1e-12), "axis equals q e_z q* (and the file's particles/axis)")
ok(np.allclose(scpack.packing.axis_of(p.quaternion), axes_here, atol=1e-12), "axis_of(quaternion) = q e_z q*")
ok(p.config_resolved.scene.n == 128 and p.config_given.scene.seed == 7, "config given and resolved parsed")
m = p.moduli()
ok(all(k in m for k in ("K", "K_err", "K_s", "mu", "mu_s")) and m["K"] > 0 and m["mu"] > 0, "moduli K, mu from response/")
ok(p.response.bulk.strain.shape == (3,) and p.response.shear.sigma.shape == (3,), "response series (start + 2 steps)")
ok(scpack.__version__ == p.provenance.attrs["scpack_version"], "package version = the C++ library's (provenance)")
ok(p.status == "converged" and isinstance(p.status, str), "run status")

# --- a sheared copy: Lees-Edwards strain 0.3, centres moved affinely (x += gamma y) -------------
gamma = 0.3
shutil.copy("packing.h5", "sheared.h5")
with h5py.File("sheared.h5", "r+") as f:
    f["box/shear_strain"][()] = gamma
    x = f["particles/position"][()]
    x[:, 0] += gamma * x[:, 1]
    f["particles/position"][...] = x
s = scpack.load("sheared.h5")
L = s.edge
H_ours = L * np.array([[1, gamma, 0], [0, 1, 0], [0, 0, 1]])  # include/scpack/box/periodic_box.hpp
ok(np.allclose(s.box_matrix, H_ours), "box_matrix = L [[1, gamma, 0], [0, 1, 0], [0, 0, 1]]")
ok(np.allclose(s.fractional(), p.fractional(), atol=1e-12), "shearing with the box keeps fractional coordinates")

# --- GSD: read back by gsd ---------------------------------------------------------------------
for src, pk in (("packing.h5", p), ("sheared.h5", s)):
    out = src.replace(".h5", ".gsd")
    r = run(SCPACK, "export", src, "--gsd", out)
    ok(r.returncode == 0 and os.path.isfile(out), f"scpack export {src} --gsd {out}")
    with gsd.hoomd.open(out, "r") as traj:
        ok(len(traj) == 1, f"{out}: one frame")
        fr = traj[0]
    ok(fr.particles.N == pk.n, f"{out}: N")
    g = pk.strain
    ok(np.allclose(fr.configuration.box, [L, L, L, g, 0, 0], rtol=1e-6), f"{out}: box (L, L, L, {g}, 0, 0)")
    Lx, Ly, Lz, xy, xz, yz = (float(v) for v in fr.configuration.box)
    H_hoomd = np.array([[Lx, xy * Ly, xz * Lz], [0, Ly, yz * Lz], [0, 0, Lz]])  # HOOMD's box vectors as columns
    f_gsd = fr.particles.position.astype(float) @ np.linalg.inv(H_hoomd).T + 0.5
    ok(f_gsd.min() >= -1e-6 and f_gsd.max() < 1 + 1e-6, f"{out}: every centre inside HOOMD's box")
    d = (f_gsd - pk.fractional() + 0.5) % 1.0 - 0.5
    ok(np.abs(d).max() < 1e-6, f"{out}: positions are the packing's in HOOMD's centred box")
    ok(np.allclose(fr.particles.orientation, pk.quaternion, atol=1e-7), f"{out}: orientations (w, x, y, z)")
    kinds = sorted({(float(a), float(b)) for a, b in zip(pk.diameter, pk.length)})
    ok(len(fr.particles.types) == len(kinds) == 2, f"{out}: one type per species")
    for t, (dd, ll) in enumerate(kinds):
        shape = fr.particles.type_shapes[t]
        rods = fr.particles.typeid == t
        ok(np.allclose(pk.diameter[rods], dd) and np.allclose(pk.length[rods], ll), f"{out}: typeid {t} is d {dd}, l {ll}")
        ok(shape["type"] == "ConvexPolyhedron" and abs(shape["rounding_radius"] - dd / 2) < 1e-12 and
           np.allclose(shape["vertices"], [[0, 0, -ll / 2], [0, 0, ll / 2]]),
           f"{out}: type {t} a spherocylinder: vertices +-l/2 along z, rounding radius d/2")
    ok(np.array_equal(fr.log["particles/contact_number"], counts), f"{out}: log contact_number")
    ok(np.array_equal(fr.log["particles/end_contacts"], minus.astype(int) + plus.astype(int)), f"{out}: log end_contacts")
    ok(np.array_equal(fr.log["particles/rattler"], counts == 0), f"{out}: log rattler")

# --- GSD: read back by OVITO -------------------------------------------------------------------
from ovito.io import import_file  # noqa: E402
from ovito.vis import ParticlesVis  # noqa: E402

for out, pk in (("packing.gsd", p), ("sheared.gsd", s)):
    dc = import_file(out).compute()
    ok(dc.particles.count == pk.n, f"OVITO {out}: particle count")
    cell = np.asarray(dc.cell[...])
    ok(np.allclose(cell[:, :3], pk.box_matrix, rtol=1e-6), f"OVITO {out}: cell vectors = our H (tilt gamma L in a2)")
    ok(np.allclose(cell[:, 3], -pk.box_matrix @ [0.5, 0.5, 0.5], rtol=1e-6), f"OVITO {out}: cell origin -H (1/2, 1/2, 1/2)")
    types = dc.particles.particle_types.types
    ok(all(t.shape == ParticlesVis.Shape.Spherocylinder for t in types), f"OVITO {out}: every type a Spherocylinder")
    ok(np.allclose(dc.particles["Radius"], pk.diameter / 2, rtol=1e-6), f"OVITO {out}: Radius d/2")
    ok(np.allclose(np.asarray(dc.particles["Aspherical Shape"])[:, 2], pk.length, rtol=1e-6),
       f"OVITO {out}: cylinder length l")
    ok(np.allclose(dc.particles["Orientation"], pk.quaternion[:, [1, 2, 3, 0]], atol=1e-7),
       f"OVITO {out}: Orientation (x, y, z, w)")
    ok(np.array_equal(dc.particles["contact_number"], counts), f"OVITO {out}: contact_number property")
    ok(abs(dc.attributes["scpack/shear_strain"] - pk.strain) < 1e-12, f"OVITO {out}: shear strain attribute")

# --- pictures ----------------------------------------------------------------------------------
import matplotlib  # noqa: E402

matplotlib.use("Agg")
from matplotlib.image import imread  # noqa: E402


def magenta_pixels(img):
    rgb = img[..., :3]
    return int(((rgb[..., 0] > 0.8) & (rgb[..., 1] < 0.25) & (rgb[..., 2] > 0.8)).sum())


ok(o.N_r == 0, "the test packing has no rattler (so no magenta in its picture)")
r = run(SCPACK, "render", "packing.h5", "--png", "contacts.png", "--size", "240x180")
ok(r.returncode == 0 and os.path.isfile("contacts.png"), "scpack render --color contacts")
img = imread("contacts.png")
ok(img.shape[:2] == (180, 240) and float(img[..., :3].var()) > 1e-3, f"contacts.png 240x180, pixel variance {img[..., :3].var():.3g}")
ok(magenta_pixels(img) == 0, "contacts.png: no rattler colour")
r = run(PY, "-m", "scpack", "render", "packing.h5", "--png", "ends.png", "--color", "ends", "--size", "240x180")
ok(r.returncode == 0 and float(imread("ends.png")[..., :3].var()) > 1e-3, "python -m scpack render --color ends, not blank")

# the rod nearest the camera made a rattler (its contacts removed): it must show in magenta
shutil.copy("packing.h5", "rattler.h5")
k = int(np.argmax(p.fractional() @ p.box_matrix.T @ np.array([1.0, 0.75, 0.55])))
with h5py.File("rattler.h5", "r+") as f:
    keep = (f["contacts/i"][()] != k) & (f["contacts/j"][()] != k)
    for name in list(f["contacts"]):
        data = f["contacts/" + name][()][keep]
        del f["contacts/" + name]
        f["contacts/" + name] = data
ok(scpack.load("rattler.h5").rattlers().sum() == 1, "rattler.h5: one rattler")
r = run(SCPACK, "render", "rattler.h5", "--png", "rattler.png", "--size", "240x180")
ok(r.returncode == 0 and magenta_pixels(imread("rattler.png")) > 20, "rattler.png: the rattler drawn in magenta")

# --- bad input: one line naming the file, exit 2, nothing written ------------------------------
with h5py.File("foreign.h5", "w") as f:
    f["x"] = [1, 2, 3]
with open("foreign.json", "w") as f:
    json.dump({"format": "something-else"}, f)
with open("packing.h5", "rb") as f:
    head = f.read(4096)
with open("truncated.h5", "wb") as f:
    f.write(head)
cases = {"missing.h5": "no such file", "packing.h5.ckpt": "checkpoint", "foreign.h5": "not a file sc_jam wrote",
         "foreign.json": "not scpack-analysis", "truncated.h5": "truncated", "cfg.json": "not scpack-analysis"}
for bad, words in cases.items():
    for cmd in (["info", bad], ["export", bad, "--gsd", "bad.gsd"], ["render", bad, "--png", "bad.png"]):
        r = run(SCPACK, *cmd)
        lines = r.stderr.strip().splitlines()
        ok(r.returncode == 2 and len(lines) == 1 and bad in lines[0] and words in lines[0],
           f"scpack {cmd[0]} {bad}: exit 2, '{lines[0] if lines else ''}'")
    ok(not os.path.exists("bad.gsd") and not os.path.exists("bad.png"), f"{bad}: nothing written")
    try:
        scpack.load(bad)
        ok(False, f"scpack.load({bad}) raises")
    except scpack.ScpackError as e:
        ok(bad in str(e), f"scpack.load({bad}) raises ScpackError")
r = run(SCPACK, "export", "packing.h5")
ok(r.returncode == 2 and "--gsd" in r.stderr, "export without --gsd: usage error, exit 2")
r = run(SCPACK, "export", "packing.h5", "--gsd", "no_such_folder/x.gsd")
ok(r.returncode == 2 and "no_such_folder" in r.stderr, "export into a missing folder: exit 2")
# an export never replaces its input (by identity: the same name, another name, a hard link) nor
# a device, a FIFO or a symbolic link (devices made here, never the system's)
sum_before = hashlib.sha256(open("packing.h5", "rb").read()).hexdigest()
if os.path.lexists("hard_link.h5"):
    os.remove("hard_link.h5")
os.link("packing.h5", "hard_link.h5")
for target in ("packing.h5", "./packing.h5", "hard_link.h5"):
    r = run(SCPACK, "export", "packing.h5", "--gsd", target)
    ok(r.returncode == 2 and "never overwritten" in r.stderr, f"export packing.h5 --gsd {target}: exit 2 ({r.stderr.strip()})")
ok(hashlib.sha256(open("packing.h5", "rb").read()).hexdigest() == sum_before, "packing.h5 unchanged by the exports onto it")
try:
    scpack.export_gsd(p, "hard_link.h5")
    ok(False, "scpack.export_gsd over the packing's own file raises")
except scpack.ScpackError as e:
    ok("never overwritten" in str(e), f"scpack.export_gsd over the packing's own file raises ScpackError ({e})")
os.remove("hard_link.h5")
specials = []
if os.path.lexists("fifo.gsd"):
    os.remove("fifo.gsd")
os.mkfifo("fifo.gsd")
specials.append(("fifo.gsd", "a FIFO", stat.S_ISFIFO))
if os.path.lexists("link.gsd"):
    os.remove("link.gsd")
os.symlink("packing.h5", "link.gsd")
specials.append(("link.gsd", "a symbolic link", stat.S_ISLNK))
try:
    if os.path.lexists("null.gsd"):
        os.remove("null.gsd")
    os.mknod("null.gsd", 0o666 | stat.S_IFCHR, os.makedev(1, 3))  # as /dev/null; needs root
    specials.append(("null.gsd", "a character device", stat.S_ISCHR))
except (PermissionError, OSError):
    print("skip: no character device node here (not root)")
for name, what, is_kind in specials:
    r = run(SCPACK, "export", "packing.h5", "--gsd", name)
    ok(r.returncode == 2 and what in r.stderr and is_kind(os.lstat(name).st_mode),
       f"export --gsd {name}: exit 2, '{r.stderr.strip()}', still {what}")
    os.remove(name)
r = run(SCPACK, "render", "packing.h5", "--png", "x.png", "--size", "big")
ok(r.returncode == 2 and "--size big" in r.stderr and not os.path.exists("x.png"), "render --size big: exit 2")

# --- info ---------------------------------------------------------------------------------------
r = run(SCPACK, "info", "packing.h5", "--json")
info = json.loads(r.stdout)
ok(r.returncode == 0 and info["N"] == 128 and info["z"] == o.z and info["moduli"]["K"] == m["K"], "info --json")
with h5py.File("sheared.h5", "r+") as f:  # a stress that is exactly -0.0 in the file
    f["observables/sigma"][()] = -0.0
r = run(SCPACK, "info", "sheared.h5")
ok(r.returncode == 0 and " sigma 0 " in r.stdout and "sigma -0" not in r.stdout, "info prints sigma -0.0 as 0")
r = run(SCPACK, "info", "sheared.h5", "--json")
ok(r.returncode == 0 and '"sigma": 0.0' in r.stdout, "info --json writes sigma -0.0 as 0.0")
r = run(PY, "-m", "scpack", "info", "packing.h5")
ok(r.returncode == 0 and "z " in r.stdout and "K " in r.stdout, "python -m scpack info")

# --- sc_analyze's JSON --------------------------------------------------------------------------
if os.path.exists("analysis.json"):
    a = scpack.load("analysis.json")
    ok(isinstance(a, scpack.Analysis) and len(a.packings) == 1, "load(analysis.json): one packing")
    ok(abs(a.column("z")[0] - o.z) <= 1e-9 * o.z, "analysis z = the packing's z")
    ok(abs(a.column("bulk.K")[0] - m["K"]) <= 1e-6 * m["K"], "analysis bulk.K = the packing's K")
    r = run(SCPACK, "info", "analysis.json")
    ok(r.returncode == 0 and "1 packings" in r.stdout, "scpack info analysis.json")
    r = run(SCPACK, "export", "analysis.json", "--gsd", "bad.gsd")
    ok(r.returncode == 2 and not os.path.exists("bad.gsd"), "export of an analysis: exit 2")
else:
    print("note: no analysis.json (sc_analyze not given): its checks not run")
print("python_package: all checks passed")
