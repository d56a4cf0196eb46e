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

A second table says where the supermesh's faces come from. A disc
triangulation with ``n_i`` interior and ``n_b`` boundary vertices has
``2 n_i + n_b - 2`` faces, so exactly

    faces = Fa + Fb + 2 X + 2 C - 2 S_i - S_b + 2

with ``X`` crossings, ``C`` centroids of split boundary faces, ``S_i``
(``S_b``) interior (boundary) vertices the two inputs share: the
re-triangulation adds nothing, the face count is fixed by the crossings.
Some crossings are artificial (an input edge crossing a fan edge of a split
boundary face, no edge of either input): ``mesh3d.feature_edges.
drop_artificial_vertices`` removes them exactly (column 'dropped'). For the
terrains the table adds Tutte weights and the reference of the same two
grids laid on one square without any parametrisation (the identity): the
crossing density of two aligned grids, what no parametrisation of the disc
beats by much.

Both tables show each case without and with vertex snapping
(``mesh3d.vertex_snapping``; column 'snap': the reach as a fraction of the
shortest edge, 0: off, 0.5: the default of ``supermesh`` and
``mesh3d.morph``): interior target vertices near a source vertex in the
domain are moved onto it, so ``S_i`` grows and the nearly parallel edges
around them stop crossing (``X`` falls); the surfaces do not move, so the
tiling stays exact.

Usage: ``python benchmarks/bench_supermesh.py [--runs N]``
"""

import argparse
import time

import numpy as np

from mesh3d.feature_edges import drop_artificial_vertices
from mesh3d.mesh import boundary_loop
from mesh3d.overlay import overlay_triangulations, supermesh
from mesh3d.samples import terrain_disc
from mesh3d.vertex_snapping import DEFAULT_FRACTION

#: The snapping reaches compared: off (the overlay before snapping) and the default.
SNAPS = (0.0, DEFAULT_FRACTION)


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


def face_budget(sm, A, B):
    """X, C, S_i, S_b of the face count identity (module notes) and the identity's total."""
    n = len(sm.uv)
    bnd = np.zeros(n, bool)
    bnd[boundary_loop(sm.faces)] = True
    shared = (sm.source_vertex >= 0) & (sm.target_vertex >= 0)
    X = sm.n_crossings
    C = int(((sm.source_vertex < 0) & (sm.target_vertex < 0)).sum()) - X
    si, sb = int((shared & ~bnd).sum()), int((shared & bnd).sum())
    return X, C, si, sb, len(A[1]) + len(B[1]) + 2 * X + 2 * C - 2 * si - sb + 2


def square_grid(n):
    """The unit square in n x n cells, diagonals alternating like terrain_disc's."""
    xs = np.linspace(0.0, 1.0, n + 1)
    X, Y = np.meshgrid(xs, xs)
    uv = np.column_stack([X.ravel(), Y.ravel()])
    j, i = np.divmod(np.arange(n * n), n)
    a = j * (n + 1) + i
    b, c, d = a + 1, a + n + 2, a + n + 1
    odd = ((i + j) % 2 == 1)[:, None]
    first = np.where(odd, np.column_stack([a, b, c]), np.column_stack([a, b, d]))
    second = np.where(odd, np.column_stack([a, c, d]), np.column_stack([b, c, d]))
    return uv, np.stack([first, second], axis=1).reshape(-1, 3)


#: Grid cells across of the source terrain of each terrain case (the target has one fewer).
GRID_CELLS = {"terrains 3.1k / 3.1k": 45, "terrains 12.8k / 12.5k": 91}


