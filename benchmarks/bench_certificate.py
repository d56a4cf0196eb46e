"""Speed of the certificate (issue 9): ``growmorph.validity(m)`` per morph, by size.

The 80 dev pairs are centred (each shape's centroid at the origin, as in
``bench_crossing_free.py``) and morphed with ``method="geodesic"`` and
``"auto"``. For every morph, side by side in the same round:

- ``validity``: ``growmorph.validity(m)``, the certificate (exact crossings
  at every t, GEOS validity of 199 sampled inner frames, the endpoints);
- ``sampled``: the plain test it replaces for the frames, shapely's
  vectorised ``is_valid`` of the 201 frames (repeated consecutive vertices
  dropped), frames evaluated included. It sees no crossing between frames.

A second table compares the certificate's test of the 199 sampled inner
frames on its own: the compiled one (:func:`growmorph.invalid_frames`,
GEOS's simplicity test with its arithmetic) against GEOS itself
(``shapely.is_simple`` of the same rings, geometries built from ragged
arrays included), on the same evaluated frames, and whether every verdict
agrees.

Times are medians of ``--runs`` calls per morph, then medians over the
morphs of each size band (vertices M of the morph). The load average is
printed: on a shared machine compare the columns of one run, not runs.

Usage: ``python benchmarks/bench_certificate.py [PAIRS.json] [--runs 5]``
"""

import argparse
import os
import time
from pathlib import Path

import numba
import numpy as np
import shapely
from shapely.geometry import Polygon

import growmorph
from growmorph.study.datasets import load_pairs

HERE = Path(__file__).resolve().parent
DEFAULT_PAIRS = HERE.parent.parent / "shared" / "corpus" / "dev_pairs.json"
BANDS = [(0, 200), (200, 400), (400, 600), (600, 10**9)]


def centred(ring):
    ring = np.asarray(ring, dtype=np.float64)
    return ring - np.asarray(Polygon(ring).centroid.coords[0])


def sampled_is_valid(m, frames=201) -> bool:
    """All ``frames`` frames valid for GEOS (repeats dropped), shapely only."""
    f = m.frames(frames)
    keep = np.any(f != np.roll(f, 1, axis=1), axis=2)
    counts = keep.sum(axis=1)
    if (counts < 3).any():
        return False
    rings = shapely.linearrings(f[keep], indices=np.repeat(np.arange(len(f)), counts))
    return bool(shapely.is_valid(shapely.polygons(rings)).all())


@numba.njit(cache=True)
def closed_distinct(frames):
    """The frames' rings without repeated consecutive vertices (cyclically), closed, end
    to end: ``(coords, offsets)`` as ``shapely.from_ragged_array`` takes them (the
    certificate's way to GEOS before its test was compiled)."""
    nt, m = frames.shape[0], frames.shape[1]
    coords = np.empty((nt * (m + 1), 2))
    offsets = np.zeros(nt + 1, np.int64)
    c = 0
    for i in range(nt):
        start = c
        for j in range(m):
            if frames[i, j, 0] != frames[i, j - 1, 0] or frames[i, j, 1] != frames[i, j - 1, 1]:
                coords[c] = frames[i, j]
                c += 1
        if c == start:
            coords[c] = frames[i, 0]
            c += 1
        coords[c] = coords[start]
        c += 1
        offsets[i + 1] = c
    return coords[:c], offsets


def geos_invalid_frames(frames):
    """What ``invalid_frames`` says, by GEOS: ``is_simple`` of every frame's ring
    (repeats dropped; fewer than three distinct vertices: invalid)."""
    coords, offsets = closed_distinct(frames)
    sizes = np.diff(offsets) - 1
    out = sizes < 3
    if out.any():
        keep = np.repeat(~out, sizes + 1)
        coords = coords[keep]
        offsets = np.concatenate([[0], np.cumsum((sizes + 1)[~out])])
    if len(offsets) > 1:
        polys = shapely.from_ragged_array(shapely.GeometryType.POLYGON, coords,
                                          (offsets, np.arange(len(offsets))))
        out[~out] = ~shapely.is_simple(polys)
    return out


def median_ms_each(fns, runs):
    """Median ms of each function, called in alternating rounds (the same machine state)."""
    ts = [[] for _ in fns]
    for _ in range(runs):
        for fn, out in zip(fns, ts):
            t0 = time.perf_counter()
            fn()
            out.append(time.perf_counter() - t0)
    return [1e3 * float(np.median(t)) for t in ts]


def banded(rows, methods):
    """``(method, band label, rows)`` of every method and size band that has morphs."""
    for method in methods:
        for lo, hi in BANDS:
            sel = [r for r in rows if r[0] == method and lo <= r[1] < hi]
            if sel:
                yield method, (f"{lo}-{hi - 1}" if hi < 10**9 else f">= {lo}"), sel


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pairs", nargs="?", default=str(DEFAULT_PAIRS))
    ap.add_argument("--runs", type=int, default=5, help="calls per morph (median)")
    ap.add_argument("--methods", default="geodesic,auto")
    args = ap.parse_args(argv)
    print("load average at start: " + " ".join(f"{x:.2f}" for x in os.getloadavg()))
    pairs = load_pairs(args.pairs)
    rows = []
    for method in args.methods.split(","):
        for p in pairs:
            try:
                m = growmorph.morph(centred(p["source"]), centred(p["target"]), method=method)
            except growmorph.GrowmorphError:
                continue
            v = growmorph.validity(m)  # warm caches of the paths
            sampled_is_valid(m)
            inner = np.ascontiguousarray(m.frames(np.linspace(0.0, 1.0, 201)[1:-1]))
            same = bool(np.array_equal(growmorph.invalid_frames(inner),
                                       geos_invalid_frames(inner)))
            rows.append((method, m.n_vertices, v.certified,
                         *median_ms_each([lambda m=m: growmorph.validity(m),
                                          lambda m=m: growmorph.validity(m, threads=1),
                                          lambda m=m: sampled_is_valid(m),
                                          lambda f=inner: growmorph.invalid_frames(f),
                                          lambda f=inner: geos_invalid_frames(f)], args.runs),
                         same))
    print(f"{len(pairs)} dev pairs, {len(rows)} morphs, median of {args.runs} calls per morph")
    print("\n| method | vertices M | morphs | certified | validity ms | validity, 1 thread ms "
          "| sampled is_valid ms | ratio |\n|---|---|---|---|---|---|---|---|")
    for method, band, sel in banded(rows, args.methods.split(",")):
        va = np.median([r[3] for r in sel])
        v1 = np.median([r[4] for r in sel])
        sa = np.median([r[5] for r in sel])
        print(f"| {method} | {band} | {len(sel)} | {sum(r[2] for r in sel)} | {va:.1f} "
              f"| {v1:.1f} | {sa:.1f} | {va / sa:.2f} |")
    print("\nthe 199 sampled inner frames' test alone, on the same frames\n\n"
          "| method | vertices M | morphs | compiled ms | GEOS is_simple ms | ratio "
          "| morphs with every verdict the same |\n|---|---|---|---|---|---|---|")
    for method, band, sel in banded(rows, args.methods.split(",")):
        ours, geos = np.median([r[6] for r in sel]), np.median([r[7] for r in sel])
        print(f"| {method} | {band} | {len(sel)} | {ours:.2f} | {geos:.2f} | {ours / geos:.2f} "
              f"| {sum(r[8] for r in sel)} |")
    print("\nload average at end: " + " ".join(f"{x:.2f}" for x in os.getloadavg()))


if __name__ == "__main__":
    main()
