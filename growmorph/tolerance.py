"""The one place for tolerances.

All tolerances are relative: they are multiplied by the size of the shapes
involved (the diagonal of their common bounding box), so a glyph in font
units and an icon in pixels behave the same.
"""

from dataclasses import dataclass

import numpy as np

__all__ = ["MAX_CHORD", "TINY", "Tolerance", "bounding_box", "scale_of", "tol"]


@dataclass(frozen=True)
class Tolerance:
    #: Areas below ``area * size**2`` count as zero (zero-area shapes,
    #: sliver faces of the arrangement, an empty core).
    area: float = 1e-12
    #: Lengths below ``length * size`` count as zero (coincident points).
    length: float = 1e-12
    #: Orientation determinants below ``collinear * size**2`` count as zero
    #: when crossings are counted: vertices sliding along an edge are
    #: collinear with it up to rounding, and must not count as crossing it.
    collinear: float = 1e-9
    #: Relative slack of comparisons between lengths or areas of one shape
    #: (snapping to a value, "no larger than", monotonicity of an area curve).
    relative: float = 1e-9
    #: Default largest distance between a curve and its chords when curves and
    #: arcs are flattened (SVG input), relative to the shape's size.
    chord: float = 1e-3
    #: A subpath is closed when its end lies within ``closing * max(1, |start|)``
    #: of its start: rounding of the path data's numbers, which are absolute
    #: coordinates, not sizes.
    closing: float = 1e-9
    #: Curves are not split into pieces shorter than this share of their
    #: parameter range when flattened (a bound on the work, 16 halvings).
    curve_piece: float = 2.0 ** -16


tol = Tolerance()

#: The smallest positive float, a floor for sizes and squared lengths.
TINY = float(np.finfo(np.float64).tiny)

#: The coarsest curve-flattening tolerance (``tol.chord``) the command line
#: takes, relative to the shape's size: chords half the shape's size away
#: from its curves no longer draw the shape.
MAX_CHORD = 0.5


def bounding_box(points):
    """Lower and upper corners, ``(2,)`` each, of points given as ``(..., 2)``.

    The reductions run over a transposed copy: numpy reduces an ``(N, 2)``
    array along its first axis element by element, ten times slower for the
    frames of a morph than two contiguous rows.
    """
    xy = np.asarray(points, dtype=np.float64).reshape(-1, 2).T.copy()
    return xy.min(axis=1), xy.max(axis=1)


def scale_of(*rings) -> float:
    """Size of the rings: the diagonal of their common bounding box (>= tiny)."""
    pts = rings[0] if len(rings) == 1 else np.concatenate(
        [np.asarray(r, dtype=np.float64).reshape(-1, 2) for r in rings])
    lo, hi = bounding_box(pts)
    return max(float(np.hypot(*(hi - lo))), TINY)
