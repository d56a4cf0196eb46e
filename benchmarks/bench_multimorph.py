"""Benchmark: a space of glyph shapes (thesis chapter 5) against plain numpy.

The letter A of every font shipped with matplotlib (23 faces of DejaVu, STIX
and Computer Modern draw it with one outline and one counter), resampled in
common to ``--vertices`` vertices. matplotlib has no 26 faces with an A, so the
26-shape space adds the first three glyphs mirrored left-right (stated in the
table). Printed, median of ``--repeat`` runs on one BLAS thread:

- **combination**: ``--frames`` frames of ``S.combine(w)`` (target <= 10 ms for
  1000 frames of 1000 vertices), with and without a reused output array,
  the Bezier path's frames, and three plain numpy ways (the same matrix
  product written by hand, ``einsum``, a Python loop over the shapes);
- **projection** onto 10 basis shapes (target <= 1 ms): ``S.project`` of a
  shape of the space and of a new glyph (resampled into it first), next to
  plain numpy solving the Gram system, or ``lstsq``, from scratch each call.

Run: ``python benchmarks/bench_multimorph.py [--vertices 1000 --frames 1000 --repeat 9]``.
"""

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # one thread, before numpy loads a BLAS

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
import shapely.affinity  # noqa: E402
from timing import median_ms  # noqa: E402

from growmorph.multimorph import ShapeSpace  # noqa: E402
from growmorph.multimorph.fonts import letter_set  # noqa: E402


def table(title, rows):
    print(f"\n{title}")
    width = max(len(r[0]) for r in rows)
    print(f"  {'':<{width}}  {'median ms':>10}  {'target':>8}")
    for name, ms, target in rows:
        mark = "" if target is None else ("ok" if ms <= target else "MISSED")
        print(f"  {name:<{width}}  {ms:>10.3f}  {'' if target is None else target:>8}  {mark}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vertices", type=int, default=1000)
    ap.add_argument("--frames", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=9)
    args = ap.parse_args(argv)
    names, glyphs = letter_set("A")
    mirrored = [shapely.affinity.scale(g, -1.0, 1.0, origin=(0, 0)) for g in glyphs[:3]]
    t = time.perf_counter()
    S = ShapeSpace(glyphs + mirrored, vertices=args.vertices)
    build = time.perf_counter() - t
    k, n, d = S.shapes.shape
    print(f"{k} shapes ({len(glyphs)} fonts + 3 mirrored), {n} vertices each, "
          f"BLAS threads {os.environ['OPENBLAS_NUM_THREADS']}; built in {1e3 * build:.0f} ms")

    rng = np.random.default_rng(0)
    w = rng.dirichlet(np.ones(k), size=args.frames)
    out = np.empty((args.frames, n, d))
    bez = S.bezier_morph()
    ts = np.linspace(0, 1, args.frames)

    def loop():
        acc = np.zeros((args.frames, n, d))
        for i in range(k):
            acc += w[:, i, None, None] * S.shapes[i]
        return acc

    rep = args.repeat
    table(f"combination: {args.frames} frames of {n} vertices from {k} shapes", [
        ("S.combine(w)", median_ms(lambda: S.combine(w), rep), 10),
        ("S.combine(w, out=buffer)", median_ms(lambda: S.combine(w, out=out), rep), 10),
        ("S.bezier_morph().frames(ts)", median_ms(lambda: bez.frames(ts), rep), None),
        ("numpy w @ shapes.reshape(K, -1)", median_ms(
            lambda: (w @ S.shapes.reshape(k, -1)).reshape(-1, n, d), rep), None),
        ("numpy einsum('tk,knd->tnd')", median_ms(
            lambda: np.einsum("tk,knd->tnd", w, S.shapes), rep), None),
        ("numpy loop over shapes", median_ms(loop, rep), None),
    ])

    B = S.subspace(range(10))
    target = B.combine(rng.dirichlet(np.ones(10)))
    new_glyph = glyphs[12]  # a font of the basis's family, as its own outline
    basis = B.shapes

    def gram_from_scratch():
        g = (basis[1:] - basis[0]).reshape(9, -1)
        lam = np.linalg.solve(g @ g.T, g @ (target - basis[0]).ravel())
        return np.concatenate([[1 - lam.sum()], lam])

    def lstsq_from_scratch():
        g = (basis[1:] - basis[0]).reshape(9, -1)
        lam = np.linalg.lstsq(g.T, (target - basis[0]).ravel(), rcond=None)[0]
        return np.concatenate([[1 - lam.sum()], lam])

    B.project(target)  # the factorisation is made once per basis and kept
    err = max(abs(B.project(target) - gram_from_scratch()).max(),
              abs(B.project(target) - lstsq_from_scratch()).max())
    table(f"projection onto 10 basis shapes of {n} vertices (agree to {err:.1e})", [
        ("S.project(shape of the space)", median_ms(lambda: B.project(target), rep * 20), 1),
        ("S.projection(...) with shape and error",
         median_ms(lambda: B.projection(target), rep * 20), 1),
        ("S.project(new glyph, resampled first)", median_ms(
            lambda: B.project(new_glyph), rep * 5), None),
        ("numpy Gram system from scratch", median_ms(gram_from_scratch, rep * 20), None),
        ("numpy lstsq from scratch", median_ms(lstsq_from_scratch, rep * 5), None),
    ])


if __name__ == "__main__":
    main()
