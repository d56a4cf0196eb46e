"""Geometric controls of a space of shapes (thesis 5.4.1): pick a point, get weights.

Basis shapes sit at the corners of a triangle (or of a convex polygon); the
coordinates of a picked point with respect to the corners are the weights of
an affine combination of the shapes. They sum to one, so the result is an
affine combination whatever the point.
"""

import numpy as np

from ..errors import InvalidOptionError

__all__ = ["polygon_coordinates", "regular_polygon", "triangle_coordinates"]

#: The default triangle of :func:`triangle_coordinates`.
UNIT_TRIANGLE = ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0))


def _points(point, name="point"):
    p = np.asarray(point, dtype=np.float64)
    if p.shape[-1:] != (2,) or p.ndim > 2:
        raise InvalidOptionError(
            f"{name}: expected (2,) or (n, 2) coordinates, got shape {p.shape}")
    if not np.isfinite(p).all():
        raise InvalidOptionError(f"{name}: expected finite coordinates, got {p.tolist()}")
    return p


def _corners(polygon, name, count=None):
    q = np.asarray(polygon, dtype=np.float64)
    if q.ndim != 2 or q.shape[1] != 2 or (count is not None and len(q) != count):
        want = f"({count}, 2)" if count else "(n, 2)"
        raise InvalidOptionError(f"{name}: expected {want} corners, got shape {q.shape}")
    if not np.isfinite(q).all():
        raise InvalidOptionError(f"{name}: expected finite corners, got {q.tolist()}")
    return q


def _cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def triangle_coordinates(point, triangle=UNIT_TRIANGLE) -> np.ndarray:
    """Barycentric coordinates ``(u, v, w)`` of points with respect to a triangle.

    Outside the triangle some coordinates are negative (the combination is an
    extrapolation, thesis 5.5.1); they still sum to one.

    Parameters
    ----------
    point : (2,) or (n, 2) array-like
    triangle : (3, 2) array-like
        Its corners; either orientation.

    Returns
    -------
    (3,) or (n, 3) float64

    Raises
    ------
    InvalidOptionError
        The triangle has no area.

    Examples
    --------
    >>> triangle_coordinates([0.25, 0.5]).tolist()
    [0.25, 0.25, 0.5]
    """
    p = _points(point)
    a, b, c = _corners(triangle, "triangle", 3)
    area = _cross(b - a, c - a)
    if abs(area) <= 1e-12 * float(np.ptp(np.stack([a, b, c]), axis=0).max()) ** 2:
        raise InvalidOptionError(f"triangle: expected three corners not on one line, "
                                 f"got {np.stack([a, b, c]).tolist()}")
    v = _cross(p - a, c - a) / area
    w = _cross(b - a, p - a) / area
    return np.stack([1.0 - v - w, v, w], axis=-1)


def regular_polygon(n: int) -> np.ndarray:
    """``n`` corners of a regular polygon on the unit circle, counter-clockwise from (0, 1)."""
    a = np.pi / 2 + 2 * np.pi * np.arange(n) / n
    return np.column_stack([np.cos(a), np.sin(a)])


def polygon_coordinates(point, polygon) -> np.ndarray:
    """Meyer's generalised barycentric coordinates in a convex polygon [Mey02] (thesis 5.4.1).

    ``w_j = (cot(a_j) + cot(b_j)) / |p - q_j|^2``, normalised, which equals the
    Wachspress form ``A(q_j-1, q_j, q_j+1) / (A(p, q_j-1, q_j) A(p, q_j, q_j+1))``.
    We evaluate it multiplied out, ``A(q_j-1, q_j, q_j+1)`` times the product of
    the other triangle areas ``A(p, q_k, q_k+1)``, so that points on an edge or
    a corner need no special case (there the vanishing areas zero the weights
    of every other corner).

    The limitation the thesis states: inside the polygon every weight is
    positive, so a mixture of only some of the shapes (three of five, say) is
    out of reach; on an edge only its two corners mix, at a corner one shape.

    Parameters
    ----------
    point : (2,) or (n, 2) array-like
        Inside the polygon or on its boundary.
    polygon : (m, 2) array-like
        A strictly convex polygon, either orientation, ``m >= 3``.

    Returns
    -------
    (m,) or (n, m) float64, non-negative, summing to one.

    Raises
    ------
    InvalidOptionError
        The polygon is not strictly convex, or a point lies outside it (the
        coordinates are not defined there: they can have poles).

    Examples
    --------
    >>> polygon_coordinates([0.0, 0.0], [[-1, -1], [1, -1], [1, 1], [-1, 1]]).tolist()
    [0.25, 0.25, 0.25, 0.25]
    """
    p = _points(point)
    q = _corners(polygon, "polygon")
    m = len(q)
    if m < 3:
        raise InvalidOptionError(f"polygon: expected at least 3 corners, got {m}")
    size = float(np.ptp(q, axis=0).max())
    if size <= 0:
        raise InvalidOptionError("polygon: the corners are all one point")
    # unit size, so that products of m - 2 areas stay far from under- and overflow
    centre = q.mean(axis=0)
    q = (q - centre) / size
    pts = (p - centre) / size
    turn = _cross(q - np.roll(q, 1, axis=0), np.roll(q, -1, axis=0) - q)  # at each corner
    if turn[0] < 0:
        q, turn = q[::-1], -turn[::-1]
        flipped = True
    else:
        flipped = False
    if not (turn > 1e-12).all():
        raise InvalidOptionError(
            "polygon: expected a strictly convex polygon (every corner turning the same way); "
            "Meyer's coordinates are not defined for others")
    nxt = np.roll(q, -1, axis=0)
    # A_k(p) = area(p, q_k, q_k+1) for every point and edge: (n, m)
    areas = 0.5 * _cross(q[None] - pts.reshape(-1, 1, 2), nxt[None] - pts.reshape(-1, 1, 2))
    if (areas < -1e-12).any():
        raise InvalidOptionError(
            f"point: expected points inside the polygon or on its boundary, got "
            f"{np.asarray(point).tolist()}")
    areas = np.maximum(areas, 0.0)
    corner = 0.5 * turn  # A(q_j-1, q_j, q_j+1)
    # w_j = C_j * prod of A_k over the edges k not touching q_j
    w = np.empty_like(areas)
    for j in range(m):
        others = np.delete(areas, [(j - 1) % m, j], axis=1)
        w[:, j] = corner[j] * np.prod(others, axis=1)
    w /= w.sum(axis=1, keepdims=True)
    if flipped:
        w = w[:, ::-1]
    return w.reshape(p.shape[:-1] + (m,))
