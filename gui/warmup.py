"""Warming growmorph's compiled loops in a worker when the editor starts.

On a machine whose numba cache is cold, the first morph compiles every
kernel it meets (:mod:`growmorph._jit`), about a minute on two cores. Done
by the first preview on the UI thread, that is a window frozen for a
minute. Instead the editor warms the kernels in its recompute worker
(:meth:`gui.recompute.Recomputer.warm_up`), one :class:`KernelWarmup` job
per step of :func:`warm_steps`: small made-up pairs morphed with every
family of method the editor shows, so numba compiles, or loads from its
cache, all the kernels off the UI thread. The UI thread computes no morph
meanwhile:

- the first preview is the worker's first job, and it also evaluates the
  morph's frames there (:func:`with_frames`), so drawing it on the UI
  thread compiles nothing; it shows as soon as its own kernels are ready;
- an edit during the warm-up is computed in the worker too, ahead of the
  warm-up steps still waiting (a morph job has the higher priority);
- the certificate is computed in its own worker, as always.

Numba compiles under one global lock: a job that needs a kernel another
thread is compiling waits for it, on a worker.

The status bar speaks only if numba actually compiles: :class:`CompileWatch`
listens for numba's ``"numba:compile"`` event (a kernel loaded from the
cache fires none) in any thread while the warm-up lasts, so on a warm
machine nothing is said. With ``NUMBA_DISABLE_JIT=1`` there is nothing to
compile and no warm-up at all (:func:`jit_enabled`).

Choices where nothing prescribes them:

- The sample shapes are made up (no font, no file): wavy blobs with deep
  bays, so a decomposition has several vanishing and growing parts and the
  geodesic growth bends around corners; and a square with a hole against
  one with two, for the ring pairing of shapes with holes. Kernels are
  compiled per argument type, not per size, so small shapes compile the
  same machine code as large ones; a kernel reached only by a rare case
  of geometry is compiled when it is first met, as before.
- Every method of :data:`growmorph.METHODS` is warmed, not only the
  default: the side-by-side view and the method menu reach them all, and
  one that compiles nothing costs milliseconds.
- A step that fails is skipped (the warm-up never stops the editor) and
  reported in :attr:`WarmupReport.failed`; whatever is still cold is
  compiled when it is first met, as before.
- The side-by-side view computes its morph on the UI thread when the
  model changes, so the window builds it only once the warm-up is done.
"""

import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np
from numba.core import config, event
from PySide6.QtCore import QObject, QRunnable, Signal

__all__ = ["COMPILING_MESSAGE", "CompileWatch", "KernelWarmup", "WarmupReport", "jit_enabled",
           "sample_pair", "warm_kernels", "warm_steps", "with_frames"]

COMPILING_MESSAGE = ("Compiling growmorph's fast loops for this machine, once (about a minute); "
                     "the preview appears when its loops are ready.")


def jit_enabled() -> bool:
    """Whether kernels are compiled at all (``NUMBA_DISABLE_JIT=1`` runs them as Python)."""
    return not config.DISABLE_JIT


def _blob(n: int, lobes: int, depth: float, phase: float = 0.0) -> np.ndarray:
    a = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    r = 1.0 + depth * np.sin(lobes * a + phase)
    return np.column_stack([r * np.cos(a), r * np.sin(a)])


def sample_pair() -> tuple:
    """Two small overlapping rings that differ in several bays (a source and a target)."""
    return _blob(48, 5, 0.45), _blob(40, 3, 0.6, 0.4)


def _sample_holes() -> tuple:
    """A square with one hole against a square with two: paired, opening and closing rings."""
    from shapely.geometry import Polygon

    def square(x, y, s):
        return [(x, y), (x + s, y), (x + s, y + s), (x, y + s)]

    source = Polygon(square(0, 0, 10), [square(3, 3, 3)])
    target = Polygon(square(1, 0, 10), [square(3.5, 3, 3), square(2, 7.5, 1.5)])
    return source, target


