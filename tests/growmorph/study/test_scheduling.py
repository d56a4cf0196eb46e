"""Studies on executors: chunks of pairs, retries, marked rows, checkpoints and resume."""

import math
import os
import signal
from concurrent.futures import Executor, ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from growmorph import InvalidOptionError
from growmorph.study import rows as study_rows
from growmorph.study.checkpoint import CheckpointWriter, read_rows
from growmorph.study.compare import Table, compare
from growmorph.study.dispatch import FAILED, plan_chunks

from ...conftest import square

METHODS = ["perimeter", "linear", ("projection", {"projection_steps": 2})]
METRICS = ["crossings", "area", "first_crossing", "travel"]  # travel last: never empty


def same_rows(a, b, columns):
    """Equal cell by cell but ``seconds`` (NaN equals NaN); the first difference otherwise."""
    assert len(a) == len(b)
    for ra, rb in zip(a, b):
        for c in columns:
            if c == "seconds":
                continue
            va, vb = ra.get(c), rb.get(c)
            both_nan = isinstance(va, float) and isinstance(vb, float) and math.isnan(va) \
                and math.isnan(vb)
            assert both_nan or va == vb, (ra["pair"], ra["method"], c, va, vb)
    return True


@pytest.fixture
def study(dev_pairs):
    """Six real pairs and one that the core-increment methods refuse (no overlap)."""
    pairs = dev_pairs[:6]
    pairs.insert(3, {"name": "apart", "source": square(), "target": square(9, 9)})
    return pairs


@pytest.fixture
def serial(study):
    return compare(study, METHODS, frames=11, metrics=METRICS, progress=False)


class Recording(Executor):
    """Runs tasks in this thread and keeps what each task was given."""

    def __init__(self):
        self.chunks = []
        self._pool = ThreadPoolExecutor(1)

    def submit(self, fn, *args, **kwargs):
        self.chunks.append(args[0])
        return self._pool.submit(fn, *args, **kwargs)

    def shutdown(self, wait=True, **kwargs):
        self._pool.shutdown(wait)


class FailingOn(Recording):
    """An engine whose tasks fail whenever they hold the pair named ``bad``."""

    def __init__(self, bad):
        super().__init__()
        self.bad = bad

    def submit(self, fn, *args, **kwargs):
        chunk = args[0]
        if any(item[1] == self.bad for item in chunk.items):
            self.chunks.append(chunk)
            return self._pool.submit(_raise, ConnectionResetError("the worker went away"))
        return super().submit(fn, *args, **kwargs)


def _raise(err):
    raise err


def test_the_serial_table_is_in_order_and_knows_the_refusals(study, serial):
    assert [(r["pair"], r["method"]) for r in serial] == [
        (p["name"], m) for p in study
        for m in ("perimeter", "linear", "projection(projection_steps=2)")]
    by = {(r["pair"], r["method"]): r["status"] for r in serial}
    assert by[("apart", "perimeter")] == "NoOverlapError" and by[("apart", "linear")] == "ok"


@pytest.mark.parametrize("make", [lambda: ThreadPoolExecutor(2), lambda: ProcessPoolExecutor(2)],
                         ids=["threads", "processes"])
def test_any_executor_gives_the_serial_table(study, serial, make):
    with make() as executor:
        table = compare(study, METHODS, frames=11, metrics=METRICS, progress=False,
                        executor=executor, chunk_size=2)
    assert table.columns == serial.columns
    assert same_rows(table.rows, serial.rows, table.columns)


def test_own_process_pool_gives_the_serial_table(study, serial):
    table = compare(study, METHODS, frames=11, metrics=METRICS, progress=False, workers=2)
    assert same_rows(table.rows, serial.rows, table.columns)


