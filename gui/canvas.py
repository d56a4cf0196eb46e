"""The canvas: shapes, their decomposition and the current frame, in a QGraphicsView.

Scene coordinates are y-down, so every point is drawn at ``(x, -y)``. The
canvas observes the model and redraws; dragging a shape with the mouse
moves it through the model (one undo step per drag), and so does the
keyboard (arrows move, ``+``/``-`` scale, ``[``/``]`` rotate the selected
shape). Clicking a part selects it, so the panel can set its method.
"""

import numpy as np
from PySide6.QtCore import QPointF, Qt, Signal
from PySide6.QtGui import QBrush, QColor, QPainter, QPainterPath, QPen, QPolygonF
from PySide6.QtWidgets import QGraphicsScene, QGraphicsView

from growmorph.io.svg_out import COLOURS

ROLE_PENS = {"source": QColor("#1d3d6b"), "target": QColor("#7a2e8e")}
FRAME_FILL = QColor(58, 123, 213, 170)


def _polygon(ring) -> QPolygonF:
    return QPolygonF([QPointF(float(x), float(-y)) for x, y in np.asarray(ring)])


class Canvas(QGraphicsView):
    """Draws the model; mouse and keys edit the placement of the selected shape."""

    part_clicked = Signal(int)

    def __init__(self, model, parent=None):
        super().__init__(parent)
        self.model = model
        self.setScene(QGraphicsScene(self))
        self.setRenderHint(QPainter.Antialiasing)
        self.setBackgroundBrush(QColor("white"))
        self.setFocusPolicy(Qt.StrongFocus)
        self.selected = "target"
        self._drag = None
        self._fitted = False
        self.show_decomposition = True
        self.show_frame = True
        model.subscribe(self._on_model)
        self.redraw()

    # -- drawing ---------------------------------------------------------------------
    def _on_model(self, what):
        self.redraw()

    def redraw(self):
        scene = self.scene()
        scene.clear()
        m = self.model
        # The frame first, the parts over it in light translucent colours, the
        # core opaque on top: the core never moves, and its colour stays true.
        frame = m.frame() if self.show_frame else None
        if frame is not None:
            path = QPainterPath()
            path.addPolygon(_polygon(frame))
            path.closeSubpath()
            scene.addPath(path, QPen(QColor("#1d3d6b"), 0), QBrush(FRAME_FILL))
        dec = m.decomposition if self.show_decomposition else None
        if dec is not None:
            for part in dec.parts:
                colour = QColor(COLOURS[part.kind])
                colour.setAlpha(90)
                scene.addPolygon(_polygon(part.ring), QPen(Qt.NoPen), QBrush(colour))
            scene.addPolygon(_polygon(dec.core), QPen(Qt.NoPen), QBrush(QColor(COLOURS["core"])))
        for role in ("source", "target"):
            ring = m.placed(role)
            if ring is None:
                continue
            pen = QPen(ROLE_PENS[role], 2 if role == self.selected else 1)
            pen.setCosmetic(True)
            if role == "target":
                pen.setStyle(Qt.DashLine)
            if m.error is not None and role == self.selected:
                pen.setColor(QColor("red"))
            scene.addPolygon(_polygon(ring), pen)
        if not self._fitted and m.ready:
            self.fit()

    def fit(self):
        rect = self.scene().itemsBoundingRect()
        if rect.isValid() and rect.width() > 0:
            self.fitInView(rect.adjusted(-rect.width() * 0.1, -rect.height() * 0.1,
                                         rect.width() * 0.1, rect.height() * 0.1),
                           Qt.KeepAspectRatio)
            self._fitted = True

    def resizeEvent(self, event):
        super().resizeEvent(event)
        self._fitted = False
        self.fit()

    # -- editing ---------------------------------------------------------------------
    def _model_point(self, pos):
        p = self.mapToScene(pos)
        return np.array([p.x(), -p.y()])

    def _hit(self, point):
        """The shape under a model point, the selected one first."""
        from shapely.geometry import Point, Polygon

        for role in (self.selected, *(r for r in ("source", "target") if r != self.selected)):
            ring = self.model.placed(role)
            if ring is not None and Polygon(ring).buffer(0).contains(Point(*point)):
                return role
        return None

    def _part_at(self, point):
        from shapely.geometry import Point, Polygon

        dec = self.model.decomposition
        if dec is None:
            return None
        for part in dec.parts:
            if Polygon(part.ring).buffer(0).contains(Point(*point)):
                return part.id
        return None

    def mousePressEvent(self, event):
        point = self._model_point(event.position().toPoint())
        if event.button() == Qt.LeftButton:
            part = self._part_at(point) if event.modifiers() & Qt.ShiftModifier else None
            if part is not None:
                self.part_clicked.emit(part)
                return
            role = self._hit(point)
            if role is not None:
                self.selected = role
                self._drag = point
                self.redraw()
                return
        super().mousePressEvent(event)

    def mouseMoveEvent(self, event):
        if self._drag is not None:
            point = self._model_point(event.position().toPoint())
            d = point - self._drag
            self._drag = point
            self.model.move(self.selected, float(d[0]), float(d[1]), merge=True)
            return
        super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event):
        if self._drag is not None:
            self._drag = None
            self.model.end_merge()  # one undo step per drag
            return
        super().mouseReleaseEvent(event)

    def keyPressEvent(self, event):
        m, role = self.model, self.selected
        if m.placed(role) is None:
            return super().keyPressEvent(event)
        ring = m.placed(role)
        step = 0.02 * float(np.ptp(ring, axis=0).max())
        p = m.placement(role)
        key = event.key()
        moves = {Qt.Key_Left: (-step, 0), Qt.Key_Right: (step, 0), Qt.Key_Up: (0, step),
                 Qt.Key_Down: (0, -step)}
        if key in moves:
            m.move(role, *moves[key])
        elif key in (Qt.Key_Plus, Qt.Key_Equal):
            m.place(role, scale=p.scale * 1.05)
        elif key == Qt.Key_Minus:
            m.place(role, scale=p.scale / 1.05)
        elif key == Qt.Key_BracketLeft:
            m.place(role, angle=p.angle + np.radians(5))
        elif key == Qt.Key_BracketRight:
            m.place(role, angle=p.angle - np.radians(5))
        elif key == Qt.Key_Tab:
            self.selected = "source" if role == "target" else "target"
            self.redraw()
        else:
            super().keyPressEvent(event)
