"""The editor model, without Qt."""

import numpy as np
import pytest

from growmorph import NoOverlapError
from gui.model import EditorModel, Placement, ProjectError

from ..conftest import imports_qt, square, star


def loaded():
    m = EditorModel()
    m.set_shape("source", square())
    m.set_shape("target", square(1, 1))
    return m


def test_model_imports_no_qt():
    assert not imports_qt("gui.model")
    assert imports_qt("gui.app")  # the check can fail


def test_morph_follows_the_state():
    m = loaded()
    assert m.morph is not None and m.error is None
    assert len(m.decomposition.parts) == 2
    m.set_option("method", "projection")
    assert m.morph.method == "projection"
    m.move("target", 10, 10)
    assert m.morph is None and isinstance(m.error, NoOverlapError)
    m.undo()
    assert m.morph is not None


def test_undo_redo_and_drag_merging():
    m = loaded()
    for _ in range(5):
        m.move("target", 0.1, 0.0, merge=True)
    m.end_merge()
    m.move("target", 0.0, 0.5, merge=True)
    assert m.placement("target").dx == pytest.approx(0.5)
    assert m.undo()  # the second drag
    assert m.placement("target").dy == 0.0 and m.placement("target").dx == pytest.approx(0.5)
    assert m.undo()  # the whole first drag at once
    assert m.placement("target") == Placement()
    assert m.redo() and m.placement("target").dx == pytest.approx(0.5)
    m.set_option("schedule", "sequential")
    assert not m.can_redo  # a new edit clears the redo stack
    m.undo()
    assert m.options["schedule"] == "simultaneous"


def test_observers_and_time_is_not_an_edit():
    m = loaded()
    seen = []
    unsubscribe = m.subscribe(seen.append)
    m.set_time(0.4)
    m.set_option("timing", "arc")
    unsubscribe()
    m.set_time(0.5)
    assert seen == ["time", "options"]
    m.undo()
    assert m.time == 0.5 and m.options["timing"] == "steps"


def test_part_methods_change_the_morph():
    m = loaded()
    before = m.frame(0.5).copy()
    m.set_part_method(0, "projection-2")
    assert m.morph.meta["part_methods"][0] == "projection-2"
    assert not np.allclose(m.frame(0.5), before)
    m.set_part_method(0, None)
    np.testing.assert_allclose(m.frame(0.5), before)
    with pytest.raises(ValueError):
        m.set_part_method(0, "spline")


def test_exact_shared_vertices_survive_placement():
    # A pure move keeps coordinates exact, so shared vertices keep matching.
    m = EditorModel()
    a = star(6, 0.5, 1.0)
    m.set_shape("source", a)
    m.set_shape("target", a * [1.0, 1.0])
    m.move("target", 0.0, 0.0)
    np.testing.assert_array_equal(m.placed("target"), a)
    m.place("target", angle=0.3, scale=1.2)
    np.testing.assert_allclose(m.placed("target").mean(axis=0), a.mean(axis=0), atol=1e-12)


def test_save_load_round_trip_and_broken_files(tmp_path):
    m = loaded()
    m.place("target", dx=0.2, angle=0.1, scale=1.1)
    m.set_option("method", "half-line")
    m.set_part_method(1, "projection")
    m.set_time(0.3)
    path = m.save(tmp_path / "p.growmorph.json")
    assert not m.dirty
    back = EditorModel.load(path)
    np.testing.assert_array_equal(back.frame(), m.frame())
    assert back.options == m.options and back.part_methods == m.part_methods
    assert not list(tmp_path.glob(".p.growmorph.json.*"))  # no temporary file left
    bad = tmp_path / "bad.growmorph.json"
    for text in ("{", '{"format": "other"}', '{"format": "growmorph-project", "version": 9}',
                 '{"format": "growmorph-project", "version": 1, "shapes": {"x": {}}}'):
        bad.write_text(text)
        with pytest.raises(ProjectError, match="cannot read the project"):
            EditorModel.load(bad)


def test_part_methods_of_parts_that_no_longer_exist_are_ignored():
    m = loaded()
    m.set_part_method(1, "projection")  # two parts now
    m.set_shape("target", square(-1, -1, 4))  # the source inside the target: one (cut) part
    assert m.morph is not None and m.error is None
    assert len(m.decomposition.parts) == 1
