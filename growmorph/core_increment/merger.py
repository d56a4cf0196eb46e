"""Merging (8.2.5): one ring with one vertex path per vertex.

Weiler-Atherton style, we walk the core ring once. Core vertices that are
not inside a contact chain stay fixed (intersection vertices and arcs where
both outlines coincide); at the start of each part's contact chain its
moving vertices are spliced in, in order along C1, and the walk resumes at
the chain's end. C0's own vertices are not in the ring: they are the ends
of the moving vertices' paths. Parts that touch the core in one point are
spliced at that vertex (counter-clockwise order around it), each followed
by a copy of the vertex.

Timing (the thesis leaves it open) turns a part's topological steps into
times in [0, 1]:

- ``"steps"``: every step takes the same time; the longest path of the part
  spans the whole interval and shorter ones finish earlier (growing starts
  together, the vertices nearest the core settle first);
- ``"arc"``: every vertex of the part moves at the same speed, the one with
  the longest path for the whole interval.

A vanishing part plays its growing paths backwards in time, so
``morph(a, b).at(t)`` and ``morph(b, a).at(1 - t)`` are the same shape.
The schedule places parts in time: ``"simultaneous"`` (the thesis: all in
[0, 1]) or ``"sequential"`` (vanishing in [0, 1/2], growing in [1/2, 1];
when only one kind of part exists it takes the whole interval).
"""

import numpy as np

from ..errors import check_choice
from ..paths import VertexPaths
from .decomposition import VANISH, Decomposition
from .growing import GrowthPaths

__all__ = ["SCHEDULES", "TIMINGS", "block_times", "merge"]

TIMINGS = ("steps", "arc")
SCHEDULES = ("simultaneous", "sequential")


def block_times(g: GrowthPaths, timing: str, vanish: bool, window):
    """(times, points, counts) of one part's moving vertices in global time.

    A vanishing part plays its growing paths backwards: knot ``q`` of the
    played path is knot ``count - 1 - q`` of the growing one, at time
    ``1 - t``; padding repeats the last knot (the C0 end).
    """
    n, k = g.points.shape[:2]
    q = np.arange(k)[None, :]
    last = g.counts[:, None] - 1
    idx = np.maximum(last - q, 0) if vanish else np.minimum(q, last)  # growing knot per slot
    points = g.points[np.arange(n)[:, None], idx] if vanish else g.points
    cum = None
    if g.radii is not None:  # geodesic: the time is the radius
        cum = g.radii
    elif timing == "arc":
        seg = np.sqrt((np.diff(g.points, axis=1) ** 2).sum(axis=2))  # padding adds zeros
        cum = np.zeros((n, k))
        np.cumsum(seg, axis=1, out=cum[:, 1:])
    if cum is not None and n and cum[:, -1].max() > 0:
        grown = np.take_along_axis(cum, idx, axis=1) / cum[:, -1].max()
    else:  # steps, or arc timing of paths that do not move
        steps = float(last.max()) if n else 0.0
        grown = idx / steps if steps > 0 else idx.astype(np.float64)
    times = 1.0 - grown if vanish else grown
    lo, hi = window
    if (lo, hi) != (0.0, 1.0):
        times = lo + (hi - lo) * times
    return times, points, g.counts


def _stack(pieces) -> VertexPaths:
    """One VertexPaths from blocks and fixed points (ring order), padded once."""
    m = sum(len(c) if c is not None else len(p) for _, p, c in pieces)
    k = max([2] + [t.shape[1] for t, _, c in pieces if c is not None])
    times = np.empty((m, k))
    points = np.empty((m, k, 2))
    counts = np.empty(m, np.int64)
    r = 0
    for t, p, c in pieces:
        if c is None:  # fixed vertices: two equal knots
            n = len(p)
            times[r:r + n, 0] = 0.0
            times[r:r + n, 1:] = 1.0
            points[r:r + n] = p[:, None, :]
            counts[r:r + n] = 2
        else:
            n, kk = t.shape
            times[r:r + n, :kk] = t
            times[r:r + n, kk:] = t[:, -1:]
            points[r:r + n, :kk] = p
            points[r:r + n, kk:] = p[:, -1:]
            counts[r:r + n] = c
        r += n
    return VertexPaths(times, points, counts)


def merge(dec: Decomposition, growth: dict, timing: str = "steps",
          schedule: str = "simultaneous") -> VertexPaths:
    """Merge the parts of ``dec`` into the vertex paths of one ring.

    Parameters
    ----------
    dec : Decomposition
    growth : dict
        ``part id -> GrowthPaths``; parts missing here are left out (they
        stay at their C0, as if absent: used to look at one part alone).
    timing : {'steps', 'arc'}
    schedule : {'simultaneous', 'sequential'}

    Returns
    -------
    VertexPaths
        In ring order, counter-clockwise.
    """
    check_choice("timing", timing, TIMINGS)
    check_choice("schedule", schedule, SCHEDULES)
    parts = [p for p in dec.parts if p.id in growth]
    windows = {VANISH: (0.0, 1.0), "grow": (0.0, 1.0)}
    if schedule == "sequential" and len({p.kind for p in parts}) == 2:
        windows = {VANISH: (0.0, 0.5), "grow": (0.5, 1.0)}
    core = dec.core
    n = len(core)
    covered = np.zeros(n, bool)  # core vertices strictly inside a contact chain
    starts = {}
    for p in parts:
        a, b = p.span
        covered[np.arange(a + 1, b) % n] = True
        starts.setdefault(a % n, []).append(p)  # parts are in splice order already
    if covered.all():  # a cut part covers the ring; walk from the cut
        first = parts[0].span[0] % n
    else:
        first = int(np.flatnonzero(~covered)[0])
    pieces = []  # (times, points, counts), or (None, fixed points, None)
    fixed = []

    def flush():
        if fixed:
            pieces.append((None, core[fixed], None))
            fixed.clear()

    i = first
    while True:
        fixed.append(i)
        jump = None
        for p in starts.get(i, ()):
            g = growth[p.id]
            if g.closed:  # the part's vertices replace the whole core ring
                fixed.pop()
            if len(g):
                flush()
                pieces.append(block_times(g, timing, p.kind == VANISH, windows[p.kind]))
            if p.contact == "point" or (p.contact == "cut" and not g.closed):
                fixed.append(i)  # the loop closes at the same vertex
            if p.contact in ("chain", "cut"):
                jump = p.span[1] % n
        i = (i + 1) % n if jump is None else jump
        while covered[i] and i != first:
            i = (i + 1) % n
        if i == first:
            break
    flush()
    return _stack(pieces)
