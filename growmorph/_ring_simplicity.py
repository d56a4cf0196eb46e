"""GEOS's simplicity test of closed rings, as compiled loops with GEOS's arithmetic.

The certificate tests 199 sampled frames of a morph for GEOS validity
(:func:`growmorph.certificate.invalid_frames`): after repeated vertices are
dropped, a one-ring frame is valid when GEOS calls its ring simple. Handing
every frame to GEOS cost half the certificate (building the geometries a
fifth of that); this module gives GEOS's verdict without GEOS.

GEOS (``IsSimpleOp`` over a monotone-chain noder) calls a closed ring
simple when no two of its segments meet except neighbours at their shared
vertex, and the first and last segments at the ring's start. Segment pairs
are classified as its line intersector classifies them, with its
predicates computed as it computes them, so the verdict is the same bit
for bit, not only up to rounding:

- two segments are tested when their bounding boxes meet (closed
  intervals): GEOS's line intersector turns the others away on their
  boxes, and its noder hands it every pair but those inside one
  monotone chain (a run of segments whose directions lie in one quadrant),
  which never meet but as neighbours at their shared vertex, so leaving
  them out changes nothing, and testing them would change nothing either;
- the orientation of a point against a segment's line is GEOS 3.14's: its
  floating-point filter (Ozaki et al.'s error bound, ``3.33e-16`` of the
  products' sum) and, where the filter cannot tell, its double-double
  determinant with GEOS's own double-double addition and multiplication
  (not exact arithmetic: where the two would differ, GEOS's sign is the one
  that counts). GEOS before 3.14 had another filter, which differs where
  the products overflow (coordinates beyond about 1e150); the project needs
  shapely 2.2, whose wheels carry GEOS 3.14. GEOS built with fused
  multiply-adds (not the x86-64 wheels) could round its double-double
  otherwise;
- a pair meets unless the ends of one lie strictly on one side of the
  other's line (either way round); when all four orientations are zero it
  is collinear and meets if the boxes of the ends overlap; a pair that
  meets is harmless only when it meets in one point that is an end of
  both (a shared vertex): then it is fine between neighbours, and between
  the first and last segments at the ring's start; anything else (a
  proper crossing, a vertex on the other segment, an overlap) is not
  simple. No intersection point is computed: GEOS's point of a proper
  crossing can never be an end of both segments, so the verdict does not
  depend on it.

The pairs are found as the noder finds them, over monotone chains, which is
what makes the test cheap: a frame of 180 distinct vertices has about a
dozen chains. Neighbours are tested only where a chain ends and the next
begins; two chains whose boxes meet are searched only along the runs of
their segments inside the overlap of the boxes (a binary search each way,
since a chain is monotone in x and in y), and in x order within those. The
first version swept all segments sorted by the left sides of their boxes:
2.5 times slower than this, and slower than GEOS, for the sort and the
unpredictable branches of about 900 box pairs in x per frame, of which only
the neighbours met in y.

Written plain and compiled at import by :func:`growmorph._jit.kernel`.
"""

import numpy as np

from ._jit import kernel
from ._paths_kernel import planar_frames

__all__ = ["COLLAPSED", "NOT_FINITE", "NOT_SIMPLE", "SIMPLE", "frames_simple_compiled",
           "geos_orientation_compiled", "path_frames_simple_compiled",
           "segments_meet_badly_compiled"]

#: :func:`frames_simple`'s verdicts.
SIMPLE, NOT_SIMPLE, COLLAPSED, NOT_FINITE = 0, 1, 2, 3
#: GEOS's bound on the relative error of its floating-point orientation filter
#: (Ozaki, Bünger, Ogita, Oishi and Rump's, in GEOS since 3.14).
FILTER_ERROR = 3.3306690621773724e-16
#: Dekker's splitter for doubles: 2^27 + 1, as GEOS's double-double type uses it.
SPLIT = 134217729.0


