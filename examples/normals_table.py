"""Chapter 6's comparisons of normals on real meshes: tables 6.2 and 6.4, figures 6.10-6.11.

Four linear deformations of meshes that come with the dependencies:

* terrain -> terrain: matplotlib's ``jacksboro_fault_dem.npz`` crop morphing
  into its ``topobathy.npz`` terrain, resampled onto the same grid, with a
  sideways warp;
* terrain -> turned terrain: the same crop turned by 120 degrees about the
  vertical and tilted (straight vertex paths shrink it on the way);
* sphere -> blob: ``trimesh.creation.icosphere`` pushed out radially into
  lobes;
* torus -> twisted torus: ``trimesh.creation.torus`` twisted and pinched.

Printed: table 6.2's shape (the error of Eq. 6.11, the sum over faces and 21
samples of the angle in degrees between the exact and the interpolated face
normal, for each method of 6.3), table 6.4's shape (time for 200, 500 and
1000 frames of unit vertex normals, recomputed (RA) or t-variant (TVVN), one
frame at a time) and the quaternion correction of 6.5 (AAE per frame when
the area-weighted t-variant normals mimic other weightings, and the ADH of
the worst frame).

Run: ``python examples/normals_table.py [--quick]`` (``--quick``: 20, 50 and
100 frames in table 6.4).
"""

import sys
import time

import matplotlib.cbook
import numpy as np
import scipy.ndimage
import trimesh

from mesh3d.normal_interpolation import (
    FACE_METHODS,
    aae,
    adh,
    interpolate_face_normals,
    interpolation_error,
)
from mesh3d.normals import TVariantNormals, reference_vertex_normals

LABELS = {"linear": "Linear", "quadratic": "Quadratic", "cubic": "Cubic",
          "t-variant": "t-variant cross product", "vector-slerp": "Vector SLERP",
          "de-casteljau": "Spherical de Casteljau", "quaternion-slerp": "Quaternion SLERP"}


# -- the four deformations ------------------------------------------------------------------
def _sample(name):
    with np.load(matplotlib.cbook.get_sample_data(name, asfileobj=False)) as data:
        return {k: data[k] for k in data.files}


def _grid(n, z, spacing=30.0):
    y, x = np.mgrid[0:n, 0:n].astype(np.float64) * spacing
    idx = np.arange(n * n).reshape(n, n)
    a, b = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel()
    c, d = idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    faces = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return np.column_stack([x.ravel(), y.ravel(), z.ravel()]), faces


def terrain_to_terrain(n=90):
    z0 = _sample("jacksboro_fault_dem.npz")["elevation"][100:100 + n, 150:150 + n].astype(float)
    topo = _sample("topobathy.npz")["topo"].astype(float)
    z1 = scipy.ndimage.zoom(topo, (n / topo.shape[0], n / topo.shape[1]), order=1)[:n, :n]
    z1 = z0.min() + (z1 - z1.min()) / np.ptp(z1) * np.ptp(z0)
    v0, f = _grid(n, z0)
    v1, _ = _grid(n, z1)
    span = n * 30.0
    v1[:, 0] += 0.03 * span * np.sin(2 * np.pi * v0[:, 1] / span)
    v1[:, 1] += 0.03 * span * np.cos(2 * np.pi * v0[:, 0] / span)
    return v0, v1, f


def terrain_turned(n=120):
    z0 = _sample("jacksboro_fault_dem.npz")["elevation"][:n, -n:].astype(float)
    v0, f = _grid(n, z0)
    c = v0.mean(axis=0)
    a, tilt = np.radians(120.0), np.radians(25.0)
    rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    rx = np.array([[1, 0, 0], [0, np.cos(tilt), -np.sin(tilt)], [0, np.sin(tilt), np.cos(tilt)]])
    return v0, (v0 - c) @ (rx @ rz).T + c, f


def sphere_to_blob():
    s = trimesh.creation.icosphere(subdivisions=5)
    v0 = np.asarray(s.vertices, dtype=float)
    x, y, z = v0.T
    r = 1.0 + 0.45 * np.clip(np.sin(3 * np.arctan2(y, x)) * (1 - z * z), 0, None) + 0.3 * z ** 3
    return v0, v0 * r[:, None], np.asarray(s.faces)


def torus_twisted():
    t = trimesh.creation.torus(major_radius=1.0, minor_radius=0.35, major_sections=128,
                               minor_sections=48)
    v0 = np.asarray(t.vertices, dtype=float)
    phi = np.arctan2(v0[:, 1], v0[:, 0])
    ring = np.column_stack([np.cos(phi), np.sin(phi), np.zeros_like(phi)])
    rel = v0 - ring  # from the core circle
    out = (rel * ring).sum(axis=1)  # radial and vertical parts of the tube
    up = rel[:, 2]
    twist = 2.0 * phi  # two turns of the cross-section around the ring
    pinch = 0.55 + 0.45 * np.cos(phi) ** 2
    out1 = pinch * (out * np.cos(twist) - up * np.sin(twist))
    up1 = 1.6 * (out * np.sin(twist) + up * np.cos(twist))
    v1 = ring * (1.0 + 0.2 * np.sin(3 * phi))[:, None] + out1[:, None] * ring
    v1[:, 2] += up1
    return v0, v1, np.asarray(t.faces)


