"""first_failure: the first failing sampled time before a bound, on one thread or two."""

import threading
import time

import numpy as np
import pytest
import shapely
import shapely.affinity
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

import growmorph
from growmorph import _first_failure
from growmorph._first_failure import first_failure

from ..conftest import in_forked_child, square, star

TS = np.linspace(0.0, 1.0, 201)[1:-1]


def failing_at(indices, calls=None):
    """A test over chunks of ``TS`` that fails at the given indices of ``TS``."""
    bad = set(indices)

    def test(ts):
        if calls is not None:
            calls.append((float(ts[0]), len(ts)))
        start = int(np.searchsorted(TS, ts[0]))
        for k in range(len(ts)):
            if start + k in bad:
                return k, f"frame {start + k}"
        return None, None

    return test


@settings(max_examples=150, deadline=None)
@given(bad=st.sets(st.integers(0, len(TS) - 1), max_size=6),
       bound=st.one_of(st.none(), st.floats(0.0, 1.0)),
       chunk=st.integers(1, 60), threads=st.sampled_from([1, 2]))
def test_the_answer_is_the_first_failing_time_before_the_bound(bad, bound, chunk, threads):
    got = first_failure(failing_at(bad), TS, lambda: bound, chunk=chunk, threads=threads)
    before = sorted(k for k in bad if bound is None or TS[k] < bound)
    want = before[0] if before else None
    assert got == (bound, want, None if want is None else f"frame {want}")


def test_without_a_side_job_the_bound_is_none():
    assert first_failure(failing_at([7, 3]), TS, chunk=4, threads=2) == (None, 3, "frame 3")
    assert first_failure(failing_at([]), TS, threads=2) == (None, None, None)


def test_on_one_thread_nothing_after_the_bound_or_a_failure_is_tested():
    calls = []
    first_failure(failing_at([], calls), TS, lambda: 0.3, chunk=25, threads=1)
    assert [start for start, _ in calls] == [TS[0], TS[25], TS[50]]  # TS[59] = 0.3 is the bound
    calls.clear()
    assert first_failure(failing_at([30, 120], calls), TS, lambda: None, chunk=25,
                         threads=1)[1] == 30
    assert len(calls) == 2 and sum(n for _, n in calls) == 50


def test_two_threads_test_every_chunk_once_and_the_side_job_runs_on_the_helper():
    calls, sides = [], []

    def side():
        sides.append(threading.current_thread())
        return None

    first_failure(failing_at([], calls), TS, side, chunk=10, threads=2)
    assert sorted(start for start, _ in calls) == [float(TS[k]) for k in range(0, len(TS), 10)]
    assert sides and sides[0] is not threading.main_thread()


def test_the_helper_starts_before_the_calling_thread_tests_a_frame(monkeypatch):
    # the calling thread's chunks hold the GIL between short compiled calls: a helper
    # left to find its own way in started only once they were all done
    monkeypatch.setattr(_first_failure, "_START_WAIT", 60.0)  # a busy machine may be slow
    for _ in range(20):
        calls, seen = [], []

        def side(calls=calls, seen=seen):
            seen.append(len(calls))
            return None

        first_failure(failing_at([], calls), TS, side, chunk=10, threads=2)
        assert seen == [0]


@pytest.mark.parametrize("threads", [1, 2])
def test_a_check_that_says_stop_stops_everything_and_one_that_does_not_changes_nothing(threads):
    calls, order = [], []

    def check(stop):
        def run():
            order.append(("check", threading.current_thread() is threading.main_thread(),
                          len(calls)))
            return stop
        return run

    def side():
        order.append(("side", None, None))
        return None

    got = first_failure(failing_at([], calls), TS, side, chunk=10, threads=threads,
                        check=check(True))
    assert got == (None, None, None)
    checks = [o for o in order if o[0] == "check"]
    assert len(checks) == 1 and checks[0][1]  # once, on the calling thread
    if threads == 1:  # first of all: nothing else ran
        assert order == [("check", True, 0)] and calls == []
    else:  # after the calling thread's share of the frames, and the helper is done
        assert checks[0][2] >= 1 and ("side", None, None) in order
    calls.clear()
    got = first_failure(failing_at([40, 70], calls), TS, lambda: 0.5, chunk=10, threads=threads,
                        check=check(False))
    assert got == (0.5, 40, "frame 40")
    assert got == first_failure(failing_at([40, 70]), TS, lambda: 0.5, chunk=10, threads=threads)


