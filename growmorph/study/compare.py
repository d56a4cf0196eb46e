"""The study runner: many pairs x many methods -> one table of metrics.

One bad pair never stops a study: its row gets the error's class name as
``status`` and empty metrics. The rows are measured in chunks of pairs
(:mod:`.rows`) by this process, a process pool, or any
:class:`concurrent.futures.Executor` such as a Dask cluster's
(:mod:`.dispatch`); they stream into a checkpoint CSV as they arrive, and a
study resumes from it (:mod:`.checkpoint`).
"""

import csv
import io
import json
import math
from collections import defaultdict, deque
from concurrent.futures import ProcessPoolExecutor
from contextlib import ExitStack
from dataclasses import dataclass, field

import numpy as np

from .._progress import Progress
from ..errors import InvalidOptionError
from ..io.atomic import write_text
from .checkpoint import CheckpointWriter, read_rows
from .dispatch import plan_chunks, slots_of, stream_rows
from .rows import is_final, label_of

__all__ = ["METRICS", "Table", "compare"]

#: Metric groups and the columns they add.
METRICS = {
    "crossings": ("crossing_frames", "crossing_share"),
    "invalid": ("invalid_frames", "invalid_share"),
    "first_crossing": ("first_crossing_t",),
    "area": ("min_area_ratio", "area_monotonic"),
    "travel": ("travel",),
    "turning": ("turning_distortion",),
    "edges": ("edge_length_distortion",),
    "endpoints": ("endpoint_error",),
    "containment": ("core_covered", "vanish_monotonic", "grow_monotonic"),
}
BASE_COLUMNS = ("pair", "method", "status", "vertices", "seconds")


@dataclass
class Table:
    """Rows of a study, one per (pair, method), as dicts with the same keys."""

    rows: list = field(default_factory=list)
    columns: tuple = BASE_COLUMNS

    def __len__(self):
        return len(self.rows)

    def __iter__(self):
        return iter(self.rows)

    def column(self, name: str) -> list:
        return [r.get(name) for r in self.rows]

    def where(self, **equal) -> "Table":
        """The rows whose columns equal the given values."""
        rows = [r for r in self.rows if all(r.get(k) == v for k, v in equal.items())]
        return Table(rows, self.columns)

    def to_csv(self, path=None) -> str:
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=list(self.columns), extrasaction="ignore")
        w.writeheader()
        for r in self.rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in self.columns})
        text = buf.getvalue()
        if path is not None:
            write_text(text, path)
        return text

    def to_json(self, path=None) -> str:
        text = json.dumps({"columns": list(self.columns), "rows": self.rows}, indent=1)
        if path is not None:
            write_text(text, path)
        return text

    def to_markdown(self, columns=None, digits: int = 3) -> str:
        cols = list(columns or self.columns)

        def cell(v):
            if v is None:
                return ""
            if isinstance(v, float):
                return "nan" if math.isnan(v) else f"{v:.{digits}g}"
            return str(v)

        lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
        lines += ["| " + " | ".join(cell(r.get(c)) for c in cols) + " |" for r in self.rows]
        return "\n".join(lines) + "\n"

    def summary(self) -> "Table":
        """Per method: pairs, ok, share of pairs with a crossing, medians of the metrics."""
        out = []
        methods = list(dict.fromkeys(self.column("method")))
        numeric = [c for c in self.columns if c not in BASE_COLUMNS + ("seconds",)]
        for m in methods:
            rows = [r for r in self.rows if r["method"] == m]
            ok = [r for r in rows if r["status"] == "ok"]
            row = {"method": m, "pairs": len(rows), "ok": len(ok)}
            if ok and "crossing_frames" in self.columns:
                row["pairs_with_crossings"] = float(np.mean([r["crossing_frames"] > 0
                                                             for r in ok]))
            if ok and "invalid_frames" in self.columns:
                row["pairs_with_invalid"] = float(np.mean([r["invalid_frames"] > 0 for r in ok]))
            for c in numeric:
                vals = [r[c] for r in ok if isinstance(r.get(c), (int, float))
                        and not isinstance(r.get(c), bool) and r.get(c) is not None]
                if vals:
                    row[f"median_{c}"] = float(np.median(vals))
            if ok:
                row["median_ms"] = 1e3 * float(np.median([r["seconds"] for r in ok]))
            out.append(row)
        cols = list(dict.fromkeys(k for r in out for k in r))
        return Table(out, tuple(cols))


