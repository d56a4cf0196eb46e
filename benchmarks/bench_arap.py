"""As-rigid-as-possible morphs (issue 15 item 3): endpoints, flips, crossings, congruence, speed.

On the dev corpus (pairs superimposed at their centroids, as in
``bench_crossing_free.py``, whose loading and scoring this reuses), prints:

1. per method (``arap`` next to ``linear`` and ``sederberg``, same pairs, same
   201 frames, same crossing test): pairs with a proper crossing of the
   outline in an inner frame, pairs whose end frames are not the inputs
   (> 1e-9 of the area), errors; for ``arap`` also pairs with a triangle of
   the compatible triangulation flat or flipped in some frame;
2. rotated copies (every source turned by 2 radians and moved): the largest
   change of any pairwise distance of the mesh at t = 1/2, relative to the size;
3. speed: setup (compatible triangulation and factorisation) per pair, and
   one frame after the first, median of repeated runs, for the pairs whose
   outlines are nearest 500 vertices (the dev corpus's rings subdivided to
   about 250 vertices each) and for the dev pairs themselves.

Usage: ``python benchmarks/bench_arap.py [PAIRS.json] [--quick]``
"""

import argparse
import sys
import time
import warnings

import numpy as np
from bench_crossing_free import DEFAULT_PAIRS, FRAMES, centre_pairs, score

import growmorph
from growmorph.baselines._compatible import triangle_areas
from growmorph.geometry import as_ring, subdivide_to
from growmorph.study.datasets import load_pairs

METHODS = ["arap", "linear", "sederberg"]


def quality(pairs):
    rows = {m: {"cross": 0, "inexact": 0, "errors": 0, "flipped": 0} for m in METHODS}
    ts = np.linspace(0, 1, FRAMES)
    for p in pairs:
        for method in METHODS:
            try:
                m = growmorph.morph(p["source"], p["target"], method=method)
                f = m.frames(ts)
            except growmorph.GrowmorphError:
                rows[method]["errors"] += 1
                continue
            r = score(f, p["source"], p["target"])
            rows[method]["cross"] += r["crossing"]
            rows[method]["inexact"] += not r["exact"]
            if method == "arap":
                areas = np.array([triangle_areas(x, m.faces) for x in m.mesh_frames(ts)])
                rows[method]["flipped"] += bool((areas <= 0).any())
    return rows


def rotated(pairs, theta=2.0):
    c, s = np.cos(theta), np.sin(theta)
    worst = 0.0
    for p in pairs:
        a = as_ring(p["source"])
        m = growmorph.morph(a, a @ np.array([[c, s], [-s, c]]) + [3.0, -1.0], method="arap")
        half = m.mesh_frames([0.5])[0]
        d0 = np.linalg.norm(m.start[:, None] - m.start[None], axis=2)
        d = np.linalg.norm(half[:, None] - half[None], axis=2)
        worst = max(worst, float(np.abs(d - d0).max() / d0.max()))
    return worst


def timing(pairs, runs):
    out = []
    for p in pairs:
        t0 = time.perf_counter()
        m = growmorph.morph(p["source"], p["target"], method="arap")
        setup = time.perf_counter() - t0
        m.at(0.3)  # the first frame
        ts = []
        for k in range(runs):
            t1 = time.perf_counter()
            m.at(0.31 + 0.001 * k)
            ts.append(time.perf_counter() - t1)
        batch = time.perf_counter()
        m.frames(FRAMES)
        batch = (time.perf_counter() - batch) / FRAMES
        out.append((m.n_vertices, len(m.start), len(m.faces), 1e3 * setup,
                    1e3 * float(np.median(ts)), 1e3 * batch))
    return np.array(out)


def subdivided(pairs, n):
    return [{"name": p["name"], "source": subdivide_to(as_ring(p["source"]), n),
             "target": subdivide_to(as_ring(p["target"]), n)} for p in pairs]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pairs", nargs="?", default=str(DEFAULT_PAIRS))
    ap.add_argument("--quick", action="store_true", help="20 pairs, fewer timing runs")
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore", RuntimeWarning)
    pairs = centre_pairs(load_pairs(args.pairs))
    if args.quick:
        pairs = pairs[:20]
    runs = 5 if args.quick else 21
    print(f"{len(pairs)} pairs, centred; {FRAMES} frames per morph\n")
    rows = quality(pairs)
    print("1. quality (pairs)")
    print(f"{'method':<12} {'cross':>6} {'inexact':>8} {'errors':>7} {'flipped':>8}")
    for m in METHODS:
        r = rows[m]
        flipped = str(r["flipped"]) if m == "arap" else "-"
        print(f"{m:<12} {r['cross']:>6} {r['inexact']:>8} {r['errors']:>7} {flipped:>8}")
    print(f"\n2. rotated copies (turned 2 rad): largest change of a mesh distance at t = 1/2, "
          f"relative to the size: {rotated(pairs):.1e}")
    print("\n3. speed (ms): setup = morph(); frame = at(t) after the first, median of "
          f"{runs}; per frame in frames({FRAMES})")
    print(f"{'pairs':<28} {'outline':>8} {'mesh':>6} {'faces':>6} {'setup':>9} {'frame':>8}"
          f" {'batched':>8}")
    big = subdivided(pairs[: (4 if args.quick else 10)], 250)
    for label, ps in (("dev pairs (median)", pairs), ("subdivided to 250 + 250", big)):
        t = timing(ps, runs)
        med = np.median(t, axis=0)
        print(f"{label:<28} {med[0]:>8.0f} {med[1]:>6.0f} {med[2]:>6.0f} {med[3]:>9.1f}"
              f" {med[4]:>8.3f} {med[5]:>8.3f}")
        if label.startswith("subdivided"):
            for row in t:
                print(f"{'':<28} {row[0]:>8.0f} {row[1]:>6.0f} {row[2]:>6.0f} {row[3]:>9.1f}"
                      f" {row[4]:>8.3f} {row[5]:>8.3f}")


if __name__ == "__main__":
    sys.exit(main())
