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
observers ``"certified"`` when it is there.
"""

from PySide6.QtCore import QObject, QRunnable, QThreadPool, QTimer, Signal

SLOW_SECONDS = 0.03
PAUSE_MS = 40


class _Done(QObject):
    finished = Signal(int, object)
    certified = Signal(int, object)


class _Certify(QRunnable):
    def __init__(self, version, morph, done):
        super().__init__()
        self.version, self.morph, self.done = version, morph, done

    def run(self):
        try:
            self.morph.meta.get("certified")  # computes the certificate, if the morph has one
        finally:
            self.done.certified.emit(self.version, self.morph)


class _Job(QRunnable):
    def __init__(self, version, compute, done):
        super().__init__()
        self.version, self.compute, self.done = version, compute, done

    def run(self):
        self.done.finished.emit(self.version, self.compute())  # queued to the UI thread


class Recomputer(QObject):
    """Watches a model; defers and backgrounds its morph when computing it is slow."""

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
        self.certificates = QThreadPool(self)  # its own thread: a morph never waits for one
        self.certificates.setMaxThreadCount(1)
        self.timer = QTimer(self)
        self.timer.setSingleShot(True)
        self.timer.setInterval(PAUSE_MS)
        self.timer.timeout.connect(self._start)
        self.pending = 0
        model.subscribe(self._on_model)

    def _on_model(self, what):
        if what in ("time", "computed"):
            return
        if self.model.compute_seconds >= self.slow_seconds:
            self.model.defer = True
            self.timer.start()  # restarts: one job once the edits pause

    def _start(self):
        version, compute = self.model.job()
        self.pending += 1
        self.pool.start(_Job(version, compute, self._done))

    def _finished(self, version, result):
        self.pending -= 1
        if self.model.set_result(version, result):
            self.model.defer = False

    def certify(self, morph) -> bool:
        """Compute ``morph``'s certificate in the worker; whether it is still on its way.

        False once ``meta`` holds it (or has none to give).
        """
        if morph is None or "certified" in morph.meta or morph is self._checked:
            return False
        if morph is not self._certifying:
            self._certifying = morph
            self.certificates.clear()  # certificates of older states that have not started
            self.certificates.start(_Certify(self.model.version, morph, self._done))
        return True

    def _certified(self, version, morph):
        self._checked = morph
        if morph is self._certifying:
            self._certifying = None
        if version == self.model.version:
            self.model.notify_certified()

    def wait(self, ms: int = 5000) -> bool:
        """Block until queued jobs are done (for tests and headless use)."""
        from PySide6.QtCore import QCoreApplication

        done = self.pool.waitForDone(ms) and self.certificates.waitForDone(ms)
        QCoreApplication.processEvents()  # deliver their results
        return done