@pytest.mark.parametrize("threads", [1, 2])
def test_a_stop_by_the_check_is_the_answer_even_if_the_side_job_fails(threads):
    def side():
        raise RuntimeError("the side job broke")

    assert first_failure(failing_at([]), TS, side, threads=threads,
                         check=lambda: True) == (None, None, None)


def test_an_error_of_the_check_reaches_the_caller_once_the_helper_is_done():
    done = threading.Event()

    def side():
        time.sleep(0.05)
        done.set()
        raise RuntimeError("the side job broke too")  # the caller's error is the check's

    def check():
        raise ValueError("the check broke")

    with pytest.raises(ValueError, match="the check broke"):
        first_failure(failing_at([]), TS, side, threads=2, check=check)
    assert done.is_set()  # nothing left running behind the error


@pytest.mark.parametrize("threads", [1, 2])
def test_errors_of_the_test_and_of_the_side_job_reach_the_caller(threads):
    def broken(ts):
        raise ValueError("the test broke")

    def side():
        raise RuntimeError("the side job broke")

    with pytest.raises(ValueError, match="the test broke"):
        first_failure(broken, TS, lambda: None, threads=threads)
    with pytest.raises(RuntimeError, match="the side job broke"):
        first_failure(failing_at([]), TS, side, threads=threads)


def _in_child(queue):
    queue.put(first_failure(failing_at([40]), TS, lambda: 0.5, chunk=10, threads=2))


def test_a_forked_child_gets_a_helper_of_its_own():
    first_failure(failing_at([]), TS, lambda: None, threads=2)  # the parent's helper exists
    assert in_forked_child(_in_child) == ((0.5, 40, "frame 40"), 0)


def test_usable_cores_counts_at_least_one():
    assert _first_failure.usable_cores() >= 1


def _morphs():
    """Morphs with and without crossings, touching frames, and several rings."""
    a, b = star(40, 0.5, 1.0), star(40, 0.4, 1.1, phase=0.3) + [0.2, 0.1]
    holed = Polygon(square(0, 0, 4), [square(1, 1, 1)])
    rolled = np.roll(b, 23, axis=0)  # vertex k goes straight to vertex k + 23: it crosses
    yield growmorph.PathMorph(a, rolled, growmorph.VertexPaths(
        np.tile([0.0, 1.0], (len(a), 1)), np.stack([a, rolled], axis=1)), "linear")
    yield growmorph.morph(a, b, method="perimeter")         # touches the core
    yield growmorph.morph(a, b, method="geodesic")          # certified
    m = growmorph.morph(holed, shapely.affinity.translate(holed, 0.7, 0.3), method="auto")
    assert len(m.rings) > 1
    yield m
    yield growmorph.PathMorph(a + 5.0, b, growmorph.morph(a, b).paths, "auto")  # frame 0: a


@pytest.mark.parametrize("frames", [11, 201])
def test_the_certificate_is_the_same_on_one_thread_and_two(frames):
    verdicts = []
    for m in _morphs():
        v = growmorph.validity(m, frames, threads=1)
        assert growmorph.validity(m, frames, threads=2) == v
        verdicts.append(v)
    assert verdicts[-1].first_invalid_t == 0.0 and verdicts[-1].first_crossing_t is None
    assert [v.certified for v in verdicts] == [False, False, True, True, False]
    assert verdicts[0].reason == "crossing" and verdicts[1].first_crossing_t is not None


