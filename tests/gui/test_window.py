"""The editor's widgets, offscreen: both directions of every binding, export, screenshot."""

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QColor
from PySide6.QtTest import QTest

from growmorph.io.svg_out import COLOURS
from gui.app import SLIDER_STEPS, MainWindow, main
from gui.model import EditorModel

from ..conftest import square

EXAMPLES = __import__("pathlib").Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture
def window(qtbot):
    m = EditorModel()
    m.set_shape("source", square(s=4))
    m.set_shape("target", square(2, 2, 4))
    w = MainWindow(m)
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    return w


def test_model_to_widgets(window):
    m = window.model
    m.set_time(0.25)
    assert window.slider.value() == SLIDER_STEPS // 4
    m.set_option("method", "projection")
    assert window.combos["method"].currentData() == "projection"
    assert window.parts.count() == len(m.decomposition.parts)


def test_widgets_to_model(window):
    window.slider.setValue(SLIDER_STEPS // 2)
    assert window.model.time == pytest.approx(0.5)
    box = window.combos["schedule"]
    box.setCurrentIndex(box.findData("sequential"))
    assert window.model.options["schedule"] == "sequential"
    window.parts.setCurrentRow(0)
    window.part_method.setCurrentIndex(window.part_method.findData("projection-2"))
    assert window.model.part_methods == {0: "projection-2"}
    assert window.model.morph.meta["part_methods"][0] == "projection-2"
    window.model.undo()
    assert window.model.part_methods == {}


def _view_point(canvas, x, y):
    return canvas.mapFromScene(float(x), float(-y))


def test_dragging_a_shape_moves_it_and_updates_the_decomposition(window, qtbot):
    canvas = window.canvas
    core_before = window.model.decomposition.core.copy()
    start = _view_point(canvas, 5.0, 5.0)  # inside the target only
    end = start + QPoint(-40, 0)
    QTest.mousePress(canvas.viewport(), Qt.LeftButton, Qt.NoModifier, start)
    for k in range(1, 5):
        QTest.mouseMove(canvas.viewport(), start + QPoint(-10 * k, 0))
    QTest.mouseRelease(canvas.viewport(), Qt.LeftButton, Qt.NoModifier, end)
    p = window.model.placement("target")
    assert p.dx < 0 and p.dy == pytest.approx(0.0, abs=1e-9)
    assert not np.allclose(window.model.decomposition.core, core_before)  # the core grew
    window.model.undo()  # one drag, one undo step
    np.testing.assert_allclose(window.model.decomposition.core, core_before)


def test_keys_move_scale_rotate(window, qtbot):
    canvas = window.canvas
    canvas.setFocus()
    QTest.keyClick(canvas, Qt.Key_Right)
    QTest.keyClick(canvas, Qt.Key_Plus)
    QTest.keyClick(canvas, Qt.Key_BracketLeft)
    p = window.model.placement("target")
    assert p.dx > 0 and p.scale > 1 and p.angle > 0


def test_no_overlap_shows_a_banner_not_a_crash(window):
    window.model.move("target", 50, 0)
    assert "move the shapes" in window.banner.text()
    assert window.model.morph is None
    window.model.undo()
    assert window.banner.text() == ""


def test_export_writes_files(window, tmp_path):
    assert window.export("svg", tmp_path / "m.svg", frames=8)
    assert "<animate" in (tmp_path / "m.svg").read_text()
    window.export("gif", tmp_path / "m.gif", frames=4)
    assert (tmp_path / "m.gif").stat().st_size > 0


def test_screenshot_shows_the_core_where_the_core_is(window, tmp_path):
    window.model.set_time(0.0)
    path = tmp_path / "shot.png"
    assert window.screenshot(path)
    img = window.canvas.grab().toImage()
    # the core is [2, 4] x [2, 4]; its centre (3, 3) must be drawn in the core's colour
    p = window.canvas.mapFromScene(3.0, -3.0)
    colour = QColor(img.pixel(p.x(), p.y()))
    want = QColor(COLOURS["core"])
    assert abs(colour.red() - want.red()) < 12 and abs(colour.green() - want.green()) < 12
    assert QColor(img.pixel(3, 3)).lightness() > 240  # a corner of the view: background


def test_headless_command(tmp_path, qapp):
    shot, project = tmp_path / "e.png", tmp_path / "p.growmorph.json"
    rc = main(["--source", str(EXAMPLES / "horns-source.svg"), "--target",
               str(EXAMPLES / "horns-target.svg"), "--time", "0.5", "--save", str(project),
               "--screenshot", str(shot)])
    assert rc == 0 and shot.stat().st_size > 0 and project.exists()
    assert main([str(project), "--screenshot", str(tmp_path / "again.png")]) == 0
    bad = tmp_path / "bad.growmorph.json"
    bad.write_text("{")
    assert main([str(bad), "--screenshot", str(tmp_path / "x.png")]) == 1
