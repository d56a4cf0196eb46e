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
from ._merge_kernels import (
    CHAIN,
    CUT,
    PART_COLUMNS,
    POINT,
    part_times_compiled,
    ring_pieces_compiled,
    stack_pieces_compiled,
)
from .decomposition import VANISH, Decomposition
from .growing import GrowthPaths

__all__ = ["SCHEDULES", "TIMINGS", "block_times", "merge"]

TIMINGS = ("steps", "arc")
SCHEDULES = ("simultaneous", "sequential")
_CONTACTS = {"chain": CHAIN, "point": POINT, "cut": CUT}


def block_times(g: GrowthPaths, timing: str, vanish: bool, window):
    """(times, points, counts) of one part's moving vertices in global time.

    A vanishing part plays its growing paths backwards: knot ``q`` of the
    played path is knot ``count - 1 - q`` of the growing one, at time
    ``1 - t``; padding repeats the last knot (the C0 end).
    """
    radii = g.radii if g.radii is not None else np.zeros((0, 0))
    lo, hi = window
    times, points = part_times_compiled(g.points, g.counts, radii, g.radii is not None,
                                        timing == "arc", vanish, float(lo), float(hi))
    return times, points, g.counts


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
    window_of = {VANISH: (0.0, 1.0), "grow": (0.0, 1.0)}
    if schedule == "sequential" and len({p.kind for p in parts}) == 2:
        window_of = {VANISH: (0.0, 0.5), "grow": (0.5, 1.0)}
    core = dec.core
    gs = [growth[p.id] for p in parts]
    table = np.array([(p.span[0], p.span[1], _CONTACTS[p.contact], g.closed, *g.points.shape[:2],
                       g.radii is not None, p.kind == VANISH) for p, g in zip(parts, gs)],
                     np.int64).reshape(-1, PART_COLUMNS)
    part_windows = np.array([window_of[p.kind] for p in parts], np.float64).reshape(-1, 2)
    fixed, fixed_start, pieces, windows, block_parts = ring_pieces_compiled(
        len(core), table, part_windows)
    blocks = [gs[p] for p in block_parts.tolist()]
    return _stack(core, fixed, fixed_start, pieces, windows, blocks, timing)


def _stack(core, fixed, fixed_start, pieces, windows, blocks, timing) -> VertexPaths:
    """One VertexPaths from the pieces of the ring, padded once (:mod:`._merge_kernels`).

    ``fixed``, ``fixed_start``, ``pieces`` and ``windows`` are
    :func:`._merge_kernels.stack_pieces`' tables (from
    :func:`._merge_kernels.ring_pieces`), ``blocks`` the parts' GrowthPaths they number.
    """
    flat = [g.points.reshape(-1, 2) for g in blocks]
    radii = [g.radii.ravel() for g in blocks if g.radii is not None]
    k = max([2] + [g.points.shape[1] for g in blocks])
    times, points, counts = stack_pieces_compiled(
        np.ascontiguousarray(core, dtype=np.float64), fixed, fixed_start, pieces, windows,
        np.concatenate(flat) if flat else np.zeros((0, 2)),
        np.concatenate(radii) if radii else np.zeros(0),
        np.concatenate([g.counts for g in blocks]).astype(np.int64) if blocks
        else np.zeros(0, np.int64),
        timing == "arc", k)
    return VertexPaths(times, points, counts)
