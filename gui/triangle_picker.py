"""The triangle picker (thesis 5.4.1): three shapes at the corners, drag a point, see the mix.

:class:`PickerState` is plain Python (the three corner shapes as a
:class:`growmorph.multimorph.ShapeSpace`, the picked point, listeners);
:class:`TrianglePicker` draws it and writes the dragged point back through
it; :func:`install_picker` adds a "Triangle picker" entry to a menu of the
main window, which opens the picker in a dock (built on first use, since the
default corners are glyphs of three fonts).

A point outside the triangle extrapolates (the weights go negative, as in
the thesis's Figure 5.4e); the weights are shown under the triangle.
"""

import numpy as np
from PySide6.QtCore import QPointF, Qt, Signal
from PySide6.QtGui import QAction, QColor, QPainter, QPainterPath, QPen
from PySide6.QtWidgets import QDockWidget, QHBoxLayout, QLabel, QLineEdit, QVBoxLayout, QWidget

from growmorph.errors import GrowmorphError
from growmorph.multimorph import ShapeSpace

#: The picker's triangle, y up: equilateral with side 1.
TRIANGLE = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, np.sqrt(3) / 2]])
#: Default corner fonts (files shipped with matplotlib) for a letter.
CORNER_FONTS = ("DejaVuSans", "DejaVuSerif-Bold", "cmtt10")


class PickerState:
    """The picker's model: a space of three shapes and the picked point (no Qt).

    Parameters
    ----------
    shapes : sequence of three shapes
        Anything :class:`ShapeSpace` takes (rings of any counts are resampled).
    vertices : int
        Vertices of the common resampling.
    """

    def __init__(self, shapes, vertices: int = 300):
        self._listeners = []
        self.point = TRIANGLE.mean(axis=0)
        self.set_shapes(shapes, vertices)

    def set_shapes(self, shapes, vertices: int = 300):
        shapes = list(shapes)
        if len(shapes) != 3:
            raise GrowmorphError(f"the triangle picker takes three shapes, got {len(shapes)}")
        self.space = ShapeSpace(shapes, vertices=vertices)
        self._notify()

    def subscribe(self, callback):
        self._listeners.append(callback)

    def _notify(self):
        for cb in self._listeners:
            cb()

    def set_point(self, point):
        self.point = np.asarray(point, dtype=np.float64).copy()
        self._notify()

    @property
    def weights(self) -> np.ndarray:
        """The barycentric weights of the point (negative outside the triangle)."""
        return self.space.triangle_weights(self.point, (0, 1, 2), TRIANGLE)

    def shape(self) -> np.ndarray:
        """The combination at the picked point, ``(N, 2)``."""
        return self.space.combine(self.weights)


def _rings_path(shape, rings, to_px) -> QPainterPath:
    path = QPainterPath()
    path.setFillRule(Qt.OddEvenFill)
    for lo, hi in rings:
        pts = to_px(shape[lo:hi])
        path.moveTo(QPointF(*pts[0]))
        for x, y in pts[1:]:
            path.lineTo(QPointF(x, y))
        path.closeSubpath()
    return path


def _fitter(shapes, centre, size):
    """y-up shape coordinates -> pixels: all ``shapes`` in a ``size`` box at ``centre``."""
    pts = np.concatenate([np.asarray(s).reshape(-1, 2) for s in shapes])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    scale = size / max(float((hi - lo).max()), 1e-12)
    mid = (lo + hi) / 2

    def to_px(p):
        q = (np.asarray(p) - mid) * scale
        return np.column_stack([centre[0] + q[:, 0], centre[1] - q[:, 1]])

    return to_px


