"""A seed grows tentacles: the built-in example, written as a PNG filmstrip.

Run ``python examples/filmstrip.py [OUT_DIR]``; it writes
``OUT_DIR/filmstrip-<method>.png`` (default ``out/``) for each growing method
and prints what the decomposition found.
"""

import sys
from pathlib import Path

import numpy as np

import growmorph
from growmorph.io.raster import filmstrip_png


def seed(n: int = 64) -> np.ndarray:
    """A round seed, slightly flattened."""
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([1.1 * np.cos(a), 0.9 * np.sin(a)])


def tentacles(n: int = 400, arms: int = 5) -> np.ndarray:
    """A body with curling tentacles: the arms bend more the further out they reach."""
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    reach = np.maximum(0.0, np.cos(arms * a)) ** 8
    r = 0.8 + 1.6 * reach
    bend = a + 0.5 * (r - 0.8) ** 1.5
    return np.column_stack([r * np.cos(bend), r * np.sin(bend)])


def main(out_dir="out"):
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    source, target = seed(), tentacles()
    for method in ("perimeter", "half-line", "projection"):
        m = growmorph.morph(source, target, method=method, schedule="sequential")
        path = out / f"filmstrip-{method}.png"
        filmstrip_png(m, path, n=7, title=f"seed -> tentacles, {method} growing")
        crossings = int((growmorph.crossing_frames(m.frames(21)) > 0).sum())
        dec = m.meta["decomposition"]
        print(f"{path}: {m.n_vertices} vertices, {len(dec.growing)} growing and "
              f"{len(dec.vanishing)} vanishing parts, "
              f"{crossings} of 19 inner frames with crossings")


if __name__ == "__main__":
    main(*sys.argv[1:])