def _sign(x):
    return -1 if x < 0.0 else (1 if x > 0.0 else 0)


_sign_compiled = kernel(_sign)


def _dd_add(hi, lo, yhi, ylo):
    """GEOS's double-double addition (``DD::selfAdd``), in its order of operations."""
    s_ = hi + yhi
    t_ = lo + ylo
    e = s_ - hi
    f = t_ - lo
    s = s_ - e
    t = t_ - f
    s = (yhi - e) + (hi - s)
    t = (ylo - f) + (lo - t)
    e = s + t_
    h_ = s_ + e
    h = e + (s_ - h_)
    e = t + h
    zhi = h_ + e
    return zhi, e + (h_ - zhi)


_dd_add_compiled = kernel(_dd_add)


def _dd_mul(hi, lo, yhi, ylo):
    """GEOS's double-double multiplication (``DD::selfMultiply``), in its order of operations."""
    c_ = SPLIT * hi
    hx = c_ - hi
    c = SPLIT * yhi
    hx = c_ - hx
    tx = hi - hx
    hy = c - yhi
    c_ = hi * yhi
    hy = c - hy
    ty = yhi - hy
    c = ((((hx * hy - c_) + hx * ty) + tx * hy) + tx * ty) + (hi * ylo + lo * yhi)
    zhi = c_ + c
    hx = c_ - zhi
    return zhi, c + hx


_dd_mul_compiled = kernel(_dd_mul)


def geos_orientation(p1x, p1y, p2x, p2y, qx, qy):
    """GEOS's orientation index of ``q`` against the line ``p1 -> p2``: 1 left, -1 right,
    0 on it (``CGAlgorithmsDD::orientationIndex`` of GEOS 3.14: its filter, then
    double-double).

    The filter is Ozaki et al.'s bound, as GEOS 3.14 has it (before, GEOS had a
    Shewchuk-style filter with a bound of ``1e-15`` of the products' sum, which
    gives another sign where the two products overflow to opposite infinities:
    GEOS 3.14's bound is then not a number, its double-double not a number
    either, and the point counts as on the line).
    """
    detleft = (p1x - qx) * (p2y - qy)
    detright = (p1y - qy) * (p2x - qx)
    det = detleft - detright
    if abs(det) >= abs(detleft + detright) * FILTER_ERROR:  # a NaN bound goes on
        return _sign_compiled(det)
    dx1 = _dd_add_compiled(p2x, 0.0, -p1x, 0.0)
    dy1 = _dd_add_compiled(p2y, 0.0, -p1y, 0.0)
    dx2 = _dd_add_compiled(qx, 0.0, -p2x, 0.0)
    dy2 = _dd_add_compiled(qy, 0.0, -p2y, 0.0)
    a = _dd_mul_compiled(dx1[0], dx1[1], dy2[0], dy2[1])
    b = _dd_mul_compiled(dy1[0], dy1[1], dx2[0], dx2[1])
    hi, lo = _dd_add_compiled(a[0], a[1], -b[0], -b[1])
    return _sign_compiled(hi) if hi != 0.0 else _sign_compiled(lo)


geos_orientation_compiled = kernel(geos_orientation)


def _in_box(ax, ay, bx, by, qx, qy):
    """Whether ``q`` lies in the closed box of ``a`` and ``b``."""
    return min(ax, bx) <= qx <= max(ax, bx) and min(ay, by) <= qy <= max(ay, by)


_in_box_compiled = kernel(_in_box)


