"""A part's knot times and the merged paths of a ring as compiled loops (see :mod:`.merger`).

:func:`part_times` is :func:`.merger.block_times`: a part's paths in global
time, played backwards for a vanishing part. :func:`ring_pieces` is the
merge's walk around the core ring, which finds those pieces;
:func:`stack_pieces` lays the pieces of the ring (runs of fixed core
vertices and the parts' blocks, in ring order) into one padded table: a
fixed vertex has the knots ``(0, p), (1, p)`` repeated, a block's paths,
with :func:`part_times`' numbers, are padded with their last knot.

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

__all__ = ["BLOCK", "CHAIN", "CUT", "KIND", "KNOTS", "NUMBER", "PART_COLUMNS", "PIECE_COLUMNS",
           "POINT", "POINTS_AT", "RADII_AT", "ROWS", "RUN", "VANISHING", "part_times_compiled",
           "ring_pieces_compiled", "stack_pieces_compiled"]

#: The columns of :func:`stack_pieces`' piece table, one row per piece in ring
#: order: its kind (:data:`RUN` of fixed core vertices or a part's
#: :data:`BLOCK`), the run's or the block's number, and for a block its paths,
#: its knots per path, where its points and its radii (-1: none) start in the
#: flattened inputs, and whether it vanishes.
KIND, NUMBER, ROWS, KNOTS, POINTS_AT, RADII_AT, VANISHING = range(7)
PIECE_COLUMNS = 7
RUN, BLOCK = 0, 1
#: :func:`ring_pieces`' part table, one row per part in splice order: the
#: ends of its span on the core ring, its contact, whether its paths replace
#: the whole ring, its paths, knots per path, whether it has radii and
#: whether it vanishes.
SPAN_A, SPAN_B, CONTACT, CLOSED, P_ROWS, P_KNOTS, HAS_RADII, P_VANISH = range(8)
PART_COLUMNS = 8
#: Contacts of a part with the core.
CHAIN, POINT, CUT = 0, 1, 2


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
        # part_times' numbers written straight into the rows (no tables to copy):
        # the longest path and the most steps first, then each slot's knot
        vanish, lo, hi = pieces[b, VANISHING] > 0, windows[b, 0], windows[b, 1]
        use_cum = has_radii or arc
        cum = np.zeros(kk)  # one path's arc length at each knot
        last_max = 0
        longest = 0.0
        for i in range(n):
            last_max = max(last_max, counts[count_at + i] - 1)
            total = 0.0
            if has_radii:
                total = radii[i, kk - 1]
            elif arc:
                for q in range(1, kk):
                    dx = pts[i, q, 0] - pts[i, q - 1, 0]
                    dy = pts[i, q, 1] - pts[i, q - 1, 1]
                    total += np.sqrt(dx * dx + dy * dy)  # padding adds zeros
            if i == 0 or total > longest or total != total:  # numpy's max: NaN if any is
                if longest == longest:
                    longest = total
        for i in range(n):
            last = counts[count_at + i] - 1
            if arc and not has_radii:
                total = 0.0
                for q in range(1, kk):
                    dx = pts[i, q, 0] - pts[i, q - 1, 0]
                    dy = pts[i, q, 1] - pts[i, q - 1, 1]
                    total += np.sqrt(dx * dx + dy * dy)
                    cum[q] = total
            for q in range(k_max):
                s = min(q, kk - 1)  # padding repeats the last slot
                j = max(last - s, 0) if vanish else min(s, last)  # the growing knot
                if use_cum and longest > 0:
                    t = (radii[i, j] if has_radii else cum[j]) / longest
                else:  # steps, or arc timing of paths that do not move
                    t = j / last_max if last_max > 0 else float(j)
                if vanish:
                    t = 1.0 - t
                if not (lo == 0.0 and hi == 1.0):
                    t = lo + (hi - lo) * t
                times[row, q] = t
                points[row, q, 0] = pts[i, j, 0]
                points[row, q, 1] = pts[i, j, 1]
            out_counts[row] = counts[count_at + i]
            row += 1
        count_at += n
    return times, points, out_counts


stack_pieces_compiled = kernel(stack_pieces)


def ring_pieces(n, parts, part_windows):
    """The walk around a core ring of ``n`` vertices (:func:`.merger.merge`):
    ``(fixed_ids, fixed_start, pieces, windows, block_parts)``, the first four
    :func:`stack_pieces`' tables, ``block_parts`` the part of each block.

    ``parts``: one row per part (the columns :data:`SPAN_A` ...
    :data:`P_VANISH`), in splice order; ``part_windows``: each part's time
    window. The walk visits, from the first core vertex no contact chain
    covers (strictly inside it), every core vertex not covered, in ring
    order: each one is fixed, and the parts that start there are spliced in
    after it (a part whose paths replace the whole ring takes the vertex
    back; a part touching at a point, or cut open and not closed, closes at
    a copy of it). Where the chains cover the whole ring, the walk is the
    first part's start alone.
    """
    m = parts.shape[0]
    covered = np.zeros(n, np.bool_)
    for p in range(m):
        a, b = parts[p, SPAN_A], parts[p, SPAN_B]
        inside = b - a - 1  # a + 1 .. b - 1, around the ring
        if inside >= n:
            covered[:] = True
        elif inside > 0:
            lo = (a + 1) % n
            covered[lo:lo + inside] = True
            covered[:max(lo + inside - n, 0)] = True
    # the parts that start at each vertex, in splice order (a linked list)
    head = np.full(n, -1, np.int64)
    after = np.full(m, -1, np.int64)
    for p in range(m - 1, -1, -1):
        v = parts[p, SPAN_A] % n
        after[p] = head[v]
        head[v] = p
    first = -1
    for i in range(n):
        if not covered[i]:
            first = i
            break
    walk = np.empty(n, np.int64)
    nw = 0
    if first < 0:  # a cut part covers the ring; walk from the cut
        walk[0] = parts[0, SPAN_A] % n
        nw = 1
    else:
        for t in range(n):
            i = (first + t) % n
            if not covered[i]:
                walk[nw] = i
                nw += 1
    fixed = np.empty(n + m, np.int64)
    fixed_start = np.zeros(m + 2, np.int64)
    pieces = np.zeros((2 * m + 1, PIECE_COLUMNS), np.int64)
    windows = np.zeros((2 * m + 1, 2))
    block_parts = np.empty(m, np.int64)
    nf = nr = npc = nb = 0  # fixed vertices, runs, pieces, blocks so far
    at = at_r = 0  # where the next block's points and radii start, flattened
    for e in range(nw):
        i = walk[e]
        fixed[nf] = i
        nf += 1
        p = head[i]
        while p >= 0:
            if parts[p, CLOSED]:  # the part's vertices replace the whole core ring
                nf -= 1
            if parts[p, P_ROWS] > 0:
                if nf > fixed_start[nr]:  # the run of fixed vertices before the block
                    pieces[npc, KIND], pieces[npc, NUMBER] = RUN, nr
                    npc += 1
                    nr += 1
                    fixed_start[nr] = nf
                size = parts[p, P_ROWS] * parts[p, P_KNOTS]
                pieces[npc, KIND], pieces[npc, NUMBER] = BLOCK, nb
                pieces[npc, ROWS], pieces[npc, KNOTS] = parts[p, P_ROWS], parts[p, P_KNOTS]
                pieces[npc, POINTS_AT] = at
                pieces[npc, RADII_AT] = at_r if parts[p, HAS_RADII] else -1
                pieces[npc, VANISHING] = parts[p, P_VANISH]
                windows[npc, 0], windows[npc, 1] = part_windows[p, 0], part_windows[p, 1]
                npc += 1
                at += size
                at_r += size if parts[p, HAS_RADII] else 0
                block_parts[nb] = p
                nb += 1
            contact = parts[p, CONTACT]
            if contact == POINT or (contact == CUT and not parts[p, CLOSED]):
                fixed[nf] = i  # the loop closes at the same vertex
                nf += 1
            p = after[p]
    if nf > fixed_start[nr]:
        pieces[npc, KIND], pieces[npc, NUMBER] = RUN, nr
        npc += 1
        nr += 1
        fixed_start[nr] = nf
    return fixed[:nf], fixed_start[:nr + 1], pieces[:npc], windows[:npc], block_parts[:nb]


ring_pieces_compiled = kernel(ring_pieces)
