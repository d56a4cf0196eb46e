"""Study benchmarks: the dev corpus study, and the engines that run large studies.

``python benchmarks/bench_study.py [PAIRS.json]``
    80 pairs x all methods x 21 frames, all metrics: the per-method summary
    and the study's wall time (serial, and with 2 worker processes). Target:
    a whole study comfortably inside a coffee break; the exact first-crossing
    time of a 500-vertex morph well under 1 s.

``python benchmarks/bench_study.py --engines [--quick] [--repeats N]``
    2000 glyph pairs of DejaVu Sans and Serif (``--quick``: 200) x 4 methods (perimeter, projection,
    linear, sederberg), 21 frames, the crossings, area and travel metrics, run
    serially, on a Dask ``LocalCluster`` of 2 worker processes (one thread
    each) and on a process pool of 2 processes; the median of ``--repeats``
    runs each, alternating the engines round by round. The cluster is started
    once, before the timing (a cluster outlives a study); the pool is made by
    each ``compare`` call, as ``workers=2`` does. The overhead per task is
    measured apart: empty tasks sent through the same dispatch loop, so it is
    what the engine and growmorph's streaming cost per task, without any work.
"""

import argparse
import os
import statistics
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

import growmorph
from growmorph.study.compare import compare
from growmorph.study.datasets import glyph_pairs, load_pairs
from growmorph.study.dispatch import stream_rows
from growmorph.study.metrics import first_crossing_time
from growmorph.study.rows import Chunk

DEFAULT_PAIRS = Path(__file__).resolve().parents[2] / "shared" / "corpus" / "dev_pairs.json"
METHODS = ["perimeter", "half-line", "projection", ("projection", {"projection_steps": 2}),
           "auto", "linear", "merging", "sederberg", "edge-angle"]
ENGINE_METHODS = ["perimeter", "projection", "linear", "sederberg"]
ENGINE_METRICS = ["crossings", "area", "travel"]
EMPTY_TASKS = 400


def corpus_study(pairs_file=DEFAULT_PAIRS):
    pairs = load_pairs(pairs_file)
    for workers in (None, 2):
        t0 = time.perf_counter()
        table = compare(pairs, METHODS, frames=21, workers=workers, progress=False)
        dt = time.perf_counter() - t0
        print(f"{len(pairs)} pairs x {len(METHODS)} methods x 21 frames, all metrics, "
              f"workers={workers or 1}: {dt:.1f} s")
    print(table.summary().to_markdown(["method", "ok", "pairs_with_crossings",
                                       "median_first_crossing_t", "median_travel",
                                       "median_ms"]))
    a = np.linspace(0, 2 * np.pi, 480, endpoint=False)
    unit = np.column_stack([np.cos(a), np.sin(a)])
    m = growmorph.morph(unit * (1 + 0.3 * np.sin(5 * a))[:, None],
                        unit * (1 + 0.5 * np.sin(3 * a + 0.4))[:, None], method="projection")
    ts = []
    for _ in range(3):
        t0 = time.perf_counter()
        t = first_crossing_time(m)
        ts.append(time.perf_counter() - t0)
    print(f"first_crossing_time of a {m.n_vertices}-vertex morph: {np.median(ts):.3f} s "
          f"(median of 3; first crossing at t = {t})")


def _overhead_per_task(executor):
    """Seconds per empty task through the dispatch loop, many in flight."""
    empty = [Chunk((), (), 21, ()) for _ in range(EMPTY_TASKS)]
    t0 = time.perf_counter()
    assert sum(len(b) for b in stream_rows(empty, executor)) == 0
    return (time.perf_counter() - t0) / EMPTY_TASKS


def many_glyph_pairs(n):
    """``n`` pairs of glyphs: one font gives ~1500 pairs, so take the next fonts too."""
    pairs = []
    for font in ("DejaVu Sans", "DejaVu Serif", "DejaVu Sans Mono"):
        pairs += glyph_pairs(font=font, n=n - len(pairs), seed=17)
        if len(pairs) >= n:
            return pairs
    raise SystemExit(f"only {len(pairs)} glyph pairs in the three fonts; ask for fewer")


def engines(n_pairs, repeats):
    from distributed import Client, LocalCluster

    pairs = many_glyph_pairs(n_pairs)
    rows = len(pairs) * len(ENGINE_METHODS)
    study = {"frames": 21, "metrics": ENGINE_METRICS, "progress": False}
    times = {"serial": [], "dask, 2 workers": [], "process pool, 2": []}
    ok_rows = {}
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address="127.0.0.1:0") as lc, \
            Client(lc, set_as_default=False) as client:
        executor = client.get_executor()
        runs = {"serial": lambda: compare(pairs, ENGINE_METHODS, **study),
                "dask, 2 workers": lambda: compare(pairs, ENGINE_METHODS, executor=executor,
                                                   **study),
                "process pool, 2": lambda: compare(pairs, ENGINE_METHODS, workers=2, **study)}
        reference = None
        for _ in range(repeats):
            for name, run in runs.items():
                t0 = time.perf_counter()
                table = run()
                times[name].append(time.perf_counter() - t0)
                ok = [r for r in table if r["status"] == "ok"]
                key = [(r["pair"], r["method"], r.get("crossing_frames")) for r in table]
                reference = reference or key
                assert key == reference, f"{name} gave another table"
                ok_rows[name] = len(ok)
        overhead = {"dask, 2 workers": _overhead_per_task(executor)}
    with ProcessPoolExecutor(2) as pool:
        overhead["process pool, 2"] = _overhead_per_task(pool)
    print(f"{len(pairs)} pairs x {len(ENGINE_METHODS)} methods = {rows} rows, 21 frames, "
          f"metrics {'+'.join(ENGINE_METRICS)}; median of {repeats} runs; "
          f"{os.cpu_count()} cores, shared with other work (a loaded machine)\n")
    serial = statistics.median(times["serial"])
    best_serial = min(times["serial"])
    print("| engine | wall s (median) | runs | speed-up (median) | best s | speed-up (best) "
          "| ok rows | overhead per task |")
    print("|---|---|---|---|---|---|---|---|")
    for name, ts in times.items():
        wall = statistics.median(ts)
        per_task = f"{1e3 * overhead[name]:.2f} ms" if name in overhead else "-"
        print(f"| {name} | {wall:.2f} | {', '.join(f'{t:.2f}' for t in ts)} | "
              f"{serial / wall:.2f}x | {min(ts):.2f} | {best_serial / min(ts):.2f}x | "
              f"{ok_rows[name]} | {per_task} |")
    print(f"\noverhead per task: {EMPTY_TASKS} empty tasks through the same dispatch loop "
          "(submit, run nothing, stream back); a default task holds 8 pairs x 4 methods "
          "= 32 rows")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pairs", nargs="?", default=str(DEFAULT_PAIRS), help="a pairs JSON file")
    ap.add_argument("--engines", action="store_true",
                    help="serial vs 2 Dask workers vs a process pool of 2 on glyph pairs")
    ap.add_argument("--quick", action="store_true", help="200 pairs instead of 2000")
    ap.add_argument("--repeats", type=int, default=3, help="runs per engine (default 3)")
    args = ap.parse_args()
    if args.engines:
        engines(200 if args.quick else 2000, args.repeats)
    else:
        corpus_study(args.pairs)