def test_work_ships_in_chunks_of_whole_pairs(study):
    engine = Recording()
    table = compare(study, METHODS, frames=11, metrics=["crossings"], progress=False,
                    executor=engine, chunk_size=3)
    engine.shutdown()
    assert len(engine.chunks) == math.ceil(len(study) / 3)  # 3 tasks for 21 rows
    shipped = [item[1] for chunk in engine.chunks for item in chunk.items]
    assert shipped == [p["name"] for p in study]  # each pair once, with all its methods
    assert all(item[4] == (0, 1, 2) for chunk in engine.chunks for item in chunk.items)
    assert len(table) == 21


def test_rows_stream_into_the_checkpoint_while_the_study_runs(study, tmp_path, capsys):
    path = tmp_path / "results.csv"

    class Watching(Recording):
        _max_workers = 1  # a window of 2 tasks: the next is sent when one is back

        def __init__(self):
            super().__init__()
            self.seen = []

        def submit(self, fn, *args, **kwargs):
            self.seen.append(len(read_rows(path)[1]))
            return super().submit(fn, *args, **kwargs)

    engine = Watching()
    table = compare(study, METHODS, frames=11, metrics=["crossings"], progress=True,
                    executor=engine, chunk_size=1, checkpoint=path)
    engine.shutdown()
    # rows were on disk before the last task was sent, a pair's 3 rows at a time
    assert engine.seen == sorted(engine.seen) and 0 < engine.seen[-1] < len(table)
    assert all(n % 3 == 0 for n in engine.seen)
    assert f"comparing [{'#' * 30}] {len(table)}/{len(table)}" in capsys.readouterr().err


def test_default_chunks_give_each_slot_several_tasks():
    work = [(i, f"p{i}", None, None, (0, 1, 2, 3)) for i in range(2000)]
    methods = [("perimeter", {})] * 4
    chunks = plan_chunks(work, methods, 21, ("crossings",), slots=2)
    assert {c.n_rows for c in chunks[:-1]} == {32}  # 8 pairs x 4 methods per task
    small = plan_chunks(work[:20], methods, 21, ("crossings",), slots=2)
    assert len(small) == 7 and max(c.n_rows for c in small) == 12  # 3 pairs: 4 tasks a slot
    assert [k for c in small for k in c.keys()] == [(i, k) for i in range(20) for k in range(4)]


@pytest.mark.parametrize("retries", [0, 2])
def test_a_failing_task_becomes_marked_rows_and_the_study_goes_on(study, serial, retries):
    bad = study[1]["name"]
    engine = FailingOn(bad)
    table = compare(study, METHODS, frames=11, metrics=METRICS, progress=False,
                    executor=engine, chunk_size=3, retries=retries)
    engine.shutdown()
    failed = [r for r in table if r["status"].startswith(FAILED)]
    assert {r["pair"] for r in failed} == {bad} and len(failed) == 3
    assert {r["status"] for r in failed} == {FAILED + "ConnectionResetError"}
    assert all(r.get("crossing_frames") is None for r in failed)
    # the bad pair's task: once with its chunk, then alone 1 + retries times
    assert sum(bad in [i[1] for i in c.items] for c in engine.chunks) == 2 + retries
    # its chunk mates were retried one by one, and measured
    rest = [(a, b) for a, b in zip(table.rows, serial.rows) if a["pair"] != bad]
    assert same_rows([a for a, _ in rest], [b for _, b in rest], table.columns)


def test_an_engine_that_fails_every_task_is_given_up_on_without_trying_each_pair(study):
    class AllFail(FailingOn):
        _max_workers = 1  # a window of 2 tasks

        def submit(self, fn, *args, **kwargs):
            self.chunks.append(args[0])
            return self._pool.submit(_raise, ConnectionRefusedError("no scheduler"))

    engine = AllFail(None)
    table = compare(study, METHODS, frames=11, metrics=METRICS, progress=False,
                    executor=engine, chunk_size=3, retries=1)
    engine.shutdown()
    assert len(table) == 21
    assert {r["status"] for r in table} == {FAILED + "ConnectionRefusedError"}
    # the 2 chunks of the window, their 6 pairs alone in turn, then 3 of them
    # (GIVE_UP_AFTER) a second time: the last chunk is marked without being sent
    assert len(engine.chunks) == 2 + 6 + 3
    assert study[6]["name"] not in {item[1] for c in engine.chunks for item in c.items}


