"""The certificate on numba's two lanes: the one thread's answers, and a safe threading layer."""

import os
import platform
import subprocess
import sys
import threading

import numba
import numpy as np

import growmorph
from growmorph import _parallel_certificate, certificate
from growmorph._jit import PRANGE_ONLY
from growmorph._parallel_certificate import ring_certificate_compiled
from growmorph._ring_simplicity import NOT_SIMPLE, SIMPLE
from growmorph.morphs import PathMorph

from ..conftest import in_forked_child, star

TS = np.linspace(0.0, 1.0, 201)[1:-1]


def square_through(end_x):
    """A square whose vertex 2 moves straight to (end_x, 0.5): through the edge 3-0 at
    t = 0.5 when end_x = -1 (the frame at 0.5 touches, those after it cross)."""
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    end = sq.copy()
    end[2] = [end_x, 0.5]
    vp = growmorph.VertexPaths(np.tile([0.0, 1.0], (4, 1)), np.stack([sq, end], axis=1))
    return PathMorph(sq, end, vp, "linear")


def lanes(morph, ts=TS):
    assert _parallel_certificate.parallel_ready()  # on TBB: numba's default would be OpenMP
    return ring_certificate_compiled(ts, *certificate._search_setting(morph))


def test_the_lanes_find_the_crossing_and_the_first_frame_that_is_not_simple():
    t_cross, bad, verdict = lanes(square_through(-1.0))
    assert t_cross == 0.5
    assert (bad, verdict) == (99, NOT_SIMPLE) and TS[99] == 0.5  # in the fourth chunk
    assert lanes(square_through(0.5)) == (np.inf, -1, SIMPLE)  # a dent, never a crossing


def test_a_frame_failing_at_the_crossing_itself_leaves_the_answer_to_the_crossing():
    v = growmorph.validity(square_through(-1.0))
    assert v == (False, 0.5, 0.5, "crossing")
    assert growmorph.validity(square_through(-1.0), threads=1) == v


