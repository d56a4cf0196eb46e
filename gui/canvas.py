"""The canvas: shapes, their decomposition and the current frame, in a QGraphicsView.

Scene coordinates are y-down, so every point is drawn at ``(x, -y)``. The
canvas observes the model and redraws; dragging a shape with the mouse
moves it through the model (one undo step per drag), its corner handle
scales it and the round handle above it rotates it, and so does the
keyboard (arrows move, ``+``/``-`` scale, ``[``/``]`` rotate the selected
shape). Shift-clicking a part selects it, so the panel can set its method.

A shape may have holes and several pieces: every ring is drawn, regions
are filled even-odd (a hole is a hole), and placement, vertex edits and
hit tests take all rings. :meth:`Canvas.start_hole` draws a hole inside
the selected shape. For a morph of several rings the decomposition shown is
that of every paired ring (``meta["ring_plan"]``, see
:func:`gui.model.ring_regions`), coloured by what the material does, and
shift-click selects the ring a part belongs to.
"""

import numpy as np
from PySide6.QtCore import QPointF, Qt, Signal
from PySide6.QtGui import QBrush, QColor, QPainter, QPainterPath, QPen, QPolygonF
from PySide6.QtWidgets import QGraphicsItem, QGraphicsScene, QGraphicsView

from growmorph.errors import GrowmorphError
from growmorph.io.svg_out import COLOURS

ROLE_PENS = {"source": QColor("#1d3d6b"), "target": QColor("#7a2e8e")}
FRAME_FILL = QColor(58, 123, 213, 170)


def _polygon(ring) -> QPolygonF:
    return QPolygonF([QPointF(float(x), float(-y)) for x, y in np.asarray(ring)])


def _is_collapsed(ring) -> bool:
    """A ring of (about) no area: a hole being born or closing, drawn as nothing."""
    r = np.asarray(ring, dtype=np.float64)
    x, y = r[:, 0], r[:, 1]
    area = 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))
    span = float(np.ptp(r, axis=0).max()) if len(r) else 0.0
    return area <= 1e-12 * max(span, 1e-300) ** 2


def _rings_path(rings) -> QPainterPath:
    """One path of closed rings, filled even-odd: holes stay empty whatever their orientation."""
    path = QPainterPath()
    path.setFillRule(Qt.OddEvenFill)
    for ring in rings:
        if not _is_collapsed(ring):
            path.addPolygon(_polygon(ring))
            path.closeSubpath()
    return path


def _polygons_of(geom) -> list:
    """The polygons of a shapely geometry (collections flattened; lines and points dropped)."""
    if geom.is_empty:
        return []
    if geom.geom_type == "Polygon":
        return [geom]
    return [p for g in getattr(geom, "geoms", []) for p in _polygons_of(g)]


def _geometry_path(geom) -> QPainterPath:
    """A shapely Polygon or MultiPolygon (or collection) as an even-odd path."""
    rings = []
    for poly in _polygons_of(geom):
        rings.append(np.asarray(poly.exterior.coords)[:-1])
        rings.extend(np.asarray(h.coords)[:-1] for h in poly.interiors)
    return _rings_path(rings)


