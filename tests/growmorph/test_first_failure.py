"""first_failure: the first failing sampled time before a bound, on one thread or two."""

import multiprocessing
import threading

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

from ..conftest import square, star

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
    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue()
    child = ctx.Process(target=_in_child, args=(queue,))
    child.start()
    got = queue.get(timeout=60)
    child.join(60)
    assert got == (0.5, 40, "frame 40")


def test_usable_cores_counts_at_least_one():
    assert _first_failure.usable_cores() >= 1


def _morphs():
    """Morphs with and without crossings, touching frames, and several rings."""
    a, b = star(40, 0.5, 1.0), star(40, 0.4, 1.1, phase=0.3) + [0.2, 0.1]
    holed = Polygon(square(0, 0, 4), [square(1, 1, 1)])
    yield growmorph.morph(a, b, method="linear")            # linear: crosses
    yield growmorph.morph(a, b, method="perimeter")         # touches the core
    yield growmorph.morph(a, b, method="geodesic")          # certified
    m = growmorph.morph(holed, shapely.affinity.translate(holed, 0.7, 0.3), method="auto")
    assert len(m.rings) > 1
    yield m


@pytest.mark.parametrize("frames", [11, 201])
def test_the_certificate_is_the_same_on_one_thread_and_two(frames):
    for m in _morphs():
        assert growmorph.validity(m, frames, threads=1) == growmorph.validity(m, frames, threads=2)
