"""Benchmark: t-variant vertex normals against recomputation and libigl (thesis 6.4, table 6.4).

A 200k-face mesh made from the terrain that ships with matplotlib (a 317 x 317
crop of ``jacksboro_fault_dem.npz``, 30 m spacing) deforms into another terrain
(matplotlib's ``topobathy.npz``, resampled onto the same grid and rescaled) with
a sideways warp. Printed: exactness at 101 times, time per frame (median of
several runs, one thread) of ``TVariantNormals.vertex`` (float64 and float32)
next to ``reference_vertex_normals`` and libigl's ``per_vertex_normals`` with
area weighting, the precompute time and the coefficient memory.

libigl is only needed here. Install it outside the project, e.g.::

    pip install --target ~/.cache/growmorph-bench/libigl libigl

(or point ``GROWMORPH_BENCH_LIBIGL`` at such a folder); without it the libigl
column is skipped with a note. Run: ``python benchmarks/bench_normals.py``.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
             "NUMEXPR_NUM_THREADS", "IGL_NUM_THREADS"):
    os.environ[_var] = "1"  # one thread, before numpy loads a BLAS

import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import matplotlib.cbook  # noqa: E402
import numpy as np  # noqa: E402
import scipy.ndimage  # noqa: E402

from mesh3d import normals as nm  # noqa: E402
from mesh3d.normal_interpolation import angles  # noqa: E402
from mesh3d.normals import TVariantNormals, reference_vertex_normals  # noqa: E402

SIDE = 317  # 316 * 316 * 2 = 199,712 faces
SPACING = 30.0  # metres between grid points
REPEAT = 7  # runs per timing; the median is printed
TIMES = 101


def load_igl():
    """libigl from the benchmark's own folder (appended, so it cannot shadow numpy)."""
    folder = Path(os.environ.get("GROWMORPH_BENCH_LIBIGL",
                                 Path.home() / ".cache" / "growmorph-bench" / "libigl"))
    if folder.is_dir() and str(folder) not in sys.path:
        sys.path.append(str(folder))
    try:
        import igl
    except ImportError:
        return None
    return igl


def sample(name):
    with np.load(matplotlib.cbook.get_sample_data(name, asfileobj=False)) as data:
        return {k: data[k] for k in data.files}


def grid_faces(n):
    idx = np.arange(n * n).reshape(n, n)
    a, b = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel()
    c, d = idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    return np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])


def terrain_morph(n=SIDE):
    """(v0, v1, faces): jacksboro terrain -> rescaled topobathy terrain, warped sideways."""
    z0 = sample("jacksboro_fault_dem.npz")["elevation"][:n, :n].astype(np.float64)
    topo = sample("topobathy.npz")["topo"].astype(np.float64)
    z1 = scipy.ndimage.zoom(topo, (n / topo.shape[0], n / topo.shape[1]), order=1)[:n, :n]
    z1 = z0.min() + (z1 - z1.min()) / np.ptp(z1) * np.ptp(z0)
    y, x = np.mgrid[0:n, 0:n].astype(np.float64) * SPACING
    v0 = np.column_stack([x.ravel(), y.ravel(), z0.ravel()])
    span = n * SPACING
    x1 = x + 0.02 * span * np.sin(2 * np.pi * y / span)
    y1 = y + 0.02 * span * np.cos(2 * np.pi * x / span)
    v1 = np.column_stack([x1.ravel(), y1.ravel(), z1.ravel()])
    return v0, v1, grid_faces(n)


def median_ms(fn, args_list):
    """Median wall time of fn(*args) over args_list (one call per entry), in ms."""
    return side_by_side({"one": (fn, args_list)})["one"]


def side_by_side(contenders):
    """Median wall times in ms of several ``name: (fn, args_list)``, run in turns.

    Each round calls every contender once, so a busy machine slows all of them
    alike and the ratios stay fair.
    """
    times = {name: [] for name in contenders}
    for fn, args_list in contenders.values():
        fn(*args_list[0])  # warm up
    rounds = len(next(iter(contenders.values()))[1])
    for r in range(rounds):
        for name, (fn, args_list) in contenders.items():
            t0 = time.perf_counter()
            fn(*args_list[r])
            times[name].append(time.perf_counter() - t0)
    return {name: 1e3 * float(np.median(t)) for name, t in times.items()}


