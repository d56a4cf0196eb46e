"""The arrangement of two rings: the direct overlay of crossing rings against GEOS.

``growmorph.arrangement.arrange`` overlays two rings that cross in general
position by one compiled pass (``growmorph._crossing_faces``) when they have
at most ``DIRECT_PAIRS`` edge pairs (it tries every pair), else GEOS's
``node`` + ``polygonize`` (``_geos_arrangement``). This prints both, side by
side, median ms of ``--runs`` calls, for two families of ring pairs:

- two stars of n points each, turned a little: many crossings (about 2 n),
  where GEOS's noding and polygonizing grow fast;
- two offset circles of n vertices: 2 crossings, GEOS's best case, where
  the direct pass's every-pair loop grows as n^2.

The crossover of the second family sets ``DIRECT_PAIRS``.

Usage: ``python benchmarks/bench_arrangement.py [--runs 15]``
"""

import argparse

import numpy as np
from timing import median_ms

from growmorph import arrangement
from growmorph._crossing_faces import crossing_faces_compiled
from growmorph.geometry import as_ring


def star(n, r_in, r_out, x=0.0, phase=0.0):
    a = np.linspace(0, 2 * np.pi, 2 * n, endpoint=False) + phase
    r = np.where(np.arange(2 * n) % 2 == 0, r_out, r_in)
    return np.column_stack([x + r * np.cos(a), r * np.sin(a)])


def circle(n, x=0.0, y=0.0, phase=0.0):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False) + phase
    return np.column_stack([x + np.cos(t), y + np.sin(t)])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=15)
    args = ap.parse_args()
    families = {
        "stars (many crossings)": [(star(n, 0.6, 1.0), star(n - 3, 0.55, 1.05, x=0.1, phase=0.05))
                                   for n in (25, 50, 100, 200, 300)],
        "offset circles (2 crossings)": [(circle(n), circle(n, 0.7, 0.1, 0.01))
                                         for n in (50, 100, 200, 400, 800)],
    }
    print(f"arrange: direct pass against GEOS, median ms of {args.runs} calls; "
          f"DIRECT_PAIRS = {arrangement.DIRECT_PAIRS}")
    print(f"{'family':30} {'vertices':>9} {'edge pairs':>11} {'direct':>8} {'GEOS':>8} "
          f"{'GEOS / direct':>14}")
    for name, pairs in families.items():
        for a, b in pairs:
            a, b = as_ring(a), as_ring(b)
            ok = crossing_faces_compiled(a, b, 10**12)[0]
            direct = median_ms(lambda a=a, b=b: crossing_faces_compiled(a, b, 10**12), args.runs)
            geos = median_ms(lambda a=a, b=b: arrangement._geos_arrangement(a, b), args.runs)
            note = "" if ok else " (not general: GEOS)"
            print(f"{name:30} {len(a) + len(b):9d} {len(a) * len(b):11d} {direct:8.3f} "
                  f"{geos:8.3f} {geos / direct:13.1f}x{note}")


if __name__ == "__main__":
    main()
