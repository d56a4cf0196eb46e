"""Ship a study's chunks to an executor and stream the rows back.

Any :class:`concurrent.futures.Executor` runs a study: a
:class:`~concurrent.futures.ProcessPoolExecutor`, a Dask
``distributed.Client(...).get_executor()``, Ray's executor. This module only
uses ``submit`` and the futures it returns, so the engine does the
scheduling, the data transfer and (for Dask) the rescheduling of tasks whose
worker died; what is left here is what no engine can know:

- **Chunks, not rows.** A task is a few pairs with all their methods
  (:class:`~growmorph.study.rows.Chunk`): a pair ships once, and a task
  lasts long enough (~ a second) that the engine's overhead per task
  (a millisecond or so) disappears.
- **A bounded window.** At most ``pending`` tasks are in flight, so a study
  of 100k pairs does not load them all into the scheduler at once, and the
  rows stream back while the rest is still queued.
- **Failed tasks are retried, then marked.** A failed task (a worker killed,
  a broken process pool, an engine error) is split into one task per pair;
  those run one at a time, alone, so that a pair that kills its worker is
  found without blaming the pairs that happened to share the pool with it.
  A pair whose task fails alone more than ``retries`` times gets rows with
  status ``"task failed: <error class>"``: the study goes on and a resume
  runs them again. When :data:`GIVE_UP_AFTER` pairs in a row fail so, the
  engine is down: the rows left are marked at once.
"""

import math
from collections import deque
from concurrent.futures import FIRST_COMPLETED, wait

from .rows import Chunk, label_of, run_chunk

__all__ = ["FAILED", "GIVE_UP_AFTER", "ROWS_PER_TASK", "failed_rows", "plan_chunks",
           "slots_of", "stream_rows"]

#: Rows a task aims at: a few seconds of work at most, a few ms of overhead.
ROWS_PER_TASK = 32
#: Tasks per worker slot at least, when the study is large enough: the last
#: tasks then finish close together, and the progress bar moves.
TASKS_PER_SLOT = 4
#: Worker slots assumed for an executor that does not say how many it has.
DEFAULT_SLOTS = 8
#: Prefix of the status of rows whose task failed (not a result: resumes run them again).
FAILED = "task failed: "
#: Pairs marked failed in a row, with no task coming back between them, after
#: which the engine itself is taken to be down (a lost scheduler): the rest of
#: the study is marked at once instead of tried pair by pair.
GIVE_UP_AFTER = 3


def slots_of(executor) -> int:
    """How many tasks ``executor`` runs at once, as far as it tells.

    Process and thread pools say ``_max_workers``; a Dask executor's client
    counts its workers' threads. Others (Ray's) get :data:`DEFAULT_SLOTS`,
    which only sizes the chunks and the window, never the results.
    """
    n = getattr(executor, "_max_workers", None)
    client = getattr(executor, "_client", None)
    if n is None and client is not None and hasattr(client, "nthreads"):
        try:
            n = sum(client.nthreads().values())
        except Exception:  # a client that cannot answer now: keep the default
            n = None
    return int(n) if n else DEFAULT_SLOTS


def plan_chunks(work, methods, frames, groups, chunk_size=None, slots=1) -> list:
    """Cut the work into chunks of whole pairs.

    Parameters
    ----------
    work : list of (pair_index, name, source, target, method_indices)
        The pairs with rows still to run, and which of ``methods`` they need.
    methods : tuple of (name, options)
    frames : int
    groups : tuple of str
    chunk_size : int, optional
        Pairs per chunk. Default: about :data:`ROWS_PER_TASK` rows, but small
        enough to give every slot :data:`TASKS_PER_SLOT` chunks.
    slots : int
        Tasks the executor runs at once.
    """
    if not work:
        return []
    if chunk_size is None:
        by_rows = math.ceil(ROWS_PER_TASK / max(len(methods), 1))
        by_balance = math.ceil(len(work) / (TASKS_PER_SLOT * max(slots, 1)))
        chunk_size = max(1, min(by_rows, by_balance))
    return [Chunk(tuple(work[i:i + chunk_size]), tuple(methods), frames, tuple(groups))
            for i in range(0, len(work), chunk_size)]


