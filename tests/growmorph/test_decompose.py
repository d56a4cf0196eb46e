import numpy as np
import pytest
from shapely.geometry import Polygon

from growmorph import InvalidOptionError, NoOverlapError, decompose

from ..conftest import circle, square


def chains_consistent(dec):
    """Every part: C0 is on the core ring, C1 and C0 share their ends."""
    core = {tuple(p) for p in dec.core}
    for part in dec.parts:
        assert all(tuple(p) in core for p in part.c0), part
        np.testing.assert_array_equal(part.c0[0], part.c1[0])
        np.testing.assert_array_equal(part.c0[-1], part.c1[-1])


def test_two_squares_known_parts():
    dec = decompose(square(), square(1, 1))
    np.testing.assert_array_equal(dec.core, [[1, 1], [2, 1], [2, 2], [1, 2]])
    assert [(p.id, p.kind, p.contact, p.n0, p.n1) for p in dec.parts] == [
        (0, "grow", "chain", 1, 3), (1, "vanish", "chain", 1, 3)]
    np.testing.assert_array_equal(dec.parts[1].c1, [[1, 2], [0, 2], [0, 0], [2, 0], [2, 1]])
    chains_consistent(dec)


def test_areas_add_up():
    a, b = circle(40), circle(50, 1.2, 0.9, 0.3)
    dec = decompose(a, b)
    core = Polygon(dec.core).area
    vanish = sum(p.area for p in dec.vanishing)
    grow = sum(p.area for p in dec.growing)
    assert core + vanish == pytest.approx(Polygon(a).area)
    assert core + grow == pytest.approx(Polygon(b).area)
    chains_consistent(dec)


def test_shared_edge_stays_fixed():
    # Both shapes share the bottom edge from (1, 0) to (2, 0): collinear outlines.
    a = square()
    b = [[1, 0], [3, 0], [3, 1], [1, 1]]
    dec = decompose(a, b)
    assert len(dec.parts) == 2
    for part in dec.parts:
        assert part.contact == "chain"
        # C0 never runs along the shared edge
        assert not {(1.0, 0.0), (2.0, 0.0)} <= {tuple(p) for p in part.c0}
    chains_consistent(dec)


def test_target_vertex_on_source_corner():
    # The target's outline passes through the source's corner (2, 2).
    a = square()
    b = [[1, 1], [2.5, 1], [2.5, 1.5], [2, 2], [3, 3], [1, 3]]
    dec = decompose(a, b)
    chains_consistent(dec)
    assert sum(p.area for p in dec.growing) == pytest.approx(Polygon(b).area - 1.0)


def test_edge_through_reflex_vertex_splits_the_intersection():
    # The target's edge x + y = 2 passes through the L's reflex vertex (1, 1):
    # the intersection is two triangles touching there. Whichever is the core,
    # the other is in both remaining parts, and both parts meet the core
    # along a chain (a part of a simple polygon never touches the core in a
    # single point; only rounding could make one, see test_merge.py).
    a = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]
    b = [[-1, 3], [3, -1], [3, 3]]
    for core in (0, 1):
        dec = decompose(a, b, core=core)
        assert len(dec.candidates) == 2
        assert sorted((p.kind, p.contact) for p in dec.parts) == [
            ("grow", "chain"), ("vanish", "chain")]
        chains_consistent(dec)


def test_containment_is_cut_open():
    inner, outer = circle(16, 0.5, 0.1, 0.0), circle(24, 2.0)
    for a, b, kind in ((outer, inner, "vanish"), (inner, outer, "grow")):
        dec = decompose(a, b)
        (part,) = dec.parts
        assert (part.kind, part.contact) == (kind, "cut")
        np.testing.assert_array_equal(part.c0[0], part.c0[-1])  # both ends at the cut
        # The cut is the shortest segment between the outlines: 2 - 0.5 - 0.1
        assert np.linalg.norm(part.c1[1] - part.c1[0]) == pytest.approx(1.4, abs=0.02)
        assert part.area == pytest.approx(Polygon(outer).area - Polygon(inner).area)


def test_containment_touching_in_a_point():
    outer = square(s=4)
    inner = [[0, 0], [2, 1], [1, 2]]  # touches the outer corner (0, 0)
    dec = decompose(outer, inner)
    (part,) = dec.parts
    assert part.contact == "cut"
    np.testing.assert_array_equal(part.c1[0], [0, 0])


@pytest.mark.parametrize("b", [square(5, 5), square(2, 0)], ids=["disjoint", "touching"])
def test_no_overlap(b):
    with pytest.raises(NoOverlapError, match="move the shapes"):
        decompose(square(), b)


def test_several_pieces_of_intersection():
    u = [[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3]]  # a U
    bar = [[-1, 2], [4, 2], [4, 2.6], [-1, 2.6]]
    dec = decompose(u, bar)
    assert len(dec.candidates) == 2
    # The core is one arm's overlap; the other arm's overlap (area 0.6) is in
    # the big vanishing part (the U less the core and its tip) and in the
    # growing part on the right (the bar from x = 1 to 4).
    assert sorted(round(p.area, 9) for p in dec.vanishing) == [0.4, 6.0]
    assert sorted(round(p.area, 9) for p in dec.growing) == [0.6, 1.8]
    right = decompose(u, bar, core=(2.5, 2.3))
    assert Polygon(right.core).centroid.x > 2
    with pytest.raises(InvalidOptionError, match="0..1"):
        decompose(u, bar, core=5)
    with pytest.raises(InvalidOptionError, match="not in the intersection"):
        decompose(u, bar, core=(10, 10))


def test_part_ids_follow_the_core_ring():
    dec = decompose(circle(30), circle(30, 1, 0.8, 0.1))
    starts = [p.span[0] for p in dec.parts]
    assert starts == sorted(starts)
    assert [p.id for p in dec.parts] == list(range(len(dec.parts)))


def test_the_default_core_is_the_largest_piece_of_the_overlap():
    u = [[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3]]  # a U
    bar = [[-1, 2], [4, 2], [4, 2.6], [-1, 2.5]]  # the left arm's overlap is a bit smaller
    dec = decompose(u, bar)
    assert list(dec.candidates) == sorted(dec.candidates, reverse=True)
    assert Polygon(dec.core).area == pytest.approx(dec.candidates[0])
    assert Polygon(dec.core).centroid.x > 2  # the right arm's
