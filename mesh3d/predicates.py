"""Exact orientation of three points in the plane.

``orient2d(a, b, c)`` is the sign of the determinant

    | bx - ax   cx - ax |
    | by - ay   cy - ay |

evaluated *exactly* for float64 inputs: +1 when ``a, b, c`` turn
counter-clockwise, -1 clockwise, 0 when they are collinear. The float
result is trusted when it is larger than Shewchuk's forward error bound
(``ccwerrboundA``, "Adaptive precision floating-point arithmetic and fast
robust geometric predicates", 1997); otherwise the determinant is evaluated
exactly in integer arithmetic (every finite float is an integer
multiple of 2**-1074). The filter decides almost every call; the fallback runs only for
(nearly) collinear triples, where a float sign would be a guess.

Three front ends: :func:`orient` for one triple of ``(x, y)`` tuples (pure
Python, used by the walks of :mod:`mesh3d.overlay`), :func:`orient2d`
vectorised over arrays of points and :func:`orient2d_xy` over arrays of
coordinates.
"""

import numpy as np

__all__ = ["orient", "orient2d", "orient2d_xy"]

_EPS = 2.0 ** -53
#: Shewchuk's bound for the float determinant (relative to |detleft| + |detright|).
CCW_ERRBOUND_A = (3.0 + 16.0 * _EPS) * _EPS


def _exact_int(v):
    p, q = v.as_integer_ratio()  # q is a power of two, at most 2**1074
    return p << (1075 - q.bit_length())


def _orient_exact(ax, ay, bx, by, cx, cy) -> int:
    """Exact sign: each float is an integer times 2**-1074, so integers carry it."""
    if ax == cx and ay == cy or bx == cx and by == cy or ax == bx and ay == by:
        return 0  # two points coincide
    ax, ay, bx, by, cx, cy = map(_exact_int, (float(ax), float(ay), float(bx), float(by),
                                              float(cx), float(cy)))
    det = (ax - cx) * (by - cy) - (ay - cy) * (bx - cx)
    return (det > 0) - (det < 0)


def orient(a, b, c) -> int:
    """Exact sign of the orientation of three points.

    Parameters
    ----------
    a, b, c : (2,) sequence of float
        Finite coordinates.

    Returns
    -------
    int
        +1 if ``a, b, c`` are counter-clockwise, -1 if clockwise, 0 if collinear.

    Examples
    --------
    >>> orient((0, 0), (1, 0), (0, 1))
    1
    >>> orient((0.5, 0.5 + 2**-50), (12.0, 12.0), (24.0, 24.0))  # the float determinant is 0.0
    1
    """
    ax, ay = a
    bx, by = b
    cx, cy = c
    detleft = (ax - cx) * (by - cy)
    detright = (ay - cy) * (bx - cx)
    det = detleft - detright
    if abs(det) > CCW_ERRBOUND_A * (abs(detleft) + abs(detright)):
        return 1 if det > 0 else -1
    return _orient_exact(ax, ay, bx, by, cx, cy)


def orient2d(a, b, c) -> np.ndarray:
    """Exact orientation signs, vectorised.

    Parameters
    ----------
    a, b, c : (..., 2) array-like of float64
        Broadcast against each other; finite.

    Returns
    -------
    (...) int8
        +1 counter-clockwise, -1 clockwise, 0 collinear, per triple.

    Examples
    --------
    >>> orient2d([[0, 0], [0.1, 0.1]], [[1, 0], [0.2, 0.2]], [[0, 1], [0.3, 0.3]]).tolist()
    [1, 0]
    """
    a, b, c = np.broadcast_arrays(*(np.asarray(x, dtype=np.float64) for x in (a, b, c)))
    with np.errstate(all="ignore"):  # overflow gives inf or NaN: not trusted, decided exactly
        detleft = (a[..., 0] - c[..., 0]) * (b[..., 1] - c[..., 1])
        detright = (a[..., 1] - c[..., 1]) * (b[..., 0] - c[..., 0])
        det = detleft - detright
        bound = CCW_ERRBOUND_A * (np.abs(detleft) + np.abs(detright))
        unsure = ~(np.abs(det) > bound)
        out = np.where(unsure, 0, np.sign(det)).astype(np.int8)
    if unsure.any():
        rows = np.column_stack([a[unsure], b[unsure], c[unsure]]).tolist()
        out[unsure] = [_orient_exact(*r) for r in rows]
    return out


def orient2d_xy(ax, ay, bx, by, cx, cy) -> np.ndarray:
    """:func:`orient2d` of points given by coordinate arrays (no (..., 2) stacking).

    Parameters
    ----------
    ax, ay, bx, by, cx, cy : (K,) float64 arrays
        Finite.

    Returns
    -------
    (K,) int8

    Examples
    --------
    >>> ax, ay = np.array([0, 0.1]), np.array([0, 0.1])
    >>> bx, by = np.array([1, 0.2]), np.array([0, 0.2])
    >>> cx, cy = np.array([0, 0.3]), np.array([1, 0.3])
    >>> orient2d_xy(ax, ay, bx, by, cx, cy).tolist()
    [1, 0]
    """
    with np.errstate(all="ignore"):  # overflow gives inf or NaN: not trusted, decided exactly
        detleft = (ax - cx) * (by - cy)
        detright = (ay - cy) * (bx - cx)
        det = detleft - detright
        unsure = ~(np.abs(det) > CCW_ERRBOUND_A * (np.abs(detleft) + np.abs(detright)))
        out = np.sign(det).astype(np.int8)
    if unsure.any():
        k = np.nonzero(unsure)[0]
        rows = np.column_stack([ax[k], ay[k], bx[k], by[k], cx[k], cy[k]]).tolist()
        out[k] = [_orient_exact(*r) for r in rows]
    return out
