"""Side by side: the same pair with another method, at the same time, next to the canvas."""

from PySide6.QtGui import QBrush, QColor, QPainter, QPen
from PySide6.QtWidgets import QComboBox, QGraphicsScene, QGraphicsView, QVBoxLayout, QWidget

import growmorph
from growmorph.errors import GrowmorphError

from .canvas import FRAME_FILL, _rings_path


class CompareView(QWidget):
    """Shows the model's pair morphed by a second method; follows placement and time."""

    def __init__(self, model, method: str = "linear", parent=None):
        super().__init__(parent)
        self.model = model
        self.method = QComboBox()
        for name in growmorph.METHODS:
            self.method.addItem(name, name)
        self.method.setCurrentIndex(max(self.method.findData(method), 0))
        self.method.currentIndexChanged.connect(lambda _i: self._invalidate())
        self.view = QGraphicsView(QGraphicsScene(self))
        self.view.setRenderHint(QPainter.Antialiasing)
        self.view.setBackgroundBrush(QColor("white"))
        layout = QVBoxLayout(self)
        layout.addWidget(self.method)
        layout.addWidget(self.view, 1)
        self._morph, self._error, self._stale = None, None, True
        model.subscribe(self._on_model)
        self.redraw()

    def _invalidate(self):
        self._stale = True
        self.redraw()

    def _on_model(self, what):
        if what != "time":
            self._stale = True
        self.redraw()

    def showEvent(self, event):
        super().showEvent(event)
        self.redraw()  # what changed while hidden

    @property
    def morph(self):
        if self._stale:
            self._stale = False
            self._morph = self._error = None
            if self.model.ready:
                try:
                    self._morph = growmorph.morph(self.model.placed("source"),
                                                  self.model.placed("target"),
                                                  method=self.method.currentData())
                except GrowmorphError as err:
                    self._error = err
        return self._morph

    def redraw(self):
        """Draw the second method's frame at the model's time; hidden, nothing is
        morphed (an edit only marks the morph stale: it runs on the UI thread)."""
        if not self.isVisible():
            return
        scene = self.view.scene()
        scene.clear()
        m = self.morph
        if m is None:
            if self._error is not None:
                scene.addText(str(self._error))
            return
        f = m.at(self.model.time)
        path = _rings_path([f[lo:hi] for lo, hi in m.rings])  # even-odd: holes stay open
        scene.addPath(path, QPen(QColor("#1d3d6b"), 0), QBrush(FRAME_FILL))
        frames = m.frames(21)
        lo, hi = frames.reshape(-1, 2).min(axis=0), frames.reshape(-1, 2).max(axis=0)
        pad = 0.1 * float((hi - lo).max() or 1.0)
        self.view.fitInView(lo[0] - pad, -hi[1] - pad, hi[0] - lo[0] + 2 * pad,
                            hi[1] - lo[1] + 2 * pad)
