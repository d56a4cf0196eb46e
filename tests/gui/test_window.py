"""The editor's widgets, offscreen: both directions of every binding, export, screenshot."""

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QColor
from PySide6.QtTest import QTest
from shapely.geometry import Polygon

from growmorph.io.svg_in import read_shape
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
    # Morphs are computed on the UI thread, whatever the machine's load: otherwise a morph
    # that happens to take 30 ms defers the next one, and a test reads the last result.
    # (test_slow_morphs_are_computed_off_the_ui_thread covers the deferred path.)
    w.recompute.slow_seconds = float("inf")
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
    assert window.canvas.highlight == 0  # the selected part is outlined on the canvas
    window.part_method.setCurrentIndex(window.part_method.findData("projection-2"))
    assert window.model.part_methods == {0: "projection-2"}
    assert window.model.morph.meta["part_methods"][0] == "projection-2"
    window.model.undo()
    assert window.model.part_methods == {}


def _view_point(canvas, x, y):
    return canvas.mapFromScene(float(x), float(-y))


@pytest.mark.parametrize("slow", [False, True])
def test_dragging_a_shape_moves_it_and_updates_the_decomposition(window, qtbot, slow):
    canvas = window.canvas
    if slow:  # as on a loaded machine: the morph is computed in the background
        window.recompute.slow_seconds = 0.0
        window.model.compute_seconds = 1.0
    core_before = window.model.decomposition.core.copy()
    start = _view_point(canvas, 5.0, 5.0)  # inside the target only
    end = start + QPoint(-40, 0)
    QTest.mousePress(canvas.viewport(), Qt.LeftButton, Qt.NoModifier, start)
    for k in range(1, 5):
        QTest.mouseMove(canvas.viewport(), start + QPoint(-10 * k, 0))
    QTest.mouseRelease(canvas.viewport(), Qt.LeftButton, Qt.NoModifier, end)
    p = window.model.placement("target")
    assert p.dx < 0 and p.dy == pytest.approx(0.0, abs=1e-9)
    qtbot.waitUntil(lambda: not window.model.defer, timeout=5000)  # the result of this state
    core = window.model.decomposition.core
    assert Polygon(core).area == pytest.approx(4.0 - 2.0 * p.dx)  # the core grew to the left
    window.model.undo()  # one drag, one undo step
    qtbot.waitUntil(lambda: not window.model.defer, timeout=5000)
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
    assert window.export("png", tmp_path / "m.png", frames=5)
    assert (tmp_path / "m.png").stat().st_size > 0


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


def test_drawing_a_polygon_by_clicks(window, qtbot):
    canvas = window.canvas
    canvas.start_drawing("source")
    for x, y in ((0, 0), (3, 0), (3, 3), (0, 3)):
        QTest.mouseClick(canvas.viewport(), Qt.LeftButton, Qt.NoModifier,
                         _view_point(canvas, x, y))
    QTest.keyClick(canvas, Qt.Key_Return)
    ring = window.model.outline("source")
    assert len(ring) == 4
    np.testing.assert_allclose(ring.min(axis=0), [0, 0], atol=0.1)
    np.testing.assert_allclose(ring.max(axis=0), [3, 3], atol=0.1)
    window.model.undo()
    assert len(window.model.outline("source")) == 4 and window.model.outline("source").max() == 4


def test_self_intersecting_drawing_is_flagged_not_fatal(window, qtbot):
    canvas = window.canvas
    canvas.start_drawing("target")
    for x, y in ((1, 1), (5, 5), (5, 1), (1, 5)):  # a bow tie
        QTest.mouseClick(canvas.viewport(), Qt.LeftButton, Qt.NoModifier,
                         _view_point(canvas, x, y))
    QTest.keyClick(canvas, Qt.Key_Enter)
    assert window.model.morph is None
    assert "not simple" in window.banner.text() or "zero area" in window.banner.text()


