"""Quality options of the mesh morph (issue 15, item 1; thesis 4.4), measured.

Three tables:

1. *PN point insertion* (``morph(..., pn_triangles=True)``): two patches of
   the Stanford bunny (npm ``bunny``, ~500 faces each; the package's model is
   already coarse, 3674 faces, so the patches are cut at a radius that gives
   ~500 faces instead of decimating). For the supermesh at t = 0: how far
   its vertices are from the PN surface (re-evaluated independently: a vertex
   on an input edge from the face on the other side of the edge) and from the
   flat input (the PN bulge), next to the largest bulge of the PN patches
   themselves (sampled densely), all over the mean input edge length.
2. *Flips of auxiliary edges* (``flip_edges=True``): smallest angles of the
   supermesh at t = 0 and t = 1 together before and after, the worst tiling
   error after.
3. *Adaptive feature edges* (``feature_angle=10``): supermesh faces with and
   without, the saving, and the Hausdorff distance of the supermesh at t = 0
   and t = 1 to the source and the target (both directions: points sampled
   on one surface, exact point-triangle distances to the other's nearby
   faces), over the bounding-box diagonal.

Usage: ``python benchmarks/bench_mesh_quality.py [--runs N] [--big]``
(``--big`` adds the 12.8k / 12.5k-face terrain pair to tables 2 and 3).
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from mesh3d.edge_flips import min_angles
from mesh3d.mesh_morph import morph
from mesh3d.overlay import supermesh
from mesh3d.pn_triangles import input_vertex_normals, pn_points
from mesh3d.samples import disc_patch, terrain_disc

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))


def median_time(fn, runs):
    ts, out = [], None
    for _ in range(runs):
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts)), out


def areas3(P, F):
    return 0.5 * np.linalg.norm(np.cross(P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]]), axis=1)


def mean_edge(V, F):
    return float(np.linalg.norm(V[F] - V[np.roll(F, -1, axis=1)], axis=2).mean())


# --- distances ---------------------------------------------------------------------------

def point_triangle_distance(p, a, b, c):
    """Exact distances of points p (K, 3) to triangles (a, b, c) (K, 3) each (Ericson 5.1.5)."""
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = (ab * ap).sum(1), (ac * ap).sum(1)
    bp = p - b
    d3, d4 = (ab * bp).sum(1), (ac * bp).sum(1)
    cp = p - c
    d5, d6 = (ab * cp).sum(1), (ac * cp).sum(1)
    va = d3 * d6 - d5 * d4
    vb = d5 * d2 - d1 * d6
    vc = d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = va + vb + vc
        v = vb / denom
        w = vc / denom
        q = a + ab * v[:, None] + ac * w[:, None]  # inside the face
        # regions, later ones overriding earlier
        t_ab = d1 / (d1 - d3)
        q = np.where(((vc <= 0) & (d1 >= 0) & (d3 <= 0))[:, None], a + t_ab[:, None] * ab, q)
        t_ac = d2 / (d2 - d6)
        q = np.where(((vb <= 0) & (d2 >= 0) & (d6 <= 0))[:, None], a + t_ac[:, None] * ac, q)
        t_bc = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        q = np.where(((va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0))[:, None],
                     b + t_bc[:, None] * (c - b), q)
    q = np.where(((d1 <= 0) & (d2 <= 0))[:, None], a, q)
    q = np.where(((d3 >= 0) & (d4 <= d3))[:, None], b, q)
    q = np.where(((d6 >= 0) & (d5 <= d6))[:, None], c, q)
    return np.linalg.norm(p - q, axis=1)


def samples_on(V, F, per_face=1, seed=0):
    """Vertices, edge midpoints and random points of every face."""
    rng = np.random.default_rng(seed)
    tri = V[F]
    bary = rng.dirichlet([1, 1, 1], size=(len(F), per_face))
    pts = [V, 0.5 * (tri[:, 0] + tri[:, 1]), 0.5 * (tri[:, 1] + tri[:, 2]),
           0.5 * (tri[:, 2] + tri[:, 0]), np.einsum("fsk,fkd->fsd", bary, tri).reshape(-1, 3)]
    return np.concatenate(pts)


def _min_distance(P, V, F, rows, f, out):
    for s in range(0, len(rows), 500_000):
        r, g = rows[s:s + 500_000], f[s:s + 500_000]
        d = point_triangle_distance(P[r], V[F[g, 0]], V[F[g, 1]], V[F[g, 2]])
        np.minimum.at(out, r, d)
    return out


def directed_distance(P, V, F):
    """Largest distance from points P to the surface (V, F), exactly.

    An upper bound from the nearest vertex; then, for the faces in classes
    of similar size (bounding-sphere radius R within a factor 2), every face
    whose centroid is within the bound plus the class's largest R (a face
    farther away cannot be nearer).
    """
    best, _ = cKDTree(V).query(P)  # the nearest vertex: a point of the surface
    centre = V[F].mean(axis=1)
    radius = np.linalg.norm(V[F] - centre[:, None], axis=2).max(axis=1)
    size_class = np.floor(np.log2(np.maximum(radius, 1e-300))).astype(np.int64)
    exact = best.copy()
    for c in np.unique(size_class):
        ids = np.nonzero(size_class == c)[0]
        tree = cKDTree(centre[ids])
        reach = radius[ids].max()
        for s in range(0, len(P), 20_000):
            idx = np.arange(s, min(s + 20_000, len(P)))
            k = 16
            while len(idx):
                k = min(k, len(ids))
                d, hit = tree.query(P[idx], k=k, distance_upper_bound=best[idx].max() + reach)
                d, hit = d.reshape(len(idx), k), hit.reshape(len(idx), k)
                ok = np.isfinite(d)
                _min_distance(P, V, F, np.repeat(idx, k)[ok.ravel()], ids[hit[ok]], exact)
                if k == len(ids):
                    break
                idx = idx[ok[:, -1]]  # all k found within the bound: there may be more
                k *= 4
    return float(exact.max())


def hausdorff(V1, F1, V2, F2):
    return max(directed_distance(samples_on(V1, F1), V2, F2),
               directed_distance(samples_on(V2, F2), V1, F1))


# --- tables ------------------------------------------------------------------------------

def bunny_patches():
    from bunny_morph import Missing, load_bunny

    try:
        V, F = load_bunny()
    except Missing as err:
        print(f"(PN table: the bunny is not available: {err})")
        return None
    ear = int(np.argmax(V[:, 2]))
    behind = np.flatnonzero(V[:, 0] > V[ear, 0] + 2.5)
    back = int(behind[np.argmax(V[behind, 2])])
    return disc_patch(V, F, ear, 5.75), disc_patch(V, F, back, 4.25)


def pn_table(runs):
    pair = bunny_patches()
    if pair is None:
        return
    A, B = pair
    t_flat, flat = median_time(lambda: morph(A, B), runs)
    t_pn, m = median_time(lambda: morph(A, B, pn_triangles=True), runs)
    sm = m.supermesh
    print(f"\n1. PN point insertion: bunny patches {len(A[1])} / {len(B[1])} faces -> supermesh "
          f"{len(m.faces)} faces; morph {t_flat:.3f} s flat, {t_pn:.3f} s on PN triangles "
          f"(median of {runs})")
    head = (f"{'end':6s} {'new verts':>9s} {'off PN':>9s} {'bulge max':>9s} {'bulge mean':>10s} "
            f"{'patch max':>9s} {'input verts moved':>17s}")
    print(head)
    print("-" * len(head))
    for name, (V, F), t, vf, vb, iv in (
            ("t = 0", A, 0.0, sm.vertex_source_face, sm.vertex_source_bary,
             m.meta["source_vertex"]),
            ("t = 1", B, 1.0, sm.vertex_target_face, sm.vertex_target_bary,
             m.meta["target_vertex"])):
        h = mean_edge(V, F)
        N = input_vertex_normals((V, F), V, F)
        pts = m.at(t)
        ref = pn_points(V[F[vf]], N[F[vf]], vb)
        # vertices on an edge: evaluate from the face on the other side too
        on_edge = (vb == 0).sum(axis=1) == 1
        other = _other_side(F, vf, vb, on_edge)
        off = np.abs(pts - ref).max()
        if len(other[0]):
            rows, f2, b2 = other
            off = max(off, np.abs(pts[rows] - pn_points(V[F[f2]], N[F[f2]], b2)).max())
        flat_pts = flat.at(t)
        bulge = np.linalg.norm(pts - flat_pts, axis=1)[iv < 0]
        dense = np.random.default_rng(1).dirichlet([1, 1, 1], size=(len(F), 32))
        Pf = np.repeat(V[F], 32, axis=0)
        Nf = np.repeat(N[F], 32, axis=0)
        patch = np.linalg.norm(pn_points(Pf, Nf, dense.reshape(-1, 3))
                               - np.einsum("kc,kcd->kd", dense.reshape(-1, 3), Pf), axis=1)
        moved = np.abs(pts[iv >= 0] - V[iv[iv >= 0]]).max()
        print(f"{name:6s} {int((iv < 0).sum()):9d} {off / h:9.1e} {bulge.max() / h:9.4f} "
              f"{bulge.mean() / h:10.4f} {patch.max() / h:9.4f} {moved:17.1e}")
    print("'off PN': largest distance of a supermesh vertex from the PN surface (evaluated again, "
          "from the neighbouring face for vertices on input edges) / mean input edge length; "
          "'bulge': distance of the new vertices from their flat positions / mean edge; 'patch "
          "max': the largest bulge of the input's PN patches (32 random points a face); 'input "
          "verts moved': largest move of an input vertex (absolute)")


def _other_side(F, vf, vb, on_edge):
    """For vertices on an input edge: the neighbouring face and the coordinates in it."""
    he = {}
    for fi, (a, b, c) in enumerate(F.tolist()):
        he[(a, b)] = fi
        he[(b, c)] = fi
        he[(c, a)] = fi
    rows, faces, bary = [], [], []
    for r in np.nonzero(on_edge)[0].tolist():
        f = F[vf[r]]
        z = int(np.nonzero(vb[r] == 0)[0][0])
        i, j = (z + 1) % 3, (z + 2) % 3  # the edge f[i] -> f[j]
        g = he.get((int(f[j]), int(f[i])))
        if g is None:
            continue  # a boundary edge
        coords = np.zeros(3)
        gf = F[g].tolist()
        coords[gf.index(int(f[i]))] = vb[r, i]
        coords[gf.index(int(f[j]))] = vb[r, j]
        rows.append(r)
        faces.append(g)
        bary.append(coords)
    return np.array(rows, np.int64), np.array(faces, np.int64), np.array(bary).reshape(-1, 3)


def flips_table(cases, runs):
    print("\n2. Flips of auxiliary edges (never an input edge)")
    head = (f"{'case':22s} {'faces':>7s} {'aux':>6s} {'flips':>6s} {'s':>6s} "
            f"{'min before':>10s} {'min after':>9s} {'p1 before':>9s} {'p1 after':>8s} "
            f"{'p5 before':>9s} {'p5 after':>8s} "
            f"{'med b':>6s} {'med a':>6s} {'tiling':>8s}")
    print(head)
    print("-" * len(head))
    for name, A, B in cases:
        sm = supermesh(A, B)
        t, m = median_time(lambda A=A, B=B: morph(A, B, flip_edges=True), runs)
        t0, _ = median_time(lambda A=A, B=B: morph(A, B), runs)

        def both(P0, P1, F):
            return np.degrees(np.minimum(min_angles(P0, F), min_angles(P1, F)))

        before = both(sm.source_points, sm.target_points, sm.faces)
        after = both(m.at(0), m.at(1), m.faces)
        tiling = 0.0
        for (V, F), P, fmap in ((A, m.at(0), m.meta["source_face"]),
                                (B, m.at(1), m.meta["target_face"])):
            got = np.bincount(fmap, weights=areas3(P, m.faces), minlength=len(F))
            tiling = max(tiling, float(np.max(np.abs(got - areas3(V, F)) / areas3(V, F))))
        rep = m.meta["flips"]
        q = [np.quantile(x, p) for p in (0.01, 0.05, 0.5) for x in (before, after)]
        print(f"{name:22s} {len(m.faces):7d} {rep.auxiliary:6d} {rep.flips:6d} {t - t0:6.2f} "
              f"{before.min():10.2e} {after.min():9.2e} {q[0]:9.3f} {q[1]:8.3f} {q[2]:9.3f} "
              f"{q[3]:8.3f} {q[4]:6.2f} {q[5]:6.2f} {tiling:8.1e}")
    print("angles in degrees, each face's smallest angle at t = 0 and t = 1 together (the smaller "
          "of the two); 'min': the smallest of all faces, 'p1'/'p5'/'med': quantiles; 's': the "
          "flips' own time (morph with flips minus without, median); 'tiling': worst relative "
          "area error of an input face after the flips. A flip never lowers the smallest angle "
          "of its two faces, so 'min' cannot drop; it does not rise either: the smallest angle "
          "of all is at the boundary, in an input face fanned to the other mesh's boundary "
          "points on its boundary edge, which are collinear on the surface, so no "
          "quadrilateral there is strictly convex and no flip is allowed.")


def adaptive_table(cases, runs, angle=10.0):
    print(f"\n3. Adaptive feature edges at {angle:g} degrees")
    head = (f"{'case':30s} {'mode':7s} {'faces':>7s} {'adaptive':>8s} {'saved':>6s} "
            f"{'s':>6s} {'H(t=0, src)':>11s} {'H(t=1, tgt)':>11s} {'stuck':>5s}")
    print(head)
    print("-" * len(head))
    for name, A, B in cases:
        exact = len(supermesh(A, B).faces)
        for mode in ("target", "both"):
            t, m = median_time(lambda A=A, B=B, mode=mode: morph(
                A, B, feature_angle=angle, approximate=mode), runs)
            h0 = hausdorff(m.at(0), m.faces, *A) / np.linalg.norm(np.ptp(A[0], axis=0))
            h1 = hausdorff(m.at(1), m.faces, *B) / np.linalg.norm(np.ptp(B[0], axis=0))
            print(f"{name:30s} {mode:7s} {exact:7d} {len(m.faces):8d} "
                  f"{1 - len(m.faces) / exact:6.1%} {t:6.2f} {h0:11.2e} {h1:11.2e} "
                  f"{m.meta['adaptive'].kept_vertices:5d}")
    print("'faces': the exact supermesh; 'adaptive': with only the feature edges inserted "
          "exactly; 's': morph time with the option (median); 'H': symmetric Hausdorff "
          "distance between the supermesh at t = 0 (t = 1) and the source (target) / its "
          "bounding-box diagonal (vertices, edge midpoints and a random point of every face of "
          "each surface, exact distances to the other surface); 'stuck': removable vertices "
          "kept because their hole could not be cut exactly")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--big", action="store_true", help="add the 12.8k / 12.5k-face terrains")
    args = ap.parse_args(argv)
    import os

    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    pn_table(args.runs)
    jack, topo = "jacksboro_fault_dem.npz", "topobathy.npz"
    cases = [("terrains 3.1k / 3.1k", terrain_disc(jack, 45), terrain_disc(topo, 44))]
    if args.big:
        cases.append(("terrains 12.8k / 12.5k", terrain_disc(jack, 91), terrain_disc(topo, 90)))
    flips_table(cases, args.runs)
    both_ways = [("jacksboro -> topobathy 3.1k", terrain_disc(jack, 45), terrain_disc(topo, 44)),
                 ("topobathy -> jacksboro 3.1k", terrain_disc(topo, 45), terrain_disc(jack, 44))]
    if args.big:
        both_ways += [
            ("jacksboro -> topobathy 12.6k", terrain_disc(jack, 91), terrain_disc(topo, 90)),
            ("topobathy -> jacksboro 12.6k", terrain_disc(topo, 91), terrain_disc(jack, 90))]
    adaptive_table(both_ways, args.runs)


if __name__ == "__main__":
    main()