def segments_meet_badly(p1x, p1y, p2x, p2y, q1x, q1y, q2x, q2y, ends_allowed):
    """Whether segments ``p1 p2`` and ``q1 q2``, whose boxes meet, make a ring not simple.

    ``ends_allowed``: whether meeting in one shared end vertex is allowed
    (neighbours on the ring, or its last segment and its first). Returns 0
    for a harmless pair, 1 where the segments cross, overlap or one ends on
    the other's inside, 2 where they share an end vertex that is not allowed.
    """
    pq1 = geos_orientation_compiled(p1x, p1y, p2x, p2y, q1x, q1y)
    pq2 = geos_orientation_compiled(p1x, p1y, p2x, p2y, q2x, q2y)
    if (pq1 > 0 and pq2 > 0) or (pq1 < 0 and pq2 < 0):
        return 0
    qp1 = geos_orientation_compiled(q1x, q1y, q2x, q2y, p1x, p1y)
    qp2 = geos_orientation_compiled(q1x, q1y, q2x, q2y, p2x, p2y)
    if (qp1 > 0 and qp2 > 0) or (qp1 < 0 and qp2 < 0):
        return 0
    shared = ((p1x == q1x and p1y == q1y) or (p1x == q2x and p1y == q2y)
              or (p2x == q1x and p2y == q1y) or (p2x == q2x and p2y == q2y))
    if pq1 == 0 and pq2 == 0 and qp1 == 0 and qp2 == 0:  # collinear
        q1_in_p = _in_box_compiled(p1x, p1y, p2x, p2y, q1x, q1y)
        q2_in_p = _in_box_compiled(p1x, p1y, p2x, p2y, q2x, q2y)
        p1_in_q = _in_box_compiled(q1x, q1y, q2x, q2y, p1x, p1y)
        p2_in_q = _in_box_compiled(q1x, q1y, q2x, q2y, p2x, p2y)
        if (q1_in_p and q2_in_p) or (p1_in_q and p2_in_q):
            return 1  # one inside the other: an overlap
        # the overlap is one point only where the ends meet and reach no further
        if q1_in_p and p1_in_q:
            single = p1x == q1x and p1y == q1y and not q2_in_p and not p2_in_q
        elif q1_in_p and p2_in_q:
            single = p2x == q1x and p2y == q1y and not q2_in_p and not p1_in_q
        elif q2_in_p and p1_in_q:
            single = p1x == q2x and p1y == q2y and not q1_in_p and not p2_in_q
        elif q2_in_p and p2_in_q:
            single = p2x == q2x and p2y == q2y and not q1_in_p and not p1_in_q
        else:
            return 0  # apart along their common line
        if not single:
            return 1
    elif not shared:
        return 1  # a proper crossing, or an end on the other segment's inside
    return 0 if ends_allowed else 2


segments_meet_badly_compiled = kernel(segments_meet_badly)


def _quadrant(dx, dy):
    """GEOS's quadrant of a direction: 0 (x and y not decreasing), 1 (x decreasing, y
    not), 2 (both decreasing), 3 (y decreasing, x not)."""
    if dx >= 0.0:
        return 0 if dy >= 0.0 else 3
    return 1 if dy >= 0.0 else 2


_quadrant_compiled = kernel(_quadrant)


def _chains(ring, n, starts):
    """Cut the closed ring ``ring[:n + 1]`` into chains of segments of one quadrant
    each, monotone in x and y: chain ``c`` is segments ``starts[c]:starts[c + 1]``.
    Returns the number of chains."""
    k = 0
    last = -1
    for i in range(n):
        q = _quadrant_compiled(ring[i + 1, 0] - ring[i, 0], ring[i + 1, 1] - ring[i, 1])
        if q != last:
            starts[k] = i
            k += 1
            last = q
    starts[k] = n
    return k


_chains_compiled = kernel(_chains)


