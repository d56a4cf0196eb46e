"""The linear baseline: what flubber and KUTE.js do."""

import numpy as np

from ..geometry import as_ring, subdivide_to
from ._common import best_shift, straight_morph

__all__ = ["linear"]


def linear(source, target, method: str = "linear"):
    """Straight vertex paths after matching vertex counts and the best cyclic shift.

    The ring with fewer vertices gets new ones on its longest edges (both
    outlines are kept exactly, so the end shapes are exact); then the
    target's start vertex is the cyclic shift minimising the sum of squared
    distances between corresponding vertices (all shifts at once by FFT).
    Both inputs are normalised to counter-clockwise on entry, so only that
    orientation is matched: pairing one ring backwards would turn the shape
    inside out half-way (its area passes through zero).

    Parameters
    ----------
    source, target : (N, 2) array-like or shapely.geometry.Polygon

    Returns
    -------
    PathMorph
        ``meta["shift"]`` is the chosen shift.

    Examples
    --------
    >>> m = linear([[0, 0], [1, 0], [1, 1], [0, 1]], [[2, 0], [3, 0], [3, 1], [2, 1]])
    >>> m.at(0.5).tolist()
    [[1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0]]
    """
    a = as_ring(source, "source")
    b = as_ring(target, "target")
    n = max(len(a), len(b))
    p, q = subdivide_to(a, n), subdivide_to(b, n)
    shift = best_shift(p, q)
    q = np.roll(q, -shift, axis=0)
    return straight_morph(a, b, p, q, method, {"shift": shift, "vertices": n})
