"""Morph a patch of the Stanford bunny into another by topology merging (thesis chapter 4).

The bunny comes from the ``bunny`` npm package (Mikola Lysenko's packaging of
the Stanford 3D scanning repository's model: 1839 vertices, 3674 faces,
closed), installed with npm into a cache folder outside the repository
(``~/.cache/growmorph-bench/npm``) and read with node. Two disc patches are
cut out of it with geodesic balls (:func:`mesh3d.samples.disc_patch`): one
around the tip of an ear, one around the middle of the back. The first is
morphed into the second; the result is written as a glTF file with a morph
target (``bunny_morph.glb``, one shape key in Blender) and a PNG filmstrip
(``bunny_morph.png``), with vertex colours by height carried over by the
face maps.

Run ``python examples/bunny_morph.py [OUT_DIR] [--ear-radius R] [--back-radius R]``
(default ``out/``); it needs ``node`` and ``npm``, and says so in one line and
exits with status 1 when they or the package are missing.
"""

import argparse
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

import matplotlib
import numpy as np

from mesh3d.errors import MeshError
from mesh3d.io import render_filmstrip, save_gltf
from mesh3d.mesh_morph import morph
from mesh3d.samples import disc_patch

CACHE = Path.home() / ".cache" / "growmorph-bench" / "npm"
PACKAGE = "bunny@1.0.1"

READ_JS = ("const b = require(process.argv[1]);"
           "process.stdout.write(JSON.stringify({positions: b.positions, cells: b.cells}));")


class Missing(Exception):
    """node, npm or the bunny package is not available (the message says which)."""


def load_bunny(cache=CACHE):
    """The bunny as ``(V (N, 3) float64, F (F, 3) int64)``, z up (y up in the package).

    Installs the npm package into ``cache`` when it is not there yet.
    """
    for tool in ("node", "npm"):
        if shutil.which(tool) is None:
            raise Missing(f"{tool} not found: install Node.js (node and npm) to run this example")
    package = cache / "node_modules" / "bunny"
    if not (package / "index.js").exists():
        cache.mkdir(parents=True, exist_ok=True)
        try:
            subprocess.run(["npm", "install", "--silent", "--no-audit", "--no-fund", "--prefix",
                            str(cache), PACKAGE], check=True, capture_output=True, timeout=300)
        except (subprocess.SubprocessError, OSError) as err:
            raise Missing(f"the npm package {PACKAGE} is not installed in {cache} and "
                          f"'npm install' failed ({type(err).__name__}); install it with: "
                          f"npm install --prefix {cache} {PACKAGE}") from None
        if not (package / "index.js").exists():
            raise Missing(f"the npm package {PACKAGE} is missing from {cache} after npm install")
    try:
        res = subprocess.run(["node", "-e", READ_JS, str(package)], check=True,
                             capture_output=True, text=True, timeout=120)
        data = json.loads(res.stdout)
        V = np.asarray(data["positions"], np.float64)
        F = np.asarray(data["cells"], np.int64)
    except (subprocess.SubprocessError, OSError, ValueError, KeyError) as err:
        raise Missing(f"could not read the bunny from {package} with node "
                      f"({type(err).__name__})") from None
    # z up: a rotation by +90 degrees about x (y -> z, z -> -y) keeps the orientation
    return np.column_stack([V[:, 0], -V[:, 2], V[:, 1]]), F


def main(out_dir="out", ear_radius=4.0, back_radius=3.0):
    out = Path(out_dir)
    t0 = time.perf_counter()
    try:
        V, F = load_bunny()
    except Missing as err:
        print(f"bunny_morph: {err}", file=sys.stderr)
        return 1
    print(f"bunny: {len(V)} vertices, {len(F)} faces (loaded in {time.perf_counter() - t0:.2f} s)")
    ear = int(np.argmax(V[:, 2]))  # the highest point: the tip of an ear
    # the back: the highest point of the body behind the head (the head and the ears are
    # towards -x, the body and the tail towards +x)
    behind = np.flatnonzero(V[:, 0] > V[ear, 0] + 2.5)
    back = int(behind[np.argmax(V[behind, 2])])
    t0 = time.perf_counter()
    try:
        A = disc_patch(V, F, ear, ear_radius)
        B = disc_patch(V, F, back, back_radius)
    except MeshError as err:
        print(f"bunny_morph: {err}", file=sys.stderr)
        return 1
    took = time.perf_counter() - t0
    print(f"patches: ear (vertex {ear}, radius {ear_radius:g}) {len(A[1])} faces, back (vertex "
          f"{back}, radius {back_radius:g}) {len(B[1])} faces, cut in {took:.3f} s")
    cmap = matplotlib.colormaps["viridis"]
    lo, hi = V[:, 2].min(), V[:, 2].max()

    def colours(P):  # per-vertex RGB by height on the whole bunny (viridis stays below 1,
        return cmap((P[:, 2] - lo) / (hi - lo))[:, :3]  # so interpolation rounding cannot pass 1)

    t0 = time.perf_counter()
    m = morph(A, B, corner_attributes={"color": (colours(A[0]), colours(B[0]))})
    took = time.perf_counter() - t0
    print(f"morph: supermesh {len(m.faces)} faces, {m.n_vertices} vertices, "
          f"{m.meta['n_crossings']} crossings in {took:.3f} s")
    out.mkdir(parents=True, exist_ok=True)
    for name, write in (("bunny_morph.glb", lambda p: save_gltf(m, p)),
                        ("bunny_morph.png", lambda p: render_filmstrip(m, p, n=5, size=3.0))):
        t0 = time.perf_counter()
        path = write(out / name)
        print(f"{path}: {path.stat().st_size / 1024:.1f} KiB in {time.perf_counter() - t0:.2f} s")
    return 0


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir", nargs="?", default="out", help="folder for the outputs")
    ap.add_argument("--ear-radius", type=float, default=4.0,
                    help="geodesic radius of the ear patch (bunny units; it is ~10 tall)")
    ap.add_argument("--back-radius", type=float, default=3.0,
                    help="geodesic radius of the back patch")
    args = ap.parse_args()
    sys.exit(main(args.out_dir, args.ear_radius, args.back_radius))
