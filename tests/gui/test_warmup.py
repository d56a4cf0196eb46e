"""The editor's start-up warm-up: in the worker, ahead of the first preview, announced only
when numba compiles.

Most tests give the warm-up a stand-in step (it blocks until the test lets it go, and can
fire numba's compile event as a cold cache would), so they say the same whether the cache
is cold or warm and with ``NUMBA_DISABLE_JIT=1``; the real warm-up runs in a subprocess.
"""

import os
import subprocess
import sys
import textwrap
import threading

import numpy as np
import pytest
from numba.core import event
from PySide6.QtCore import QTimer

import growmorph
import gui.recompute
from gui.app import MainWindow
from gui.model import EditorModel
from gui.warmup import COMPILING_MESSAGE, CompileWatch, warm_kernels, with_frames

from ..conftest import REPO, square


class Gate:
    """A warm-up step that waits for ``release`` (and first fires numba's compile event, as
    numba does when it starts compiling a kernel, if asked)."""

    def __init__(self, order=None, compiles: bool = False):
        self.order, self.compiles = order, compiles
        self.started, self.release = threading.Event(), threading.Event()
        self.thread = None

    def __call__(self):
        self.thread = threading.get_ident()
        if self.compiles:
            with event.trigger_event("numba:compile", data={"dispatcher": None, "args": (),
                                                             "return_type": None}):
                pass
        self.started.set()
        assert self.release.wait(20)
        if self.order is not None:
            self.order.append("gate")


class Calls(list):
    """``(thread, warming)`` of every library morph; the test sets ``warming``."""

    def warming(self):
        return None


@pytest.fixture
def pair():
    m = EditorModel()
    m.set_shape("source", square(s=4))
    m.set_shape("target", square(2, 2, 4))
    return m


@pytest.fixture
def morphs(monkeypatch):
    """The thread of every library morph, and whether a warm-up was running then."""
    calls, real = Calls(), growmorph.morph

    def recorded(*args, **kwargs):
        calls.append((threading.get_ident(), calls.warming()))
        return real(*args, **kwargs)

    monkeypatch.setattr(growmorph, "morph", recorded)
    return calls


@pytest.fixture
def frames(monkeypatch):
    """The thread of every frame evaluated (``Morph.at``)."""
    from growmorph.morphs import Morph

    threads, real = [], Morph.at

    def recorded(self, t):
        threads.append(threading.get_ident())
        return real(self, t)

    monkeypatch.setattr(Morph, "at", recorded)
    return threads


def open_window(qtbot, monkeypatch, model, steps, morphs=None):
    monkeypatch.setattr(gui.recompute, "jit_enabled", lambda: True)  # whatever the environment
    monkeypatch.setattr(gui.recompute, "warm_steps", lambda: steps)
    w = MainWindow(model, warm_up=True)
    messages = [w.statusBar().currentMessage()]
    w.statusBar().messageChanged.connect(messages.append)
    if morphs is not None:
        morphs.warming = lambda: w.recompute.warming
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    return w, messages


def test_the_first_preview_and_each_edit_are_computed_in_the_worker_during_the_warm_up(
        qtbot, monkeypatch, pair, morphs, frames):
    pair.set_option("method", "perimeter")  # one whose morph evaluates no frame of its own
    order = []
    gate = Gate(order)
    w, messages = open_window(qtbot, monkeypatch, pair,
                              [("gate", gate), ("after", lambda: order.append("after"))], morphs)
    rc, m, ui = w.recompute, w.model, threading.get_ident()
    assert rc.warming and m.defer
    assert w.statusBar().currentMessage() == "computing the preview..."
    # the first preview: the worker's first job, shown while the warm-up goes on
    qtbot.waitUntil(lambda: m.morph is not None, timeout=10000)
    assert gate.started.wait(10) and rc.warming
    assert morphs[0][0] != ui and w.statusBar().currentMessage() == "ready"
    assert frames[0] == morphs[0][0]  # its first frame too: drawing it compiles nothing here
    assert w._compare is None  # the side-by-side view would morph on this thread
    ticks = []  # the window answers its events meanwhile
    timer = QTimer()
    timer.timeout.connect(lambda: ticks.append(1))
    timer.start(10)
    qtbot.waitUntil(lambda: len(ticks) >= 3, timeout=2000)
    timer.stop()
    first = m.morph
    m.move("target", 0.5, 0.0)  # its morph waits for the worker, ahead of the step "after"
    morphs.warming = lambda: (order.append("morph"), rc.warming)[1]
    qtbot.wait(100)
    assert m.defer and m.morph is first  # the last result is shown meanwhile
    gate.release.set()
    qtbot.waitUntil(lambda: not rc.warming, timeout=10000)
    assert order[:3] == ["gate", "morph", "after"]
    assert gate.thread != ui and rc.report.thread != ui
    assert set(rc.report.seconds) == {"gate", "after"} and rc.report.failed == {}
    np.testing.assert_allclose(m.morph.target, m.placed("target"))  # the state after the edit
    assert not m.defer and rc.pending == 0
    # this thread morphed only once the warm-up was over (the side-by-side view)
    assert all(not warming for thread, warming in morphs if thread == ui)
    assert COMPILING_MESSAGE not in messages  # nothing compiled: nothing said
    # then the editor works as usual
    assert rc.wait()
    assert w.statusBar().currentMessage() == "ready"
    assert w.certificate.text().startswith("first crossing at t = ")  # perimeter, these squares
    w.toggle_compare(True)
    assert w.compare.isVisible() and w.compare.morph is not None
    m.set_option("method", "linear")
    assert m.morph.method == "linear" and w.combos["method"].currentData() == "linear"


