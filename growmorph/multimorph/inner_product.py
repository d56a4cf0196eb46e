"""The morph dot product, its norm and the Gram system (thesis 5.3.3-5.3.4).

Shapes and morphing vectors are ``(..., N, D)`` arrays of isomorphic vertex
sets. The morph dot product is the Frobenius product of two morphing vectors
(Eq. 5.5): the sum over the ``N`` vertices of the dot products of their
``D``-dimensional components.
"""

import numpy as np

from ..errors import InvalidOptionError

__all__ = ["gram_matrix", "independent_indices", "morph_distance", "morph_dot", "morph_norm"]

#: Relative size below which a direction adds nothing to a basis: a basis
#: vector whose component orthogonal to the others is shorter than this share of
#: the longest basis vector is linearly dependent on them.
DEPENDENCE = 1e-9


def morph_dot(u, v) -> np.ndarray:
    """The morph dot product ``(u, v) = sum_i sum_j u_ij v_ij`` (Eq. 5.5).

    Parameters
    ----------
    u, v : (..., N, D) array-like
        Morphing vectors (differences of shapes); leading axes broadcast.

    Returns
    -------
    float64 array of the broadcast leading shape (a 0-d array for two vectors).

    Examples
    --------
    >>> float(morph_dot([[1, 0], [0, 2]], [[3, 0], [0, 1]]))
    5.0
    """
    u = np.asarray(u, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    return np.einsum("...ij,...ij->...", u, v)


def morph_norm(v) -> np.ndarray:
    """The norm ``|v| = sqrt((v, v))`` of a morphing vector.

    The thesis writes the norm as ``(x, x)`` (Eq. 5.6); we take its square
    root, so that the norm scales with the shapes (and the distance is the
    Euclidean distance of the stacked vertex coordinates).
    """
    return np.sqrt(morph_dot(v, v))


def morph_distance(a, b) -> np.ndarray:
    """Distance ``|b - a|`` of two isomorphic shapes (zero only for identical shapes).

    Like every quantity here it sees vertex positions only: a shape and its
    scaled or rotated copy are far apart (align the shapes first if that matters).
    """
    return morph_norm(np.asarray(b, dtype=np.float64) - np.asarray(a, dtype=np.float64))


def gram_matrix(vectors) -> np.ndarray:
    """All morph dot products ``G[i, j] = (g_i, g_j)`` of ``(m, N, D)`` vectors (Eq. 5.7)."""
    g = np.asarray(vectors, dtype=np.float64)
    flat = g.reshape(len(g), int(np.prod(g.shape[1:])))
    return flat @ flat.T


def independent_indices(vectors, tolerance: float = DEPENDENCE) -> np.ndarray:
    """Indices of a linearly independent subset spanning the same space, chosen in order.

    Step 5 of the thesis's projection removes "an arbitrary shape" while the
    Gram matrix is singular. We make the choice deterministic: vectors are
    taken in the order given and a vector is dropped when it lies in the span
    of those kept before it (modified Gram-Schmidt, twice for accuracy), so the
    first shapes of a set are the ones kept.

    Parameters
    ----------
    vectors : (m, N, D) array-like
    tolerance : float
        A vector is dependent when its part orthogonal to the kept ones is
        shorter than ``tolerance`` times the longest vector.

    Returns
    -------
    (r,) int64, increasing
    """
    if not (np.isfinite(tolerance) and tolerance > 0):
        raise InvalidOptionError(f"tolerance: expected a number > 0, got {tolerance!r}")
    g = np.asarray(vectors, dtype=np.float64)
    flat = g.reshape(len(g), int(np.prod(g.shape[1:])))
    norms = np.linalg.norm(flat, axis=1)
    scale = float(norms.max()) if len(norms) else 0.0
    kept, basis = [], []
    for i, v in enumerate(flat):
        r = v.copy()
        for _ in range(2):  # re-orthogonalise: one pass loses digits on near-dependent sets
            for q in basis:
                r -= (q @ r) * q
        length = float(np.linalg.norm(r))
        if scale > 0 and length > tolerance * scale:
            kept.append(i)
            basis.append(r / length)
    return np.asarray(kept, dtype=np.int64)