DEFORMATIONS = [("terrain -> terrain", terrain_to_terrain),
                ("terrain -> turned", terrain_turned),
                ("sphere -> blob", sphere_to_blob),
                ("torus -> twisted", torus_twisted)]


# -- tables ---------------------------------------------------------------------------------------
def table_6_2(meshes, samples=21):
    ts = np.linspace(0.0, 1.0, samples)
    print(f"Table 6.2 (shape): interpolation error E = sum over faces and {samples} samples of "
          "the angle [deg]\n")
    head = "".join(f"{name:>20}" for name, _ in meshes)
    print(f"{'Normal interpolation approach':<28}{head}")
    print(f"{'':<28}" + "".join(f"{'# faces: ' + format(m.n_faces, ','):>20}" for _, m in meshes))
    exact = [interpolate_face_normals(m, ts, "t-variant") for _, m in meshes]
    for method in FACE_METHODS:
        cells = []
        for (_, m), ex in zip(meshes, exact):
            e = interpolation_error(ex, interpolate_face_normals(m, ts, method))
            cells.append(f"{e:>20.0f}" if e >= 0.5 or e == 0 else f"{e:>20.1e}")
        print(f"{LABELS[method]:<28}" + "".join(cells))
    print()


def _time(fn, frames):
    t0 = time.perf_counter()
    for t in frames:
        fn(t)
    return 1e3 * (time.perf_counter() - t0)


def table_6_4(meshes, counts=(200, 500, 1000)):
    print("Table 6.4 (shape): unit vertex normals, recomputed (RA) against t-variant (TVVN), "
          "one frame at a time, one process\n")
    print(f"{'':<14}" + "".join(f"{f'{m.n_vertices:,} v, {m.n_faces:,} f':>24}"
                                for _, m in meshes))
    print(f"{'':<14}" + "".join(f"{'RA':>12}{'TVVN':>12}" for _ in meshes))
    per_frame = []
    rows = {c: [] for c in counts}
    for _, m in meshes:
        positions = {c: m.at(np.linspace(0, 1, c)) for c in counts}
        ra, tv = [], []
        for c in counts:
            t_ra = _time(lambda v, f=m.faces: reference_vertex_normals(v, f), positions[c])
            t_tv = _time(m.vertex, np.linspace(0, 1, c))
            rows[c].append((t_ra, t_tv))
            ra.append(t_ra / c)
            tv.append(t_tv / c)
        per_frame.append((float(np.median(ra)), float(np.median(tv)), m.n_vertices))
    for c in counts:
        print(f"{f'{c} fr. [ms]':<14}" + "".join(f"{a:>12.1f}{b:>12.1f}" for a, b in rows[c]))
    print(f"{'per frame [ms]':<14}" + "".join(f"{a:>12.3f}{b:>12.3f}" for a, b, _ in per_frame))
    print(f"{'per vertex [us]':<14}" + "".join(f"{1e3 * a / n:>12.3f}{1e3 * b / n:>12.3f}"
                                              for a, b, n in per_frame))
    print(f"{'speed-up':<14}" + "".join(f"{a / b:>12.1f}{'':>12}" for a, b, _ in per_frame))
    print()


def quaternion_correction(name, m, frames=20):
    """Figures 6.10 and 6.11: AAE per frame and the ADH of the worst frame."""
    ts = np.linspace(0.0, 1.0, frames)
    print(f"Quaternion correction (6.5) on {name}: the area-weighted t-variant normals, "
          "corrected at t = 0 and 1,\nmimic another weighting; AAE [deg, sum over "
          f"{m.n_vertices:,} vertices] per frame (figure 6.10)\n")
    print(f"{'frame':<13}" + "".join(f"{k:>7d}" for k in range(frames)))
    worst = {}
    for weighting in ("angle", "equal", "inverse-area"):
        truth = np.stack([reference_vertex_normals(m.at(t), m.faces, weighting) for t in ts])
        c = m.corrected(truth[0], truth[-1])
        got = c.vertex(ts)
        e = aae(got, truth)
        plain = aae(m.vertex(ts), truth)
        print(f"{weighting:<13}" + "".join(f"{x:>7.0f}" for x in e)
              + f"   (uncorrected: {plain.mean():.0f} on average)")
        k = int(np.argmax(e))
        worst[weighting] = (k, adh(got[k], truth[k], bin_width=3.0))
    k, h = worst["angle"]
    print(f"\nADH (figure 6.11), angle weighting mimicked, worst frame {k}: fraction of "
          "vertices per 3-degree bin")
    print("  " + "  ".join(f"{lo:.0f}-{hi:.0f}: {fr:.3f}" for lo, hi, fr in
                           zip(h.edges[:6], h.edges[1:7], h.fractions[:6])) + "  ...")
    print()


def main(argv):
    quick = "--quick" in argv
    meshes = [(name, TVariantNormals(*make())) for name, make in DEFORMATIONS]
    table_6_2(meshes)
    table_6_4(meshes, (20, 50, 100) if quick else (200, 500, 1000))
    quaternion_correction(*meshes[0])


if __name__ == "__main__":
    main(sys.argv[1:])