def test_a_failure_at_the_bound_itself_does_not_count_and_its_chunk_is_not_tested():
    calls = []
    bound = float(TS[50])  # the first time of the third chunk of 25
    got = first_failure(failing_at([50], calls), TS, lambda: bound, chunk=25, threads=1)
    assert got == (bound, None, None)
    assert [start for start, _ in calls] == [TS[0], TS[25]]
    assert first_failure(failing_at([49], calls), TS, lambda: bound, chunk=25,
                         threads=2) == (bound, 49, "frame 49")


def test_a_chunk_of_no_times_is_one_time():
    calls = []
    first_failure(failing_at([], calls), TS[:5], lambda: None, chunk=0, threads=1)
    assert [n for _, n in calls] == [1] * 5


def where_it_runs(threads, cores, monkeypatch, side=True, n=None):
    """The threads that ran the side job and the chunks, with ``cores`` usable cores."""
    monkeypatch.setattr(_first_failure, "usable_cores", lambda: cores)
    seen = {"side": set(), "test": set()}
    barrier = threading.Barrier(2, timeout=5)

    def test(ts):
        seen["test"].add(threading.current_thread().name)
        if len(seen["test"]) < 2 and threads != 1 and cores > 1:
            try:  # hold the first chunk until the other thread takes one, if there is one
                barrier.wait(timeout=0.5)
            except threading.BrokenBarrierError:
                pass
        return None, None

    def side_job():
        seen["side"].add(threading.current_thread().name)

    first_failure(test, TS if n is None else TS[:n], side_job if side else None, chunk=10,
                  threads=threads)
    return seen


def test_the_helper_thread_is_used_only_with_two_cores_and_work_to_share(monkeypatch):
    main = threading.main_thread().name
    assert where_it_runs(1, 4, monkeypatch) == {"side": {main}, "test": {main}}
    assert where_it_runs(None, 1, monkeypatch) == {"side": {main}, "test": {main}}
    two = where_it_runs(None, 2, monkeypatch)
    assert two["side"] != {main} and len(two["test"]) == 2
    assert all(name.startswith("growmorph-certificate") for name in two["side"])
    # no side job: the helper shares the chunks, unless there is only one
    assert len(where_it_runs(2, 2, monkeypatch, side=False)["test"]) == 2
    assert where_it_runs(2, 2, monkeypatch, side=False, n=10)["test"] == {main}


def test_one_helper_serves_every_call_of_a_process():
    assert _first_failure._helper() is _first_failure._helper()
    assert _first_failure._helper()._max_workers == 1


def test_usable_cores_without_affinity_falls_back_on_the_cpu_count(monkeypatch):
    monkeypatch.delattr(_first_failure.os, "sched_getaffinity", raising=False)
    monkeypatch.setattr(_first_failure.os, "cpu_count", lambda: None)
    assert _first_failure.usable_cores() == 1
    monkeypatch.setattr(_first_failure.os, "cpu_count", lambda: 6)
    assert _first_failure.usable_cores() == 6


def test_a_failure_found_before_the_side_job_ends_is_dropped_at_or_after_its_bound():
    import time

    def slow_bound():
        time.sleep(0.3)  # the calling thread tests every chunk meanwhile
        return float(TS[50])

    calls = []
    got = first_failure(failing_at([50, 70], calls), TS, slow_bound, chunk=25, threads=2)
    assert got == (float(TS[50]), None, None)
    assert TS[50] in [start for start, _ in calls]  # frame 50 was tested, and did not count


def test_a_side_job_goes_to_the_helper_even_when_the_frames_are_one_chunk(monkeypatch):
    seen = where_it_runs(2, 2, monkeypatch, side=True, n=10)
    assert seen["side"] and threading.main_thread().name not in seen["side"]
