"""The built-in examples as PNG filmstrips, one per growing method.

Run ``python examples/filmstrip.py [OUT_DIR]``; it writes
``OUT_DIR/<example>-<method>.png`` (default ``out/``) and prints, per
filmstrip, the parts found and the frames with crossings.
"""

import sys
from pathlib import Path

import growmorph
from growmorph.examples import EXAMPLES, example_pair
from growmorph.io.raster import filmstrip_png


def main(out_dir="out"):
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for name, (_, options, about) in EXAMPLES.items():
        source, target = example_pair(name)
        for method in ("perimeter", "half-line", "projection"):
            opts = {**options, "method": method}
            m = growmorph.morph(source, target, **opts)
            path = out / f"{name}-{method}.png"
            filmstrip_png(m, path, n=7, title=f"{about}: {method} growing")
            crossings = int((growmorph.crossing_frames(m.frames(21)) > 0).sum())
            dec = m.meta["decomposition"]
            print(f"{path}: {m.n_vertices} vertices, {len(dec.growing)} growing and "
                  f"{len(dec.vanishing)} vanishing parts, "
                  f"{crossings} of 19 inner frames with crossings")


if __name__ == "__main__":
    main(*sys.argv[1:])
