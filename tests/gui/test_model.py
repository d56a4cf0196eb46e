"""The editor model, without Qt."""

import numpy as np
import pytest

from growmorph import InvalidOptionError, NoOverlapError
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
    assert m.options["schedule"] is None  # the default: the method's own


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
    m.set_option("method", "perimeter")  # vertex counts then stay equal across the part methods
    before = m.frame(0.5).copy()
    m.set_part_method(0, "projection-2")
    assert m.morph.meta["part_methods"][0] == "projection-2"
    assert not np.allclose(m.frame(0.5), before)
    m.set_part_method(0, None)
    np.testing.assert_allclose(m.frame(0.5), before)
    with pytest.raises(InvalidOptionError, match="part method: expected one of"):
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


def test_part_methods_of_parts_that_no_longer_exist_are_dropped():
    m = loaded()
    m.set_option("method", "perimeter")
    kinds = [p.kind for p in m.decomposition.parts]
    m.set_part_method(kinds.index("vanish"), "projection")  # two parts now
    m.set_shape("target", square(-1, -1, 4))  # the source inside the target: one (cut) part
    assert m.morph is not None and m.error is None
    assert [p.kind for p in m.decomposition.parts] == ["grow"]
    assert m.part_methods == {} and [c.method for c in m.dropped_part_methods] == ["projection"]
    assert m.morph.meta["part_methods"] == {0: "perimeter"}


# A square source, and a target with a body below and two teeth above it: six parts,
# whose ids change as the target moves sideways.
SOURCE = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float)
COMB = np.array([[0.5, -1], [3.5, -1], [3.5, 3], [3, 3], [3, 5], [2.5, 5], [2.5, 3], [1.5, 3],
                 [1.5, 5], [1, 5], [1, 3], [0.5, 3]], float)


def comb():
    m = EditorModel()
    m.set_option("method", "perimeter")
    m.set_shape("source", SOURCE)
    m.set_shape("target", COMB)
    return m


def tooth(m, x):
    """The id of the growing part whose centre is at (x, 4.5)."""
    hits = [p.id for p in m.decomposition.parts
            if p.kind == "grow" and np.allclose(p.ring.mean(axis=0), [x, 4.5], atol=0.05)]
    assert len(hits) == 1
    return hits[0]


@pytest.mark.parametrize("dx", [1.0, -0.75])
def test_a_part_method_follows_its_part_when_ids_change(dx):
    m = comb()
    right = tooth(m, 2.75)
    m.set_part_method(right, "projection")
    assert m.part_methods == {right: "projection"}
    m.move("target", dx, 0.0)
    moved = tooth(m, 2.75 + dx)
    assert moved != right  # the ids changed ...
    assert m.part_methods == {moved: "projection"}  # ... and the method stayed with the tooth
    used = m.morph.meta["part_methods"]
    assert used[moved] == "projection"
    assert [k for k, v in used.items() if v == "projection"] == [moved]
    assert m.decomposition.parts[right].kind == "vanish" and used[right] == "perimeter"
    m.place("target", angle=0.03, scale=1.02)  # turned and scaled a little: still the tooth
    assert list(m.part_methods.values()) == ["projection"] and m.dropped_part_methods == ()


def test_a_part_method_is_dropped_when_its_part_is_gone_and_undo_restores_it():
    m = comb()
    right = tooth(m, 2.75)
    m.set_part_method(right, "projection")
    m.move("target", 0.0, -1.5)  # the teeth sink into the source
    assert m.part_methods == {}
    assert [c.describe() for c in m.dropped_part_methods] == ["projection (set on growing part 2)"]
    assert "projection" not in m.morph.meta["part_methods"].values()
    m.undo()
    assert m.part_methods == {right: "projection"} and m.dropped_part_methods == ()


def test_setting_a_part_again_replaces_its_method_and_none_clears_it():
    m = comb()
    right = tooth(m, 2.75)
    m.set_part_method(right, "projection")
    m.set_part_method(right, "half-line")
    assert m.part_methods == {right: "half-line"} and len(m.part_choices) == 1
    m.set_part_method(right, None)
    assert m.part_methods == {} and m.part_choices == ()
    steps = len(m._undo)
    m.set_part_method(right, None)  # nothing to clear: not an edit
    assert len(m._undo) == steps
    m.undo()
    assert m.part_methods == {right: "half-line"}