def test_alt_drag_moves_a_vertex_and_double_click_inserts_one(window, qtbot):
    canvas = window.canvas
    start = _view_point(canvas, 6.0, 6.0)  # the target's corner
    QTest.mousePress(canvas.viewport(), Qt.LeftButton, Qt.AltModifier, start)
    QTest.mouseMove(canvas.viewport(), start + QPoint(20, 0))
    QTest.mouseRelease(canvas.viewport(), Qt.LeftButton, Qt.AltModifier, start + QPoint(20, 0))
    ring = window.model.outline("target")
    assert ring[:, 0].max() > 6.2 and len(ring) == 4
    window.model.undo()
    assert window.model.outline("target")[:, 0].max() == 6.0
    n = len(window.model.outline("target"))
    QTest.mouseDClick(canvas.viewport(), Qt.LeftButton, Qt.NoModifier,
                      _view_point(canvas, 4.0, 2.0))  # on the target's bottom edge
    assert len(window.model.outline("target")) == n + 1
    canvas.delete_vertex_near((4.0, 2.0))
    assert len(window.model.outline("target")) == n


def test_glyph_import_and_autosave(window, tmp_path, monkeypatch):
    monkeypatch.setenv("GROWMORPH_EDITOR_HOME", str(tmp_path))
    assert window.import_glyph("target", "S") is None  # set_shape returns nothing
    assert len(window.model.outline("target")) > 20
    window.write_autosave()
    from gui.app import autosave_path
    back = EditorModel.load(autosave_path())
    np.testing.assert_array_equal(back.outline("target"), window.model.outline("target"))
    assert window.model.dirty  # a recovery copy does not count as saving


def test_open_project_replaces_the_state_and_refuses_broken_files(window, tmp_path):
    other = EditorModel()
    other.set_shape("source", square(s=1))
    other.set_shape("target", square(0.5, 0.5, 1))
    other.set_option("method", "projection")
    path = other.save(tmp_path / "o.growmorph.json")
    assert window.open_project(path)
    assert window.combos["method"].currentData() == "projection"
    assert window.model.outline("source").max() == 1 and not window.model.can_undo
    bad = tmp_path / "bad.growmorph.json"
    bad.write_text("{")
    assert not window.open_project(bad)
    assert "cannot read the project" in window.banner.text()
    assert window.model.outline("source").max() == 1  # nothing lost


def test_resample_option_and_play_speed(window, qtbot):
    box = window.combos["resample"]
    box.setCurrentIndex(box.findData("auto"))
    assert window.model.options["resample"] == "auto" and window.model.morph is not None
    window.speed.setCurrentIndex(window.speed.findData(2.0))
    window.model.set_time(0.0)
    window._tick()
    assert window.model.time == pytest.approx(0.02)


def test_gif_export_can_be_cancelled(window, tmp_path, monkeypatch):
    from PySide6.QtWidgets import QProgressDialog

    monkeypatch.setattr(QProgressDialog, "wasCanceled", lambda self: True)
    assert window.export("gif", tmp_path / "c.gif", frames=6) is None
    assert not (tmp_path / "c.gif").exists()
    assert "cancelled" in window.statusBar().currentMessage()


def test_side_by_side_follows_time_and_its_own_method(window):
    window.toggle_compare(True)
    cmp = window.compare
    assert cmp.isVisible() and cmp.morph.method == "linear"
    cmp.method.setCurrentIndex(cmp.method.findData("edge-angle"))
    assert cmp.morph.method == "edge-angle"
    window.model.move("target", 0.5, 0.0)
    np.testing.assert_allclose(cmp.morph.at(1.0).mean(axis=0),
                               window.model.placed("target").mean(axis=0), atol=1e-9)
    window.toggle_compare(False)
    assert not cmp.isVisible()


def test_the_hidden_side_by_side_view_morphs_nothing_until_shown(window, monkeypatch):
    import gui.compare

    cmp = window.compare
    calls = []
    real = gui.compare.growmorph.morph
    # growmorph.morph as the side-by-side view calls it (the editor's own
    # morphs, with its default method, go to the recompute worker)
    monkeypatch.setattr(gui.compare.growmorph, "morph",
                        lambda *a, **k: (k.get("method") == "linear" and calls.append("linear"))
                        or real(*a, **k))
    assert not cmp.isVisible()
    for _ in range(5):
        window.model.move("target", 0.1, 0.0)
    window.model.set_time(0.3)
    assert calls == []  # edits while hidden only mark it stale
    window.toggle_compare(True)
    assert calls == ["linear"]  # one morph, of the pair as it is now
    np.testing.assert_allclose(cmp.morph.at(1.0).mean(axis=0),
                               window.model.placed("target").mean(axis=0), atol=1e-9)
    window.model.move("target", 0.1, 0.0)
    assert calls == ["linear", "linear"]  # shown, it follows every edit
    window.toggle_compare(False)


