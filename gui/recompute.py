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
"""

from PySide6.QtCore import QObject, QRunnable, QThreadPool, QTimer, Signal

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
        self._result = None  # (morph, what _read_certificate said) of the latest job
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
        """Block until queued jobs are done (for tests and headless use)."""
        from PySide6.QtCore import QCoreApplication

        done = self.pool.waitForDone(ms) and self.certificates.waitForDone(ms)
        QCoreApplication.processEvents()  # deliver their results
        return done
