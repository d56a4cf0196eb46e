"""Slow morphs are recomputed off the UI thread, after the edits pause.

While a morph takes less than :data:`SLOW_SECONDS` the model computes it
when asked, on the UI thread. Once one takes longer (``auto`` on large
shapes), edits set ``model.defer``: the widgets keep showing the last
result, and after :data:`PAUSE_MS` without edits the state's morph is
computed in a worker thread and handed back to the model, which
discards it if the state changed meanwhile.

The validity certificate of a morph (``meta["certified"]``, exact but
slower than the morph itself) is always computed in the worker: the
editor asks for it with :meth:`Recomputer.certify` and the model tells its
observers ``"certified"`` when it is there. A certificate the library
cannot give (a morph of several rings before it certifies those, or one
that fails) is no certificate: :meth:`Recomputer.certificate` reports it as
``None`` with the reason, never raises.

At start-up the editor can warm the compiled kernels
(:meth:`Recomputer.warm_up`, see :mod:`gui.warmup`): the model is deferred
while the warm-up lasts, so the first preview and every edit meanwhile are
computed in the worker (ahead of the warm-up steps still waiting), never
on the UI thread while numba compiles.
"""

from PySide6.QtCore import QObject, QRunnable, QThreadPool, QTimer, Signal

from .warmup import CompileWatch, KernelWarmup, WarmupReport, jit_enabled, warm_steps, with_frames

#: Morph jobs go before warm-up steps waiting in the worker's queue.
MORPH_PRIORITY, WARMUP_PRIORITY = 1, 0

SLOW_SECONDS = 0.03
PAUSE_MS = 40


class _Done(QObject):
    finished = Signal(int, object)
    certified = Signal(int, object)


def _read_certificate(morph) -> dict:
    """``{"certified", "first_invalid_t", "reason"}`` of a morph (computed if need be).

    ``certified`` is None when the morph has no certificate or the library
    cannot give one; ``reason`` then says why, if it raised.
    """
    try:
        certified = morph.meta.get("certified")
        return {"certified": certified, "first_invalid_t": morph.meta.get("first_invalid_t"),
                "reason": ""}
    except Exception as err:  # noqa: BLE001  (a missing certificate must not stop the editor)
        return {"certified": None, "first_invalid_t": None, "reason": str(err)}


class _Certify(QRunnable):
    def __init__(self, version, morph, done):
        super().__init__()
        self.version, self.morph, self.done = version, morph, done

    def run(self):
        result = None
        try:
            result = _read_certificate(self.morph)  # computes it, if the morph has one
        finally:
            self.done.certified.emit(self.version, (self.morph, result))


class _Job(QRunnable):
    def __init__(self, version, compute, done):
        super().__init__()
        self.version, self.compute, self.done = version, compute, done

    def run(self):
        self.done.finished.emit(self.version, self.compute())  # queued to the UI thread


