"""One row of a study: morph one pair with one method and measure it.

A chunk of pairs is the unit of work shipped to a worker (a process, a Dask
worker, a Ray actor): :func:`run_chunk` measures every (pair, method) of the
chunk in the worker and returns the rows. Everything here is a plain
module-level function of picklable arguments, so any
:class:`concurrent.futures.Executor` can run it.
"""

import time
from dataclasses import dataclass

from ..api import morph
from ..errors import GrowmorphError
from ..morphs import PathMorph
from . import metrics as M

__all__ = ["Chunk", "is_final", "label_of", "measure_row", "run_chunk"]


def label_of(method, options) -> str:
    """The ``method`` column of a row: ``name`` or ``name(key=value,...)``."""
    if not options:
        return method
    return method + "(" + ",".join(f"{k}={v}" for k, v in sorted(options.items())) + ")"


def measure_row(name, source, target, method, options, frames, groups) -> dict:
    """Morph one pair with one method; the row of the metrics in ``groups``.

    A :class:`~growmorph.GrowmorphError` (the method refused the pair) and
    any other exception (a bug met on this pair) both become the row's
    ``status``, the error's class name, with empty metrics: one bad pair
    never stops a study. Only ``"ok"`` rows and rows whose status names a
    growmorph error are final; the others are run again on resume.
    """
    row = {"pair": name, "method": label_of(method, options), "status": "ok"}
    t0 = time.perf_counter()
    try:
        m = morph(source, target, method=method, **options)
        m.frames(frames)
        row["seconds"] = time.perf_counter() - t0
        row["vertices"] = m.n_vertices
        _measure(row, m, frames, groups)
    except Exception as err:  # a row records its failure and the study goes on
        row = {"pair": row["pair"], "method": row["method"], "status": type(err).__name__,
               "seconds": time.perf_counter() - t0}
    return row


def _measure(row, m, frames, groups):
    if "crossings" in groups:
        row["crossing_frames"], row["crossing_share"] = M.crossing_share(m, frames)
    if "invalid" in groups:
        row["invalid_frames"], row["invalid_share"] = M.invalid_share(m, frames)
    if "first_crossing" in groups:
        row["first_crossing_t"] = (M.first_crossing_time(m) if isinstance(m, PathMorph)
                                   else None)
    if "area" in groups:
        a = M.area_curve(m)
        row["min_area_ratio"], row["area_monotonic"] = a["min_area_ratio"], a["monotonic"]
    if "travel" in groups:
        row["travel"] = M.travel(m)
    if "turning" in groups:
        row["turning_distortion"] = M.turning_distortion(m)
    if "edges" in groups:
        row["edge_length_distortion"] = M.edge_length_distortion(m)
    if "endpoints" in groups:
        row["endpoint_error"] = M.endpoint_error(m)
    if "containment" in groups:
        row.update(M.growth_containment(m, frames))


def is_final(status: str) -> bool:
    """Whether a row's status is a result that running it again would repeat.

    ``"ok"`` and the growmorph errors (the method refused the pair) are;
    a bug's exception or a lost task (``"lost: ..."``) are not.
    """
    return status == "ok" or status in _growmorph_error_names()


def _growmorph_error_names():
    def below(cls):
        for sub in cls.__subclasses__():
            yield sub.__name__
            yield from below(sub)

    return {GrowmorphError.__name__, *below(GrowmorphError)}


@dataclass(frozen=True)
class Chunk:
    """Work for one task: some pairs, each with the methods still to run on it.

    ``items`` holds ``(pair_index, name, source, target, method_indices)``;
    ``attempt`` counts the tries (it also makes a retried chunk a new task
    for engines that key tasks on their arguments, like Dask).
    """

    items: tuple
    methods: tuple
    frames: int
    groups: tuple
    attempt: int = 0

    @property
    def n_rows(self) -> int:
        return sum(len(item[4]) for item in self.items)

    def keys(self):
        """The ``(pair_index, method_index)`` of each row, in the order they are run."""
        return [(item[0], k) for item in self.items for k in item[4]]

    def split(self):
        """One chunk per pair, a try later: a retry that isolates a pair that kills workers."""
        return [Chunk((item,), self.methods, self.frames, self.groups, self.attempt + 1)
                for item in self.items]


def run_chunk(chunk: Chunk) -> list:
    """Measure every row of ``chunk``: ``[((pair_index, method_index), row), ...]``."""
    out = []
    for pair_index, name, source, target, method_indices in chunk.items:
        for k in method_indices:
            method, options = chunk.methods[k]
            out.append(((pair_index, k), measure_row(name, source, target, method, options,
                                                    chunk.frames, chunk.groups)))
    return out