def test_the_status_bar_says_so_while_numba_compiles_and_clears_after(qtbot, monkeypatch, pair):
    gate = Gate(compiles=True)
    w, messages = open_window(qtbot, monkeypatch, pair, [("gate", gate)])
    assert gate.started.wait(10)
    qtbot.waitUntil(lambda: w.statusBar().currentMessage() == COMPILING_MESSAGE, timeout=5000)
    assert w.compiling
    w.model.move("source", 0.1, 0.1)  # a model change meanwhile keeps the notice
    assert w.statusBar().currentMessage() == COMPILING_MESSAGE
    gate.release.set()
    qtbot.waitUntil(lambda: not w.recompute.warming, timeout=10000)
    assert w.recompute.wait()
    assert not w.compiling and w.statusBar().currentMessage() == "ready"
    assert COMPILING_MESSAGE in messages and messages[-1] == "ready"


COMPILE_EVENT = {"dispatcher": None, "args": (), "return_type": None}


def test_a_compilation_in_any_thread_during_the_warm_up_is_announced(qtbot, monkeypatch, pair):
    gate = Gate()
    w, _ = open_window(qtbot, monkeypatch, pair, [("gate", gate)])
    with event.trigger_event("numba:compile", data=COMPILE_EVENT):  # here, not in the step
        pass
    qtbot.waitUntil(lambda: w.compiling, timeout=5000)
    gate.release.set()
    assert w.recompute.wait() and not w.compiling


def test_after_the_warm_up_the_status_bar_no_longer_listens(qtbot, monkeypatch, pair):
    w, messages = open_window(qtbot, monkeypatch, pair, [("quick", lambda: None)])
    assert w.recompute.wait() and not w.recompute.warming
    with event.trigger_event("numba:compile", data=COMPILE_EVENT):
        pass
    qtbot.wait(50)
    assert not w.compiling and COMPILING_MESSAGE not in messages


def test_a_failing_warm_up_step_does_not_stop_the_editor(qtbot, monkeypatch, pair, capsys):
    def broken():
        raise RuntimeError("no compiler today")

    w, _ = open_window(qtbot, monkeypatch, pair, [("broken", broken)])
    assert w.recompute.wait()
    assert w.model.morph is not None and w.statusBar().currentMessage() == "ready"
    assert "no compiler today" in w.recompute.report.failed["broken"]
    assert "no compiler today" in capsys.readouterr().err


def test_shapes_imported_during_the_warm_up_are_morphed_in_the_worker(qtbot, monkeypatch,
                                                                      morphs):
    gate = Gate()
    w, _ = open_window(qtbot, monkeypatch, EditorModel(), [("gate", gate)], morphs)
    assert gate.started.wait(10)
    assert w.statusBar().currentMessage() == "import two shapes"
    w.model.set_shape("source", square(s=4))
    w.model.set_shape("target", square(1, 1, 4))
    assert w.model.morph is None  # deferred: its job waits for the worker
    gate.release.set()
    assert w.recompute.wait()
    assert w.model.morph is not None and not w.model.defer
    assert morphs[0][0] == gate.thread != threading.get_ident()


def test_without_the_jit_there_is_no_warm_up(qtbot, monkeypatch, pair, morphs):
    monkeypatch.setattr(gui.recompute, "jit_enabled", lambda: False)
    w = MainWindow(pair, warm_up=True)
    qtbot.addWidget(w)
    assert not w.recompute.warming and w.recompute.report is None
    assert w.model.morph is not None and morphs[0][0] == threading.get_ident()
    assert w.statusBar().currentMessage() == "ready" and w._compare is not None


