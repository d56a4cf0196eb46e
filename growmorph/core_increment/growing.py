"""Vertex paths of one part: perimeter, half-line and projection growing (8.2.2-8.2.4).

Every method takes a part's chains ``c1`` (free) and ``c0`` (on the core),
both from ``v_I0`` to ``v_I1``, and returns the *growing* paths: for each
moving vertex, in order along C1, the polyline from its place on C0
(collapsed, t = 0) to its place on C1 (grown, t = 1). A vanishing part plays
them backwards (8.2.1). Knots are topological steps; timing turns them into
times later (:mod:`.merger`).

Topological levels (8.2.1): the C1 vertex ``k`` (1..n1) has level
``d = min(k, n1 + 1 - k)``, the C0 vertex ``j`` level ``-min(j, n0 + 1 - j)``;
side 0 is the half next to ``v_I0``, side 1 the half next to ``v_I1``, and a
middle vertex (odd count) belongs to both sides. With ``D1`` and ``D0`` the
deepest levels, the C1 vertex of level ``d`` ends at the C0 vertex of level
``d + D0 - D1`` on its side (the deepest to the deepest, 8.2.2), which gives
the three cases of the thesis:

- ``D0 == D1``: one C0 vertex per C1 vertex;
- ``D0 > D1``: the level-1 vertices are duplicated to cover the C0 vertices
  left over (when C1 is a single edge, its end, the intersection vertex,
  is duplicated instead);
- ``D0 < D1``: the shallow vertices end at their intersection vertex.

A middle C1 vertex whose two sides end at different C0 vertices is
duplicated too, so every C0 vertex is the end of some path and the
collapsed part lies exactly on the core.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import InvalidOptionError, check_choice
from ._growth_kernels import level_walks_compiled

__all__ = ["GROWING_METHODS", "GrowthPaths", "grow"]

#: Growing methods by name; ``projection-2`` is two-step projection.
GROWING_METHODS = ("perimeter", "half-line", "projection", "projection-2", "geodesic")


@dataclass(frozen=True)
class GrowthPaths:
    """Growing paths of one part, padded with their last point.

    Attributes
    ----------
    points : (n, K, 2) float64
        Knot positions, first on C0, last on C1.
    counts : (n,) int64
        Knots per path, >= 2.
    radii : (n, K) float64 or None
        Geodesic growth only: each knot's distance from C0 along its path.
        The part's time is then ``radius / radii.max()`` whatever the timing.
    closed : bool
        The paths replace the whole core ring (geodesic growth of a part
        around the core): no fixed vertex stays where it was cut open.
    """

    points: np.ndarray
    counts: np.ndarray
    radii: np.ndarray | None = None
    closed: bool = False

    def __len__(self):
        return len(self.counts)


def grow(method: str, c1, c0, closed: bool = False) -> GrowthPaths:
    """Growing paths of one part by the named method.

    Parameters
    ----------
    method : {'perimeter', 'half-line', 'projection', 'projection-2', 'geodesic'}
    c1 : (n1 + 2, 2) float64
    c0 : (n0 + 2, 2) float64
    closed : bool
        The part surrounds the core (``contact='cut'``); only geodesic growth
        uses it, to grow from the whole core outline instead of the cut.
    """
    if method == "geodesic":
        from .geodesic import geodesic  # geodesic builds on this module

        return geodesic(c1, c0, closed=closed)
    if method == "perimeter":
        return perimeter(c1, c0)
    if method == "half-line":
        return half_line(c1, c0)
    if method == "projection":
        return projection(c1, c0, steps=1)
    if method == "projection-2":
        return projection(c1, c0, steps=2)
    check_choice("method", method, GROWING_METHODS)


def _level_walks(c1, c0, through_midpoints: bool) -> GrowthPaths:
    """Perimeter or half-line paths (:mod:`._growth_kernels`: the plan of levels above)."""
    walk, counts = level_walks_compiled(np.ascontiguousarray(c1, dtype=np.float64),
                                        np.ascontiguousarray(c0, dtype=np.float64),
                                        through_midpoints)
    return GrowthPaths(walk, counts)


def perimeter(c1, c0) -> GrowthPaths:
    """Perimeter growing (8.2.2): paths follow the part's outline.

    The path of the C1 vertex of level ``d`` ending at C0 level ``e`` visits
    every vertex between, along C0 to the intersection vertex of its side
    and up C1: ``d + e`` steps. Growing shows a straight top joining the two
    vertices of one level; best for narrow, curled or spiral parts.
    """
    return _level_walks(c1, c0, through_midpoints=False)


def half_line(c1, c0) -> GrowthPaths:
    """Half-line growing (8.2.3): like perimeter, but through midpoints.

    Between its two ends a path visits, instead of the outline vertices, the
    midpoints ``M`` of the segments joining the two vertices of each level
    (``M_0`` is the middle of ``v_I0 v_I1``), so the growing top is a spire.
    Suited to prickles and other sharp parts.
    """
    return _level_walks(c1, c0, through_midpoints=True)


def projection(c1, c0, steps: int = 1) -> GrowthPaths:
    """Projection growing (8.2.4), one-step or two-step.

    C1 vertex ``k`` (1..n1) is mapped to ``k / (n1 + 1)`` along the segment
    ``v_I0 v_I1``, C0 vertex ``j`` to ``j / (n0 + 1)``; in that order each C1
    vertex ends at the last C0 vertex before it (the first one for vertices
    before all of C0). Where the thesis leaves gaps we chose:

    - C0 vertices that no C1 vertex reaches get a duplicate of the next C1
      vertex (of the last one at the end), so the collapsed part lies exactly
      on the core;
    - with no C0 vertices, C1 vertices end at their projections (C0 is then
      the segment itself);
    - with no C1 vertices, one vertex per C0 vertex starts at its place on
      the segment (which is C1 then).

    Two-step paths also visit the projection: ``[C0 end, projection, C1]``.
    """
    if steps not in (1, 2):
        raise InvalidOptionError(f"projection_steps: expected 1 or 2, got {steps!r}")
    n1, n0 = len(c1) - 2, len(c0) - 2
    v0, v1 = c1[0], c1[-1]
    if n1 == 0 and n0 == 0:
        return GrowthPaths(np.zeros((0, 2, 2)), np.zeros(0, np.int64))
    if n1 == 0:
        at = (np.arange(1, n0 + 1) / (n0 + 1))[:, None]
        start = v0 + at * (v1 - v0)
        walk = np.stack([c0[1:-1], start], axis=1)
        return GrowthPaths(walk, np.full(n0, 2, np.int64))
    a = np.arange(1, n1 + 1) / (n1 + 1)
    proj = v0 + a[:, None] * (v1 - v0)
    if n0 == 0:
        walk = np.stack([proj, c1[1:-1]], axis=1)
        return GrowthPaths(walk, np.full(n1, 2, np.int64))
    b = np.arange(1, n0 + 1) / (n0 + 1)
    target = np.maximum(np.searchsorted(b, a, side="right"), 1)  # 1-based C0 index
    # Each C1 vertex k also covers the C0 vertices skipped since vertex k - 1;
    # the last one covers the rest of C0.
    prev = np.concatenate([[0], target[:-1]])
    lo = np.where(prev + 1 <= target, prev + 1, target)
    hi = target.copy()
    hi[-1] = n0
    reps = hi - lo + 1
    k = np.repeat(np.arange(n1), reps)
    j = np.arange(reps.sum()) - np.repeat(np.cumsum(reps) - reps, reps) + np.repeat(lo, reps)
    ends = c0[j]
    knots = [ends, proj[k], c1[1 + k]] if steps == 2 else [ends, c1[1 + k]]
    walk = np.stack(knots, axis=1)
    return GrowthPaths(walk, np.full(len(k), len(knots), np.int64))