class Canvas(QGraphicsView):
    """Draws the model; mouse and keys edit the placement of the selected shape."""

    part_clicked = Signal(int)
    message = Signal(str)  # why an edit was refused (a hole outside the shape ...)

    def __init__(self, model, parent=None):
        super().__init__(parent)
        self.model = model
        self.setScene(QGraphicsScene(self))
        self.setRenderHint(QPainter.Antialiasing)
        self.setBackgroundBrush(QColor("white"))
        self.setFocusPolicy(Qt.StrongFocus)
        self.setDragMode(QGraphicsView.NoDrag)
        # panning uses the scroll bars' values; the bars themselves stay hidden
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
        self.setVerticalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
        self.selected = "target"
        self._drag = None
        self._fitted = False
        self.show_decomposition = True
        self.show_frame = True
        self.onion = 0  # frames drawn faintly before and after the current time
        self.drawing = None  # role being drawn, with its clicked points
        self.drawing_hole = False  # whether the drawing is a hole in that role's shape
        self._points = []
        self._vertex = None  # (role, ring, index) of a vertex being dragged
        self.highlight = None  # id of the part (or, for several rings, ring) selected
        self._handle_drag = None  # (kind, centre, start point, placement) while dragging a handle
        self._pan = None  # last mouse position while panning with the middle button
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
        if self.onion and m.morph is not None:
            ghost = QColor(FRAME_FILL)
            ghost.setAlpha(35)
            for k in range(1, self.onion + 1):
                for t in (m.time - 0.08 * k, m.time + 0.08 * k):
                    if 0.0 <= t <= 1.0:
                        scene.addPath(_rings_path(m.frame_rings(t)), QPen(Qt.NoPen),
                                      QBrush(ghost))
        frame = m.frame_rings() if self.show_frame else None
        if frame is not None:
            scene.addPath(_rings_path(frame), QPen(QColor("#1d3d6b"), 0), QBrush(FRAME_FILL))
        if self.show_decomposition:
            if m.decomposition is not None:
                self._draw_decomposition(m.decomposition)
            elif m.ring_regions is not None:
                self._draw_ring_regions(m.ring_regions, frame)
        if frame is not None:  # the frame's outline on top, so it reads over the parts
            pen = QPen(QColor("#0b2a55"), 1.5)
            pen.setCosmetic(True)
            scene.addPath(_rings_path(frame), pen)
        for role in ("source", "target"):
            rings = m.placed_rings(role)
            if rings is None:
                continue
            pen = QPen(ROLE_PENS[role], 2 if role == self.selected else 1)
            pen.setCosmetic(True)
            if role == "target":
                pen.setStyle(Qt.DashLine)
            if m.error is not None and role == self.selected:
                pen.setColor(QColor("red"))
            scene.addPath(_rings_path(rings), pen)
        if self.show_decomposition and m.decomposition is None and m.ring_regions is not None:
            self._draw_ring_highlight(m.ring_regions, frame)  # on top of every outline
        handles = self.handles()
        if handles is not None:
            pen = QPen(QColor("#333333"), 1)
            pen.setCosmetic(True)
            for kind, add in (("scale", scene.addRect), ("rotate", scene.addEllipse)):
                item = add(-5, -5, 10, 10, pen, QBrush(QColor("white")))  # pixels, any zoom
                item.setFlag(QGraphicsItem.ItemIgnoresTransformations)
                item.setPos(float(handles[kind][0]), float(-handles[kind][1]))
        if self.drawing and self._points:
            pen = QPen(QColor("#d62728"), 1.5)
            pen.setCosmetic(True)
            pts = self._points
            for a, b in zip(pts[:-1], pts[1:]):
                scene.addLine(a[0], -a[1], b[0], -b[1], pen)
            for x, y in pts:
                scene.addEllipse(x - self._handle(), -y - self._handle(), 2 * self._handle(),
                                 2 * self._handle(), pen)
        rect = self.drawing_rect()
        if rect.isValid():  # room around the drawing, so the view can pan past it
            w, h = rect.width(), rect.height()
            scene.setSceneRect(rect.adjusted(-2 * w, -2 * h, 2 * w, 2 * h))
        if not self._fitted and (m.ready or m.shape("source") is not None):
            self.fit()

    def _draw_decomposition(self, dec):
        """The core and parts of a morph of two simple shapes."""
        scene = self.scene()
        for part in dec.parts:
            colour = QColor(COLOURS[part.kind])
            colour.setAlpha(90)
            scene.addPolygon(_polygon(part.ring), QPen(Qt.NoPen), QBrush(colour))
        scene.addPolygon(_polygon(dec.core), QPen(Qt.NoPen), QBrush(QColor(COLOURS["core"])))
        if self.highlight is not None and 0 <= self.highlight < len(dec.parts):
            pen = QPen(QColor(COLOURS[dec.parts[self.highlight].kind]).darker(150), 3)
            pen.setCosmetic(True)
            scene.addPolygon(_polygon(dec.parts[self.highlight].ring), pen)

    def _draw_ring_regions(self, regions, frame):
        """The parts of every ring (by what the material does) and the core, with holes."""
        scene = self.scene()
        for _ring, kind, region in regions["parts"]:
            colour = QColor(COLOURS[kind])
            colour.setAlpha(90)
            scene.addPath(_geometry_path(region), QPen(Qt.NoPen), QBrush(colour))
        scene.addPath(_geometry_path(regions["core"]), QPen(Qt.NoPen),
                      QBrush(QColor(COLOURS["core"])))
        pen = QPen(QColor("#333333"), 1)
        pen.setCosmetic(True)
        r = 0.6 * self._handle()
        for _ring, (x, y) in regions["points"]:  # where an unpaired ring is born or closes
            scene.addEllipse(x - r, -y - r, 2 * r, 2 * r, pen)

    def _draw_ring_highlight(self, regions, frame):
        """The ring selected in the panel: its parts outlined, its current outline in red."""
        if self.highlight is None or frame is None or not 0 <= self.highlight < len(frame):
            return
        scene = self.scene()
        pen = QPen(QColor("#0b2a55"), 2.5)
        pen.setCosmetic(True)
        pen.setStyle(Qt.DotLine)
        for ring, _kind, region in regions["parts"]:
            if ring == self.highlight:
                scene.addPath(_geometry_path(region), pen)
        pen = QPen(QColor("#d62728"), 3)
        pen.setCosmetic(True)
        scene.addPath(_rings_path([frame[self.highlight]]), pen)

    def handles(self):
        """Model points of the selected shape's handles: scale (corner) and rotate (above)."""
        rings = self.model.placed_rings(self.selected)
        if rings is None or self.drawing:
            return None
        points = np.concatenate(rings)
        lo, hi = points.min(axis=0), points.max(axis=0)
        gap = 0.12 * float((hi - lo).max())
        return {"scale": np.array([hi[0], lo[1]]),
                "rotate": np.array([(lo[0] + hi[0]) / 2, hi[1] + gap]),
                "centre": points.mean(axis=0)}

    def _handle(self) -> float:
        """Half the size of a vertex handle, in scene units (about 4 pixels)."""
        return 4.0 / max(self.transform().m11(), 1e-12)

    # -- drawing a polygon -------------------------------------------------------------
    def start_drawing(self, role: str, hole: bool = False):
        """Click vertices; Enter, or a click on the first vertex, closes the polygon.

        With ``hole`` the polygon is cut as a hole into ``role``'s shape
        (:meth:`gui.model.EditorModel.add_hole`) instead of replacing it.
        """
        if hole and self.model.shape(role) is None:
            self.message.emit(f"no {role} shape to cut a hole in: import or draw one first")
            return
        self.drawing, self.drawing_hole, self._points = role, hole, []
        self.setCursor(Qt.CrossCursor)

    def start_hole(self):
        """Draw a hole inside the selected shape (one undo step once closed)."""
        self.start_drawing(self.selected, hole=True)

    def _stop_drawing(self):
        self.drawing, self.drawing_hole, self._points = None, False, []
        self.unsetCursor()

    def _finish_drawing(self):
        role, hole, pts = self.drawing, self.drawing_hole, self._points
        self._stop_drawing()
        if len(pts) < 3:
            self.redraw()
            return
        self.selected = role
        if not hole:
            self.model.set_shape(role, np.array(pts))
            return
        try:
            self.model.add_hole(role, np.array(pts))
        except GrowmorphError as err:  # outside the shape, across a hole: say so, keep the shape
            self.message.emit(str(err))
            self.redraw()

    def _nearest_vertex(self, point):
        """(role, ring, index) of the placed vertex within a handle of ``point``, or None."""
        for role in (self.selected, *(r for r in ("source", "target") if r != self.selected)):
            rings = self.model.placed_rings(role)
            if rings is None:
                continue
            for k, ring in enumerate(rings):
                d = np.hypot(*(ring - point).T)
                i = int(np.argmin(d))
                if d[i] <= 2 * self._handle():
                    return role, k, i
        return None

    def drawing_rect(self):
        """The bounding box of the drawing in scene units, without the pixel-sized handles.

        (``itemsBoundingRect`` would count a handle's 10 pixels as 10 scene
        units, which on small shapes dwarfs the drawing.)
        """
        from PySide6.QtCore import QRectF

        rect = QRectF()
        for item in self.scene().items():
            if not item.flags() & QGraphicsItem.ItemIgnoresTransformations:
                rect = rect.united(item.sceneBoundingRect())
        return rect

    def fit(self):
        rect = self.drawing_rect()  # the drawing, not the panning room
        if rect.isValid() and rect.width() > 0:
            self.fitInView(rect.adjusted(-rect.width() * 0.1, -rect.height() * 0.1,
                                         rect.width() * 0.1, rect.height() * 0.1),
                           Qt.KeepAspectRatio)
            self._fitted = True

    def wheelEvent(self, event):
        """Zoom about the cursor; the view keeps the zoom until the next resize."""
        factor = 1.15 if event.angleDelta().y() > 0 else 1 / 1.15
        self.setTransformationAnchor(QGraphicsView.AnchorUnderMouse)
        self.scale(factor, factor)

    def resizeEvent(self, event):
        super().resizeEvent(event)
        self._fitted = False
        self.fit()

    # -- editing ---------------------------------------------------------------------
    def _model_point(self, pos):
        p = self.mapToScene(pos)
        return np.array([p.x(), -p.y()])

    def _hit(self, point):
        """The shape under a model point, the selected one first.

        A shape is grabbed anywhere inside the exterior of one of its pieces,
        its holes included: a small hole is no place to miss the shape.
        """
        from shapely.geometry import Point, Polygon

        for role in (self.selected, *(r for r in ("source", "target") if r != self.selected)):
            shape = self.model.placed_shape(role)
            if shape is not None and any(Polygon(poly[0]).buffer(0).contains(Point(*point))
                                         for poly in shape.polygons):
                return role
        return None

    def _part_at(self, point):
        """The id of the part under a point; for several rings, the ring of the smallest part."""
        from shapely.geometry import Point, Polygon

        dec = self.model.decomposition
        if dec is not None:
            for part in dec.parts:
                if Polygon(part.ring).buffer(0).contains(Point(*point)):
                    return part.id
            return None
        regions = self.model.ring_regions
        if regions is None:
            return None
        hits = [(region.area, ring) for ring, _kind, region in regions["parts"]
                if region.contains(Point(*point))]
        return min(hits)[1] if hits else None

    def mousePressEvent(self, event):
        if event.button() == Qt.MiddleButton:  # pan
            self._pan = event.position().toPoint()
            return
        point = self._model_point(event.position().toPoint())
        if self.drawing and event.button() == Qt.LeftButton:
            pts = self._points
            if len(pts) >= 3 and np.hypot(*(point - pts[0])) <= 2 * self._handle():
                self._finish_drawing()
            else:
                pts.append(point)
                self.redraw()
            return
        handles = self.handles()
        if event.button() == Qt.LeftButton and handles is not None:
            for kind in ("scale", "rotate"):
                if np.hypot(*(point - handles[kind])) <= 2.5 * self._handle():
                    p = self.model.placement(self.selected)
                    self._handle_drag = (kind, handles["centre"], point, p)
                    return
        if event.button() == Qt.LeftButton and event.modifiers() & Qt.AltModifier:
            hit = self._nearest_vertex(point)
            if hit is not None:  # alt-drag a vertex
                self._vertex = hit
                self.selected = hit[0]
                return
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
        if self._pan is not None:
            pos = event.position().toPoint()
            d = pos - self._pan
            self._pan = pos
            self.horizontalScrollBar().setValue(self.horizontalScrollBar().value() - d.x())
            self.verticalScrollBar().setValue(self.verticalScrollBar().value() - d.y())
            return
        if self._handle_drag is not None:
            kind, centre, start, p = self._handle_drag
            point = self._model_point(event.position().toPoint())
            a, b = start - centre, point - centre
            if kind == "scale":
                k = np.hypot(*b) / max(np.hypot(*a), 1e-300)
                self.model.place(self.selected, merge=True, scale=max(p.scale * k, 1e-6))
            else:
                turn = np.arctan2(b[1], b[0]) - np.arctan2(a[1], a[0])
                self.model.place(self.selected, merge=True, angle=p.angle + float(turn))
            return
        if self._vertex is not None:
            role, k, i = self._vertex
            ring = self.model.placed_rings(role)[k].copy()
            ring[i] = self._model_point(event.position().toPoint())
            self.model.set_ring(role, k, ring, merge=True)
            return
        if self._drag is not None:
            point = self._model_point(event.position().toPoint())
            d = point - self._drag
            self._drag = point
            self.model.move(self.selected, float(d[0]), float(d[1]), merge=True)
            return
        super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event):
        if self._pan is not None and event.button() == Qt.MiddleButton:
            self._pan = None
            return
        if self._handle_drag is not None:
            self._handle_drag = None
            self.model.end_merge()
            return
        if self._vertex is not None:
            self._vertex = None
            self.model.end_merge()
            return
        if self._drag is not None:
            self._drag = None
            self.model.end_merge()  # one undo step per drag
            return
        super().mouseReleaseEvent(event)

    def mouseDoubleClickEvent(self, event):
        """Double-click on an edge of the selected shape (any ring) inserts a vertex there."""
        point = self._model_point(event.position().toPoint())
        rings = self.model.placed_rings(self.selected)
        if rings is None or self.drawing:
            return super().mouseDoubleClickEvent(event)
        best = None  # (distance, ring, edge, point on it)
        for k, ring in enumerate(rings):
            a, b = ring, np.roll(ring, -1, axis=0)
            d = b - a
            s = np.clip(((point - a) * d).sum(axis=1) / np.maximum((d * d).sum(axis=1), 1e-300),
                        0, 1)
            dist = np.hypot(*(a + s[:, None] * d - point).T)
            i = int(np.argmin(dist))
            if best is None or dist[i] < best[0]:
                best = (dist[i], k, i, a[i] + s[i] * d[i])
        dist, k, i, new = best
        if dist <= 3 * self._handle():
            self.model.set_ring(self.selected, k, np.insert(rings[k], i + 1, new, axis=0))

    def delete_vertex_near(self, point):
        """Delete the vertex of a shape near ``point`` (a ring keeps at least 3)."""
        hit = self._nearest_vertex(np.asarray(point, dtype=float))
        if hit is not None:
            role, k, i = hit
            ring = self.model.placed_rings(role)[k]
            if len(ring) > 3:
                self.model.set_ring(role, k, np.delete(ring, i, axis=0))

    def keyPressEvent(self, event):
        if self.drawing:
            if event.key() in (Qt.Key_Return, Qt.Key_Enter):
                self._finish_drawing()
            elif event.key() == Qt.Key_Escape:
                self._stop_drawing()
                self.redraw()
            return
        if event.key() in (Qt.Key_Delete, Qt.Key_Backspace):
            pos = self.mapFromGlobal(self.cursor().pos())
            self.delete_vertex_near(self._model_point(pos))
            return
        m, role = self.model, self.selected
        rings = m.placed_rings(role)
        if rings is None:
            return super().keyPressEvent(event)
        step = 0.02 * float(np.ptp(np.concatenate(rings), axis=0).max())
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
