"""The editor model with shapes of several rings (holes, pieces), without Qt."""

import json
from functools import reduce

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely import affinity
from shapely.geometry import MultiPolygon, Polygon

from growmorph import GrowmorphError, InvalidOptionError, InvalidShapeError
from gui.model import (
    PER_PART_REFUSED,
    VERSION,
    EditorModel,
    ProjectError,
    ShapeRings,
    glyph_shape,
    ring_label,
)

from ..conftest import square


def framed(x=0.0, y=0.0, s=4.0, hole=(1.0, 1.0, 2.0)):
    """A square of side ``s`` at (x, y) with a square hole (hx, hy, side) inside it."""
    hx, hy, hs = hole
    return Polygon(square(x, y, s), [square(x + hx, y + hy, hs)[::-1]])


def holes_pair(dx=1.0):
    m = EditorModel()
    m.set_option("method", "perimeter")
    m.set_shape("source", framed())
    m.set_shape("target", affinity.translate(framed(), dx, 0.0))
    return m


def same_region(a, b, rel=1e-9):
    return a.symmetric_difference(b).area <= rel * max(a.area, b.area, 1.0)


def test_glyphs_with_holes_and_pieces_become_shapes_and_simple_ones_stay_rings():
    from growmorph.study.datasets import glyph

    b = glyph_shape("B")
    assert isinstance(b, Polygon) and len(b.interiors) == 2 and b.is_valid
    i = glyph_shape("i")
    assert isinstance(i, MultiPolygon) and len(i.geoms) == 2
    s = glyph_shape("S")  # one contour: exactly the ring the editor always took
    np.testing.assert_array_equal(s, glyph("S"))
    # the even-odd fill of the contours, as a font draws them
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextPath

    path = TextPath((0, 0), "B", size=100.0, prop=FontProperties(family="DejaVu Sans"))
    contours = [Polygon(p) for p in path.to_polygons(closed_only=True) if len(p) >= 4]
    assert same_region(b, reduce(shapely.symmetric_difference, contours))


def test_a_shape_keeps_its_rings_and_simple_shapes_are_as_before():
    m = EditorModel()
    ring = square()
    m.set_shape("source", ring)
    assert m.is_simple("source") and isinstance(m.placed("source"), np.ndarray)
    np.testing.assert_array_equal(m.outline("source"), ring)
    m.set_shape("target", framed())
    shape = m.shape("target")
    assert not shape.simple and shape.kinds == ["exterior", "hole"]
    assert shape.describe() == "1 piece with 1 hole" and not m.simple
    assert m.placed("target").equals(framed())
    two = MultiPolygon([framed(), Polygon(square(10, 0, 1))])
    m.set_shape("target", two)
    assert m.shape("target").describe() == "2 pieces with 1 hole"
    assert len(m.placed_rings("target")) == 3
    m.undo()
    assert m.shape("target").describe() == "1 piece with 1 hole"
    with pytest.raises(GrowmorphError, match=r"target: hole: expected an \(N, 2\) array"):
        m.add_hole("target", [[1, 1], [2, np.nan], [1, 2]])
    with pytest.raises(GrowmorphError, match="target: the shape is empty"):
        m.set_shape("target", Polygon())


@settings(max_examples=30, deadline=None)
@given(dx=st.floats(-5, 5), dy=st.floats(-5, 5), angle=st.floats(-3.2, 3.2),
       scale=st.floats(0.2, 4.0))
def test_placement_moves_turns_and_scales_every_ring_about_one_centre(dx, dy, angle, scale):
    m = EditorModel()
    shape = MultiPolygon([framed(), Polygon(square(6, 1, 1))])
    m.set_shape("source", shape)
    m.place("source", dx=dx, dy=dy, angle=angle, scale=scale)
    placed = m.placed("source")
    assert placed.is_valid and len(placed.geoms) == 2
    assert placed.area == pytest.approx(shape.area * scale ** 2, rel=1e-9)
    # one rigid motion for all rings: the same as shapely's about the mean of all vertices
    centre = np.concatenate(m.shape("source").rings).mean(axis=0)
    want = affinity.translate(affinity.scale(affinity.rotate(
        shape, angle, origin=tuple(centre), use_radians=True), scale, scale,
        origin=tuple(centre)), dx, dy)
    assert same_region(placed, want, rel=1e-9)


