"""Room for more: the one helper compiled loops use when they fill arrays of unknown length.

A loop that collects items (crossings, contacts) starts with a small array
and, when it is full, continues in a copy twice as large. Written plain and
compiled at import by :func:`growmorph._jit.kernel`.
"""

import numpy as np

from ._jit import kernel

__all__ = ["grown_compiled"]


def grown(values, n, cap):
    """A copy of ``values[:n]`` with room for ``cap`` items, of the same dtype."""
    out = np.empty(cap, values.dtype)
    out[:n] = values[:n]
    return out


grown_compiled = kernel(grown)