def structure_table(cases):
    head = (f"{'case':24s} {'weights':10s} {'snap':>4s} {'Fa+Fb':>6s} {'X':>6s} {'C':>4s} "
            f"{'S_i':>4s} {'S_b':>4s} {'identity':>8s} {'faces':>7s} {'ratio':>5s} "
            f"{'X/(Fa+Fb)':>9s} {'cpu s':>5s} {'dropped':>7s} {'ratio':>5s} {'drop s':>6s}")
    print("\nwhere the faces come from (faces = Fa + Fb + 2X + 2C - 2S_i - S_b + 2)")
    print(head)
    print("-" * len(head))
    for name, A, B in cases:
        nf = len(A[1]) + len(B[1])
        for weights in ("mean-value", "tutte"):
            if weights == "tutte" and name not in GRID_CELLS:
                continue
            for snap in SNAPS:
                t0 = time.process_time()
                sm = supermesh(A, B, weights=weights, snap=snap)
                merge = time.process_time() - t0
                X, C, si, sb, total = face_budget(sm, A, B)
                t0 = time.process_time()
                clean, rem = drop_artificial_vertices(sm, A[1], B[1])
                took = time.process_time() - t0
                print(f"{name:24s} {weights:10s} {snap:4.2f} {nf:6d} {X:6d} {C:4d} {si:4d} "
                      f"{sb:4d} {total:8d} {len(sm.faces):7d} {len(sm.faces) / nf:5.2f} "
                      f"{X / nf:9.3f} {merge:5.2f} {rem.removed:7d} {len(clean.faces) / nf:5.2f} "
                      f"{took:6.2f}")
        n = GRID_CELLS.get(name)
        if n:
            ua, fa = square_grid(n)
            ub, fb = square_grid(n - 1)
            ov = overlay_triangulations(ua, fa, ub, fb)
            nf2 = len(fa) + len(fb)
            X = len(ov.crossing_edges)
            print(f"{'  same grids, one square':24s} {'identity':10s} {'':4s} {nf2:6d} {X:6d} "
                  f"{'':4s} {'':4s} {'':4s} {'':8s} {len(ov.faces):7d} "
                  f"{len(ov.faces) / nf2:5.2f} {X / nf2:9.3f} {'':5s}")
    print("'identity': the right-hand side, equal to 'faces'; 'cpu s': process time of that "
          "one merge (parametrisations, snapping, overlay, supermesh); 'dropped': artificial "
          "vertices removed exactly (crossings with split-face fan edges, centroids), then "
          "the 'ratio' left and the CPU seconds that took; 'same grids, one square': the n x n and "
          "(n - 1) x (n - 1) grids of the unit square (alternating diagonals) overlaid as "
          "they are, no parametrisation")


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
    assert set(GRID_CELLS) <= {name for name, _, _ in cases}
    head = (f"{'case':24s} {'snap':>4s} {'faces A+B':>10s} {'super':>7s} {'ratio':>5s} "
            f"{'cross':>6s} {'moved':>5s} {'merge s':>8s} {'(cpu)':>6s} {'shapely s':>9s} "
            f"{'(cpu)':>6s} {'speedup':>7s} {'tiling':>8s} {'off':>8s} {'flip':>4s} "
            f"{'min area':>8s}")
    import os

    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(head)
    print("-" * len(head))
    for name, A, B in cases:
        for snap in SNAPS:
            run_case(name, A, B, snap, args.runs)
    print(f"\nmedian of {args.runs} runs; 'snap': the reach of vertex snapping (0: off); "
          "'moved': target vertices snapped; "
          "'merge' = both parametrisations (+ snapping) + overlay + supermesh; "
          "'shapely' = STRtree query + GEOS intersection of every overlapping pair of "
          "parametric triangles (the same parametrisations); '(cpu)': process time; "
          "'speedup': shapely / merge, wall clock; 'tiling': worst relative error of an input "
          "face's area; 'off': worst distance off the surfaces / bbox diagonal; 'flip': "
          "supermesh faces with area <= 0 in the domain; 'min area': the smallest (the "
          "domain's is ~pi)")
    structure_table(cases)


def run_case(name, A, B, snap, runs):
    """One row of the speed table: merge and shapely times, size, exactness."""
    t, c, sm = median_time(lambda: supermesh(A, B, snap=snap), runs)
    tb, cb, _ = median_time(lambda: shapely_clip(sm, A, B), runs)
    tiling, off, flips, min_area = quality(sm, A, B)
    nf = len(A[1]) + len(B[1])
    print(f"{name:24s} {snap:4.2f} {nf:10d} {len(sm.faces):7d} {len(sm.faces) / nf:5.2f} "
          f"{sm.n_crossings:6d} {sm.n_snapped:5d} {t:8.3f} {c:6.3f} {tb:9.3f} {cb:6.3f} "
          f"{tb / t:7.2f} {tiling:8.1e} {off:8.1e} {flips:4d} {min_area:8.1e}")


if __name__ == "__main__":
    main()
