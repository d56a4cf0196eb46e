import numpy as np
import pytest
from shapely.geometry import Polygon

from growmorph import InvalidShapeError, UnsupportedShapeError, as_ring, proper_crossings, resample
from growmorph.geometry import crossing_frames, signed_area

from ..conftest import square


def test_as_ring_orients_ccw_and_drops_closing_vertex():
    cw = [[0, 0], [0, 1], [1, 1], [1, 0], [0, 0]]
    ring = as_ring(cw)
    assert ring.shape == (4, 2) and ring.dtype == np.float64
    assert signed_area(ring) == pytest.approx(1.0)


def test_as_ring_does_not_change_the_callers_array():
    a = square()[::-1].copy()
    before = a.copy()
    as_ring(a)
    np.testing.assert_array_equal(a, before)


def test_as_ring_accepts_polygons_and_rejects_holes():
    ring = as_ring(Polygon(square()))
    assert len(ring) == 4
    holed = Polygon(square(s=4), [square(1, 1, 1)[::-1]])
    with pytest.raises(UnsupportedShapeError, match="hole"):
        as_ring(holed)


@pytest.mark.parametrize("bad, match", [
    ("abc", "numbers"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], r"shape \(N, 2\)"),
    ([1.0, 2.0, 3.0], "ndim"),
    ([[0, 0], [1, np.nan], [0, 1]], "not finite"),
    ([[0, 0], [1, 0]], "at least 3"),
    ([[0, 0], [1, 0], [1, 0], [0, 0]], "at least 3"),
    ([[0, 0], [1, 0], [2, 0]], "zero area"),
    ([[0, 0], [4, 0], [4, 4], [0, 4], [2, -1]], "not simple"),
    ([["a", "b"], ["c", "d"], ["e", "f"]], "numbers"),
])
def test_as_ring_rejects_bad_input_with_a_message(bad, match):
    with pytest.raises(InvalidShapeError, match=match):
        as_ring(bad, "source")


def test_resample_keeps_every_vertex_and_bounds_edges():
    ring = square(s=3.0)
    out = resample(ring, 0.7)
    edges = np.linalg.norm(np.roll(out, -1, axis=0) - out, axis=1)
    assert edges.max() <= 0.7 + 1e-12
    for v in ring:  # the outline is kept exactly
        assert (np.abs(out - v).sum(axis=1) == 0).any()
    assert Polygon(out).symmetric_difference(Polygon(ring)).area < 1e-12


def test_crossings_known_answers():
    eight = [[0, 0], [2, 2], [2, 0], [0, 2]]  # a figure eight (bow tie)
    assert proper_crossings(eight) == 1
    assert proper_crossings(square()) == 0
    # A zero-width spike folded back on itself and vertices stacked on an edge
    spike = [[0, 0], [2, 0], [2, 1], [3, 1], [2, 1], [2, 2], [0, 2], [1, 2], [1, 2]]
    assert proper_crossings(spike) == 0
    # Touching at a vertex is not a crossing
    touch = [[0, 0], [2, 0], [1, 1], [2, 2], [0, 2], [1, 1]]
    assert proper_crossings(touch) == 0


def test_crossing_frames_skips_endpoints():
    eight = np.array([[0, 0], [2, 2], [2, 0], [0, 2]], float)
    frames = np.stack([eight, eight, eight])
    np.testing.assert_array_equal(crossing_frames(frames), [0, 1, 0])
    np.testing.assert_array_equal(crossing_frames(frames, inner_only=False), [1, 1, 1])


def test_a_bow_tie_is_reported_as_crossing_at_its_crossing_point():
    with pytest.raises(InvalidShapeError, match=r"not simple \(Self-intersection\[1 1\]\)"):
        as_ring([[0, 0], [2, 2], [2, 0], [0, 2]])
    with pytest.raises(InvalidShapeError, match="all vertices on a line"):
        as_ring([[0, 0], [1, 1], [3, 3]])


def test_holes_and_pieces_are_unsupported_with_the_way_out():
    from shapely.geometry import MultiPolygon

    two = MultiPolygon([Polygon(square()), Polygon(square(5, 5))])
    with pytest.raises(UnsupportedShapeError, match=r"2 piece\(s\) and 0 hole.*method='linear'"):
        as_ring(two, "source")


def test_thin_shapes_are_fine_and_one_piece_is_a_polygon():
    from shapely.geometry import MultiPolygon

    assert len(as_ring([[0, 0], [1, 0], [1, 1e-6], [0, 1e-6]])) == 4
    assert len(as_ring(MultiPolygon([Polygon([[0, 0], [1, 0], [1, 1]])]))) == 3
    with pytest.raises(InvalidShapeError, match="multipolygon is empty"):
        as_ring(MultiPolygon())


def test_box_pairs_are_exactly_the_boxes_that_meet():
    from growmorph.geometry import box_pairs

    rng = np.random.default_rng(11)
    for trial in range(60):
        na, nb = rng.integers(0, 30, 2)
        alo = np.round(rng.uniform(0, 10, (na, 2)), 1)  # ties and touching on purpose
        ahi = alo + np.round(rng.uniform(0, 3, (na, 2)), 1)
        blo = np.round(rng.uniform(0, 10, (nb, 2)), 1)
        bhi = blo + np.round(rng.uniform(0, 3, (nb, 2)), 1)
        i, j = box_pairs(alo, ahi, blo, bhi)
        got = list(zip(i.tolist(), j.tolist()))
        want = {(x, y) for x in range(na) for y in range(nb)
                if alo[x, 0] <= bhi[y, 0] and blo[y, 0] <= ahi[x, 0]
                and alo[x, 1] <= bhi[y, 1] and blo[y, 1] <= ahi[x, 1]}
        assert len(got) == len(set(got)) and set(got) == want, trial


@pytest.mark.parametrize("bad, match", [
    ([[0, 0], [1, 0]], r"^source: a polygon needs at least 3 distinct vertices, 2 provided$"),
    ([[0, 0], [1, 0], [float("nan"), 1]], r"^source: vertex 2 is not finite"),
    ([[[0, 0]]], r"^source: expected a 2-d \(N, 2\) array, got ndim=3$"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], r"^source: expected shape \(N, 2\), got \(3, 3\)$"),
])
def test_shape_errors_name_the_shape_and_the_fault(bad, match):
    with pytest.raises(InvalidShapeError, match=match):
        as_ring(bad, "source")


def test_as_ring_normalises_without_touching_the_input():
    ring = np.array([[0, 0], [0, 1], [1, 1], [1, 0], [0, 0]], float)  # clockwise, closed
    before = ring.copy()
    out = as_ring(ring)
    np.testing.assert_array_equal(ring, before)
    assert len(out) == 4 and signed_area(out) > 0
    dup = np.array([[0, 0], [1, 0], [1, 0], [1, 1]], float)  # a repeated vertex
    assert len(as_ring(dup)) == 3
