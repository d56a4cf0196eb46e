"""Stable sorts of indices as compiled loops: by small integer keys, and by floats.

The arrangement groups half-edges by their tail vertex, the certificate
groups contacts by their vertex: both are keys in ``0 .. count - 1`` with
few items per key, where a counting sort is one pass and a comparison sort
is ``n log n``. The certificate's sweep orders boxes by their left sides,
floats spread over a known range: a counting sort into as many buckets as
keys, then each bucket in order, is a few passes too (numba's own stable
argsort took 0.3 ms for 6000 keys, a tenth of the whole crossing search).
Written plain and compiled at import by :func:`growmorph._jit.kernel`.
"""

import numpy as np

from ._jit import kernel

__all__ = ["bucket_order_compiled", "float_order_compiled", "sort_run_compiled"]


def bucket_order(keys, count):
    """``(start, order)``: items ``order[start[k]:start[k + 1]]`` have key ``k``, in their order.

    Examples
    --------
    >>> start, order = bucket_order_compiled(np.array([2, 0, 2, 1]), 3)
    >>> start.tolist(), order.tolist()
    ([0, 1, 2, 4], [1, 3, 0, 2])
    """
    n = len(keys)
    start = np.zeros(count + 1, np.int64)
    for i in range(n):
        start[keys[i] + 1] += 1
    for k in range(count):
        start[k + 1] += start[k]
    fill = start[:-1].copy()
    order = np.empty(n, np.int64)
    for i in range(n):
        order[fill[keys[i]]] = i
        fill[keys[i]] += 1
    return start, order


bucket_order_compiled = kernel(bucket_order)


#: Moves per key that a bucket's insertion sort may make before the bucket is
#: sorted by a merge sort instead (keys bunched in one place, far from the
#: rest; equal keys cost no moves).
INSERTION_MOVES = 8


def sort_run(order, first, last, keys):
    """Sort ``order[first:last]`` in place by ``keys[order]``, stable.

    By insertion, or by a merge sort once the insertion has moved items more
    than :data:`INSERTION_MOVES` places each (runs of a few items, or items
    nearly in order, are the common case).
    """
    budget = INSERTION_MOVES * (last - first)
    for j in range(first + 1, last):
        item = order[j]
        h = j
        while h > first and keys[order[h - 1]] > keys[item]:
            order[h] = order[h - 1]
            h -= 1
        order[h] = item
        budget -= j - h
        if budget < 0:  # stable so far: a stable sort of this state is the answer
            run = order[first:last]
            order[first:last] = run[np.argsort(keys[run], kind="mergesort")]
            return


sort_run_compiled = kernel(sort_run)


def float_order(keys):
    """The indices that sort ``keys``, stable: ``np.argsort(keys, kind="stable")``.

    The finite keys are counted into ``len(keys)`` buckets of equal width
    between the smallest and the largest, and each bucket is sorted by
    :func:`sort_run`; infinities and NaN go first (-inf) and last (+inf,
    then NaN), as numpy puts them.

    Examples
    --------
    >>> float_order_compiled(np.array([0.5, -1.0, np.nan, 0.5, 2.0])).tolist()
    [1, 0, 3, 4, 2]
    """
    n = len(keys)
    lo, hi = np.inf, -np.inf
    for i in range(n):
        x = keys[i]
        if np.isfinite(x):
            lo = min(lo, x)
            hi = max(hi, x)
    width = hi - lo
    ids = np.empty(n, np.int64)
    for i in range(n):
        x = keys[i]
        if np.isnan(x):
            ids[i] = n + 2
        elif x == np.inf:
            ids[i] = n + 1
        elif x == -np.inf:
            ids[i] = 0
        else:
            f = (x - lo) / width if width > 0 else 0.0  # in [0, 1]; nan if width overflowed
            ids[i] = 1 + (min(int(f * n), n - 1) if f >= 0 else 0)
    start, order = bucket_order_compiled(ids, n + 3)
    for b in range(1, n + 1):
        sort_run_compiled(order, start[b], start[b + 1], keys)
    return order


float_order_compiled = kernel(float_order)
