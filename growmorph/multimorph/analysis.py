"""Principal component analysis of a set of isomorphic shapes (thesis 5.1.2, [Ale00d]).

Each shape is one row of ``N * D`` coordinates; the principal components,
centred at the mean shape, are the principal morphing vectors. They are
orthonormal in the morph dot product, so coordinates are plain dot products.
"""

from typing import NamedTuple

import numpy as np

from ..errors import InvalidShapeError
from .inner_product import DEPENDENCE

__all__ = ["ShapePCA", "pca"]


class ShapePCA(NamedTuple):
    """Principal morphing vectors of a set of shapes.

    Attributes
    ----------
    mean : (N, D) float64
        The mean shape (the "average A").
    components : (r, N, D) float64
        Orthonormal morphing vectors (morph dot product), by decreasing variance.
    variance : (r,) float64
        The sample variance along each (divided by K - 1; the single-shape set has none).
    rank : int
        Number of components: the dimension of the affine hull of the shapes.
    scores : (K, r) float64
        Each input shape's coordinates.
    """

    mean: np.ndarray
    components: np.ndarray
    variance: np.ndarray
    rank: int
    scores: np.ndarray

    def coordinates(self, shapes) -> np.ndarray:
        """Coordinates ``(shape - mean, component_i)`` of ``(N, D)`` or ``(n, N, D)`` shapes."""
        s = np.asarray(shapes, dtype=np.float64)
        d = (s - self.mean).reshape(s.shape[:-2] + (-1,))
        return d @ self.components.reshape(self.rank, -1).T

    def shape(self, coordinates) -> np.ndarray:
        """The shape ``mean + sum_i c_i component_i`` for ``(r',)`` or ``(n, r')`` coordinates.

        Fewer coordinates than components use the first ones (a reduced model).
        """
        c = np.asarray(coordinates, dtype=np.float64)
        k = c.shape[-1]
        flat = c @ self.components[:k].reshape(k, -1)
        return self.mean + flat.reshape(c.shape[:-1] + self.mean.shape)

    def explained(self) -> np.ndarray:
        """The cumulative share of the variance the first 1, 2, ... components explain."""
        total = self.variance.sum()
        return np.cumsum(self.variance) / total if total > 0 else np.ones_like(self.variance)


def pca(shapes, tolerance: float = DEPENDENCE) -> ShapePCA:
    """Principal components of isomorphic shapes, centred at their mean.

    Parameters
    ----------
    shapes : (K, N, D) array-like or ShapeSpace
    tolerance : float
        Singular values below ``tolerance`` times the largest (or times the
        shapes' size, when all are tiny) count as zero: the rank of affine
        combinations of ``m`` independent shapes comes out as ``m - 1``.

    Returns
    -------
    ShapePCA

    Examples
    --------
    >>> import numpy as np
    >>> p = pca(np.array([[[0.0, 0.0]], [[2.0, 0.0]], [[4.0, 0.0]]]))
    >>> p.rank, p.mean.tolist(), p.variance.round(12).tolist()
    (1, [[2.0, 0.0]], [4.0])
    """
    s = getattr(shapes, "shapes", shapes)
    s = np.asarray(s, dtype=np.float64)
    if s.ndim != 3 or len(s) == 0:
        raise InvalidShapeError(
            f"shapes: expected (K, N, D) isomorphic shapes, got shape {s.shape}")
    if not np.isfinite(s).all():
        raise InvalidShapeError("shapes: expected finite coordinates")
    k = len(s)
    mean = s.mean(axis=0)
    x = (s - mean).reshape(k, -1)
    _, sv, vt = np.linalg.svd(x, full_matrices=False)
    size = float(np.abs(s).max()) * np.sqrt(x.shape[1])
    floor = tolerance * max(float(sv[0]) if len(sv) else 0.0, size * 1e-3)
    rank = int((sv > floor).sum())
    components = vt[:rank]
    # a deterministic sign: each component's largest coordinate is positive
    big = np.argmax(np.abs(components), axis=1)
    components = components * np.sign(components[np.arange(rank), big])[:, None]
    variance = sv[:rank] ** 2 / max(k - 1, 1)
    scores = x @ components.T
    return ShapePCA(mean, components.reshape((rank,) + mean.shape), variance, rank, scores)