class Recomputer(QObject):
    """Watches a model; defers and backgrounds its morph when computing it is slow.

    Signals ``compiling`` (numba started compiling during the warm-up) and
    ``warmed`` (the warm-up is over; its :class:`gui.warmup.WarmupReport`)
    arrive in the UI thread.
    """

    compiling = Signal()
    warmed = Signal(object)

    def __init__(self, model, parent=None, slow_seconds: float = SLOW_SECONDS):
        super().__init__(parent)
        self.model = model
        self.slow_seconds = slow_seconds
        self.pool = QThreadPool(self)
        self.pool.setMaxThreadCount(1)
        self._done = _Done()
        self._done.finished.connect(self._finished)
        self._done.certified.connect(self._certified)
        self._certifying = None  # the latest morph whose certificate was asked for
        self._checked = None  # the latest morph whose certificate job is done
        self._result = None  # (morph, what _read_certificate said) of the latest job
        self.certificates = QThreadPool(self)  # its own thread: a morph never waits for one
        self.certificates.setMaxThreadCount(1)
        self.timer = QTimer(self)
        self.timer.setSingleShot(True)
        self.timer.setInterval(PAUSE_MS)
        self.timer.timeout.connect(self._start)
        self.pending = 0
        self.warming = False  # warm-up steps are in the worker
        self.report = None  # the WarmupReport of the warm-up, filled as its steps end
        self._warm_jobs = []  # its KernelWarmup jobs, kept until all are done
        self._warm_left = 0  # how many of them are not done yet
        self._watch = None  # its CompileWatch
        model.subscribe(self._on_model)

    def warm_up(self, steps=None) -> bool:
        """Compile (or load from numba's cache) the kernels in the worker; whether it started.

        Call it before the first morph is asked for. While the warm-up lasts
        the model is deferred: the morph of the current state is the
        worker's first job (its frames evaluated there too), each edit's
        morph goes ahead of the steps still waiting, and ``compiling`` is
        emitted once if numba compiles anything, in any thread. ``warmed``
        follows the last step. Does nothing, and returns False, when kernels
        are not compiled (``NUMBA_DISABLE_JIT=1``).

        Parameters
        ----------
        steps : list of (str, callable), optional
            The warm-up steps (default :func:`gui.warmup.warm_steps`).
        """
        if not jit_enabled() or self.warming:
            return False
        steps = list(warm_steps() if steps is None else steps)
        self.warming = True
        self.model.defer = True
        self.report = WarmupReport()
        self._watch = CompileWatch(self.compiling.emit)  # emitted in a worker: queued here
        self._watch.start()
        if self.model.ready:
            self._start()  # the first preview: the worker's first job
        for name, work in steps:
            job = KernelWarmup(name, work)
            job.signals.done.connect(self._step_done)
            self._warm_jobs.append(job)
            self._warm_left += 1
            self.pool.start(job, WARMUP_PRIORITY)
        if not steps:
            self._warmed()
        return True

    def _step_done(self, name, seconds, failed, thread):
        self.report.add(name, seconds, failed)
        self.report.thread = thread
        self._warm_left -= 1
        if self._warm_left == 0:
            self._warmed()

    def _warmed(self):
        self._watch.stop()
        self._warm_jobs = []
        self.warming = False
        if self.pending == 0 and not self.timer.isActive():  # else a result on its way
            self.model.defer = False
        self.warmed.emit(self.report)

    def _on_model(self, what):
        if what in ("time", "computed"):
            return
        if self.warming or self.model.compute_seconds >= self.slow_seconds:
            self.model.defer = True
            self.timer.start()  # restarts: one job once the edits pause

    def _start(self):
        version, compute = self.model.job()
        if self.warming:  # its frames too, so that drawing it compiles nothing here
            compute = with_frames(compute)
        self.pending += 1
        self.pool.start(_Job(version, compute, self._done), MORPH_PRIORITY)

    def _finished(self, version, result):
        self.pending -= 1
        if self.model.set_result(version, result) and not self.warming:
            self.model.defer = False

    def certify(self, morph) -> bool:
        """Compute ``morph``'s certificate in the worker; whether it is still on its way.

        False once ``meta`` holds it (or has none to give).
        """
        if morph is None or morph is self._checked:
            return False
        try:
            if "certified" in morph.meta:
                return False
        except Exception:  # noqa: BLE001  (an odd meta: nothing to wait for)
            return False
        if morph is not self._certifying:
            self._certifying = morph
            self.certificates.clear()  # certificates of older states that have not started
            self.certificates.start(_Certify(self.model.version, morph, self._done))
        return True

    def certificate(self, morph) -> dict:
        """``{"certified": True/False/None, "first_invalid_t", "reason"}``; never raises.

        Read from the morph once :meth:`certify` says it is there (None:
        the morph has none, or the library could not give one: see
        ``reason``).
        """
        if morph is None:
            return {"certified": None, "first_invalid_t": None, "reason": ""}
        if self._result is not None and self._result[0] is morph and self._result[1]:
            return self._result[1]
        try:
            known = "certified" in morph.meta
        except Exception:  # noqa: BLE001
            known = False
        if not known and morph is not self._checked:
            return {"certified": None, "first_invalid_t": None, "reason": ""}
        return _read_certificate(morph)

    def _certified(self, version, done):
        morph, result = done
        self._checked = morph
        self._result = (morph, result)
        if morph is self._certifying:
            self._certifying = None
        if version == self.model.version:
            self.model.notify_certified()

    def wait(self, ms: int = 5000) -> bool:
        """Block until queued jobs are done (for tests and headless use); whether they are.

        A morph waiting for the edits to pause starts now; results are
        delivered in between, and the jobs they start (the certificate of a
        new morph) are waited for too, each round for at most ``ms`` (-1: no
        limit).
        """
        from PySide6.QtCore import QCoreApplication

        while True:
            if self.timer.isActive():
                self.timer.stop()
                self._start()
            done = self.pool.waitForDone(ms) and self.certificates.waitForDone(ms)
            QCoreApplication.processEvents()  # deliver their results
            busy = self.warming or self.pending or self._certifying is not None
            if not done or not (busy or self.timer.isActive()):
                return done
