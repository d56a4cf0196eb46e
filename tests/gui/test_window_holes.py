"""The editor with shapes of holes and several pieces, offscreen."""

import json

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QColor
from PySide6.QtTest import QTest
from shapely import affinity
from shapely.geometry import Polygon

from growmorph.io.svg_out import COLOURS
from gui.app import MainWindow, main
from gui.model import PER_PART_REFUSED, EditorModel

from ..conftest import square

FRAMED = Polygon(square(0, 0, 4), [square(1, 1, 2)[::-1]])  # a square with a square hole
COMPOUND_SVG = ('<svg xmlns="http://www.w3.org/2000/svg" viewBox="-1 -5 7 7"><path '
                'fill-rule="evenodd" d="M0 0H4V-4H0Z M1 -1H3V-3H1Z"/></svg>')


@pytest.fixture
def window(qtbot):
    m = EditorModel()
    m.set_option("method", "perimeter")  # fast, and certified on these squares
    m.set_shape("source", FRAMED)
    m.set_shape("target", affinity.translate(FRAMED, 0.5, 0.0))
    w = MainWindow(m)
    w.recompute.slow_seconds = float("inf")  # on the UI thread (see test_window.py)
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    return w


def _view_point(canvas, x, y):
    return canvas.mapFromScene(float(x), float(-y))


def _pixel(window, x, y) -> QColor:
    img = window.canvas.grab().toImage()
    p = _view_point(window.canvas, x, y)
    return QColor(img.pixel(p.x(), p.y()))


def test_the_ring_plan_is_listed_and_per_part_methods_are_off(window):
    assert [window.parts.item(i).text() for i in range(window.parts.count())] == [
        "0: exterior, paired, core-increment", "1: hole, paired, core-increment"]
    assert "depth 1; source ring 1, target ring 1" in window.parts.item(1).toolTip()
    assert window.parts_label.text().startswith("Rings")
    window.parts.setCurrentRow(1)
    assert window.canvas.highlight == 1
    assert not window.part_method.isEnabled() and window.part_method.toolTip() == PER_PART_REFUSED
    window._part_method_from(0)  # as if the combo were used anyway: refused in the banner
    assert window.banner.text() == PER_PART_REFUSED and window.model.part_choices == ()
    window.model.set_shape("target", square(0.5, 0, 4))  # simple again ...
    window.model.set_shape("source", square(0, 0, 4))
    assert window.parts_label.text().startswith("Parts")
    window.parts.setCurrentRow(0)
    assert window.part_method.isEnabled()  # ... per-part methods are back


def test_holes_are_drawn_as_holes_and_the_core_with_them(window):
    window.model.set_time(0.0)
    window.recompute.wait()
    # the hole of both shapes ([1.5, 3] x [1, 3]) is empty: background, no core, no frame
    assert _pixel(window, 2.25, 2.0).lightness() > 240
    want = QColor(COLOURS["core"])  # material of both shapes: the core
    for x, y in ((3.75, 2.0), (2.25, 0.5), (2.25, 3.5)):
        c = _pixel(window, x, y)
        assert abs(c.red() - want.red()) < 12 and abs(c.green() - want.green()) < 12, (x, y)
    window.canvas.show_decomposition = False
    window.canvas.redraw()
    assert _pixel(window, 2.25, 2.0).lightness() > 240  # the frame (at t = 0) has the hole
    assert _pixel(window, 0.5, 2.0).lightness() < 240  # and fills the material


def test_drawing_a_hole_by_clicks_and_a_refused_one(window):
    canvas, m = window.canvas, window.model
    canvas.selected = "source"
    canvas.start_hole()
    for x, y in ((0.25, 3.25), (0.75, 3.25), (0.75, 3.75), (0.25, 3.75)):
        QTest.mouseClick(canvas.viewport(), Qt.LeftButton, Qt.NoModifier,
                         _view_point(canvas, x, y))
    QTest.keyClick(canvas, Qt.Key_Return)
    assert m.shape("source").describe() == "1 piece with 2 holes"
    assert m.placed("source").area == pytest.approx(16 - 4 - 0.25, abs=0.05)
    assert m.morph is not None and len(m.morph.rings) == 3
    assert window.parts.count() == 3
    m.undo()  # one step
    assert m.shape("source").describe() == "1 piece with 1 hole"
    canvas.start_hole()
    for x, y in ((-2, -2), (-1, -2), (-1, -1)):  # outside the shape
        QTest.mouseClick(canvas.viewport(), Qt.LeftButton, Qt.NoModifier,
                         _view_point(canvas, x, y))
    QTest.keyClick(canvas, Qt.Key_Return)
    assert "not inside any of its pieces" in window.statusBar().currentMessage()
    assert m.shape("source").describe() == "1 piece with 1 hole" and not canvas.drawing


