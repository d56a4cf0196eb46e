"""Compiled loops: numba's ``njit`` with the settings every growmorph kernel shares.

Why compiled loops at all: the per-morph work of the certificate, the
geodesic growth and the frame evaluation is made of many small pieces
(a piece of motion against an edge, a few points against a few edges),
where each numpy call costs microseconds of overhead for nanoseconds of
arithmetic. A loop compiled by numba does the same arithmetic without the
calls. Kernels are written as plain functions over numpy arrays and
wrapped by :func:`kernel`; the code that calls them stays numpy.

The settings, and why:

- ``cache=True``: compiled once per machine and kept next to the module
  (or in the user's cache folder when that is read-only); later processes
  load the machine code in milliseconds.
- ``error_model="numpy"``: a division by zero gives ``inf`` or ``nan`` as
  in numpy instead of raising, so a kernel can mirror a numpy expression
  and give the same numbers, bit for bit (no ``fastmath`` either: IEEE
  arithmetic in the written order).
- ``nogil=True``: the editor computes off the UI thread.

``NUMBA_DISABLE_JIT=1`` in the environment runs every kernel as the plain
Python it is written in (slow, but traceable: mutation testing and
debugging use it).
"""

import numba

__all__ = ["kernel"]


def kernel(fn):
    """``fn`` compiled with growmorph's settings (see the module notes)."""
    return numba.njit(cache=True, nogil=True, error_model="numpy")(fn)
