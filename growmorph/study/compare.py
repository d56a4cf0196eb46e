"""The study runner: many pairs x many methods -> one table of metrics.

One bad pair never stops a study: its row gets the error's class name as
``status`` and empty metrics.
"""

import csv
import io
import json
import math
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from .._progress import Progress
from ..api import morph
from ..errors import GrowmorphError, InvalidOptionError
from ..io.atomic import write_text
from ..morphs import PathMorph
from . import metrics as M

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


def _label(method, options) -> str:
    if not options:
        return method
    return method + "(" + ",".join(f"{k}={v}" for k, v in sorted(options.items())) + ")"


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


def _row(task):
    name, source, target, method, options, frames, groups = task
    row = {"pair": name, "method": _label(method, options), "status": "ok"}
    t0 = time.perf_counter()
    try:
        m = morph(source, target, method=method, **options)
        m.frames(frames)
        row["seconds"] = time.perf_counter() - t0
        row["vertices"] = m.n_vertices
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
    except GrowmorphError as err:
        row["status"] = type(err).__name__
        row["seconds"] = time.perf_counter() - t0
    return row


def compare(pairs, methods, frames: int = 21, metrics=None, progress=None,
            workers: int | None = None) -> Table:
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
        Processes to run rows in parallel (default: in this process).

    Returns
    -------
    Table
        Columns ``pair, method, status, vertices, seconds`` and the metrics';
        ``status`` is ``"ok"`` or the error's class name.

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
    tasks = [(name, s, t, m, o, frames, groups)
             for name, s, t in _normalise_pairs(pairs) for m, o in _normalise_methods(methods)]
    columns = BASE_COLUMNS + tuple(c for g in groups for c in METRICS[g])
    rows = []
    with Progress(len(tasks), "comparing", progress) as bar:
        if workers and workers > 1:
            with ProcessPoolExecutor(workers) as pool:
                for row in pool.map(_row, tasks, chunksize=4):
                    rows.append(row)
                    bar.update()
        else:
            for task in tasks:
                rows.append(_row(task))
                bar.update()
    return Table(rows, columns)
