"""The one place for tolerances.

All tolerances are relative: they are multiplied by the size of the shapes
involved (the diagonal of their common bounding box), so a glyph in font
units and an icon in pixels behave the same.
"""

from dataclasses import dataclass

import numpy as np

__all__ = ["TINY", "Tolerance", "scale_of", "tol"]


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


tol = Tolerance()

#: The smallest positive float, a floor for sizes and squared lengths.
TINY = float(np.finfo(np.float64).tiny)


def scale_of(*rings) -> float:
    """Size of the rings: the diagonal of their common bounding box (>= tiny)."""
    pts = np.concatenate([np.asarray(r, dtype=np.float64).reshape(-1, 2) for r in rings])
    span = pts.max(axis=0) - pts.min(axis=0)
    return max(float(np.hypot(span[0], span[1])), TINY)