_label = label_of  # the plots name methods as the table does


def _normalise_methods(methods):
    out = []
    for m in methods:
        if isinstance(m, str):
            out.append((m, {}))
        elif isinstance(m, (tuple, list)) and len(m) == 2 and isinstance(m[1], dict):
            out.append((m[0], dict(m[1])))
        else:
            raise InvalidOptionError(f"methods: expected names or (name, options), got {m!r}")
    return out


def _normalise_pairs(pairs):
    out = []
    for k, p in enumerate(pairs):
        if isinstance(p, dict):
            out.append((p.get("name", f"pair {k}"), p["source"], p["target"]))
        elif len(p) == 3:
            out.append(tuple(p))
        elif len(p) == 2:
            out.append((f"pair {k}", p[0], p[1]))
        else:
            raise InvalidOptionError(f"pairs: pair {k} is not (source, target) or a dict")
    return out



def compare(pairs, methods, frames: int = 21, metrics=None, progress=None,
            workers: int | None = None, executor=None, chunk_size: int | None = None,
            retries: int = 1, checkpoint=None, resume=None) -> Table:
    """Run every method on every pair and measure the morphs.

    Parameters
    ----------
    pairs : iterable
        Dicts ``{"name", "source", "target"}`` (as in pairs files), or
        ``(source, target)`` / ``(name, source, target)`` tuples.
    methods : iterable
        Method names (see :data:`growmorph.METHODS`) or ``(name, options)``.
    frames : int
        Frames sampled for the frame-based metrics.
    metrics : iterable of str, optional
        Groups of :data:`METRICS` (default: all).
    progress : bool, optional
        A progress bar (default: when stderr is a terminal).
    workers : int, optional
        Processes of a :class:`~concurrent.futures.ProcessPoolExecutor` that
        this call makes, and makes again if a process dies (default: run in
        this process). Not with ``executor``.
    executor : concurrent.futures.Executor, optional
        Runs the chunks instead: a process pool of your own, a Dask
        ``distributed.Client(address).get_executor()``, Ray's executor. The
        workers need growmorph installed; the executor stays open.
    chunk_size : int, optional
        Pairs per task; each task measures all the pair's methods. Default:
        one pair at a time here; with an executor, about 32 rows per task
        but at least 4 tasks per worker slot (:func:`.dispatch.plan_chunks`).
    retries : int
        Times a pair's task may fail on its own (a worker killed, an engine
        error) and run again; then its rows get status
        ``"task failed: <error class>"`` and the study goes on.
    checkpoint : path, optional
        A CSV the rows are appended to as they arrive (the format of
        :meth:`Table.to_csv`, in the order they finish), so a study that is
        killed keeps its rows.
    resume : path or Table, optional
        An earlier run's rows, whole or partial (the checkpoint, or
        ``to_csv``'s file). A row is reused when its ``(pair, method)`` is
        part of this study, the file has all of this study's columns, and its
        status is a result (``"ok"`` or a growmorph error); rows of failed
        tasks and of other errors run again. It may be the same file as
        ``checkpoint``. ``frames`` is not recorded in the CSV: resume with
        the frames the study started with.

    Returns
    -------
    Table
        Columns ``pair, method, status, vertices, seconds`` and the metrics';
        ``status`` is ``"ok"`` or the error's class name. Rows are in the
        order of ``pairs`` x ``methods``, whatever ran them and in whatever
        order they finished.

    Examples
    --------
    >>> sq = [[0, 0], [2, 0], [2, 2], [0, 2]]
    >>> t = compare([(sq, [[1, 1], [3, 1], [3, 3], [1, 3]])], ["perimeter", "linear"],
    ...             metrics=["crossings"], progress=False)
    >>> [(r["method"], r["status"], r["crossing_frames"]) for r in t]
    [('perimeter', 'ok', 0), ('linear', 'ok', 0)]
    """
    groups = tuple(METRICS) if metrics is None else tuple(metrics)
    unknown = set(groups) - set(METRICS)
    if unknown:
        raise InvalidOptionError(f"metrics: unknown {sorted(unknown)}; known: {list(METRICS)}")
    _check_scheduling(workers, executor, chunk_size, retries)
    pair_list, method_list = _normalise_pairs(pairs), _normalise_methods(methods)
    columns = BASE_COLUMNS + tuple(c for g in groups for c in METRICS[g])
    table = [[None] * len(method_list) for _ in pair_list]
    work = _fill_from(table, pair_list, method_list, _reusable(resume, columns))
    done = [row for pair_rows in table for row in pair_rows if row is not None]

    pools = []  # the process pools this call made (a broken one is replaced)

    def new_pool():
        pools.append(ProcessPoolExecutor(workers))
        return pools[-1]

    renew = None
    if executor is None and workers and workers > 1:
        executor, renew = new_pool(), new_pool
    if executor is None:
        chunks = plan_chunks(work, method_list, frames, groups, chunk_size or 1)
    else:
        chunks = plan_chunks(work, method_list, frames, groups, chunk_size, slots_of(executor))
    with ExitStack() as stack:
        stack.callback(lambda: [pool.shutdown(cancel_futures=True) for pool in pools])
        bar = stack.enter_context(Progress(len(pair_list) * len(method_list), "comparing",
                                           progress))
        writer = (stack.enter_context(CheckpointWriter(checkpoint, columns, done))
                  if checkpoint is not None else None)
        bar.update(len(done))
        for batch in stream_rows(chunks, executor, renew=renew, retries=retries):
            for (i, k), row in batch:
                table[i][k] = row
            if writer is not None:
                writer.write(row for _, row in batch)
            bar.update(len(batch))
    return Table([row for pair_rows in table for row in pair_rows], columns)


