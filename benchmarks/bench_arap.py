"""As-rigid-as-possible morphs (issue 15 item 3): endpoints, flips, crossings, congruence, speed.

On the dev corpus (pairs superimposed at their centroids, as in
``bench_crossing_free.py``, whose loading and scoring this reuses), prints:

1. per method (``arap`` next to ``linear`` and ``sederberg``, same pairs, same
   201 frames, same crossing test): pairs with a proper crossing of the
   outline in an inner frame, pairs whose end frames are not the inputs
   (> 1e-9 of the area), errors; for ``arap`` also pairs with a triangle of
   the compatible triangulation flat or flipped in some frame, pairs whose
   flip guard stopped with a triangle below its margin (``exhausted``) and
   the largest end gap (the solve at t = 0 and 1 against the inputs,
   relative to the size; ``meta["end_gap"]``);
2. rotated copies (every source turned by 2 radians and moved): the largest
   change of any pairwise distance of the mesh at t = 1/2, relative to the size;
3. speed: setup (correspondence, compatible triangulation, factorisation and
   the flip guard) per pair, the sederberg correspondence alone (the part of
   the setup that is not arap's own), one frame after the first (median of
   repeated runs) and one frame of a batch of 201, for the dev pairs and for
   pairs of about 500 input vertices (dev rings subdivided to 250 each),
   with the input and mesh sizes and the flip guard's rounds. Times are the
   process's CPU time (all of it single-threaded), not the wall clock.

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
from growmorph.baselines._sederberg import correspondence
from growmorph.geometry import as_ring, subdivide_to
from growmorph.study.datasets import load_pairs

METHODS = ["arap", "linear", "sederberg"]
#: CPU time of this process: the code is single-threaded, and on a shared machine the
#: wall clock measures the other jobs too.
CLOCK = time.process_time


def quality(pairs):
    rows = {m: {"cross": 0, "inexact": 0, "errors": 0, "flipped": 0, "exhausted": 0,
                "end_gap": 0.0} for m in METHODS}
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
                rows[method]["exhausted"] += m.meta["guard_exhausted"]
                rows[method]["end_gap"] = max(rows[method]["end_gap"], m.meta["end_gap"])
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
        a, b = as_ring(p["source"]), as_ring(p["target"])
        t0 = CLOCK()
        m = growmorph.morph(a, b, method="arap")
        setup = CLOCK() - t0
        t0 = CLOCK()
        correspondence(a, b)  # the sederberg correspondence alone, part of the setup
        corr = CLOCK() - t0
        m.at(0.3)  # the first frame
        ts = []
        for k in range(runs):
            t1 = CLOCK()
            m.at(0.31 + 0.001 * k)
            ts.append(CLOCK() - t1)
        batch = []
        for _ in range(max(3, runs // 4)):
            t1 = CLOCK()
            m.frames(FRAMES)
            batch.append((CLOCK() - t1) / FRAMES)
        out.append((len(a) + len(b), m.n_vertices, len(m.start), len(m.faces), m.guard_rounds,
                    1e3 * setup, 1e3 * corr, 1e3 * float(np.median(ts)),
                    1e3 * float(np.median(batch))))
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
    print(f"{'method':<12} {'cross':>6} {'inexact':>8} {'errors':>7} {'flipped':>8} "
          f"{'exhausted':>9} {'end gap':>8}")
    for m in METHODS:
        r = rows[m]
        mine = ((str(r["flipped"]), str(r["exhausted"]), f"{r['end_gap']:.0e}") if m == "arap"
                else ("-", "-", "-"))
        print(f"{m:<12} {r['cross']:>6} {r['inexact']:>8} {r['errors']:>7} {mine[0]:>8} "
              f"{mine[1]:>9} {mine[2]:>8}")
    print(f"\n2. rotated copies (turned 2 rad): largest change of a mesh distance at t = 1/2, "
          f"relative to the size: {rotated(pairs):.1e}")
    print("\n3. speed (ms of CPU time): setup = morph(), of which corr = the sederberg "
          f"correspondence; frame = at(t) after the first, median of {runs}; batched = per "
          f"frame in frames({FRAMES}), median of several")
    head = (f"{'pairs':<26} {'input':>6} {'outline':>7} {'mesh':>6} {'faces':>6} {'guard':>5}"
            f" {'setup':>8} {'corr':>8} {'frame':>7} {'batched':>7}")
    print(head)

    def row(label, r):
        return (f"{label:<26} {r[0]:>6.0f} {r[1]:>7.0f} {r[2]:>6.0f} {r[3]:>6.0f} {r[4]:>5.0f}"
                f" {r[5]:>8.1f} {r[6]:>8.1f} {r[7]:>7.3f} {r[8]:>7.3f}")

    big = subdivided(pairs[: (4 if args.quick else 10)], 250)
    for label, ps in (("dev pairs (median)", pairs), ("subdivided to 250 + 250", big)):
        t = timing(ps, runs)
        print(row(label, np.median(t, axis=0)))
        if label.startswith("subdivided"):
            for r in t:
                print(row("", r))


if __name__ == "__main__":
    sys.exit(main())
