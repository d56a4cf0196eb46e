"""The certificate of a one-ring linear morph on two cores, in one compiled call.

:func:`growmorph.validity` has two halves, the exact crossing search and
the test of the sampled frames (:mod:`growmorph.certificate`). Here they run
side by side on two of numba's threads (``numba.prange`` over two lanes):
the search on one lane, the frames in chunks of :data:`CHUNK` on the other,
which stops at its first failing frame. Both lanes are the serial kernels
(:func:`growmorph._certificate_kernels.first_crossings`,
:func:`growmorph._ring_simplicity.path_frames_simple`), so the answer is the
one thread's, and tests pin it.

Why not Python threads (:mod:`growmorph._first_failure`, still the way for
several rings, cubic paths, and where this cannot run): their hand-overs
through the GIL and the operating system cost 0.2-0.4 ms a morph at the
dev corpus's median, a fifth of the certificate. Why not a finer split, so
that the frames' lane, which finishes first (the search is about two thirds
of the work), takes a share of the search? Two were measured, with the same
answers, and left:

- every step cut in two, one parallel loop each (the pieces, the sweep in
  blocks, the looks after contacts, the frames in rounds): each loop costs
  40-60 us where it runs, and the whole was slower than this split;
- one parallel loop whose lanes claim the steps as tasks from shared atomic
  counters (the sweep in 16 blocks; a lane waits only for a task the other
  is running): the same time as this split, within 5 % either way by size.
  Two lanes doing the same work each run about 15 % slower than one alone,
  and the tables the tasks share must be copied out of the step that builds
  them, which eats the rest.

The threading layer. Numba runs ``prange`` on TBB, OpenMP or its own
workqueue, chosen once per process at the first parallel call. The
workqueue is not thread-safe (two threads that enter it at once abort the
process: the editor and studies call the certificate from threads) and it
wakes its workers through the OS (0.13 ms a call here). With GNU's OpenMP,
every process forked after it ran terminates at once (a study's process
pool breaks). TBB is neither, and is a dependency where it has wheels.
So, before any parallel call, :func:`parallel_ready` loads TBB's library
from the environment's ``lib`` folder (pip puts it there, where a virtual
environment's interpreter does not look by itself), checks that numba's TBB
layer imports, and asks numba for TBB alone when the process chose no
layer. Where TBB does not load, nothing parallel runs (numba's default would
pick OpenMP) and the certificate keeps its Python threads. A layer the user
or another library chose is kept; the lanes run on TBB, or on OpenMP from
another vendor than GNU, and never with a single numba thread.
"""

import ctypes
import os
import site
import sys
import threading

import numba
import numpy as np
from numba import prange

from ._certificate_kernels import first_crossings_compiled
from ._jit import parallel_kernel
from ._ring_simplicity import SIMPLE, path_frames_simple_compiled

__all__ = ["CHUNK", "parallel_ready", "ring_certificate_compiled"]

#: Sampled frames per call of the frames' lane: a failure stops the rest.
CHUNK = 25


def ring_certificate(ts, times, points, counts, nxt, prv, eps, scale, slabs):
    """The crossing search and the sampled frames' test of one ring, side by side.

    Takes the sorted inner times ``ts`` and what
    :func:`growmorph._certificate_kernels.first_crossings` takes. Returns
    ``(t_cross, bad, verdict)``: the first crossing's time (``inf`` if
    none), the index in ``ts`` of the first frame that
    :func:`growmorph._ring_simplicity.path_frames_simple` does not call
    simple (-1 if none) and its verdict.
    """
    t_cross = np.full(1, np.inf)
    found = np.full(2, SIMPLE, np.int64)  # the first failing frame, its verdict
    found[0] = -1
    for lane in prange(2):
        if lane == 0:
            t, _, _, _ = first_crossings_compiled(times, points, counts, nxt, prv, eps, scale,
                                                  slabs)
            if len(t):
                t_cross[0] = t.min()
        else:
            for lo in range(0, len(ts), CHUNK):
                verdicts = path_frames_simple_compiled(ts[lo:lo + CHUNK], times, points, counts)
                for i in range(len(verdicts)):
                    if verdicts[i] != SIMPLE:
                        found[0], found[1] = lo + i, verdicts[i]
                        break
                if found[0] >= 0:
                    break
    return t_cross[0], found[0], found[1]


ring_certificate_compiled = parallel_kernel(ring_certificate)


def _lanes(x):
    """Two lanes' work, for :func:`parallel_ready` to start numba's threads."""
    out = np.zeros(2)
    for lane in prange(2):
        out[lane] = x[lane] + 1.0
    return out


_lanes_compiled = parallel_kernel(_lanes)

_ready = None
_ready_lock = threading.Lock()


def parallel_ready() -> bool:
    """Whether :func:`ring_certificate_compiled` may run: numba's threads are up on a
    layer that is thread-safe and survives a fork (see the module notes), and there
    are two of them. The layer is decided once per process, the threads' number
    (``numba.set_num_threads``) at every call."""
    global _ready
    if _ready is None:
        with _ready_lock:
            if _ready is None:
                _ready = _start_threads()
    if not _ready or numba.config.DISABLE_JIT:  # plain Python: the lanes run in turn
        return _ready
    return numba.get_num_threads() > 1


def _start_threads() -> bool:
    if numba.config.DISABLE_JIT:
        return True
    try:  # already up (another library's parallel code): whatever they run on
        return _fork_safe(numba.threading_layer())
    except ValueError:
        pass
    chosen = numba.config.THREADING_LAYER
    if chosen in ("default", "tbb", "safe"):
        if not _tbb_loads():
            return False  # numba's default would start its next choice, GNU's OpenMP
    elif chosen != "omp" or _omp_vendor() in (None, "GNU"):
        return False  # the workqueue, GNU's OpenMP, or a layer numba would pick among some
    if chosen == "default":
        numba.config.THREADING_LAYER = "tbb"
    try:
        _lanes_compiled(np.zeros(2))
    except Exception:  # numba: "No threading layer could be loaded", or TBB's own errors
        return False
    finally:
        numba.config.THREADING_LAYER = chosen
    return _fork_safe(numba.threading_layer())


def _tbb_loads() -> bool:
    """Whether numba's TBB layer imports, TBB's library loaded first from the
    ``lib`` folders where pip's ``tbb`` puts it (the environment's, its base's, the
    user's)."""
    for prefix in dict.fromkeys((sys.prefix, sys.base_prefix, site.getuserbase())):
        for name in ("libtbb.so.12", "libtbb.12.dylib"):
            path = os.path.join(prefix, "lib", name)
            if os.path.exists(path):
                try:
                    ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
                except OSError:
                    pass
    try:
        import numba.np.ufunc.tbbpool  # noqa: F401  (links against TBB's library)
    except ImportError:
        return False
    return True


def _omp_vendor():
    """The OpenMP runtime numba's OpenMP layer would use (``'GNU'``, ``'Intel'``...), or
    None where it does not load; nothing is started."""
    try:
        from numba.np.ufunc import omppool
    except ImportError:
        return None
    return omppool.openmp_vendor


def _fork_safe(layer: str) -> bool:
    """Whether the running layer may carry the lanes: TBB, or OpenMP but GNU's."""
    return layer == "tbb" or (layer == "omp" and _omp_vendor() not in (None, "GNU"))