class TrianglePicker(QWidget):
    """The triangle on the left with the corner shapes, the picked shape on the right."""

    picked = Signal(object)  # the weights, after every change of the point

    def __init__(self, state: PickerState, parent=None):
        super().__init__(parent)
        self.state = state
        self.setMinimumSize(360, 200)
        self.label = QLabel(self)
        state.subscribe(self._on_state)
        self._on_state()

    # -- geometry: the triangle fills a square on the left ----------------------------------
    def _frame(self):
        side = min(self.width() / 2, self.height() - 24)
        margin = 0.14 * side
        return margin, side - 2 * margin, side

    def triangle_px(self) -> np.ndarray:
        """The triangle's corners in widget pixels."""
        margin, span, side = self._frame()
        base = margin + span * (1 - TRIANGLE[2, 1]) / 2  # centred vertically
        x = margin + span * TRIANGLE[:, 0]
        y = side - base - span * TRIANGLE[:, 1]
        return np.column_stack([x, y])

    def to_pixels(self, point) -> np.ndarray:
        """A point of the triangle's plane in widget pixels."""
        margin, span, side = self._frame()
        base = margin + span * (1 - TRIANGLE[2, 1]) / 2
        p = np.asarray(point, dtype=np.float64)
        return np.array([margin + span * p[0], side - base - span * p[1]])

    def from_pixels(self, x, y) -> np.ndarray:
        margin, span, side = self._frame()
        base = margin + span * (1 - TRIANGLE[2, 1]) / 2
        return np.array([(x - margin) / span, (side - base - y) / span])

    # -- state -> widget, widget -> state ------------------------------------------------------
    def _on_state(self):
        w = self.state.weights
        self.label.setText("weights " + "  ".join(f"{v:+.2f}" for v in w))
        self.label.adjustSize()
        self.label.move(6, max(self.height() - self.label.height() - 4, 0))
        self.picked.emit(w)
        self.update()

    def resizeEvent(self, event):
        super().resizeEvent(event)
        self._on_state()

    def mousePressEvent(self, event):
        if event.button() == Qt.LeftButton:
            self._pick(event)

    def mouseMoveEvent(self, event):
        if event.buttons() & Qt.LeftButton:
            self._pick(event)

    def _pick(self, event):
        pos = event.position()
        self.state.set_point(self.from_pixels(pos.x(), pos.y()))

    # -- drawing ------------------------------------------------------------------------------
    def paintEvent(self, event):
        painter = QPainter(self)
        painter.setRenderHint(QPainter.Antialiasing)
        painter.fillRect(self.rect(), QColor("white"))
        space = self.state.space
        rings = space.rings
        corners = self.triangle_px()
        painter.setPen(QPen(QColor("#888888"), 1.5))
        tri = QPainterPath()
        tri.moveTo(QPointF(*corners[0]))
        for c in corners[1:]:
            tri.lineTo(QPointF(*c))
        tri.closeSubpath()
        painter.drawPath(tri)
        _, span, side = self._frame()
        thumb = 0.22 * span
        for shape, corner in zip(space.shapes, corners):
            to_px = _fitter([shape], corner, thumb)
            painter.setPen(QPen(QColor("#1d3d6b"), 1))
            painter.setBrush(QColor(58, 123, 213, 110))
            painter.drawPath(_rings_path(shape, rings, to_px))
        px, py = self.to_pixels(self.state.point)
        painter.setPen(QPen(QColor("#d62728"), 2))
        painter.drawLine(QPointF(px - 6, py), QPointF(px + 6, py))
        painter.drawLine(QPointF(px, py - 6), QPointF(px, py + 6))
        shape = self.state.shape()
        big = min(self.width() - side, self.height() - 24) * 0.8
        centre = (side + (self.width() - side) / 2, (self.height() - 24) / 2)
        to_px = _fitter([*space.shapes, shape], centre, big)
        painter.setPen(QPen(QColor("#1d3d6b"), 1.2))
        painter.setBrush(QColor("#3a7bd5"))
        painter.drawPath(_rings_path(shape, rings, to_px))
        painter.end()


class PickerDock(QDockWidget):
    """A dock with the picker and a letter box: the corners are that letter in three fonts."""

    def __init__(self, parent=None, letter: str = "A"):
        super().__init__("Triangle picker", parent)
        self.letter = QLineEdit(letter)
        self.letter.setMaxLength(1)
        self.letter.setFixedWidth(40)
        self.message = QLabel()
        self.message.setStyleSheet("color: #a00000")
        self.state = PickerState(self._glyphs(letter))
        self.picker = TrianglePicker(self.state)
        self.letter.editingFinished.connect(self._letter_changed)
        top = QHBoxLayout()
        top.addWidget(QLabel("letter"))
        top.addWidget(self.letter)
        top.addWidget(self.message, 1)
        box = QVBoxLayout()
        box.addLayout(top)
        box.addWidget(self.picker, 1)
        body = QWidget()
        body.setLayout(box)
        self.setWidget(body)

    @staticmethod
    def _glyphs(letter):
        from growmorph.multimorph.fonts import letter_set

        names, shapes = letter_set(letter)
        chosen = [shapes[names.index(f)] for f in CORNER_FONTS if f in names]
        return (chosen + shapes)[:3] if len(chosen) < 3 else chosen

    def _letter_changed(self):
        text = self.letter.text()
        if not text:
            return
        try:
            self.state.set_shapes(self._glyphs(text))
            self.message.setText("")
        except GrowmorphError as err:
            self.message.setText(str(err))


def install_picker(window, menu) -> QAction:
    """Add a checkable "Triangle picker" entry to ``menu``; it shows a dock on ``window``."""
    action = QAction("Triangle picker", window)
    action.setCheckable(True)

    def toggle(on):
        dock = getattr(window, "picker_dock", None)
        if on and dock is None:
            dock = window.picker_dock = PickerDock(window)
            window.addDockWidget(Qt.RightDockWidgetArea, dock)
            dock.visibilityChanged.connect(action.setChecked)
        if dock is not None:
            dock.setVisible(on)

    action.toggled.connect(toggle)
    menu.addAction(action)
    return action