def test_with_frames_evaluates_the_morph_where_it_is_computed():
    seen = []

    class Morph:
        def at(self, t):
            seen.append((t, threading.get_ident()))

    class Broken:
        def at(self, t):
            raise ValueError("no frames")

    result = (Morph(), None)
    assert with_frames(lambda: result)() is result
    assert seen == [(0.5, threading.get_ident())]
    assert with_frames(lambda: (None, "error"))() == (None, "error")
    broken = (Broken(), None)
    assert with_frames(lambda: broken)() is broken  # the error is the UI thread's to meet


def test_jit_enabled_follows_numba_disable_jit():
    code = "from gui.warmup import jit_enabled; print(jit_enabled())"
    out = [subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True,
                          env=dict(os.environ, NUMBA_DISABLE_JIT=v), timeout=120).stdout.strip()
           for v in ("1", "0")]
    assert out == ["False", "True"]


def test_the_compile_watch_speaks_once_and_only_while_watching():
    heard = []
    watch = CompileWatch(lambda: heard.append(threading.get_ident()))
    data = {"dispatcher": None, "args": (), "return_type": None}
    with event.trigger_event("numba:compile", data=data):
        pass
    assert heard == []
    with watch.watching():
        for _ in range(2):
            with event.trigger_event("numba:compile", data=data):
                pass
    with event.trigger_event("numba:compile", data=data):
        pass
    assert heard == [threading.get_ident()]


def test_a_failing_step_is_reported_and_the_others_run():
    ran = []
    report = warm_kernels([("a", lambda: ran.append("a")), ("b", lambda: 1 / 0),
                           ("c", lambda: ran.append("c"))])
    assert ran == ["a", "c"] and list(report.seconds) == ["a", "b", "c"]
    assert list(report.failed) == ["b"] and "ZeroDivisionError" in report.failed["b"]
    assert report.thread == threading.get_ident()


COVERAGE = textwrap.dedent("""
    import json, sys
    import numpy as np
    from numba.core.registry import CPUDispatcher
    import growmorph, gui.warmup
    from gui.model import EditorModel
    from growmorph.io.svg_in import read_input
    from growmorph.io.svg_out import animated_svg
    from shapely.geometry import Polygon

    report = gui.warmup.warm_kernels()

    def signatures():
        out = {}
        for name, mod in list(sys.modules.items()):
            if name.startswith("growmorph"):
                for attr, d in vars(mod).items():
                    if isinstance(d, CPUDispatcher):
                        out[d.py_func.__module__ + "." + d.py_func.__qualname__] = \\
                            sorted(map(str, d.overloads))
        return out

    warm = signatures()

    def blob(n, k, amp, phase=0.0):
        a = np.linspace(0, 2 * np.pi, n, endpoint=False)
        r = 1 + amp * np.sin(k * a + phase)
        return np.column_stack([r * np.cos(a), r * np.sin(a)])

    ex = sys.argv[1]
    pairs = [(blob(200, 5, 0.3), blob(200, 3, 0.5, 0.4)),
             (read_input(ex + "/spiral-source.svg"), read_input(ex + "/spiral-target.svg")),
             (Polygon([(0, 0), (9, 0), (9, 9), (0, 9)], [[(2, 2), (5, 2), (5, 5), (2, 5)]]),
              Polygon([(1, 1), (10, 1), (10, 10), (1, 10)]))]
    for source, target in pairs:
        for method in growmorph.METHODS:
            m = EditorModel()
            m.set_shape("source", source)
            m.set_shape("target", target)
            m.set_option("method", method)
            m.set_time(0.3)
            m.frame(); m.crossing_frames()
            if m.morph is not None:
                m.morph.meta.get("certified")
                animated_svg(m.morph, frames=8)
    after = signatures()
    new = {k: sorted(set(v) - set(warm.get(k, []))) for k, v in after.items()}
    print(json.dumps({"failed": report.failed, "steps": list(report.seconds),
                      "kernels": len(warm), "new": {k: v for k, v in new.items() if v}}))
""")


def test_the_warm_up_meets_every_kernel_the_editor_meets():
    """Checked on the signatures numba holds in memory (loaded or compiled alike), so the
    answer is the same on a cold machine and a warm one; the JIT is on in the subprocess."""
    import json

    run = subprocess.run([sys.executable, "-c", COVERAGE, str(REPO / "examples")], cwd=REPO,
                         env=dict(os.environ, NUMBA_DISABLE_JIT="0"), capture_output=True,
                         text=True, timeout=900)
    assert run.returncode == 0, run.stderr[-3000:]
    out = json.loads(run.stdout.strip().splitlines()[-1])
    assert out["new"] == {}  # kernel -> signatures first met after the warm-up
    assert out["failed"] == {}
    assert out["kernels"] >= 40  # the warm-up met the kernels of every module
    assert out["steps"] == ["auto", *[k for k in growmorph.METHODS if k != "auto"], "holes"]
