"""Perimeter and half-line paths of a part as one compiled loop (see :mod:`.growing`).

:func:`level_walks` is the walk of :mod:`.growing` (its notes give the
levels and the three cases of the thesis): the moving vertices in C1
order, each a path from its C0 level up to its C1 level through every
level between, padded with its last knot. The numbers are those of the
numpy code it replaced, bit for bit: gathers of the chains' points, and
for half-line the midpoints ``0.5 * (p + q)`` of the two vertices of a
level. As a dozen numpy calls this cost tens of microseconds per part for a
few hundred numbers.

Functions are written plain and compiled at import by
:func:`growmorph._jit.kernel` (``NUMBA_DISABLE_JIT=1`` runs them as Python).
"""

import numpy as np

from .._jit import kernel

__all__ = ["level_walks_compiled"]


def level_walks(c1, c0, through_midpoints):
    """(points (n, K, 2), counts (n,)) of the perimeter or half-line paths of a part.

    Parameters
    ----------
    c1, c0 : (n1 + 2, 2) and (n0 + 2, 2) float64
    through_midpoints : bool
        Half-line: the knots between a path's ends are the midpoints of the
        two vertices of their level.
    """
    n1, n0 = c1.shape[0] - 2, c0.shape[0] - 2
    d1, d0 = (n1 + 1) // 2, (n0 + 1) // 2
    half = max(d0, d1)
    # per side: the C1 level d and the C0 level e of its vertices, shallow first
    d_side = np.empty(half, np.int64)
    e_side = np.empty(half, np.int64)
    for k in range(half):
        if d0 >= d1:
            e_side[k] = k + 1
            d_side[k] = max(k + 1 - (d0 - d1), min(1, d1))
        else:
            d_side[k] = k + 1
            e_side[k] = max(k + 1 - (d1 - d0), 0)
    # one vertex for the innermost pair when both chains have a middle vertex
    merged = half > 0 and n1 % 2 == 1 and n0 % 2 == 1
    n = 2 * half - 1 if merged else 2 * half
    side = np.empty(n, np.int64)
    d = np.empty(n, np.int64)
    e = np.empty(n, np.int64)
    for i in range(n):
        if i < half:
            side[i], d[i], e[i] = 0, d_side[i], e_side[i]
        else:
            k = 2 * half - 1 - (i + 1 if merged else i)  # side 1 runs deep to shallow
            side[i], d[i], e[i] = 1, d_side[k], e_side[k]
    if n == 0:
        return np.zeros((0, 2, 2)), np.zeros(0, np.int64)
    # points per side at levels -d0 .. d1: C0 then C1, level 0 the intersection vertex
    width = d0 + d1 + 1
    table = np.empty((2 * width, 2))
    for t in range(width):
        for c in range(2):
            if t < d0:
                table[t, c] = c0[d0 - t, c]
                table[width + t, c] = c0[n0 + 1 - d0 + t, c]
            else:
                table[t, c] = c1[t - d0, c]
                table[width + t, c] = c1[n1 + 1 - (t - d0), c]
    counts = np.empty(n, np.int64)
    k_max = 0
    for i in range(n):
        counts[i] = d[i] + e[i] + 1
        k_max = max(k_max, counts[i])
    walk = np.empty((n, k_max, 2))
    for i in range(n):
        for q in range(k_max):
            level = min(q - e[i], d[i]) + d0
            inner = through_midpoints and 0 < q < counts[i] - 1
            for c in range(2):
                if inner:
                    walk[i, q, c] = 0.5 * (table[level, c] + table[width + level, c])
                else:
                    walk[i, q, c] = table[level + side[i] * width, c]
    return walk, counts


level_walks_compiled = kernel(level_walks)
