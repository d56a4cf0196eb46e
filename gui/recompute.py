"""Slow morphs are recomputed off the UI thread, after the edits pause.

While a morph takes less than :data:`SLOW_SECONDS` the model computes it
when asked, on the UI thread. Once one takes longer (``auto`` on large
shapes), edits set ``model.defer``: the widgets keep showing the last
result, and after :data:`PAUSE_MS` without edits the state's morph is
computed in a worker thread and handed back to the model, which
discards it if the state changed meanwhile.
"""

from PySide6.QtCore import QObject, QRunnable, QThreadPool, QTimer, Signal

SLOW_SECONDS = 0.03
PAUSE_MS = 40


class _Done(QObject):
    finished = Signal(int, object)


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

    def wait(self, ms: int = 5000) -> bool:
        """Block until queued jobs are done (for tests and headless use)."""
        return self.pool.waitForDone(ms)
