"""The first sampled time at which a test fails, found by two threads at once.

The certificate (:func:`growmorph.validity`) has two independent halves: the
exact crossing search, one compiled call, and the test of the sampled
frames, two compiled calls per chunk of frames (evaluating them, and GEOS's
simplicity test compiled). Both release the GIL (numba kernels are compiled
``nogil``), so on a machine with two cores they run side by side: a helper
thread runs the exact search and then joins the calling thread in testing
the frames.

The frames are tested in chunks taken in time order from a shared counter.
Only the first failing frame before the first crossing matters, so a known
bound (the crossing time, or a failing frame already found) makes every
chunk at or after it unnecessary: the threads stop there. The answer is the
one a plain loop over all frames gives, whatever the interleaving: every
chunk that holds a frame before the bound is tested in full.

With one usable core there is no helper: the side job runs first (its bound
then spares the frames after it) and the chunks follow in order.

One-ring linear morphs do not come here where numba's threads can run on
TBB: they run both halves in one compiled call
(:mod:`growmorph._parallel_certificate`, which says why); these threads are
for several rings, cubic paths and processes without TBB.
"""

import os
import threading
from concurrent.futures import ThreadPoolExecutor, wait

import numpy as np

#: Frames per test call: large enough to amortise the call, small enough that
#: two threads share the work and an early failure stops the rest.
CHUNK = 25

#: Seconds the calling thread waits at most for the helper to start.
_START_WAIT = 0.005

__all__ = ["CHUNK", "first_failure", "usable_cores"]

_pool = None
_pool_pid = None
_pool_lock = threading.Lock()


def usable_cores() -> int:
    """Cores this process may run on (its affinity where the system tells it)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _helper():
    """The helper thread's executor, made anew in a forked child (a fork keeps no threads)."""
    global _pool, _pool_pid
    with _pool_lock:
        if _pool is None or _pool_pid != os.getpid():
            _pool = ThreadPoolExecutor(1, thread_name_prefix="growmorph-certificate")
            _pool_pid = os.getpid()
        return _pool


class _Scan:
    """Chunks of ``ts`` handed out in time order, and the first failure found so far."""

    def __init__(self, test, ts, chunk):
        self.test, self.ts, self.chunk = test, ts, chunk
        self.next_start = 0
        self.bound = np.inf  # frames at or after this time need no test
        self.index, self.detail = None, None
        self.lock = threading.Lock()

    def limit(self, t):
        with self.lock:
            self.bound = min(self.bound, t)

    def _take(self):
        """The start of the next chunk to test, or None when none is needed."""
        with self.lock:
            lo = self.next_start
            if lo >= len(self.ts) or self.ts[lo] >= self.bound:
                return None
            self.next_start = lo + self.chunk
            return lo

    def run(self):
        while (lo := self._take()) is not None:
            hit, detail = self.test(self.ts[lo:lo + self.chunk])
            if hit is None:
                continue
            with self.lock:
                k = lo + int(hit)
                if self.index is None or k < self.index:
                    self.index, self.detail = k, detail
                    self.bound = min(self.bound, self.ts[k])


def first_failure(test, ts, side_job=None, chunk: int = CHUNK, threads: int | None = None,
                  check=None):
    """The first time in ``ts`` at which ``test`` fails, before the bound ``side_job`` gives.

    Parameters
    ----------
    test : callable
        ``test(ts_chunk) -> (index, detail)``: the index in the chunk of its
        first failing time and what is wrong there, or ``(None, None)``.
    ts : (T,) increasing float array
    side_job : callable, optional
        Run once, beside the test where a second core is free; returns a
        time (frames at or after it need no test) or None.
    chunk : int
        Times per ``test`` call.
    threads : int, optional
        1 runs everything on the calling thread; default: 2 when this
        process may use more than one core.
    check : callable, optional
        ``check() -> bool``, one more test, run once on the calling thread:
        on one thread first of all (a failure then costs nothing more); on
        two after the calling thread's share of the frames, while the helper
        may still be in the side job. Not before: the helper needs the GIL
        to start, and Python work on the calling thread would hold it up
        (the frames' calls drop it often). True makes the answer
        ``(None, None, None)``, once the helper is done, on one thread or two
        (an error of the side job then does not count: on one thread it
        never runs).

    Returns
    -------
    (side, index, detail)
        What ``side_job`` returned (None without one); the index in ``ts``
        of the first failing time before ``side`` (None if there is none);
        the test's detail for it.
    """
    ts = np.asarray(ts, dtype=np.float64)
    scan = _Scan(test, ts, max(int(chunk), 1))

    def side():
        bound = side_job() if side_job is not None else None
        if bound is not None:
            scan.limit(bound)
        return bound

    if threads is None:
        threads = 2 if usable_cores() > 1 else 1
    if threads > 1 and (side_job is not None or len(ts) > scan.chunk):
        started = threading.Event()

        def helper():
            started.set()
            bound = side()
            scan.run()
            return bound

        job = _helper().submit(helper)
        # Let the helper in first: it needs the GIL to start, and the calling
        # thread's chunks hold it between their compiled calls, which are too
        # short for a waking thread to take it (it started only once the
        # calling thread waited for it, after all its frames). The wait drops
        # the GIL; the timeout only guards against a helper that never comes.
        started.wait(_START_WAIT)
        try:
            scan.run()
            stop = check is not None and check()
        except BaseException:
            scan.limit(-np.inf)  # the helper takes no more frames; this error is the answer
            wait([job])
            raise
        if stop:  # the check's answer, whatever the side job does (as on one thread)
            wait([job])  # no work left behind
            return None, None, None
        bound = job.result()
    else:
        if check is not None and check():
            return None, None, None
        bound = side()
        scan.run()
    if scan.index is not None and bound is not None and ts[scan.index] >= bound:
        return bound, None, None
    return bound, scan.index, scan.detail
