"""The triangle picker, offscreen: state to widget, widget to state, and the editor's menu entry."""

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPointF, Qt
from PySide6.QtGui import QMouseEvent
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication

from gui.triangle_picker import TRIANGLE, PickerState, TrianglePicker

from ..conftest import circle, square, star


@pytest.fixture
def picker(qtbot):
    state = PickerState([square(-1, -1, 2), circle(40, 1.2), star(5, 0.6, 1.3)], vertices=120)
    w = TrianglePicker(state)
    qtbot.addWidget(w)
    w.resize(480, 260)
    w.show()
    qtbot.waitExposed(w)
    return w


def test_state_corners_are_the_shapes_and_outside_extrapolates():
    state = PickerState([square(), circle(30), star()], vertices=90)
    seen = []
    state.subscribe(lambda: seen.append(state.weights.copy()))
    for k in range(3):
        state.set_point(TRIANGLE[k])
        np.testing.assert_array_equal(state.shape(), state.space.shapes[k])
    assert len(seen) == 3
    state.set_point([1.2, 0.6])
    assert state.weights.sum() == pytest.approx(1.0) and state.weights.min() < 0
    with pytest.raises(Exception, match="three shapes"):
        state.set_shapes([square(), circle()])


def test_state_to_widget(picker):
    got = []
    picker.picked.connect(got.append)
    picker.state.set_point(TRIANGLE[1])
    assert got and np.allclose(got[-1], [0, 1, 0])
    assert "+1.00" in picker.label.text()
    px = picker.to_pixels(TRIANGLE[1])
    np.testing.assert_allclose(px, picker.triangle_px()[1])
    np.testing.assert_allclose(picker.from_pixels(*px), TRIANGLE[1], atol=1e-12)


def test_widget_to_state_click_and_drag(picker):
    corner = picker.triangle_px()[2]
    QTest.mouseClick(picker, Qt.LeftButton, Qt.NoModifier, QPointF(*corner).toPoint())
    np.testing.assert_allclose(picker.state.weights, [0, 0, 1], atol=0.02)
    mid = picker.triangle_px()[:2].mean(axis=0)
    move = QMouseEvent(QEvent.MouseMove, QPointF(*mid), QPointF(*mid), Qt.NoButton,
                       Qt.LeftButton, Qt.NoModifier)
    QApplication.sendEvent(picker, move)
    np.testing.assert_allclose(picker.state.weights, [0.5, 0.5, 0], atol=0.02)
    # the big shape is the combination: it is drawn (pixels of the fill colour on the right)
    img = picker.grab().toImage()
    right = [img.pixelColor(x, y).name() for x in range(300, 470, 5) for y in range(20, 230, 5)]
    assert "#3a7bd5" in right


def test_the_editor_opens_the_picker_from_the_view_menu(qtbot):
    from gui.app import MainWindow

    w = MainWindow()
    qtbot.addWidget(w)
    w.show()
    assert w.picker_action.text() == "Triangle picker"
    assert getattr(w, "picker_dock", None) is None  # built on first use only
    w.picker_action.setChecked(True)
    dock = w.picker_dock
    assert dock.isVisible() and len(dock.state.space) == 3
    assert dock.state.space.rings == ((0, dock.state.space.rings[0][1]),
                                      (dock.state.space.rings[0][1], 300))  # A with its counter
    dock.letter.setText("H")
    dock.letter.editingFinished.emit()
    assert dock.message.text() == "" and len(dock.state.space.rings) == 1  # H: no counter
    w.picker_action.setChecked(False)
    assert not dock.isVisible()