def test_a_hole_is_drawn_inside_the_piece_that_holds_it_and_undone_in_one_step():
    m = EditorModel()
    m.set_shape("source", MultiPolygon([Polygon(square(0, 0, 4)), Polygon(square(10, 0, 4))]))
    m.move("source", 1.0, 0.0)
    steps = len(m._undo)
    hole = square(12, 1, 1)  # drawn in the second piece, as placed
    m.add_hole("source", hole)
    shape = m.shape("source")
    assert [len(p) for p in shape.polygons] == [1, 2]
    np.testing.assert_array_equal(shape.polygons[1][1], hole)  # as drawn, placement baked in
    assert m.placement("source") == type(m.placement("source"))()
    assert m.placed("source").area == pytest.approx(32.0 - 1.0)
    assert len(m._undo) == steps + 1
    m.undo()
    assert [len(p) for p in m.shape("source").polygons] == [1, 1]
    assert m.placement("source").dx == 1.0


@pytest.mark.parametrize("hole, reason", [
    (square(20, 20, 1), "not inside any of its pieces"),
    (square(-1, 1, 2), "not inside any of its pieces"),  # across the outline
    (square(1.5, 1.5, 1), "overlap"),  # inside the existing hole
    (np.array([[0.5, 0.5], [3.5, 3.5], [3.5, 0.5], [0.5, 3.5]]), "crosses itself"),
])
def test_a_hole_the_shape_cannot_take_is_refused_and_nothing_changes(hole, reason):
    m = EditorModel()
    m.set_shape("source", framed())
    steps = len(m._undo)
    with pytest.raises(InvalidShapeError, match=reason):
        m.add_hole("source", hole)
    assert len(m._undo) == steps and len(m.shape("source").rings) == 2


def test_a_simple_shape_takes_a_hole_and_morphs_with_it():
    m = EditorModel()
    m.set_option("method", "perimeter")
    m.set_shape("source", square(0, 0, 4))
    m.set_shape("target", square(1, 0, 4))
    assert len(m.morph.rings) == 1 and m.decomposition is not None
    m.add_hole("target", square(2, 1, 2)[::-1])  # either orientation
    assert len(m.morph.rings) == 2 and m.decomposition is None
    assert [p.kind for p in m.ring_plan] == ["exterior", "hole"]
    assert shapely.is_valid(m.morph.geometry(1.0))
    assert same_region(m.morph.geometry(1.0), m.placed("target"), rel=1e-9)


def test_a_vertex_edit_replaces_one_ring():
    m = EditorModel()
    m.set_shape("source", framed())
    hole = m.placed_rings("source")[1].copy()
    hole[0] += [0.25, 0.0]
    m.set_ring("source", 1, hole, merge=True)
    np.testing.assert_array_equal(m.shape("source").rings[1], hole)
    np.testing.assert_array_equal(m.shape("source").rings[0], square(0, 0, 4))
    with pytest.raises(InvalidOptionError, match="rings 0 to 1"):
        m.set_ring("source", 2, hole)
    m.undo()
    np.testing.assert_array_equal(m.shape("source").rings[1], square(1, 1, 2)[::-1])


def test_the_decomposition_with_holes_covers_both_shapes():
    m = holes_pair(1.0)
    a, b = m.placed("source"), m.placed("target")
    assert [ring_label(k, p) for k, p in enumerate(m.ring_plan)] == [
        "0: exterior, paired, core-increment", "1: hole, paired, core-increment"]
    r = m.ring_regions
    # the core: what both shapes fill; the parts: what vanishes and what grows
    assert same_region(r["core"], a.intersection(b))
    vanish = shapely.union_all([g for _, k, g in r["parts"] if k == "vanish"])
    grow = shapely.union_all([g for _, k, g in r["parts"] if k == "grow"])
    assert same_region(vanish, a.difference(b)) and same_region(grow, b.difference(a))
    assert {k for k, _, _ in r["parts"]} == {0, 1}  # parts of both rings
    assert m.ring_regions is r  # cached with the morph


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(dx=st.floats(0.25, 1.0), hx=st.floats(0.0, 0.9), hy=st.floats(0.0, 1.5))
def test_the_regions_are_the_core_and_what_vanishes_and_grows(dx, hx, hy):
    """Every paired ring's core and parts, drawn by what the material does, tile both shapes."""
    m = EditorModel()
    m.set_option("method", "perimeter")
    shape = framed(hole=(1.0 + hx, 1.0 + hy, 1.0))
    m.set_shape("source", shape)
    m.set_shape("target", affinity.translate(shape, dx, 0.0))
    a, b = m.placed("source"), m.placed("target")
    r = m.ring_regions
    assert r is not None, m.error
    vanish = shapely.union_all([g for _, k, g in r["parts"] if k == "vanish"])
    grow = shapely.union_all([g for _, k, g in r["parts"] if k == "grow"])
    assert same_region(r["core"].union(vanish), a, rel=1e-7)
    assert same_region(r["core"].union(grow), b, rel=1e-7)
    assert r["core"].intersection(vanish.union(grow)).area <= 1e-7 * a.area