def test_a_frame_failing_before_the_first_crossing_is_the_answer():
    a = star(12, 0.5, 1.0)
    b = np.roll(a, len(a) // 2, axis=0)  # every vertex straight across: frames go wrong early
    m = PathMorph(a, b, growmorph.VertexPaths(np.tile([0.0, 1.0], (len(a), 1)),
                                              np.stack([a, b], axis=1)), "linear")
    v = growmorph.validity(m)
    assert not v.certified and v.first_invalid_t < (v.first_crossing_t or 1.0)
    assert v.reason != "crossing"
    assert growmorph.validity(m, threads=1) == v


def _glyph_morphs(pairs):
    for p in pairs[:12]:
        for method in ("auto", "perimeter", "linear"):
            yield growmorph.morph(p["source"], p["target"], method=method)


def test_the_lanes_python_threads_and_one_thread_agree_on_glyph_morphs(dev_pairs, monkeypatch):
    morphs = list(_glyph_morphs(dev_pairs))
    calls = []
    real = certificate.ring_certificate_compiled

    def counted(*args):
        calls.append(1)
        return real(*args)

    monkeypatch.setattr(certificate, "ring_certificate_compiled", counted)
    verdicts = []
    for m in morphs:
        one = growmorph.validity(m, threads=1)
        assert growmorph.validity(m) == one
        with monkeypatch.context() as python_threads:
            python_threads.setattr(certificate, "parallel_ready", lambda: False)
            assert growmorph.validity(m, threads=2) == one
        verdicts.append(one.certified)
    n = len(verdicts)
    assert len(calls) == n  # the default took the lanes, every time
    assert 0 < sum(verdicts) < n  # certified morphs and failing ones


def test_one_thread_asked_for_is_one_thread(monkeypatch):
    def refuse(*args):
        raise AssertionError("the lanes ran")

    monkeypatch.setattr(certificate, "ring_certificate_compiled", refuse)
    assert growmorph.validity(square_through(0.5), threads=1).certified


def test_one_usable_core_is_one_thread(monkeypatch):
    def refuse(*args):
        raise AssertionError("the lanes ran")

    monkeypatch.setattr(certificate, "ring_certificate_compiled", refuse)
    monkeypatch.setattr(certificate, "usable_cores", lambda: 1)
    assert growmorph.validity(square_through(0.5)).certified
    assert growmorph.validity(square_through(-1.0)) == (False, 0.5, 0.5, "crossing")


def test_threads_zero_is_one_thread_as_in_first_failure(monkeypatch):
    def refuse(*args):
        raise AssertionError("the lanes ran")

    monkeypatch.setattr(certificate, "ring_certificate_compiled", refuse)
    assert growmorph.validity(square_through(-1.0), threads=0) == (False, 0.5, 0.5, "crossing")


def test_the_certificate_from_two_python_threads_at_once(dev_pairs):
    morphs = list(_glyph_morphs(dev_pairs[:4]))
    want = [growmorph.validity(m, threads=1) for m in morphs]
    got = {}

    def run(k):
        got[k] = [[growmorph.validity(m) for m in morphs] for _ in range(5)]

    workers = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for w in workers:
        w.start()
    for w in workers:
        w.join(120)
    assert all(rounds == [want] * 5 for rounds in got.values()) and len(got) == 2


def _in_child(queue):
    queue.put(tuple(growmorph.validity(square_through(x)) for x in (-1.0, 0.5)))


def test_a_process_forked_after_the_lanes_ran_runs_them_too():
    here = tuple(growmorph.validity(square_through(x)) for x in (-1.0, 0.5))
    assert _parallel_certificate.parallel_ready()
    assert in_forked_child(_in_child) == (here, 0)


_LAYER_PROBE = """
import numba, growmorph
from growmorph import _parallel_certificate as p
sq = [[0, 0], [2, 0], [2, 2], [0, 2]]
m = growmorph.morph(sq, [[1, 1], [3, 1], [3, 3], [1, 3]], method="geodesic")
v = growmorph.validity(m)
print(p.parallel_ready(), numba.threading_layer() if p.parallel_ready() else "-",
      numba.config.THREADING_LAYER, v.certified)
"""


_FORK_PROBE = """
try:
    print(numba.threading_layer())
except ValueError:
    print("none")
import multiprocessing
from concurrent.futures import ProcessPoolExecutor
with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("fork")) as pool:
    print(pool.submit(growmorph.validity, m).result().certified)
"""


def _probe(**env):
    out = subprocess.run([sys.executable, "-c", _LAYER_PROBE], capture_output=True, text=True,
                         timeout=300, env={**os.environ, **env}, check=True)
    return out.stdout.split()


def test_a_process_that_chose_no_layer_gets_tbb_and_keeps_its_setting():
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_THREADING_LAYER"}
    out = subprocess.run([sys.executable, "-c", _LAYER_PROBE], capture_output=True, text=True,
                         timeout=300, env=env, check=True).stdout.split()
    if platform.machine() in ("x86_64", "AMD64"):  # where tbb is a dependency
        assert out == ["True", "tbb", "default", "True"]
    else:
        assert out[2:] == ["default", "True"]


def test_the_workqueue_layer_leaves_the_certificate_to_python_threads():
    assert _probe(NUMBA_THREADING_LAYER="workqueue") == ["False", "-", "workqueue", "True"]


def test_the_frames_lane_tests_the_last_chunk_of_one_frame():
    ts = np.array([0.1] * 25 + [0.6])  # 25 good frames, then one past the crossing
    assert lanes(square_through(-1.0), ts) == (0.5, 25, NOT_SIMPLE)


def test_gnu_openmp_chosen_by_the_user_is_not_started_and_a_pool_forks_after():
    out = subprocess.run([sys.executable, "-c", _LAYER_PROBE + _FORK_PROBE], capture_output=True,
                         text=True, timeout=300, env={**os.environ,
                                                      "NUMBA_THREADING_LAYER": "omp"})
    assert out.returncode == 0, out.stderr
    words = out.stdout.split()
    vendor = _parallel_certificate._omp_vendor()
    if vendor == "GNU":  # not started at all: the user's own forked children may use it
        assert words == ["False", "-", "omp", "True", "none", "True"]
    else:
        assert words[2:] == ["omp", "True", "omp", "True"]


def test_one_numba_thread_leaves_the_certificate_to_python_threads():
    assert _probe(NUMBA_NUM_THREADS="1")[:1] == ["False"]


def test_which_running_layers_carry_the_lanes(monkeypatch):
    assert _parallel_certificate._fork_safe("tbb")
    assert not _parallel_certificate._fork_safe("workqueue")
    monkeypatch.setattr(_parallel_certificate, "_omp_vendor", lambda: "GNU")
    assert not _parallel_certificate._fork_safe("omp")
    monkeypatch.setattr(_parallel_certificate, "_omp_vendor", lambda: "Intel")
    assert _parallel_certificate._fork_safe("omp")


def test_the_lanes_are_compiled_with_prange_alone():
    lanes(square_through(0.5))
    options = ring_certificate_compiled.targetoptions["parallel"]
    assert options.prange and not (options.numpy or options.setitem or options.reduction)
    assert len(PRANGE_ONLY) == 8 and not any(v for k, v in PRANGE_ONLY.items() if k != "prange")


def test_a_layer_that_does_not_load_leaves_the_setting_as_it_was(monkeypatch):
    asked = []

    def no_layer(x):
        asked.append(numba.config.THREADING_LAYER)
        raise ValueError("No threading layer could be loaded.")

    def not_started():
        raise ValueError("Threading layer is not initialized.")

    monkeypatch.setattr(numba, "threading_layer", not_started)
    monkeypatch.setattr(_parallel_certificate, "_lanes_compiled", no_layer)
    monkeypatch.setattr(numba.config, "THREADING_LAYER", "default")
    monkeypatch.setattr(numba.config, "DISABLE_JIT", False)
    assert _parallel_certificate._start_threads() is False
    assert asked == ["tbb"]  # TBB alone, never GNU's OpenMP or the workqueue by default
    assert numba.config.THREADING_LAYER == "default"


def _not_started():
    raise ValueError("Threading layer is not initialized.")


def test_without_tbb_nothing_parallel_is_started(monkeypatch):
    ran = []

    def started(x):
        ran.append(1)

    monkeypatch.setattr(numba, "threading_layer", _not_started)
    monkeypatch.setattr(numba.config, "THREADING_LAYER", "default")
    monkeypatch.setattr(numba.config, "DISABLE_JIT", False)
    monkeypatch.setattr(_parallel_certificate, "_tbb_loads", lambda: False)
    monkeypatch.setattr(_parallel_certificate, "_lanes_compiled", started)
    assert _parallel_certificate._start_threads() is False
    monkeypatch.setattr(numba.config, "THREADING_LAYER", "workqueue")
    assert _parallel_certificate._start_threads() is False
    assert ran == []


def test_a_layer_already_running_is_judged_as_it_is(monkeypatch):
    monkeypatch.setattr(numba.config, "DISABLE_JIT", False)
    monkeypatch.setattr(numba, "threading_layer", lambda: "workqueue")
    assert _parallel_certificate._start_threads() is False
    monkeypatch.setattr(numba, "threading_layer", lambda: "tbb")
    assert _parallel_certificate._start_threads() is True


def test_tbb_is_loaded_from_the_environments_lib_folder(monkeypatch, tmp_path):
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "libtbb.so.12").write_bytes(b"")
    loaded = []
    monkeypatch.setattr(sys, "prefix", str(tmp_path))
    monkeypatch.setattr(_parallel_certificate.ctypes, "CDLL",
                        lambda path, mode=0: loaded.append(path))
    _parallel_certificate._tbb_loads()  # True or not: this "library" is an empty file
    assert loaded[:1] == [str(tmp_path / "lib" / "libtbb.so.12")]
