"""A part's knot times and the merged paths of a ring as compiled loops (see :mod:`.merger`).

:func:`part_times` is :func:`.merger.block_times`: a part's paths in global
time, played backwards for a vanishing part. :func:`stack_pieces` lays the
pieces of the ring (runs of fixed core vertices and the parts' blocks, in
ring order) into one padded table: a fixed vertex has the knots
``(0, p), (1, p)`` repeated, a block's paths are padded with their last
knot.

The numbers are those of the numpy code they replaced, bit for bit: the
same divisions in the same order, ``knot / steps``, or an arc length
``sqrt(dx * dx + dy * dy)`` summed along the path and divided by the
longest (the radius for geodesic growth), then ``1 - t`` and
``lo + (hi - lo) * t``; the rest is copies. As numpy calls, this cost a
dozen calls per part and per run of fixed vertices.

Functions are written plain and compiled at import by
:func:`growmorph._jit.kernel` (``NUMBA_DISABLE_JIT=1`` runs them as Python).
"""

import numpy as np

from .._jit import kernel

__all__ = ["BLOCK", "KIND", "KNOTS", "NUMBER", "PIECE_COLUMNS", "POINTS_AT", "RADII_AT", "ROWS",
           "RUN", "VANISHING", "part_times_compiled", "stack_pieces_compiled"]

#: The columns of :func:`stack_pieces`' piece table, one row per piece in ring
#: order: its kind (:data:`RUN` of fixed core vertices or a part's
#: :data:`BLOCK`), the run's or the block's number, and for a block its paths,
#: its knots per path, where its points and its radii (-1: none) start in the
#: flattened inputs, and whether it vanishes.
KIND, NUMBER, ROWS, KNOTS, POINTS_AT, RADII_AT, VANISHING = range(7)
PIECE_COLUMNS = 7
RUN, BLOCK = 0, 1


def part_times(points, counts, radii, has_radii, arc, vanish, lo, hi):
    """(times (n, K), points (n, K, 2)) of one part's paths in global time.

    Parameters
    ----------
    points : (n, K, 2) float64
    counts : (n,) int64
    radii : (n, K) float64
        Read when ``has_radii`` (geodesic growth: the time is the radius).
    arc : bool
        Arc timing (else steps); ignored with radii.
    vanish : bool
        Played backwards: slot ``q`` is knot ``count - 1 - q``, padding the C0 end.
    lo, hi : float
        The part's window of global time.
    """
    n, k = points.shape[0], points.shape[1]
    idx = np.empty((n, k), np.int64)  # the growing knot of each slot
    last_max = 0
    for i in range(n):
        last = counts[i] - 1
        last_max = max(last_max, last)
        for q in range(k):
            idx[i, q] = max(last - q, 0) if vanish else min(q, last)
    played = np.empty((n, k, 2))
    for i in range(n):
        for q in range(k):
            played[i, q, 0] = points[i, idx[i, q], 0]
            played[i, q, 1] = points[i, idx[i, q], 1]
    cum = np.zeros((n, k))
    use_cum = has_radii or arc
    if has_radii:
        for i in range(n):
            for q in range(k):
                cum[i, q] = radii[i, q]
    elif arc:
        for i in range(n):
            total = 0.0
            for q in range(1, k):
                dx = points[i, q, 0] - points[i, q - 1, 0]
                dy = points[i, q, 1] - points[i, q - 1, 1]
                total += np.sqrt(dx * dx + dy * dy)  # padding adds zeros
                cum[i, q] = total
    longest = cum[0, k - 1] if n > 0 else 0.0  # numpy's max: NaN if any is
    for i in range(n):
        if cum[i, k - 1] > longest or cum[i, k - 1] != cum[i, k - 1]:
            longest = cum[i, k - 1]
            if longest != longest:
                break
    times = np.empty((n, k))
    for i in range(n):
        for q in range(k):
            if use_cum and n > 0 and longest > 0:
                t = cum[i, idx[i, q]] / longest
            else:  # steps, or arc timing of paths that do not move
                t = idx[i, q] / last_max if last_max > 0 else float(idx[i, q])
            if vanish:
                t = 1.0 - t
            if not (lo == 0.0 and hi == 1.0):
                t = lo + (hi - lo) * t
            times[i, q] = t
    return times, played


part_times_compiled = kernel(part_times)


def stack_pieces(core, fixed_ids, fixed_start, pieces, windows, block_points, block_radii,
                 counts, arc, k_max):
    """(times (M, K), points (M, K, 2), counts (M,)) of a ring's pieces, in order.

    Parameters
    ----------
    core : (N, 2) float64
    fixed_ids, fixed_start : (F,) and (R + 1,) int64
        Run ``r`` of fixed vertices is ``core[fixed_ids[fixed_start[r]:fixed_start[r + 1]]]``.
    pieces : (B, PIECE_COLUMNS) int64
        Per piece in ring order, the columns :data:`KIND` ... :data:`VANISHING`.
    windows : (B, 2) float64
        A block's time window ``lo, hi`` (not read for a run).
    block_points : (S, 2) float64
        Each block's ``(n, K_b, 2)`` points, flattened, one after the other.
    block_radii : (S',) float64
    counts : (sum n,) int64
        The blocks' knot counts, one after the other.
    arc : bool
    k_max : int
        At least 2 and every ``K_b``.
    """
    m = 0
    for b in range(pieces.shape[0]):
        if pieces[b, KIND] == BLOCK:
            m += pieces[b, ROWS]
        else:
            r = pieces[b, NUMBER]
            m += fixed_start[r + 1] - fixed_start[r]
    times = np.empty((m, k_max))
    points = np.empty((m, k_max, 2))
    out_counts = np.empty(m, np.int64)
    row = 0
    count_at = 0
    for b in range(pieces.shape[0]):
        if pieces[b, KIND] == RUN:  # fixed vertices: two equal knots, repeated
            r = pieces[b, NUMBER]
            for j in range(fixed_start[r], fixed_start[r + 1]):
                v = fixed_ids[j]
                times[row, 0] = 0.0
                for q in range(k_max):
                    if q > 0:
                        times[row, q] = 1.0
                    points[row, q, 0] = core[v, 0]
                    points[row, q, 1] = core[v, 1]
                out_counts[row] = 2
                row += 1
            continue
        n, kk, at = pieces[b, ROWS], pieces[b, KNOTS], pieces[b, POINTS_AT]
        pts = block_points[at:at + n * kk].reshape((n, kk, 2))
        has_radii = pieces[b, RADII_AT] >= 0
        radii = np.zeros((0, 0))
        if has_radii:
            at_r = pieces[b, RADII_AT]
            radii = block_radii[at_r:at_r + n * kk].reshape((n, kk))
        t, p = part_times_compiled(pts, counts[count_at:count_at + n], radii, has_radii, arc,
                                   pieces[b, VANISHING] > 0, windows[b, 0], windows[b, 1])
        for i in range(n):
            for q in range(k_max):
                s = min(q, kk - 1)  # padding repeats the last slot
                times[row, q] = t[i, s]
                points[row, q, 0] = p[i, s, 0]
                points[row, q, 1] = p[i, s, 1]
            out_counts[row] = counts[count_at + i]
            row += 1
        count_at += n
    return times, points, out_counts


stack_pieces_compiled = kernel(stack_pieces)