def test_an_unpaired_hole_closes_at_its_point():
    m = EditorModel()
    m.set_option("method", "perimeter")
    m.set_shape("source", framed())
    m.set_shape("target", Polygon(square(0.5, 0, 4)))  # the hole is filled
    plan = m.ring_plan
    assert [ring_label(k, p) for k, p in enumerate(plan)][1].startswith("1: hole, closes")
    r = m.ring_regions
    (k, point), = r["points"]
    assert k == 1 and Polygon(square(1, 1, 2)).contains(shapely.Point(point))
    grown = [g for ring, kind, g in r["parts"] if ring == 1]
    assert len(grown) == 1 and same_region(grown[0], Polygon(square(1, 1, 2)))
    assert [kind for ring, kind, _ in r["parts"] if ring == 1] == ["grow"]  # material fills it


def test_per_part_methods_are_refused_with_holes_and_come_back_when_simple():
    m = EditorModel()
    m.set_option("method", "perimeter")
    m.set_shape("source", square())
    m.set_shape("target", square(1, 1))
    m.set_part_method(0, "projection-2")
    assert m.part_methods == {0: "projection-2"}
    m.add_hole("target", square(1.5, 1.5, 0.5))
    assert m.part_methods == {} and m.dropped_part_methods == ()
    assert m.morph is not None and len(m.morph.rings) == 2  # the choice is not passed on
    with pytest.raises(InvalidOptionError) as err:
        m.set_part_method(0, "projection")
    assert str(err.value) == PER_PART_REFUSED
    m.undo()  # simple again: the stored choice applies
    assert m.part_methods == {0: "projection-2"}


def test_crossing_frames_of_several_rings_are_the_invalid_frames():
    m = holes_pair(1.0)
    flags = m.crossing_frames()
    assert flags.shape == (21,) and flags.sum() == 0  # a certified-looking morph
    m.set_shape("source", glyph_shape("B"))
    m.set_shape("target", glyph_shape("8"))
    flags = m.crossing_frames()
    ts = np.linspace(0, 1, 21)
    want = [0] + [int(not shapely.is_valid(m.morph.geometry(t))) for t in ts[1:-1]] + [0]
    assert flags.tolist() == want and 0 < flags.sum() < 19  # perimeter crosses on B -> 8


def test_projects_keep_shapes_with_holes_and_old_versions_still_read(tmp_path):
    m = holes_pair(0.5)
    m.place("target", angle=0.1, scale=1.1)
    m.set_time(0.4)
    path = m.save(tmp_path / "h.growmorph.json")
    data = json.loads(path.read_text())
    assert data["version"] == VERSION == 3
    assert [len(p) for p in data["shapes"]["source"]["polygons"]] == [2]
    back = EditorModel.load(path)
    for role in ("source", "target"):
        for x, y in zip(back.shape(role).rings, m.shape(role).rings):
            np.testing.assert_array_equal(x, y)
    np.testing.assert_array_equal(back.frame(), m.frame())
    assert len(back.morph.rings) == 2
    # a version 2 file: one outline per role
    old = {"format": "growmorph-project", "version": 2,
           "shapes": {"source": {"outline": square().tolist(), "placement": {"dx": 0.5}}},
           "options": {"method": "perimeter"}, "part_methods": [], "time": 0.2}
    (tmp_path / "v2.growmorph.json").write_text(json.dumps(old))
    v2 = EditorModel.load(tmp_path / "v2.growmorph.json")
    assert v2.is_simple("source") and v2.placement("source").dx == 0.5
    np.testing.assert_array_equal(v2.outline("source"), square())
    bad = dict(data)
    bad["shapes"] = {"source": {"polygons": [[square().tolist(), [[0, 0, 1], [1, 0, 1]]]]}}
    (tmp_path / "bad.growmorph.json").write_text(json.dumps(bad))
    with pytest.raises(ProjectError, match="bad ring 1 of piece 0"):
        EditorModel.load(tmp_path / "bad.growmorph.json")
    bad["shapes"] = {"source": {"polygons": []}}
    (tmp_path / "bad.growmorph.json").write_text(json.dumps(bad))
    with pytest.raises(ProjectError, match="no rings"):
        EditorModel.load(tmp_path / "bad.growmorph.json")


def test_shape_rings_from_and_to_json():
    shape = ShapeRings.of(MultiPolygon([framed(), Polygon(square(9, 9, 1))]))
    again = ShapeRings.from_json(json.loads(json.dumps(shape.to_json())), "source")
    assert [len(p) for p in again.polygons] == [2, 1]
    assert again.morph_input().equals(shape.morph_input())
    assert ShapeRings.of(shape) is shape