def _junctions_fine(ring, n, starts, k):
    """Whether the neighbouring segments where one chain ends and the next begins
    meet only at their shared vertex, as GEOS decides it.

    Neighbours inside a chain always do: one quadrant, so they never fold back.
    Of the four orientations of segments ``a b`` and ``b c``, GEOS finds the two
    of ``b`` zero whatever the coordinates; the pair is not collinear, and so
    meets in ``b`` alone, as soon as ``c`` is off the line ``a b`` or ``a`` off the
    line ``b c``. Only a pair with both zero needs the whole test.
    """
    for c in range(k):
        i = starts[c]  # the first segment of chain c, after the last one of chain c - 1
        a = i - 1 if i > 0 else n - 1
        ax, ay = ring[a, 0], ring[a, 1]
        bx, by = ring[i, 0], ring[i, 1]
        cx, cy = ring[i + 1, 0], ring[i + 1, 1]
        if geos_orientation_compiled(ax, ay, bx, by, cx, cy) != 0:
            continue
        if geos_orientation_compiled(bx, by, cx, cy, ax, ay) != 0:
            continue
        if segments_meet_badly_compiled(ax, ay, bx, by, bx, by, cx, cy, True) != 0:
            return False
    return True


_junctions_fine_compiled = kernel(_junctions_fine)


def _first_reaching(ring, a, b, axis, value, upwards, past):
    """The first segment ``i`` in ``a .. b`` of a chain monotone in ``axis`` whose far end
    has reached ``value`` (at least it when the chain goes up in ``axis``, at most it
    when it goes down; beyond it if ``past``), or ``b``."""
    lo, hi = a, b
    while lo < hi:
        mid = (lo + hi) // 2
        v = ring[mid + 1, axis]
        if upwards:
            short = v <= value if past else v < value
        else:
            short = v >= value if past else v > value
        if short:
            lo = mid + 1
        else:
            hi = mid
    return lo


_first_reaching_compiled = kernel(_first_reaching)


def _meeting(ring, starts, c, box):
    """The segments ``lo .. hi`` (ring order) of chain ``c`` that meet ``box`` (x0, x1,
    y0, y1) in x and in y: a run, since the chain is monotone in both."""
    a, b = starts[c], starts[c + 1]
    lo, hi = a, b
    for axis in range(2):
        low, high = box[2 * axis], box[2 * axis + 1]
        upwards = ring[b, axis] >= ring[a, axis]
        # going up, a segment meets from the first whose end reaches ``low`` to the
        # last whose start is at most ``high``; going down, the other way round
        enter = _first_reaching_compiled(ring, a, b, axis, low if upwards else high, upwards,
                                         False)
        # the first segment whose end goes past the box's far side still meets it;
        # the ones after it start beyond
        leave = _first_reaching_compiled(ring, a, b, axis, high if upwards else low, upwards,
                                         True)
        lo, hi = max(lo, enter), min(hi, leave + 1)
    return lo, max(lo, hi)


_meeting_compiled = kernel(_meeting)


def _chain_pair_fine(ring, n, starts, c, d, box):
    """Whether no segment of chain ``c`` meets one of chain ``d`` (but as neighbours), as
    GEOS decides it; ``box``: where the chains' boxes overlap (x0, x1, y0, y1).

    Only the runs of segments that meet the overlap can meet each other; in
    x order (both chains are monotone in x), each segment of the run of ``c``
    meets the segments of the run of ``d`` from the first one reaching it on.
    """
    c0, c1 = _meeting_compiled(ring, starts, c, box)
    d0, d1 = _meeting_compiled(ring, starts, d, box)
    if c0 == c1 or d0 == d1:
        return True
    c_right = ring[starts[c + 1], 0] >= ring[starts[c], 0]
    d_right = ring[starts[d + 1], 0] >= ring[starts[d], 0]
    nd = d1 - d0
    first = 0
    for t in range(c1 - c0):
        i = c0 + t if c_right else c1 - 1 - t
        ax, ay, bx, by = ring[i, 0], ring[i, 1], ring[i + 1, 0], ring[i + 1, 1]
        left, right = min(ax, bx), max(ax, bx)
        ylo, yhi = min(ay, by), max(ay, by)
        while first < nd:
            j = d0 + first if d_right else d1 - 1 - first
            if max(ring[j, 0], ring[j + 1, 0]) >= left:
                break
            first += 1
        for u in range(first, nd):
            j = d0 + u if d_right else d1 - 1 - u
            cx, cy, dx, dy = ring[j, 0], ring[j, 1], ring[j + 1, 0], ring[j + 1, 1]
            if min(cx, dx) > right:
                break
            if max(cy, dy) < ylo or min(cy, dy) > yhi:
                continue
            gap = abs(i - j)
            if gap == 1 or gap == n - 1:  # neighbours: the junctions' test
                continue
            if segments_meet_badly_compiled(ax, ay, bx, by, cx, cy, dx, dy, False) != 0:
                return False
    return True


