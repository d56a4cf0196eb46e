"""The average A and its principal variations; glyphs projected on a few basis fonts (thesis 5.5.3).

The letter A of every font that ships with matplotlib is resampled in common
(400 vertices, outline and counter), then

1. PCA finds the mean shape (the "average A") and the principal morphing
   vectors; the picture shows the mean and ``mean +- 2 sigma`` along the
   first three components;
2. as in the thesis's fish example (Figure 5.6), every glyph is projected on
   the span of three basis fonts; the picture shows each glyph (black
   outline) over its projection (blue), with the projection error.

Run ``python examples/multimorph_average_letter.py [OUT_DIR] [LETTER]``; it
writes ``OUT_DIR/multimorph_average_<letter>.png`` and
``OUT_DIR/multimorph_projection_<letter>.png`` (default ``out/``) and prints
the variance the components explain and the projection errors.
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import PathPatch  # noqa: E402
from matplotlib.path import Path as MplPath  # noqa: E402

from growmorph.multimorph import ShapeSpace  # noqa: E402
from growmorph.multimorph.fonts import letter_set  # noqa: E402

BASIS_FONTS = ("DejaVuSans", "DejaVuSerif-Bold", "cmtt10")


def draw(ax, shape, rings, fill="#3a7bd5", edge="#1d3d6b"):
    verts, codes = [], []
    for lo, hi in rings:
        r = shape[lo:hi]
        verts += [*r, r[0]]
        codes += [MplPath.MOVETO] + [MplPath.LINETO] * (len(r) - 1) + [MplPath.CLOSEPOLY]
    ax.add_patch(PathPatch(MplPath(verts, codes), facecolor=fill, edgecolor=edge, lw=0.8))
    ax.set_aspect("equal")
    ax.set_xlim(-45, 45)
    ax.set_ylim(-45, 45)
    ax.axis("off")


def average(space, out, char):
    p = space.pca()
    explained = p.explained()
    print(f"{len(space)} glyphs, rank {p.rank}; the first components explain "
          + ", ".join(f"{100 * e:.0f}%" for e in explained[:5]))
    fig, axes = plt.subplots(3, 3, figsize=(7.5, 7.5))
    for row in range(3):
        sigma = np.sqrt(p.variance[row])
        for col, c in enumerate((-2.0, 0.0, 2.0)):
            ax = axes[row, col]
            draw(ax, p.shape(np.eye(3)[row] * c * sigma), space.rings,
                 fill="#3a7bd5" if c == 0 else "#9ab8e6")
            ax.set_title("average" if c == 0 else f"PC{row + 1} {c:+.0f} sigma", fontsize=9)
    fig.suptitle(f"The average {char} of {len(space)} fonts and its principal variations "
                 f"({100 * explained[2]:.0f}% of the variance in 3 components)", fontsize=10)
    path = out / f"multimorph_average_{char}.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def projections(space, names, out, char):
    basis = [names.index(n) for n in BASIS_FONTS if n in names]
    proj = space.projection(space.shapes, basis=basis)
    size = space.norm(space.shapes - space.shapes.mean(axis=1, keepdims=True)).mean()
    order = np.argsort(proj.error)
    print(f"projected on {[names[i] for i in basis]}: relative error "
          f"median {np.median(proj.error) / size:.3f}, worst {proj.error.max() / size:.3f} "
          f"({names[order[-1]]})")
    cols = 6
    rows = int(np.ceil(len(names) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(1.6 * cols, 1.8 * rows))
    for ax in axes.ravel():
        ax.axis("off")
    for ax, i in zip(axes.ravel(), order):
        draw(ax, proj.shape[i], space.rings, fill="#9ab8e6", edge="#3a7bd5")
        draw(ax, space.shapes[i], space.rings, fill="none", edge="black")
        mark = " (basis)" if i in basis else ""
        ax.set_title(f"{names[i]}{mark}\nerror {proj.error[i] / size:.3f}", fontsize=6)
    fig.suptitle(f"Each {char} (black) and its projection on {len(basis)} basis fonts (blue)",
                 fontsize=9)
    path = out / f"multimorph_projection_{char}.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(out_dir="out", char="A"):
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    names, shapes = letter_set(char)
    space = ShapeSpace(shapes, vertices=400)
    for path in (average(space, out, char), projections(space, names, out, char)):
        print(f"wrote {path}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir", nargs="?", default="out")
    ap.add_argument("letter", nargs="?", default="A")
    a = ap.parse_args()
    main(a.out_dir, a.letter)
