"""Speed of the exports: animated SVG and GIF.

Targets (issue: SVG in, animated SVG / GIF out): an animated SVG of 60 frames
x 500 vertices under 0.2 s; a GIF of 60 frames at 400 px under 3 s.
Prints a table of medians over several runs.

Usage: ``python benchmarks/bench_io.py [--runs N]``
"""

import argparse
import tempfile
from pathlib import Path

import numpy as np
from timing import median_ms

import growmorph
from growmorph.io.raster import write_gif
from growmorph.io.svg_out import animated_svg


def blob(n, k, amp, phase=0.0):
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 1 + amp * np.sin(k * a + phase)
    return np.column_stack([r * np.cos(a), r * np.sin(a)])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args(argv)
    m = growmorph.morph(blob(480, 5, 0.3), blob(500, 3, 0.5, 0.4))
    tmp = Path(tempfile.mkdtemp())
    print(f"morph with {m.n_vertices} vertices; {args.runs} runs each\n")
    print(f"{'output':<34} {'median s':>9} {'target s':>9} {'size KiB':>9}")
    svg = median_ms(lambda: animated_svg(m, frames=60), args.runs) / 1e3
    size = len(animated_svg(m, frames=60)) / 1024
    print(f"{'animated SVG, 60 frames':<34} {svg:>9.3f} {0.2:>9.1f} {size:>9.0f}")
    gif = median_ms(lambda: write_gif(m, tmp / "m.gif", frames=60, size=400,
                                      progress=False), args.runs) / 1e3
    size = (tmp / "m.gif").stat().st_size / 1024
    print(f"{'GIF, 60 frames, 400 px':<34} {gif:>9.3f} {3.0:>9.1f} {size:>9.0f}")


if __name__ == "__main__":
    main()
