"""Speed and exactness of topology merging (mesh3d.overlay.supermesh).

Targets (issue 12): two ~13k-face disc meshes merged (parametrisation +
overlay + supermesh) in <= 0.5 s and at least 2x faster than clipping every
pair of overlapping parametric triangles with shapely (STRtree); the
supermesh faces of each input face sum to its area (relative error <= 1e-9);
every vertex on both surfaces (<= 1e-9 of the bounding-box diagonal); no
flipped or zero-area faces in the parametric domain; faces <= 4.5 x (source +
target faces).

Data: the two terrain grids that ship with matplotlib (``jacksboro_fault_dem``
and ``topobathy``), triangulated over a disc, and caps of icospheres. Prints
a table of medians over several runs.

Usage: ``python benchmarks/bench_supermesh.py [--runs N]``
"""

import argparse
import time

import numpy as np

from mesh3d.overlay import supermesh
from mesh3d.samples import terrain_disc


def cap(subdivisions, z):
    import trimesh

    s = trimesh.creation.icosphere(subdivisions)
    s = s.submesh([np.nonzero(s.triangles_center[:, 2] < z)[0]], append=True)
    return np.asarray(s.vertices), np.asarray(s.faces)


def median_time(fn, runs):
    """Median wall-clock and CPU seconds of ``runs`` calls, and the last result."""
    ts, cs, out = [], [], None
    for _ in range(runs):
        t0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        ts.append(time.perf_counter() - t0)
        cs.append(time.process_time() - c0)
    return float(np.median(ts)), float(np.median(cs)), out


def shapely_clip(sm, A, B):
    """The brute force: every overlapping pair of parametric triangles, clipped with GEOS."""
    import shapely

    pa = shapely.polygons(sm_uv(sm, "source")[A[1]])
    pb = shapely.polygons(sm_uv(sm, "target")[B[1]])
    tree = shapely.STRtree(pb)
    ia, ib = tree.query(pa, predicate="intersects")
    pieces = shapely.intersection(pa[ia], pb[ib])
    return int((shapely.area(pieces) > 0).sum())


def sm_uv(sm, which):
    return sm.uv_source if which == "source" else sm.uv_target


def areas3(P, F):
    return 0.5 * np.linalg.norm(np.cross(P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]]), axis=1)


def quality(sm, A, B):
    """Worst tiling error, worst distance off the surfaces, bad parametric faces."""
    tiling, off = 0.0, 0.0
    for (V, F), pts, fmap, vf, vb in ((A, sm.source_points, sm.source_face,
                                       sm.vertex_source_face, sm.vertex_source_bary),
                                      (B, sm.target_points, sm.target_face,
                                       sm.vertex_target_face, sm.vertex_target_bary)):
        ref = areas3(V, F)
        got = np.bincount(fmap, weights=areas3(pts, sm.faces), minlength=len(F))
        tiling = max(tiling, float(np.max(np.abs(got - ref) / ref)))
        diag = np.linalg.norm(V.max(axis=0) - V.min(axis=0))
        on = (vb[:, :, None] * V[F[vf]]).sum(axis=1)
        off = max(off, float(np.abs(on - pts).max() / diag))
    q = sm.uv[sm.faces]
    a = 0.5 * ((q[:, 1, 0] - q[:, 0, 0]) * (q[:, 2, 1] - q[:, 0, 1])
               - (q[:, 1, 1] - q[:, 0, 1]) * (q[:, 2, 0] - q[:, 0, 0]))
    return tiling, off, int((a <= 0).sum()), float(a.min())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args(argv)
    cases = [
        ("caps 840 / 3.3k", cap(3, 0.3), cap(4, -0.2)),
        ("terrains 3.1k / 3.1k", terrain_disc("jacksboro_fault_dem.npz", 45),
         terrain_disc("topobathy.npz", 44)),
        ("terrains 12.8k / 12.5k", terrain_disc("jacksboro_fault_dem.npz", 91),
         terrain_disc("topobathy.npz", 90)),
    ]
    head = (f"{'case':24s} {'faces A+B':>10s} {'super':>7s} {'ratio':>5s} {'cross':>6s} "
            f"{'merge s':>8s} {'(cpu)':>6s} {'shapely s':>9s} {'(cpu)':>6s} {'speedup':>7s} "
            f"{'tiling':>8s} {'off':>8s} "
            f"{'flip':>4s} {'min area':>8s}")
    import os

    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(head)
    print("-" * len(head))
    for name, A, B in cases:
        t, c, sm = median_time(lambda A=A, B=B: supermesh(A, B), args.runs)
        tb, cb, _ = median_time(lambda sm=sm, A=A, B=B: shapely_clip(sm, A, B), args.runs)
        tiling, off, flips, min_area = quality(sm, A, B)
        nf = len(A[1]) + len(B[1])
        print(f"{name:24s} {nf:10d} {len(sm.faces):7d} {len(sm.faces) / nf:5.2f} "
              f"{sm.n_crossings:6d} {t:8.3f} {c:6.3f} {tb:9.3f} {cb:6.3f} {tb / t:7.2f} "
              f"{tiling:8.1e} {off:8.1e} "
              f"{flips:4d} {min_area:8.1e}")
    print(f"\nmedian of {args.runs} runs; 'merge' = both parametrisations + overlay + supermesh; "
          "'shapely' = STRtree query + GEOS intersection of every overlapping pair of "
          "parametric triangles (the same parametrisations); '(cpu)': process time; "
          "'speedup': shapely / merge, wall clock; 'tiling': worst relative error of an input "
          "face's area; 'off': worst distance off the surfaces / bbox diagonal; 'flip': "
          "supermesh faces with area <= 0 in the domain; 'min area': the smallest (the "
          "domain's is ~pi)")


if __name__ == "__main__":
    main()
