"""Constructed CCD queries with a known contact (or a known margin), for tests and benchmarks.

A contact is built at its time ``tc``: the configuration touches there
(a point inside a triangle, two segments crossing), then every vertex gets a
random straight-line motion through its position at ``tc``. A miss is built
the same way with the point (the crossing) pushed ``margin * size`` outside
the triangle (past the segment's end) in the plane at ``tc``, so the root at
``tc`` is a miss by that much; other roots of the cubic are not controlled
(check them when it matters).

Queries come as ``(8, K, 3)`` arrays in the argument order of
:func:`mesh3d.ccd.point_triangle` / :func:`mesh3d.ccd.edge_edge`.
"""

import numpy as np

__all__ = ["edge_edge_queries", "point_triangle_queries"]


def _unit(x):
    return x / np.linalg.norm(x, axis=-1, keepdims=True)


def _move(rng, at_tc, tc, speed):
    """Positions at 0 and 1 of points at ``at_tc`` (K, 3) at time ``tc`` (K,)."""
    v = rng.normal(size=at_tc.shape) * speed
    x0 = at_tc - tc[:, None] * v
    return x0, x0 + v


def point_triangle_queries(rng, k, margin=0.0, speed=0.5, tc=None):
    """``k`` point-triangle queries with a contact at ``tc`` (or a miss by ``margin``).

    Parameters
    ----------
    rng : numpy.random.Generator
    k : int
    margin : float
        0 for contacts; > 0 puts the point that far (relative to the
        triangle's size) outside an edge, in the plane, at ``tc``.
    speed : float
        Standard deviation of each vertex's motion over [0, 1].
    tc : (k,) float64, optional
        Contact times (uniform in [0, 1] by default).

    Returns
    -------
    queries : (8, k, 3) float64
        ``p0, p1, a0, a1, b0, b1, c0, c1``.
    tc : (k,) float64

    Examples
    --------
    >>> q, tc = point_triangle_queries(np.random.default_rng(0), 4)
    >>> q.shape, tc.shape
    ((8, 4, 3), (4,))
    """
    tc = rng.uniform(0, 1, k) if tc is None else np.asarray(tc, dtype=np.float64)
    a, b, c = rng.uniform(-1, 1, (3, k, 3))
    lam = rng.dirichlet([2.0, 2.0, 2.0], size=k)
    lam = 0.05 + 0.85 * lam
    p = lam[:, :1] * a + lam[:, 1:2] * b + lam[:, 2:] * c
    if margin > 0:  # past the middle of edge ab, in the plane, by margin * size
        n = np.cross(b - a, c - a)
        out = _unit(np.cross(b - a, n))  # in-plane, away from c
        mid = 0.5 * (a + b) + (rng.uniform(-0.3, 0.3, (k, 1))) * (b - a)
        size = np.linalg.norm(np.stack([a, b, c]).max(0) - np.stack([a, b, c]).min(0), axis=1)
        p = mid + margin * size[:, None] * out
    pts = [_move(rng, x, tc, speed) for x in (p, a, b, c)]
    return np.stack([x for pair in pts for x in pair]), tc


def edge_edge_queries(rng, k, margin=0.0, speed=0.5, tc=None):
    """``k`` edge-edge queries with a crossing at ``tc`` (or a miss by ``margin``).

    The miss puts the lines' crossing past the end ``b`` of segment ``ab`` so
    that the segments are ``margin * size`` apart at ``tc``.

    Returns
    -------
    queries : (8, k, 3) float64
        ``a0, a1, b0, b1, c0, c1, d0, d1``.
    tc : (k,) float64

    Examples
    --------
    >>> q, tc = edge_edge_queries(np.random.default_rng(0), 4)
    >>> q.shape
    (8, 4, 3)
    """
    tc = rng.uniform(0, 1, k) if tc is None else np.asarray(tc, dtype=np.float64)
    a, b = rng.uniform(-1, 1, (2, k, 3))
    s = rng.uniform(0.05, 0.95, (k, 1))
    r = rng.uniform(0.05, 0.95, (k, 1))
    direc = _unit(rng.normal(size=(k, 3)))
    length = rng.uniform(0.5, 2.0, (k, 1))
    if margin > 0:
        ab = b - a
        sin = np.linalg.norm(np.cross(_unit(ab), direc), axis=1, keepdims=True)
        x = b + margin * length * 0 + (margin * np.linalg.norm(ab, axis=1, keepdims=True)
                                       / np.maximum(sin, 1e-3)) * _unit(ab)
    else:
        x = a + s * (b - a)
    c = x - r * length * direc
    d = c + length * direc
    pts = [_move(rng, y, tc, speed) for y in (a, b, c, d)]
    return np.stack([x for pair in pts for x in pair]), tc
