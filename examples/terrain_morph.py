"""Morph one terrain into another by topology merging (thesis chapter 4).

The two terrain grids that ship with matplotlib (``jacksboro_fault_dem`` and
``topobathy``) are triangulated over a disc, merged into one supermesh and
morphed; the result is written as a glTF file with a morph target (open it in
Blender: one shape key), a PNG filmstrip and a GIF, with face colours by
height carried over by the face maps.

Run ``python examples/terrain_morph.py [OUT_DIR] [CELLS]``; it writes
``OUT_DIR/terrain_morph.glb``, ``.png`` and ``.gif`` (default ``out/``, 40
cells across) and prints the sizes.
"""

import argparse
import time
from pathlib import Path

import matplotlib

from mesh3d.io import render_filmstrip, save_gif, save_gltf
from mesh3d.mesh_morph import morph
from mesh3d.samples import terrain_disc


def main(out_dir="out", cells=40):
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    A = terrain_disc("jacksboro_fault_dem.npz", cells)
    B = terrain_disc("topobathy.npz", cells - 3)
    cmap = matplotlib.colormaps["terrain"]

    def colours(V):  # per-vertex RGBA by height
        return cmap(V[:, 2] / 0.3)

    t0 = time.perf_counter()
    m = morph(A, B, corner_attributes={"color": (colours(A[0]), colours(B[0]))})
    took = time.perf_counter() - t0
    print(f"source {len(A[1])} faces, target {len(B[1])} faces -> supermesh "
          f"{len(m.faces)} faces, {m.n_vertices} vertices, {m.meta['n_crossings']} crossings "
          f"in {took:.2f} s")
    for path in (save_gltf(m, out / "terrain_morph.glb"),
                 render_filmstrip(m, out / "terrain_morph.png", n=5),
                 save_gif(m, out / "terrain_morph.gif", n=15)):
        print(path)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir", nargs="?", default="out", help="folder for the outputs")
    ap.add_argument("cells", nargs="?", type=int, default=40, help="grid cells across")
    args = ap.parse_args()
    main(args.out_dir, args.cells)
