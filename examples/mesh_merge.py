"""Merge four disc meshes into one supermesh on which each is a frame (thesis 4.5).

Two terrain grids that ship with matplotlib (triangulated over a disc) and,
when node and the npm ``bunny`` package are there (see
``examples/bunny_morph.py``), two patches of the Stanford bunny; otherwise
two coarser terrain discs. ``mesh3d.merge`` merges them by pairwise stages;
every input is then a frame of one connectivity: the input for multimorphing
(thesis chapter 5), where any weighted mix of the frames is a mesh too.

Run ``python examples/mesh_merge.py [OUT_DIR] [--cells N]``; it writes one
OBJ per frame (``merge_frame_K.obj``, all with the same faces), a PNG with
the four frames side by side (``mesh_merge.png``) and prints the sizes.
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from mesh3d.multi_merge import merge
from mesh3d.samples import disc_patch, terrain_disc


def inputs(cells):
    """Four (name, (V, F)) disc meshes."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from bunny_morph import Missing, load_bunny

    jack, topo = "jacksboro_fault_dem.npz", "topobathy.npz"
    meshes = [("terrain (jacksboro)", terrain_disc(jack, cells)),
              ("terrain (topobathy)", terrain_disc(topo, cells - 1))]
    try:
        V, F = load_bunny()
    except Missing as err:
        print(f"mesh_merge: {err}; two coarser terrains instead", file=sys.stderr)
        return meshes + [("terrain (jacksboro, coarse)", terrain_disc(jack, cells // 2)),
                         ("terrain (topobathy, coarse)", terrain_disc(topo, cells // 2 + 1))]
    ear = int(np.argmax(V[:, 2]))
    behind = np.flatnonzero(V[:, 0] > V[ear, 0] + 2.5)
    back = int(behind[np.argmax(V[behind, 2])])
    return meshes + [("bunny ear", disc_patch(V, F, ear, 4.0)),
                     ("bunny back", disc_patch(V, F, back, 3.0))]


def render(mm, names, path, size=3.0):
    """The frames side by side, each in its own box, faces shaded by their normal's z."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    fig = Figure(figsize=(size * mm.n_inputs, size), dpi=80)
    for k in range(mm.n_inputs):
        ax = fig.add_subplot(1, mm.n_inputs, k + 1, projection="3d")
        P = mm.frame(k)
        tri = P[mm.faces]
        n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        light = np.abs(n[:, 2]) / np.maximum(np.linalg.norm(n, axis=1), 1e-300)
        colours = matplotlib.colormaps["Greys"](0.35 + 0.5 * light)
        ax.add_collection3d(Poly3DCollection(tri, facecolors=colours, linewidths=0.05,
                                             edgecolors=(0, 0, 0, 0.25)))
        lo, hi = P.min(axis=0), P.max(axis=0)
        c, r = (lo + hi) / 2, (hi - lo).max() / 2
        ax.set(xlim=(c[0] - r, c[0] + r), ylim=(c[1] - r, c[1] + r), zlim=(c[2] - r, c[2] + r))
        ax.set_axis_off()
        ax.set_title(f"frame {k}: {names[k]}", fontsize=8)
    fig.savefig(path)
    return path


def main(out_dir="out", cells=20):
    import trimesh

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    named = inputs(cells)
    t0 = time.perf_counter()
    mm = merge([m for _, m in named])
    took = time.perf_counter() - t0
    print(f"inputs: {', '.join(f'{n} {len(F)} faces' for n, (_, F) in named)}")
    print(f"merged in {mm.meta['stages']} stages, {took:.2f} s: {len(mm.faces)} faces, "
          f"{mm.n_vertices} vertices, one connectivity for all {mm.n_inputs} frames")
    for k in range(mm.n_inputs):
        path = out / f"merge_frame_{k}.obj"
        trimesh.Trimesh(mm.frame(k), mm.faces, process=False).export(path)
        print(path)
    print(render(mm, [n for n, _ in named], out / "mesh_merge.png"))
    return 0


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir", nargs="?", default="out", help="folder for the outputs")
    ap.add_argument("--cells", type=int, default=20, help="terrain grid cells across")
    args = ap.parse_args()
    sys.exit(main(args.out_dir, args.cells))