def warm_steps() -> list:
    """``(name, work)`` for each family of computation the editor does on a morph."""
    import growmorph
    from growmorph.io.svg_out import animated_svg

    source, target = sample_pair()

    def show(m):
        """What the preview does with a morph: a frame, the timeline's frames and crossings."""
        m.at(0.5)
        growmorph.crossing_frames(m.frames(21))

    def method(name):
        return lambda: show(growmorph.morph(source, target, method=name))

    def certified():
        m = growmorph.morph(source, target, method="auto")
        show(m)
        m.meta.get("certified")  # the certificate, as the editor's badge asks for it
        animated_svg(m, frames=4)  # the export's own loops, if any

    def holes():
        import shapely

        m = growmorph.morph(*_sample_holes(), method="auto")
        m.meta.get("certified")
        m.at(0.5)
        shapely.is_valid(m.geometry(0.5))

    steps = [("auto", certified)]
    steps += [(name, method(name)) for name in growmorph.METHODS if name != "auto"]
    steps.append(("holes", holes))
    return steps


@dataclass
class WarmupReport:
    """What a warm-up did: seconds per step, the steps that failed and why, its thread."""

    seconds: dict = field(default_factory=dict)
    failed: dict = field(default_factory=dict)
    thread: int = 0  # threading.get_ident() of the thread it ran in (the last step's)

    @property
    def total(self) -> float:
        return sum(self.seconds.values())

    def add(self, name: str, seconds: float, failed: str = ""):
        self.seconds[name] = seconds
        if failed:
            self.failed[name] = failed


def _run_step(work) -> tuple:
    """``(seconds, why it failed or "")`` of one step; never raises."""
    t0 = time.perf_counter()
    try:
        work()
        failed = ""
    except Exception as err:  # noqa: BLE001  (a warm-up must never stop the editor)
        failed = f"{type(err).__name__}: {err}"
    return time.perf_counter() - t0, failed


def warm_kernels(steps=None) -> WarmupReport:
    """Run every warm-up step (default :func:`warm_steps`) once, in this thread.

    Returns
    -------
    WarmupReport
        Never raises for a failing step: it is listed in ``failed``.
    """
    report = WarmupReport(thread=threading.get_ident())
    for name, work in (warm_steps() if steps is None else steps):
        report.add(name, *_run_step(work))
    return report


def with_frames(compute):
    """``compute`` followed by an evaluation of the morph it returns, in the same thread.

    ``compute`` returns a :class:`gui.model.Result`; evaluating a frame there
    compiles (or loads) the frame loops before the UI thread draws it.
    """

    def computed():
        result = compute()
        morph = result[0]
        if morph is not None:
            try:
                morph.at(0.5)
            except Exception:  # noqa: BLE001  (the UI thread meets the error as usual)
                pass
        return result

    return computed


class CompileWatch(event.Listener):
    """Calls ``on_first()`` when numba starts its first compilation while watching.

    Numba fires ``"numba:compile"`` in the compiling thread, only for a
    kernel it compiles (one loaded from the cache fires nothing); the
    callback must therefore be thread-safe (emitting a Qt signal is).
    """

    def __init__(self, on_first):
        self.on_first, self.fired = on_first, False

    def on_start(self, ev):
        if not self.fired:
            self.fired = True
            self.on_first()

    def on_end(self, ev):
        pass

    def start(self):
        event.register("numba:compile", self)

    def stop(self):
        event.unregister("numba:compile", self)

    @contextmanager
    def watching(self):
        self.start()
        try:
            yield self
        finally:
            self.stop()


class _Signals(QObject):
    done = Signal(str, float, str, object)  # name, seconds, why it failed ("": it did not), thread


class KernelWarmup(QRunnable):
    """One warm-up step as a thread-pool job; ``signals.done`` says how it went.

    The signal is queued to the thread its receiver lives in (the UI
    thread), so the window hears of it between two of its own events.
    """

    def __init__(self, name: str, work):
        super().__init__()
        self.name, self.work = name, work
        self.signals = _Signals()
        self.setAutoDelete(False)  # the recompute object keeps it until it is done

    def run(self):
        seconds, failed = _run_step(self.work)
        self.signals.done.emit(self.name, seconds, failed, threading.get_ident())
