"""A Bezier path through several shapes, exported as animated SVG and GIF (thesis 5.4.2).

1. **Bernstein form**: the letter A in four fonts (DejaVu Sans, DejaVu Serif
   Bold, Computer Modern typewriter, STIX italic), resampled in common; the
   curve starts at the first, ends at the last and is pulled towards the two
   between. ``S.bezier_morph()`` is a ``growmorph.Morph``, so growmorph.io
   writes it like any morph.
2. **de Casteljau over growth morphs**: three different letters (vertex
   counts differ, and so does every pair's morph); each level of de
   Casteljau's algorithm is a geodesic core-increment morph, and the frames
   are resampled to one vertex count (each starting where the previous one
   did) so that they make one animation.

Run ``python examples/multimorph_bezier_path.py [OUT_DIR] [--frames N]``; it
writes ``OUT_DIR/multimorph_bezier_A.svg``/``.gif`` and
``OUT_DIR/multimorph_casteljau.svg``/``.gif`` (default ``out/``).
"""

import argparse
import time
from pathlib import Path

import numpy as np
from shapely.geometry import Polygon

from growmorph.io.atomic import write_text
from growmorph.io.raster import write_gif
from growmorph.io.svg_out import animated_svg
from growmorph.multimorph import ShapeSpace, de_casteljau, morph_function, sampled_morph
from growmorph.multimorph.fonts import letter_set
from growmorph.study.datasets import glyph

FONTS = ("DejaVuSans", "DejaVuSerif-Bold", "cmtt10", "STIXGeneralItalic")
LETTERS = "CGS"


def bernstein_path(out, frames):
    names, shapes = letter_set("A")
    S = ShapeSpace([shapes[names.index(f)] for f in FONTS], vertices=400)
    m = S.bezier_morph()
    svg = write_text(animated_svg(m, frames=frames, duration=3.0, pingpong=True),
                     out / "multimorph_bezier_A.svg")
    gif = write_gif(m, out / "multimorph_bezier_A.gif", frames=frames, duration=3.0,
                    pingpong=True, size=240, progress=False)
    return svg, gif


def casteljau_path(out, frames):
    def centred(ring):
        return ring - np.asarray(Polygon(ring).centroid.coords[0])

    controls = [centred(glyph(c, "DejaVu Sans")) for c in LETTERS]
    ts = np.linspace(0.0, 1.0, frames)
    t0 = time.perf_counter()
    f = de_casteljau(morph_function("geodesic"), controls, ts, vertices=300)
    took = time.perf_counter() - t0
    print(f"de Casteljau through {' -> '.join(LETTERS)}: {frames} frames, "
          f"{frames * 3} geodesic morphs in {took:.1f} s")
    m = sampled_morph(f, ts, method="de-casteljau")
    svg = write_text(animated_svg(m, frames=frames, duration=3.0, pingpong=True),
                     out / "multimorph_casteljau.svg")
    gif = write_gif(m, out / "multimorph_casteljau.gif", frames=frames, duration=3.0,
                    pingpong=True, size=240, progress=False)
    return svg, gif


def main(out_dir="out", frames=24):
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for path in (*bernstein_path(out, frames), *casteljau_path(out, frames)):
        print(f"wrote {path} ({Path(path).stat().st_size // 1024} KiB)")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir", nargs="?", default="out")
    ap.add_argument("--frames", type=int, default=24)
    a = ap.parse_args()
    main(a.out_dir, a.frames)