@pytest.mark.parametrize("part", [999, -1, "0", 1.0, True, None])
def test_a_part_that_does_not_exist_is_refused(part):
    m = loaded()
    with pytest.raises(InvalidOptionError, match=r"no such part; the parts are 0, 1$"):
        m.set_part_method(part, "projection")
    assert m.part_choices == () and len(m._undo) == 2  # the two shapes, nothing more
    m.move("target", 10, 10)
    with pytest.raises(InvalidOptionError, match="there is no decomposition now .*move the"):
        m.set_part_method(0, "projection")


def test_part_methods_are_saved_with_their_parts_and_old_projects_still_read(tmp_path):
    import json

    m = comb()
    right = tooth(m, 2.75)
    m.set_part_method(right, "projection")
    m.move("target", 1.0, 0.0)
    back = EditorModel.load(m.save(tmp_path / "p.growmorph.json"))
    assert back.part_methods == m.part_methods == {tooth(m, 3.75): "projection"}
    data = json.loads((tmp_path / "p.growmorph.json").read_text())
    data["version"] = 1  # version 1 stored {part id: method}
    data["part_methods"] = {str(tooth(m, 3.75)): "projection"}
    (tmp_path / "v1.growmorph.json").write_text(json.dumps(data))
    old = EditorModel.load(tmp_path / "v1.growmorph.json")
    assert old.part_methods == m.part_methods
    old.move("target", -1.0, 0.0)
    assert old.part_methods == {right: "projection"}  # now tied to the tooth


def test_undo_back_to_the_saved_state_is_not_dirty(tmp_path):
    m = loaded()
    assert m.dirty
    m.save(tmp_path / "p.growmorph.json")
    assert not m.dirty
    m.move("target", 0.1, 0.0)
    assert m.dirty
    m.undo()
    assert not m.dirty  # back where it was saved
    m.undo()
    assert m.dirty
    m.redo()
    assert not m.dirty
    m.redo()
    assert m.dirty
    for _ in range(3):  # one merged drag, saved halfway: every step of it is a new state
        m.move("target", 0.1, 0.0, merge=True)
    m.save(tmp_path / "p.growmorph.json")
    m.move("target", 0.1, 0.0, merge=True)
    assert m.dirty
    m.write_copy(tmp_path / "copy.growmorph.json")  # a recovery copy is not a save
    assert m.dirty
    fresh = EditorModel.load(tmp_path / "p.growmorph.json")
    assert not fresh.dirty and not EditorModel().dirty


def test_the_default_method_and_the_lists_come_from_growmorph():
    import growmorph
    import growmorph.api
    from growmorph.core_increment import GROWING_METHODS
    from gui.model import GROWTH_METHODS, OPTION_CHOICES, PART_METHODS

    assert EditorModel().options["method"] == getattr(growmorph.api, "DEFAULT_METHOD",
                                                      "perimeter")
    assert OPTION_CHOICES["method"] == tuple(growmorph.METHODS)
    assert PART_METHODS == tuple(GROWING_METHODS)
    assert set(GROWTH_METHODS) == {m for m in growmorph.METHODS
                                   if m in GROWING_METHODS or m == "auto"}


def test_a_choice_only_goes_to_a_part_of_its_kind_that_overlaps_it_enough():
    from types import SimpleNamespace

    from gui.model import MATCH_OVERLAP, PartChoice, match_choices

    def box(x0, x1):
        return np.array([[x0, 0], [x1, 0], [x1, 1], [x0, 1]], float)

    def dec(*parts):
        return SimpleNamespace(parts=[SimpleNamespace(id=i, kind=k, ring=r)
                                      for i, (k, r) in enumerate(parts)])

    def same(role, ring):
        return ring

    arm = PartChoice("projection", "grow", box(0, 2), 3)
    # the same place, but now a vanishing part (the arm that became a vanishing sliver)
    assert match_choices((arm,), dec(("vanish", box(0, 2))), same) == ({}, (arm,))
    # the growing part that overlaps it most takes it, if the overlap is enough
    assert match_choices((arm,), dec(("grow", box(1.5, 3)), ("grow", box(0.5, 2))), same) == (
        {1: "projection"}, ())
    just = 2 * MATCH_OVERLAP  # box(0, just) over box(0, 2): intersection over union = 0.5
    assert match_choices((arm,), dec(("grow", box(0, just))), same)[0] == {0: "projection"}
    assert match_choices((arm,), dec(("grow", box(0, just - 0.01))), same)[0] == {}
    # two choices on one part: the later one wins, the other is dropped
    later = PartChoice("half-line", "grow", box(0, 2), 3)
    assert match_choices((arm, later), dec(("grow", box(0, 2))), same) == (
        {0: "half-line"}, (arm,))
