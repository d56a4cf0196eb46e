"""Compiled loops: numba's ``njit`` with the settings every growmorph kernel shares.

Why compiled loops at all: the per-morph work of the certificate, the
geodesic growth and the frame evaluation is made of many small pieces
(a piece of motion against an edge, a few points against a few edges),
where each numpy call costs microseconds of overhead for nanoseconds of
arithmetic. A loop compiled by numba does the same arithmetic without the
calls. Kernels are written as plain functions over numpy arrays and
wrapped at module level, ``name_compiled = kernel(name)``; the code that
calls them stays numpy, and a kernel calls other kernels by their compiled
names. Plain functions, not decorated ones, because mutation testing
(``benchmarks/mutation_score.py``) mutates only undecorated functions and
runs them as Python.

The settings, and why:

- ``cache=True``: compiled once per machine (and again after the module's
  source changes) and kept next to the module, or in the user's cache
  folder when that is read-only; later processes load the machine code (a
  few tenths of a second for all kernels a morph meets).
- ``error_model="numpy"``: a division by zero gives ``inf`` or ``nan`` as
  in numpy instead of raising, so a kernel can mirror a numpy expression
  and give the same numbers, bit for bit (no ``fastmath`` either: IEEE
  arithmetic in the written order).
- ``nogil=True``: the editor computes off the UI thread.

``NUMBA_DISABLE_JIT=1`` in the environment runs every kernel as the plain
Python it is written in (slow, but traceable: mutation testing and
debugging use it).

The first run on a machine compiles every kernel it meets (about a minute
for a whole morph and its exports on two cores); the command line and the
editor say so once (:func:`announce_compiling`) rather than sit silent.
"""

import sys

import numba
from numba.core import event
from numba.core.cpu_options import ParallelOptions

__all__ = ["PRANGE_ONLY", "announce_compiling", "kernel", "parallel_kernel"]

COMPILING = ("growmorph: compiling its fast loops for this machine; this happens once "
             "and can take a minute")


def kernel(fn):
    """``fn`` compiled with growmorph's settings (see the module notes)."""
    return numba.njit(cache=True, nogil=True, error_model="numpy")(fn)


def parallel_kernel(fn):
    """``fn`` compiled as :func:`kernel` does, with its ``numba.prange`` loops run on
    numba's threads (see :mod:`growmorph._parallel_certificate` for the one use and
    the threading layer it needs)."""
    # an options object, not the dict: numba empties a dict it is given as it reads it,
    # so the next compilation (another kernel, another signature) would get every
    # conversion
    return numba.njit(cache=True, nogil=True, error_model="numpy",
                      parallel=ParallelOptions(dict(PRANGE_ONLY)))(fn)


#: Only the ``prange`` loops run on numba's threads: its other conversions
#: (array expressions, slice assignments, reductions) would make every small
#: array statement a parallel loop of its own, each a hand-over of its own.
PRANGE_ONLY = {"prange": True, "comprehension": False, "reduction": False,
               "inplace_binop": False, "setitem": False, "numpy": False, "stencil": False,
               "fusion": False}


class _FirstCompile(event.Listener):
    """Writes ``message`` to ``stream`` when the first compilation of this process starts."""

    def __init__(self, stream, message):
        self.stream, self.message, self.said = stream, message, False

    def on_start(self, ev):
        if not self.said:
            self.said = True
            # standard error as it is now (a test harness swaps it); a closed or broken
            # stream loses the notice, never the compilation
            stream = self.stream if self.stream is not None else sys.stderr
            try:
                print(self.message, file=stream, flush=True)
            except (OSError, ValueError):
                pass

    def on_end(self, ev):
        pass


_announcer = None


def announce_compiling(stream=None, message: str = COMPILING):
    """Say once per process, on ``stream`` (standard error by default), that kernels
    are being compiled.

    Kernels found in the cache load without compiling, so a warm machine
    never sees the line. Calling again changes where and what it says, if it
    has not spoken yet; it returns the one listener.
    """
    global _announcer
    if _announcer is None:
        _announcer = _FirstCompile(stream, message)
        event.register("numba:compile", _announcer)
    _announcer.stream = stream  # None: standard error when it speaks
    _announcer.message = message
    return _announcer
