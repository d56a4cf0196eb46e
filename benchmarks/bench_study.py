"""A full study of the dev corpus: 80 pairs x all methods x 21 frames, all metrics.

Prints the per-method summary and the study's wall time (serial, and with
2 worker processes). Target: a whole study comfortably inside a coffee
break; the exact first-crossing time of a 500-vertex morph well under 1 s.

Usage: ``python benchmarks/bench_study.py [PAIRS.json]``
"""

import argparse
import time
from pathlib import Path

import numpy as np

import growmorph
from growmorph.study.compare import compare
from growmorph.study.datasets import load_pairs
from growmorph.study.metrics import first_crossing_time

DEFAULT_PAIRS = Path(__file__).resolve().parents[2] / "shared" / "corpus" / "dev_pairs.json"
METHODS = ["perimeter", "half-line", "projection", ("projection", {"projection_steps": 2}),
           "auto", "linear", "merging", "sederberg", "edge-angle"]


def main(pairs_file=DEFAULT_PAIRS):
    pairs = load_pairs(pairs_file)
    for workers in (None, 2):
        t0 = time.perf_counter()
        table = compare(pairs, METHODS, frames=21, workers=workers, progress=False)
        dt = time.perf_counter() - t0
        print(f"{len(pairs)} pairs x {len(METHODS)} methods x 21 frames, all metrics, "
              f"workers={workers or 1}: {dt:.1f} s")
    print(table.summary().to_markdown(["method", "ok", "pairs_with_crossings",
                                       "median_first_crossing_t", "median_travel",
                                       "median_ms"]))
    a = np.linspace(0, 2 * np.pi, 480, endpoint=False)
    unit = np.column_stack([np.cos(a), np.sin(a)])
    m = growmorph.morph(unit * (1 + 0.3 * np.sin(5 * a))[:, None],
                        unit * (1 + 0.5 * np.sin(3 * a + 0.4))[:, None], method="projection")
    ts = []
    for _ in range(3):
        t0 = time.perf_counter()
        t = first_crossing_time(m)
        ts.append(time.perf_counter() - t0)
    print(f"first_crossing_time of a {m.n_vertices}-vertex morph: {np.median(ts):.3f} s "
          f"(median of 3; first crossing at t = {t})")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pairs", nargs="?", default=str(DEFAULT_PAIRS), help="a pairs JSON file")
    main(ap.parse_args().pairs)