def main():
    igl = load_igl()
    v0, v1, f = terrain_morph()
    n_v, n_f = len(v0), len(f)
    print(f"mesh: {n_v:,} vertices, {n_f:,} faces (matplotlib terrain {SIDE} x {SIDE} -> "
          f"another terrain); one thread; median of {REPEAT} runs\n")

    tv = TVariantNormals(v0, v1, f)
    tv32 = TVariantNormals(v0, v1, f, dtype="float32")

    # -- exactness at 101 times ------------------------------------------------------
    ts = np.linspace(0.0, 1.0, TIMES)
    worst64 = worst32 = worst_igl = 0.0
    n_bad = 0
    for t in ts:
        vt = tv.at(t)
        ref, bad = reference_vertex_normals(vt, f, return_mask=True)
        n_bad += int(bad.sum())
        worst64 = max(worst64, float(np.nanmax(angles(tv.vertex(t), ref))))
        worst32 = max(worst32, float(np.nanmax(angles(tv32.vertex(t).astype(float), ref))))
        if igl is not None:
            g = igl.per_vertex_normals(vt, f, igl.PER_VERTEX_NORMALS_WEIGHTING_TYPE_AREA)
            worst_igl = max(worst_igl, float(np.nanmax(angles(g, ref))))

    # -- time per frame and precompute, side by side ------------------------------------
    tq = np.random.default_rng(0).uniform(0, 1, REPEAT)
    positions = [(tv.at(t),) for t in tq]
    contenders = {
        "tv": (tv.vertex, [(t,) for t in tq]),
        "tv32": (tv32.vertex, [(t,) for t in tq]),
        "ref": (lambda v: reference_vertex_normals(v, f), positions),
        "pre": (lambda: TVariantNormals(v0, v1, f), [()] * REPEAT),
        "pre32": (lambda: TVariantNormals(v0, v1, f, dtype="float32"), [()] * REPEAT),
    }
    if igl is not None:
        area = igl.PER_VERTEX_NORMALS_WEIGHTING_TYPE_AREA
        contenders["igl"] = (lambda v: igl.per_vertex_normals(v, f, area), positions)
    ms = side_by_side(contenders)
    t_tv, t_tv32, t_ref, t_pre, t_pre32 = (ms[k] for k in ("tv", "tv32", "ref", "pre", "pre32"))
    t_igl = ms.get("igl")
    t_many = median_ms(tv.vertex, [(ts,)] * 3) / TIMES

    # -- how the face polynomials are summed per vertex (precompute) -------------------
    fc = nm._face_coefficients(v0, v1, f).reshape(9, -1)
    t_sparse = median_ms(lambda: nm._to_vertices(fc, f, n_v), [()] * REPEAT)
    rows = np.ascontiguousarray(fc.T)

    def reduceat():
        corner_vertex = f.ravel()
        order = np.argsort(corner_vertex, kind="stable")
        starts = np.flatnonzero(np.r_[True, np.diff(corner_vertex[order]) != 0])
        return np.add.reduceat(rows[order // 3], starts, axis=0)

    t_reduce = median_ms(reduceat, [()] * REPEAT)

    # -- the table ---------------------------------------------------------------------
    def row(name, ms, note=""):
        speed = f"{t_ref / ms:7.1f}x" if ms else ""
        igl_x = f"{t_igl / ms:7.1f}x" if (ms and t_igl) else ""
        print(f"  {name:<42}{ms:9.2f} ms  {speed:>9}  {igl_x:>9}  {note}")

    print(f"  {'unit vertex normals, one frame':<42}{'time':>12}  {'vs ref':>9}  {'vs libigl':>9}")
    row("t-variant vertex(t), float64", t_tv)
    row("t-variant vertex(t), float32", t_tv32)
    row(f"t-variant vertex(ts), {TIMES} times at once", t_many, "(per frame, float64)")
    row("reference_vertex_normals (recompute)", t_ref)
    if t_igl is None:
        print("  libigl per_vertex_normals (area)          -- not installed: "
              "pip install --target ~/.cache/growmorph-bench/libigl libigl")
    else:
        row("libigl per_vertex_normals (area)", t_igl)

    print(f"\n  exactness at {TIMES} times in [0, 1], max angle to reference_vertex_normals:")
    print(f"    t-variant float64 {worst64:.2e} deg   float32 {worst32:.2e} deg"
          + ("" if igl is None else f"   libigl {worst_igl:.2e} deg")
          + f"   (degenerate vertices: {n_bad})")
    print(f"\n  precompute: float64 {t_pre:.1f} ms = {t_pre / t_ref:.1f} recomputed frames; "
          f"float32 {t_pre32:.1f} ms")
    print(f"    summing face polynomials per vertex: sparse incidence {t_sparse:.1f} ms, "
          f"np.add.reduceat on sorted corners {t_reduce:.1f} ms")
    print(f"  coefficient memory: float64 {tv.nbytes / 1e6:.1f} MB "
          f"({tv.nbytes / n_v:.0f} B/vertex: 9 coefficients + 1 threshold), "
          f"float32 {tv32.nbytes / 1e6:.1f} MB")

    print("\n  targets:")
    checks = [("exactness <= 1e-9 deg (float64)", worst64 <= 1e-9),
              (f">= 8x faster than recomputation ({t_ref / t_tv:.1f}x)", t_ref / t_tv >= 8),
              (f"precompute <= 10 recomputed frames ({t_pre / t_ref:.1f})", t_pre <= 10 * t_ref)]
    if t_igl is not None:
        checks.insert(1, (f">= 5x faster than libigl ({t_igl / t_tv:.1f}x)", t_igl / t_tv >= 5))
    for name, ok in checks:
        print(f"    [{'ok' if ok else 'MISSED'}] {name}")


if __name__ == "__main__":
    main()
