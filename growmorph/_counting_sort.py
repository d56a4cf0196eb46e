"""A stable counting sort of indices by small integer keys, as a compiled loop.

The arrangement groups half-edges by their tail vertex, the certificate
groups contacts by their vertex: both are keys in ``0 .. count - 1`` with
few items per key, where a counting sort is one pass and a comparison sort
is ``n log n``. Written plain and compiled at import by
:func:`growmorph._jit.kernel`.
"""

import numpy as np

from ._jit import kernel

__all__ = ["bucket_order_compiled"]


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
