"""The thesis's three situations (8.3) with every method, and the study on the dev corpus.

Writes to ``OUT_DIR`` (default ``out/thesis``): ``spiral.png``, ``convex.png``,
``fingers.png`` (methods x moments, crossing edges in red), and, when the
dev corpus is found, ``results.csv`` and ``summary.md`` for all methods.

Run: ``python examples/thesis_comparison.py [OUT_DIR] [PAIRS.json]``
"""

import sys
from pathlib import Path

import numpy as np
from shapely.geometry import Polygon, box

from growmorph.examples import spiral_arm
from growmorph.study.compare import compare
from growmorph.study.datasets import load_pairs
from growmorph.study.plots import filmstrip_grid

METHODS = ["perimeter", "half-line", "projection", ("projection", {"projection_steps": 2}),
           "auto", "linear", "merging", "sederberg", "edge-angle"]


def convex_parts():
    """8.3.2: a body whose convex lobes grow out (a blob to a rounded cross)."""
    a = np.linspace(0, 2 * np.pi, 80, endpoint=False)
    body = np.column_stack([np.cos(a), 0.8 * np.sin(a)])
    lobes = Polygon(body).buffer(0)
    for ang in (0, np.pi / 2, np.pi, 3 * np.pi / 2):
        lobes = lobes.union(Polygon(body * 0.55 + 1.1 * np.array([np.cos(ang), np.sin(ang)])))
    return body, np.asarray(lobes.exterior.coords)[:-1]


def long_fingers():
    """8.3.3: a fish-like body, and a body with long straight fingers (the octopus)."""
    a = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    fish = np.column_stack([1.6 * np.cos(a), 0.6 * np.sin(a)])
    body = Polygon(np.column_stack([0.9 * np.cos(a), 0.7 * np.sin(a) + 0.2]))
    for x in np.linspace(-0.75, 0.75, 6):
        body = body.union(box(x - 0.07, -2.0, x + 0.07, 0.0))
    return fish, np.asarray(body.simplify(1e-9).exterior.coords)[:-1]


def main(out_dir="out/thesis", pairs_file=None):
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for name, (a, b) in {"spiral": spiral_arm(), "convex": convex_parts(),
                         "fingers": long_fingers()}.items():
        print(filmstrip_grid(a, b, METHODS, out / f"{name}.png", title=name))
    pairs_file = pairs_file or Path(__file__).resolve().parents[2] / "shared/corpus/dev_pairs.json"
    if Path(pairs_file).exists():
        table = compare(load_pairs(pairs_file), METHODS)
        table.to_csv(out / "results.csv")
        (out / "summary.md").write_text(table.summary().to_markdown(), encoding="utf-8")
        print(out / "summary.md")
        print(table.summary().to_markdown(
            ["method", "ok", "pairs_with_crossings", "median_travel", "median_ms"]))


if __name__ == "__main__":
    main(*sys.argv[1:])