def test_dragging_moves_every_ring_and_alt_drag_edits_a_hole(window):
    canvas, m = window.canvas, window.model
    start = _view_point(canvas, 4.25, 2.0)  # inside the target only
    QTest.mousePress(canvas.viewport(), Qt.LeftButton, Qt.NoModifier, start)
    QTest.mouseMove(canvas.viewport(), start + QPoint(0, -20))
    QTest.mouseRelease(canvas.viewport(), Qt.LeftButton, Qt.NoModifier, start + QPoint(0, -20))
    p = m.placement("target")
    assert p.dy > 0 and p.dx == pytest.approx(0.0, abs=1e-9)
    moved = m.placed_rings("target")
    for ring, stored in zip(moved, m.shape("target").rings):
        np.testing.assert_allclose(ring, stored + [0.0, p.dy])
    m.undo()
    corner = _view_point(canvas, 3.5, 3.0)  # the target hole's corner
    QTest.mousePress(canvas.viewport(), Qt.LeftButton, Qt.AltModifier, corner)
    QTest.mouseMove(canvas.viewport(), corner + QPoint(0, 15))
    QTest.mouseRelease(canvas.viewport(), Qt.LeftButton, Qt.AltModifier, corner + QPoint(0, 15))
    hole, before = m.shape("target").rings[1], square(1.5, 1, 2)[::-1]
    moved = np.flatnonzero(np.any(hole != before, axis=1))
    assert len(moved) == 1 and np.allclose(before[moved[0]], [3.5, 3.0])  # that corner only,
    assert hole[moved[0], 1] < 2.95  # dragged down
    np.testing.assert_array_equal(m.shape("target").rings[0], square(0.5, 0, 4))


def test_shift_click_on_a_part_of_a_hole_selects_its_ring(window):
    canvas = window.canvas
    # [1, 1.5] x [1, 3]: in the source hole, not the target's: a part of ring 1
    QTest.mouseClick(canvas.viewport(), Qt.LeftButton, Qt.ShiftModifier,
                     _view_point(canvas, 1.25, 2.0))
    assert window.parts.currentRow() == 1 and canvas.highlight == 1
    QTest.mouseClick(canvas.viewport(), Qt.LeftButton, Qt.ShiftModifier,
                     _view_point(canvas, 4.25, 2.0))  # outside the source: ring 0 grows there
    assert window.parts.currentRow() == 0


@pytest.mark.parametrize("meta, text", [
    ({"certified": True, "first_invalid_t": None}, "certified"),
    ({"certified": False, "first_invalid_t": 0.371}, "first crossing at t = 0.37"),
    ({"certified": None}, "not certified"),
    (None, "not certified"),  # a library whose certificate refuses several rings
])
def test_the_certificate_badge_with_several_rings(window, monkeypatch, meta, text):
    import growmorph
    from growmorph.errors import UnsupportedShapeError

    real = growmorph.morph

    class Refusing(dict):
        def __missing__(self, key):
            if key in ("certified", "first_invalid_t", "validity"):
                raise UnsupportedShapeError("validity: the morph has 2 rings; it takes one")
            raise KeyError(key)

        def get(self, key, default=None):
            try:
                return self[key]
            except KeyError:
                return default

    def certified(*args, **kwargs):
        m = real(*args, **kwargs)
        kept = {k: v for k, v in dict(m.meta).items()
                if k not in ("certified", "first_invalid_t", "validity")}
        m.meta = Refusing(kept) if meta is None else {**kept, **meta}
        return m

    monkeypatch.setattr(growmorph, "morph", certified)
    window.model.move("target", 0.1, 0.0)
    window.recompute.wait()
    assert window.certificate.text() == text
    if meta is None:
        assert "2 rings" in window.certificate.toolTip()


def test_exports_of_shapes_with_holes(window, tmp_path):
    assert window.export("svg", tmp_path / "m.svg", frames=6)
    svg = (tmp_path / "m.svg").read_text()
    assert 'fill-rule="evenodd"' in svg and "<animate" in svg
    assert window.export("gif", tmp_path / "m.gif", frames=3)
    assert (tmp_path / "m.gif").stat().st_size > 0


def test_glyphs_with_holes_are_imported(qtbot):
    w = MainWindow(EditorModel())
    w.recompute.slow_seconds = float("inf")
    qtbot.addWidget(w)
    w.model.set_option("method", "perimeter")
    assert w.import_glyph("source", "B") is None and w.import_glyph("target", "8") is None
    assert w.model.shape("source").describe() == "1 piece with 2 holes"
    assert w.model.morph is not None and len(w.model.morph.rings) == 3
    assert w.parts.count() == 3
    assert w.crossings.text().endswith("of 19 frames cross")


def test_the_command_opens_compound_svgs_and_saves_them(tmp_path, qapp):
    a, b = tmp_path / "a.svg", tmp_path / "b.svg"
    a.write_text(COMPOUND_SVG)
    b.write_text(COMPOUND_SVG.replace('viewBox="-1 -5 7 7"', 'viewBox="-1 -5 7 7" '
                                      'transform="translate(0.5 0)"').replace(
        "M0 0H4V-4H0Z M1 -1H3V-3H1Z", "M0.5 0H4.5V-4H0.5Z M1.5 -1H3.5V-3H1.5Z"))
    project, shot = tmp_path / "p.growmorph.json", tmp_path / "s.png"
    assert main(["--source", str(a), "--target", str(b), "--method", "perimeter", "--time",
                 "0.5", "--save", str(project), "--screenshot", str(shot)]) == 0
    data = json.loads(project.read_text())
    assert data["version"] == 3
    assert [len(p) for p in data["shapes"]["source"]["polygons"]] == [2]
    back = EditorModel.load(project)
    assert back.placed("source").area == pytest.approx(12.0)
    assert shot.read_bytes().startswith(b"\x89PNG")