_chain_pair_fine_compiled = kernel(_chain_pair_fine)


def _ring_simple(ring, n, starts, boxes):
    """Whether the closed ring ``ring[:n + 1]`` (no repeated consecutive vertices, at
    least three) is simple for GEOS; ``starts``, ``boxes``: scratch."""
    k = _chains_compiled(ring, n, starts)
    if not _junctions_fine_compiled(ring, n, starts, k):
        return False
    for c in range(k):  # a chain's box is the box of its ends: it is monotone
        p, q = starts[c], starts[c + 1]
        boxes[c, 0], boxes[c, 1] = min(ring[p, 0], ring[q, 0]), max(ring[p, 0], ring[q, 0])
        boxes[c, 2], boxes[c, 3] = min(ring[p, 1], ring[q, 1]), max(ring[p, 1], ring[q, 1])
    overlap = np.empty(4)
    for c in range(k):
        for d in range(c + 1, k):
            overlap[0], overlap[1] = max(boxes[c, 0], boxes[d, 0]), min(boxes[c, 1], boxes[d, 1])
            overlap[2], overlap[3] = max(boxes[c, 2], boxes[d, 2]), min(boxes[c, 3], boxes[d, 3])
            if overlap[0] > overlap[1] or overlap[2] > overlap[3]:
                continue
            if not _chain_pair_fine_compiled(ring, n, starts, c, d, overlap):
                return False
    return True


_ring_simple_compiled = kernel(_ring_simple)


def frames_simple(frames):
    """GEOS's verdict on every frame of ``(T, M, 2)`` ``frames``, each one ring after
    dropping repeated consecutive vertices (cyclically): ``(T,)`` int, :data:`SIMPLE`,
    :data:`NOT_SIMPLE`, :data:`COLLAPSED` (fewer than three distinct vertices
    left) or :data:`NOT_FINITE` (a coordinate that is no finite number)."""
    nt, m = frames.shape[0], frames.shape[1]
    out = np.zeros(nt, np.int64)
    ring = np.empty((m + 1, 2))
    starts = np.empty(m + 1, np.int64)
    boxes = np.empty((m, 4))
    for f in range(nt):
        n = 0
        finite = True
        for j in range(m):
            x, y = frames[f, j, 0], frames[f, j, 1]
            finite = finite and np.isfinite(x) and np.isfinite(y)
            if x != frames[f, j - 1, 0] or y != frames[f, j - 1, 1]:  # j - 1 = -1: the last
                ring[n, 0], ring[n, 1] = x, y
                n += 1
        if not finite:
            out[f] = NOT_FINITE
        elif n < 3:
            out[f] = COLLAPSED
        else:
            ring[n, 0], ring[n, 1] = ring[0, 0], ring[0, 1]
            out[f] = SIMPLE if _ring_simple_compiled(ring, n, starts, boxes) else NOT_SIMPLE
    return out


frames_simple_compiled = kernel(frames_simple)


def path_frames_simple(ts, times, points, counts):
    """:func:`frames_simple` of the frames of linear 2D vertex paths at the sorted ``ts``
    (:func:`growmorph._paths_kernel.planar_frames`' numbers): one compiled call per
    chunk of frames, where the certificate's two threads each hand the GIL back and
    forth at every call."""
    out = np.empty((len(ts), times.shape[0], 2))
    return frames_simple_compiled(planar_frames(ts, times, points, counts, out))


path_frames_simple_compiled = kernel(path_frames_simple)