def failed_rows(chunk: Chunk, err: BaseException) -> list:
    """The rows of a chunk whose task failed: named, marked, without metrics."""
    status = FAILED + type(err).__name__
    return [((pair_index, k), {"pair": name, "method": label_of(*chunk.methods[k]),
                               "status": status})
            for pair_index, name, _, _, method_indices in chunk.items for k in method_indices]


class _Pool:
    """The executor, renewed when it breaks if ``renew`` can make another."""

    def __init__(self, executor, renew=None):
        self.executor = executor
        self.renew = renew

    def submit(self, chunk):
        try:
            return self.executor.submit(run_chunk, chunk)
        except Exception:
            # A broken process pool refuses new work: make a fresh one, once.
            if self.renew is None:
                raise
            self.executor.shutdown(wait=False, cancel_futures=True)
            self.executor = self.renew()
            return self.executor.submit(run_chunk, chunk)


def stream_rows(chunks, executor=None, *, renew=None, retries=1, pending=None):
    """Run the chunks; yield each finished chunk's ``[(key, row), ...]``.

    Parameters
    ----------
    chunks : list of Chunk
    executor : concurrent.futures.Executor, optional
        Default: run the chunks here, one after another.
    renew : callable, optional
        Makes a new executor when ``executor`` breaks (a process pool that
        lost a process refuses all work); without it, or when the new one
        refuses too, the rows not yet run are marked failed.
    retries : int
        Times a pair's task may fail alone and be tried again.
    pending : int, optional
        Tasks in flight at most (default: twice the executor's slots).

    Yields
    ------
    list of ((pair_index, method_index), row)
        In the order the chunks finish.
    """
    if executor is None:
        for chunk in chunks:
            yield run_chunk(chunk)
        return
    pool = _Pool(executor, renew)
    pending = pending or 2 * slots_of(executor)
    queue = deque(chunks)
    suspects = deque()  # one-pair chunks whose task failed: each runs alone
    strikes = {}  # pair index -> failures while running alone
    running = {}  # future -> (chunk, whether it runs alone)
    given_up = 0  # pairs marked failed since the last task that came back
    try:
        while queue or suspects or running:
            try:
                if suspects and not running:
                    chunk = suspects.popleft()
                    running[pool.submit(chunk)] = (chunk, True)
                while not suspects and queue and len(running) < pending:
                    chunk = queue.popleft()
                    running[pool.submit(chunk)] = (chunk, False)
            except Exception as err:  # the executor takes no more work
                yield from _finish_refused(err, chunk, queue, suspects, running)
                return
            done, _ = wait(list(running), return_when=FIRST_COMPLETED)
            for future in done:
                chunk, alone = running.pop(future)
                try:
                    rows = future.result()
                except Exception as err:
                    if not alone:  # any task of the pool may have broken it: suspect each pair
                        suspects.extend(chunk.split())
                        continue
                    pair_index = chunk.items[0][0]
                    strikes[pair_index] = strikes.get(pair_index, 0) + 1
                    if strikes[pair_index] <= retries:
                        suspects.append(chunk.split()[0])
                        continue
                    yield failed_rows(chunk, err)
                    given_up += 1
                    if given_up >= GIVE_UP_AFTER:  # the engine fails, not the pairs
                        yield from _finish_refused(err, None, queue, suspects, running)
                        return
                    continue
                given_up = 0
                yield rows
    finally:
        for future in running:
            future.cancel()


def _finish_refused(err, chunk, queue, suspects, running):
    """The executor refuses work: collect what is in flight, mark the rest failed."""
    for future in list(running):
        done_chunk, _ = running.pop(future)
        try:
            yield future.result()
        except Exception as lost:
            yield failed_rows(done_chunk, lost)
    for rest in (chunk, *suspects, *queue):
        if rest is not None:
            yield failed_rows(rest, err)
