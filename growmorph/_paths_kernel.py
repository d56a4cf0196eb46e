"""Linear evaluation of vertex paths as compiled loops (see :mod:`growmorph.paths`).

:meth:`growmorph.paths.VertexPaths.evaluate` explains the motion; this
module is its linear arithmetic as one pass over the sorted frames. A frame
costs each vertex a comparison and a multiply-add: the vertex keeps its
current motion (start time ``T0``, point ``P0``, velocity ``V``) and the
time of its next knot, and recomputes the motion only when a knot passes.
As numpy calls the same work needed a table of every knot's motion, a
histogram of the knots passed per frame and gathers from the table, each a
pass over a frame-sized array.

The numbers are those of the numpy code these loops replaced, bit for bit
(tests pin them):

- the motion once ``s`` knots have passed: at rest at the first point
  (``V = 0``) while none has, then ``P0 = points[s - 1]`` and
  ``V = (points[s] - points[s - 1]) / h`` per coordinate with ``h`` the
  time to the next knot, ``V = 0`` where ``h`` is not positive (a segment
  of no duration) and once the path's ``count`` knots have all passed
  (the padding after them is never read);
- a position is ``P0 + (t - T0) * V``: exactly the knot at ``t = T0`` and
  exactly still at rest, so stacked vertices with shared knots coincide;
- 2D paths were evaluated as complex numbers, and numpy's product of a
  complex and a real number is the complex product with ``dt + 0j``:
  ``x dt - y 0`` and ``x 0 + y dt``, which differ from ``x dt`` and
  ``y dt`` in the sign of a zero, and where a velocity is infinite or NaN
  (the other coordinate turns NaN too). :func:`planar_frames` keeps that
  arithmetic; :func:`spatial_frames` is per coordinate, for any D. Each
  product is rounded on its own, as numpy's baseline loop does, so the
  bits are the same on every machine. numpy's SIMD loop (x86 from AVX2 on)
  fuses ``x dt - y 0`` into one rounding: where ``x dt`` underflows to
  ``-0`` and ``y 0`` is ``-0`` it gives ``-0`` where this gives ``+0``,
  a difference that ``+ x0`` keeps where ``x0`` is ``-0``: the one case
  where the old numbers depended on the machine.

A knot has passed at a frame when the frame's time is at or after it.
Knot times do not decrease along a path; a path whose times do (or hold a
NaN: outside the contract) has its knots counted one by one at every frame,
as the numpy code counted them. A NaN frame (sorted last) is NaN for every
vertex whatever knots count as passed, since ``t - T0`` is NaN.

The 2D loop is written for its two coordinates and the general one for D:
with the coordinates in an inner loop, the 2D case ran at half the speed.
Functions are written plain and compiled at import by
:func:`growmorph._jit.kernel` (``NUMBA_DISABLE_JIT=1`` runs them as Python).
"""

import numpy as np

from ._jit import kernel

__all__ = ["planar_frames", "spatial_frames"]


def _ordered(times, counts):
    """(M,) bool: the path's knot times never decrease (False for a NaN among them)."""
    m = times.shape[0]
    ordered = np.ones(m, np.bool_)
    for r in range(m):
        for j in range(counts[r] - 1):
            if not times[r, j] <= times[r, j + 1]:
                ordered[r] = False
    return ordered


ordered_rows = kernel(_ordered)


def _advance(times, count, row, passed, ordered, t):
    """``(knots passed, next knot time)`` of path ``row`` (``count`` knots) at ``t``.

    An ordered path walks on from the ``passed`` knots it had (frames come
    in order); the next knot time is ``inf`` once all have passed. Another
    path recounts its knots and gives ``-inf``, so that it is recounted at
    the next frame too.
    """
    if not ordered:
        n = 0
        for j in range(count):
            if times[row, j] <= t:
                n += 1
        return n, -np.inf
    while passed < count and times[row, passed] <= t:
        passed += 1
    return passed, times[row, passed] if passed < count else np.inf


advance = kernel(_advance)


def _planar_frames(ts, times, points, counts, out):
    """Fill ``out (T, M, 2)`` with the linear positions of 2D paths at the sorted ``ts``.

    ``times (M, K)`` and ``points (M, K, 2)`` are the padded paths with
    ``counts (M,)`` knots each (the padding is never read); ``ts`` is
    sorted with NaN last, as ``np.sort`` leaves it.
    """
    m = times.shape[0]
    ordered = ordered_rows(times, counts)
    passed = np.zeros(m, np.int64)
    upcoming = np.empty(m)  # the time the next knot passes
    motion = np.zeros((m, 5))  # T0, P0 (x, y), V (x, y): at rest before the first knot
    for r in range(m):
        upcoming[r] = times[r, 0] if ordered[r] else -np.inf
        motion[r, 0] = times[r, 0]
        motion[r, 1] = points[r, 0, 0]
        motion[r, 2] = points[r, 0, 1]
    for i in range(ts.shape[0]):
        t = ts[i]
        for r in range(m):
            if upcoming[r] <= t:
                s, upcoming[r] = advance(times, counts[r], r, passed[r], ordered[r], t)
                if s != passed[r]:
                    passed[r] = s
                    j = max(s - 1, 0)  # the knot the motion leaves from
                    h = times[r, j + 1] - times[r, j] if 0 < s < counts[r] else 0.0
                    motion[r, 0] = times[r, j]
                    motion[r, 1] = points[r, j, 0]
                    motion[r, 2] = points[r, j, 1]
                    motion[r, 3] = (points[r, j + 1, 0] - points[r, j, 0]) / h if h > 0 else 0.0
                    motion[r, 4] = (points[r, j + 1, 1] - points[r, j, 1]) / h if h > 0 else 0.0
            dt = t - motion[r, 0]
            vx, vy = motion[r, 3], motion[r, 4]
            out[i, r, 0] = (vx * dt - vy * 0.0) + motion[r, 1]  # the complex product (see above)
            out[i, r, 1] = (vx * 0.0 + vy * dt) + motion[r, 2]
    return out


planar_frames = kernel(_planar_frames)


def _spatial_frames(ts, times, points, counts, out):
    """:func:`planar_frames` for any D, each coordinate on its own: ``out (T, M, D)``."""
    m, _, d = points.shape
    ordered = ordered_rows(times, counts)
    passed = np.zeros(m, np.int64)
    upcoming = np.empty(m)
    motion = np.zeros((m, 1 + 2 * d))  # T0, P0, V
    for r in range(m):
        upcoming[r] = times[r, 0] if ordered[r] else -np.inf
        motion[r, 0] = times[r, 0]
        for c in range(d):
            motion[r, 1 + c] = points[r, 0, c]
    for i in range(ts.shape[0]):
        t = ts[i]
        for r in range(m):
            if upcoming[r] <= t:
                s, upcoming[r] = advance(times, counts[r], r, passed[r], ordered[r], t)
                if s != passed[r]:
                    passed[r] = s
                    j = max(s - 1, 0)
                    h = times[r, j + 1] - times[r, j] if 0 < s < counts[r] else 0.0
                    motion[r, 0] = times[r, j]
                    for c in range(d):  # (no next knot to read once all have passed: h = 0)
                        motion[r, 1 + c] = points[r, j, c]
                        motion[r, 1 + d + c] = ((points[r, j + 1, c] - points[r, j, c]) / h
                                                if h > 0 else 0.0)
            dt = t - motion[r, 0]
            for c in range(d):
                out[i, r, c] = motion[r, 1 + c] + motion[r, 1 + d + c] * dt
    return out


spatial_frames = kernel(_spatial_frames)
