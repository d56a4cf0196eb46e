"""Merging several disc meshes into one supermesh (issue 15, item 2; thesis 4.5), measured.

``mesh3d.merge([m0, m1, m2, m3])`` on four real disc meshes: the two
terrain grids that ship with matplotlib (triangulated over a disc) and two
patches of the Stanford bunny (npm ``bunny``, cut with geodesic balls; when
node or the package is missing, two more terrain discs instead, and the
table says so). For every input, whether it is reproduced exactly as a
frame: the supermesh faces of each input face sum to its area (worst
relative error), every supermesh corner lies in the plane of its input face
(worst distance / bounding-box diagonal), every input vertex is a vertex of
the frame (bit for bit), no face is flipped or flat in the domain. Prints
the median time of several runs.

Usage: ``python benchmarks/bench_mesh_merge.py [--runs N] [--cells N]``
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from mesh3d.multi_merge import merge
from mesh3d.predicates import orient2d
from mesh3d.samples import disc_patch, terrain_disc

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))


def areas3(P, F):
    return 0.5 * np.linalg.norm(np.cross(P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]]), axis=1)


def inputs(cells):
    from bunny_morph import Missing, load_bunny

    jack, topo = "jacksboro_fault_dem.npz", "topobathy.npz"
    meshes = [("terrain jacksboro", terrain_disc(jack, cells)),
              ("terrain topobathy", terrain_disc(topo, cells - 1))]
    try:
        V, F = load_bunny()
        ear = int(np.argmax(V[:, 2]))
        behind = np.flatnonzero(V[:, 0] > V[ear, 0] + 2.5)
        back = int(behind[np.argmax(V[behind, 2])])
        meshes += [("bunny ear", disc_patch(V, F, ear, 4.0)),
                   ("bunny back", disc_patch(V, F, back, 3.0))]
    except Missing as err:
        print(f"(the bunny is not available: {err}; two more terrain discs instead)")
        meshes += [("terrain jacksboro (coarse)", terrain_disc(jack, cells - 5)),
                   ("terrain topobathy (coarse)", terrain_disc(topo, cells - 6))]
    return meshes


def reproduction(mm, k):
    """Worst tiling error, worst off-plane distance, input vertices found, flipped faces."""
    V, F = mm.inputs[k]
    P = mm.frame(k)
    fmap = mm.meta["input_faces"][k]
    ref = areas3(V, F)
    got = np.bincount(fmap, weights=areas3(P, mm.faces), minlength=len(F))
    tri = V[F[fmap]]
    nrm = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    nrm /= np.linalg.norm(nrm, axis=1)[:, None]
    off = np.abs(np.einsum("mkd,md->mk", P[mm.faces] - tri[:, :1], nrm)).max()
    diag = np.linalg.norm(np.ptp(V, axis=0))
    dist, _ = cKDTree(P).query(V)
    return (float(np.max(np.abs(got - ref) / ref)), float(off / diag), int((dist == 0).sum()),
            len(V))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--cells", type=int, default=20, help="terrain grid cells across")
    args = ap.parse_args(argv)
    import os

    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    named = inputs(args.cells)
    meshes = [m for _, m in named]
    ts, mm = [], None
    for _ in range(args.runs):
        t0 = time.perf_counter()
        mm = merge(meshes)
        ts.append(time.perf_counter() - t0)
    q = mm.uv[mm.faces]
    flipped = int((orient2d(q[:, 0], q[:, 1], q[:, 2]) <= 0).sum())
    total = sum(len(F) for _, F in meshes)
    print(f"merge of {len(meshes)} meshes ({total} faces in all): supermesh {len(mm.faces)} "
          f"faces ({len(mm.faces) / total:.1f}x), {mm.n_vertices} vertices, "
          f"{mm.meta['stages']} stages, {np.median(ts):.2f} s (median of {args.runs}); "
          f"{flipped} faces flipped or flat in the domain")
    head = (f"{'k':>2s} {'input':28s} {'faces':>6s} {'tiling':>8s} {'off':>8s} "
            f"{'vertices found':>15s}")
    print(head)
    print("-" * len(head))
    for k, (name, (_, F)) in enumerate(named):
        tiling, off, found, nv = reproduction(mm, k)
        print(f"{k:2d} {name:28s} {len(F):6d} {tiling:8.1e} {off:8.1e} {found:>7d} / {nv:<6d}")
    print("'tiling': worst relative error of an input face's area summed over its supermesh "
          "faces in frame k; 'off': worst distance of a supermesh corner from the plane of its "
          "input face / the input's bounding-box diagonal; 'vertices found': input vertices "
          "that are a vertex of frame k bit for bit")


if __name__ == "__main__":
    main()