def test_crossing_frames_are_marked_on_the_timeline(window):
    from growmorph.examples import example_pair

    source, target = example_pair("spiral")  # projection growing crosses in frames 1..13
    window.model.set_shape("source", source)
    window.model.set_shape("target", target)
    window.model.set_option("method", "projection")
    flags = window.strip.flags
    assert len(flags) == 21 and flags[0] is False and flags[-1] is False
    assert 5 <= sum(flags) < 19  # some frames cross, and some do not
    assert flags == (window.model.crossing_frames() > 0).tolist()
    assert window.crossings.text() == f"{sum(flags)} of 19 frames cross"
    # the strip paints red exactly over the frames that cross
    img = window.strip.grab().toImage()
    w = img.width()
    for k, flag in enumerate(flags):
        x = min(max(round(w * k / 20), 1), w - 2)
        red = QColor(img.pixel(x, img.height() // 2))
        assert (red.red() > 180 and red.green() < 80) == flag, k
    window.model.set_option("method", "perimeter")  # the spiral arm, followed: no crossing
    assert window.strip.flags == [False] * 21 and window.crossings.text() == "0 of 19 frames cross"


def test_handles_scale_and_rotate_the_selected_shape(window):
    canvas = window.canvas
    h = canvas.handles()
    start = _view_point(canvas, *h["scale"])
    QTest.mousePress(canvas.viewport(), Qt.LeftButton, Qt.NoModifier, start)
    QTest.mouseMove(canvas.viewport(), start + QPoint(30, 30))
    QTest.mouseRelease(canvas.viewport(), Qt.LeftButton, Qt.NoModifier, start + QPoint(30, 30))
    assert window.model.placement("target").scale > 1.1
    h = canvas.handles()
    start = _view_point(canvas, *h["rotate"])
    QTest.mousePress(canvas.viewport(), Qt.LeftButton, Qt.NoModifier, start)
    QTest.mouseMove(canvas.viewport(), start + QPoint(-60, 0))
    QTest.mouseRelease(canvas.viewport(), Qt.LeftButton, Qt.NoModifier, start + QPoint(-60, 0))
    assert window.model.placement("target").angle > 0.1  # dragged left over the top: ccw
    window.model.undo()
    window.model.undo()
    assert window.model.placement("target").scale == 1.0


def test_wheel_zoom_and_middle_button_pan_change_the_view_not_the_model(window):
    from PySide6.QtCore import QPointF
    from PySide6.QtGui import QWheelEvent
    from PySide6.QtWidgets import QApplication

    canvas = window.canvas
    before = canvas.transform().m11()
    centre = QPointF(canvas.viewport().width() / 2, canvas.viewport().height() / 2)
    wheel = QWheelEvent(centre, canvas.viewport().mapToGlobal(centre), QPoint(0, 0),
                        QPoint(0, 120), Qt.NoButton, Qt.NoModifier, Qt.NoScrollPhase, False)
    QApplication.sendEvent(canvas.viewport(), wheel)
    assert canvas.transform().m11() > before * 1.1
    placement = window.model.placement("target")
    h0 = canvas.horizontalScrollBar().value()
    start = QPoint(50, 50)
    QTest.mousePress(canvas.viewport(), Qt.MiddleButton, Qt.NoModifier, start)
    QTest.mouseMove(canvas.viewport(), start + QPoint(-30, 0))
    QTest.mouseRelease(canvas.viewport(), Qt.MiddleButton, Qt.NoModifier, start + QPoint(-30, 0))
    assert canvas.horizontalScrollBar().value() != h0
    assert window.model.placement("target") == placement


def test_slow_morphs_are_computed_off_the_ui_thread(window, qtbot, tmp_path):
    m, rc = window.model, window.recompute
    rc.slow_seconds = 0.0  # treat every morph as slow
    before = m.morph
    m.move("target", 0.25, 0.0)
    assert m.defer and m.morph is before  # the last result is shown meanwhile
    assert window.export("svg", tmp_path / "x.svg", 4)
    assert m.current_morph() is not before  # exports always take the current state
    qtbot.waitUntil(lambda: not m.defer, timeout=5000)
    assert m.morph is not before
    np.testing.assert_allclose(m.morph.target, m.placed("target"))
    # edits in quick succession give one job for the last state only
    for _ in range(5):
        m.move("target", 0.01, 0.0)
    qtbot.waitUntil(lambda: not m.defer, timeout=5000)
    np.testing.assert_allclose(m.morph.target, m.placed("target"))
    assert rc.pending == 0


def test_dropping_svg_files_imports_them(qtbot, tmp_path):
    from PySide6.QtCore import QMimeData, QPointF, QUrl
    from PySide6.QtGui import QDropEvent

    w = MainWindow(EditorModel())
    qtbot.addWidget(w)
    mime = QMimeData()
    mime.setUrls([QUrl.fromLocalFile(str(EXAMPLES / "spiral-source.svg")),
                  QUrl.fromLocalFile(str(EXAMPLES / "spiral-target.svg"))])
    event = QDropEvent(QPointF(10, 10), Qt.CopyAction, mime, Qt.LeftButton, Qt.NoModifier)
    w.dropEvent(event)
    assert w.model.ready and w.model.morph is not None
    assert len(w.model.decomposition.parts) == 1  # the spiral arm grows out of the disc


def test_a_dropped_part_method_is_shown_and_undo_brings_it_back(window):
    from .test_model import COMB, SOURCE

    m = window.model
    m.set_shape("source", SOURCE)
    m.set_shape("target", COMB)
    window.parts.setCurrentRow(2)  # the right-hand tooth
    window.part_method.setCurrentIndex(window.part_method.findData("projection"))
    assert m.part_methods == {2: "projection"}
    assert window.parts.item(2).text() == "2: growing, projection (set)"
    assert window.dropped.text() == ""
    m.move("target", 0.0, -1.5)  # the teeth sink into the source
    assert m.part_methods == {} and window.dropped.text() == (
        "Not applied, their part is gone: projection (set on growing part 2) "
        "(undo brings the part back)")
    assert not any("(set)" in window.parts.item(i).text() for i in range(window.parts.count()))
    m.undo()
    assert window.dropped.text() == "" and m.part_methods == {2: "projection"}


def test_setting_a_part_that_does_not_exist_is_refused_in_the_banner(window):
    window.parts.setCurrentRow(0)
    window.model.move("target", 50, 0)  # no overlap: no parts
    window._part_method_from(0)  # as if the combo still pointed at part 0
    assert window.model.part_choices == ()


@pytest.mark.parametrize("meta, text", [
    ({"certified": True, "first_invalid_t": None}, "certified"),
    ({"certified": False, "first_invalid_t": 0.371}, "first crossing at t = 0.37"),
    ({}, ""),  # before the library certifies morphs
])
def test_the_certificate_badge(window, monkeypatch, meta, text):
    import growmorph

    real = growmorph.morph

    def certified(*args, **kwargs):
        m = real(*args, **kwargs)
        # a plain dict: the library's meta computes the certificate when it is asked for
        m.meta = {k: v for k, v in dict(m.meta).items()
                  if k not in ("certified", "first_invalid_t", "validity")}
        m.meta.update(meta)
        return m

    monkeypatch.setattr(growmorph, "morph", certified)
    window.model.move("target", 0.1, 0.0)
    if meta:  # known with the morph: shown at once
        assert window.certificate.text() == text
    window.recompute.wait()
    assert window.certificate.text() == text
    # beside the crossing count, right of the timeline
    assert window.certificate.geometry().left() >= window.crossings.geometry().right()


def test_the_librarys_certificate_is_computed_in_the_background_and_shown(window, qtbot):
    import growmorph.api

    m = window.model
    m.set_option("method", "perimeter")
    m.set_shape("source", read_shape(EXAMPLES / "horns-source.svg"))
    m.set_shape("target", read_shape(EXAMPLES / "horns-target.svg"))
    morph = growmorph.api.morph(m.placed("source"), m.placed("target"), method="perimeter")
    if morph.meta.get("certified") is None:  # a library without certificates: no badge
        window.recompute.wait()
        assert window.certificate.text() == ""
        return
    want = ("certified" if morph.meta["certified"] else
            f"first crossing at t = {morph.meta['first_invalid_t']:.2f}")
    qtbot.waitUntil(lambda: window.certificate.text() == want, timeout=10_000)
    assert "certified" in m.morph.meta  # computed on the morph the editor shows


def test_the_parts_label_is_not_cut_off(window):
    from PySide6.QtCore import QRect

    label = window.parts_label
    need = label.fontMetrics().boundingRect(QRect(0, 0, label.width(), 10_000),
                                            int(Qt.TextWordWrap), label.text())
    assert need.width() <= label.width() and need.height() <= label.height()


def test_headless_command_says_why_it_fails(tmp_path, qapp, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["--screenshot", "nodir/x.png"]) == 1
    assert capsys.readouterr().err == (
        "growmorph-editor: error: cannot write nodir/x.png: the folder nodir does not exist; "
        "create it first or write somewhere else\n")
    for bad in ("5", "-0.1", "nan", "soon"):
        with pytest.raises(SystemExit) as exit_:
            main(["--time", bad, "--screenshot", "x.png"])
        assert exit_.value.code == 2
        assert ("argument --time: expected a time from 0 to 1 (0: the source, 1: the target), "
                f"got '{bad}'") in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["--method", "nope"])
    assert "invalid choice: 'nope'" in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()
    # the project is an input: a screenshot never replaces it
    project = tmp_path / "p.growmorph.json"
    EditorModel().save(project)
    before = project.read_bytes()
    assert main([str(project), "--screenshot", str(project)]) == 1
    assert "it is the input" in capsys.readouterr().err and project.read_bytes() == before
    svg = tmp_path / "s.svg"
    svg.write_bytes((EXAMPLES / "horns-source.svg").read_bytes())
    assert main(["--source", str(svg), "--save", str(svg)]) == 1  # not over an input SVG
    assert "it is the input" in capsys.readouterr().err
    assert svg.read_bytes() == (EXAMPLES / "horns-source.svg").read_bytes()
    assert main([str(project), "--save", str(project), "--screenshot", "x.png"]) == 0


def test_screenshots_and_exports_go_through_the_one_writer(window, tmp_path, monkeypatch):
    import stat

    old = __import__("os").umask(0o022)
    try:
        shot = window.screenshot(tmp_path / "s.png")
        assert stat.S_IMODE(shot.stat().st_mode) == 0o644
        assert shot.read_bytes().startswith(b"\x89PNG")
        window.path = str(tmp_path / "p.growmorph.json")
        window.save()
        before = (tmp_path / "p.growmorph.json").read_bytes()
        assert stat.S_IMODE((tmp_path / "p.growmorph.json").stat().st_mode) == 0o644
        assert window.export("svg", window.path, frames=3) is None  # never over the project
        assert "it is the input" in window.banner.text()
        assert (tmp_path / "p.growmorph.json").read_bytes() == before
    finally:
        __import__("os").umask(old)


def test_exports_and_saves_never_replace_an_imported_svg(window, tmp_path):
    svg = tmp_path / "shape.svg"
    svg.write_bytes((EXAMPLES / "spiral-target.svg").read_bytes())
    before = svg.read_bytes()
    assert window.import_svg("target", str(svg)) is None and window.imported == {
        "target": str(svg)}
    for kind in ("svg", "png", "gif"):
        assert window.export(kind, svg, frames=3) is None
        assert "it is the input" in window.banner.text()
    assert window.save(str(svg)) is None and svg.read_bytes() == before
    assert window.save(str(tmp_path / "p.growmorph.json")) is not None
    assert window.save() is not None  # saving the project again is fine