def _exit_once(flag, ring):
    """Unpickled in a worker: kill the worker the first time (a node lost mid-study)."""
    if not os.path.exists(flag):
        open(flag, "w").close()
        os._exit(3)
    return ring


class DiesOnce:
    """A ring whose first unpickling kills the process that unpickles it."""

    def __init__(self, flag, ring):
        self.flag, self.ring = flag, ring

    def __reduce__(self):
        return _exit_once, (self.flag, self.ring)


class AlwaysDies:
    """A ring that kills every process that unpickles it."""

    def __reduce__(self):
        return os._exit, (3,)


def test_a_killed_worker_process_loses_no_rows(study, serial, tmp_path):
    flag = str(tmp_path / "killed")
    pairs = [dict(p) for p in study]
    pairs[2]["source"] = DiesOnce(flag, np.asarray(pairs[2]["source"]))
    table = compare(pairs, METHODS, frames=11, metrics=METRICS, progress=False, workers=2,
                    chunk_size=2)
    assert os.path.exists(flag)  # a worker did die
    assert same_rows(table.rows, serial.rows, table.columns)


def test_a_pair_that_always_kills_its_worker_is_marked_alone(study, serial):
    pairs = [dict(p) for p in study]
    pairs[4]["source"] = AlwaysDies()
    table = compare(pairs, METHODS, frames=11, metrics=METRICS, progress=False, workers=2,
                    chunk_size=2, retries=1)
    failed = {r["pair"] for r in table if r["status"].startswith(FAILED)}
    assert failed == {pairs[4]["name"]}
    assert {r["status"] for r in table if r["pair"] == pairs[4]["name"]} == {
        FAILED + "BrokenProcessPool"}
    rest = [(a, b) for a, b in zip(table.rows, serial.rows) if a["pair"] != pairs[4]["name"]]
    assert same_rows([a for a, _ in rest], [b for _, b in rest], table.columns)


class KillsAWorker(Executor):
    """A process pool of the caller's that loses a process at the third task."""

    _max_workers = 2

    def __init__(self):
        self.pool = ProcessPoolExecutor(2)
        self.submitted = 0

    def submit(self, fn, *args, **kwargs):
        self.submitted += 1
        future = self.pool.submit(fn, *args, **kwargs)
        if self.submitted == 3:
            os.kill(next(iter(self.pool._processes)), signal.SIGKILL)
        return future

    def shutdown(self, wait=True, **kwargs):
        self.pool.shutdown(wait)


def test_a_broken_executor_of_the_caller_marks_the_rest_and_a_resume_finishes(
        study, serial, tmp_path):
    csv_path = tmp_path / "results.csv"
    engine = KillsAWorker()
    table = compare(study, METHODS, frames=11, metrics=METRICS, progress=False,
                    executor=engine, chunk_size=1, checkpoint=csv_path)
    engine.shutdown()
    assert len(table) == len(serial)  # every row is there: measured or marked
    failed = [r for r in table if r["status"].startswith(FAILED)]
    assert failed and {r["status"] for r in failed} == {FAILED + "BrokenProcessPool"}
    assert len(read_rows(csv_path)[1]) == len(serial)
    resumed = compare(study, METHODS, frames=11, metrics=METRICS, progress=False,
                      resume=csv_path, checkpoint=csv_path)
    assert same_rows(resumed.rows, serial.rows, resumed.columns)


def _count_morphs(monkeypatch):
    calls = []
    real = study_rows.morph

    def counting(source, target, method, **options):
        calls.append(method)
        return real(source, target, method=method, **options)

    monkeypatch.setattr(study_rows, "morph", counting)
    return calls