def _check_scheduling(workers, executor, chunk_size, retries):
    if workers is not None and executor is not None:
        raise InvalidOptionError("workers: not with executor (the executor has its own "
                                 "workers); give one of them")
    for name, value, low in (("workers", workers, 1), ("chunk_size", chunk_size, 1),
                             ("retries", retries, 0)):
        if value is None and name != "retries":
            continue
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
            raise InvalidOptionError(f"{name}: expected a whole number >= {low}, got {value!r}")


def _reusable(resume, columns) -> dict:
    """``{(pair, method): deque of rows}`` that a resumed study keeps."""
    if resume is None:
        return {}
    if isinstance(resume, Table):
        have, rows = resume.columns, resume.rows
    else:
        have, rows = read_rows(resume)
    if not set(columns) <= set(have):  # the earlier run measured other metrics
        return {}
    kept = defaultdict(deque)
    for row in rows:
        if isinstance(row.get("status"), str) and is_final(row["status"]):
            kept[(row["pair"], row["method"])].append({c: row.get(c) for c in columns})
    return kept


def _fill_from(table, pair_list, method_list, kept) -> list:
    """Put the kept rows into ``table``; the work left: ``(i, name, source, target, ks)``."""
    labels = [label_of(m, o) for m, o in method_list]
    work = []
    for i, (name, source, target) in enumerate(pair_list):
        todo = []
        for k, label in enumerate(labels):
            reused = kept.get((name, label))
            if reused:  # pairs named alike take the earlier rows in turn
                table[i][k] = reused.popleft()
            else:
                todo.append(k)
        if todo:
            work.append((i, name, source, target, tuple(todo)))
    return work