def test_resume_runs_only_the_rows_not_done(study, tmp_path, monkeypatch):
    path = tmp_path / "results.csv"
    full = compare(study, METHODS, frames=11, metrics=METRICS, progress=False, checkpoint=path)
    lines = path.read_bytes().decode().splitlines(keepends=True)
    assert len(lines) == 1 + len(full)
    # the study was killed while writing row 8, in its last cell: 7 rows are whole
    assert full.rows[7]["status"] == "ok" and lines[8].endswith("\r\n")
    path.write_bytes(("".join(lines[:8]) + lines[8][:-4]).encode())
    calls = _count_morphs(monkeypatch)
    resumed = compare(study, METHODS, frames=11, metrics=METRICS, progress=False, resume=path,
                      checkpoint=path)
    assert len(calls) == len(full) - 7
    assert same_rows(resumed.rows, full.rows, full.columns)
    kept = resumed.rows[:7]
    assert [r["seconds"] for r in kept] == [r["seconds"] for r in full.rows[:7]]  # not re-run
    assert len(read_rows(path)[1]) == len(full)  # the checkpoint is whole again
    calls.clear()
    again = compare(study, METHODS, frames=11, metrics=METRICS, progress=False, resume=path)
    assert calls == [] and same_rows(again.rows, full.rows, full.columns)


def test_resume_reruns_failed_tasks_and_bugs_but_keeps_refusals(study, tmp_path, monkeypatch):
    full = compare(study, METHODS, frames=11, metrics=METRICS, progress=False)
    rows = [dict(r) for r in full.rows]
    rows[0]["status"] = FAILED + "KilledWorker"
    rows[1]["status"] = "ZeroDivisionError"
    assert rows[9]["status"] == "NoOverlapError"
    calls = _count_morphs(monkeypatch)
    resumed = compare(study, METHODS, frames=11, metrics=METRICS, progress=False,
                      resume=Table(rows, full.columns))
    assert calls == ["perimeter", "linear"]
    assert same_rows(resumed.rows, full.rows, full.columns)
    # an earlier study of other metrics has no rows for this one
    calls.clear()
    compare(study, METHODS, frames=11, metrics=["crossings", "turning"], progress=False,
            resume=Table(rows, full.columns))
    assert len(calls) == len(full)


names = st.text(st.characters(blacklist_categories=("Cs", "Cc")), max_size=6)
cells = st.one_of(st.none(), st.booleans(), st.integers(-10**12, 10**12),
                  st.floats(allow_nan=True, allow_infinity=True), names)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(names, cells, cells), min_size=1, max_size=6))
def test_a_checkpoint_reads_back_the_values_written(tmp_path_factory, rows):
    columns = ("pair", "method", "status", "a", "b")
    table = [{"pair": p, "method": "m", "status": "ok", "a": a, "b": b} for p, a, b in rows]
    path = tmp_path_factory.mktemp("ck") / "c.csv"
    with CheckpointWriter(path, columns, table[:1]) as w:
        w.write(table[1:])
    header, back = read_rows(path)
    assert header == columns and len(back) == len(table)
    for want, got in zip(table, back):
        assert got["pair"] == want["pair"]  # names stay text, "17" included
        for c in ("a", "b"):
            v = want[c]
            if isinstance(v, str):
                continue  # text cells that look like numbers read back as numbers
            if isinstance(v, float) and math.isnan(v):
                assert math.isnan(got[c])
            else:
                assert got[c] == v and type(got[c]) is type(v), (c, v, got[c])


def test_scheduling_options_are_checked(study):
    with pytest.raises(InvalidOptionError, match="workers: not with executor"):
        compare(study, METHODS, workers=2, executor=ThreadPoolExecutor(1), progress=False)
    with pytest.raises(InvalidOptionError, match="chunk_size: expected a whole number >= 1"):
        compare(study, METHODS, chunk_size=0, progress=False)
    with pytest.raises(InvalidOptionError, match="retries"):
        compare(study, METHODS, retries=-1, progress=False)
