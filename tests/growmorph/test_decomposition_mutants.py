"""Decomposition behaviour that the hand-made pairs do not reach.

Simple polygons always give each part one contact chain (thesis 8.2.1). The
cases the decomposition documents outside the thesis (a part touching the
core in one point, a part whose outline passes a vertex twice, a part with
several chains) come from rounding: outlines that nearly touch end up
touching exactly. They are built here exactly, as weakly simple rings (a
ring that passes one point twice, or runs along one segment both ways),
and given to ``decompose_rings``, which takes rings as they come, as
rounding would hand them over.
"""

import numpy as np
import pytest
from shapely.geometry import Polygon

from growmorph import InvalidShapeError, NoOverlapError, UnsupportedShapeError, decompose
from growmorph.core_increment.decomposition import decompose_rings

from ..conftest import region, square

# A triangle hanging from the corner (2, 2) of the square (0, 0)-(2, 2), and
# a hook-shaped lobe that leaves (2, 2) eastwards and curls back over it.
TRIANGLE = [[2, 2], [3, 2], [3, 3]]
HOOK = [[2, 2], [4, 2], [1.5, 5], [3, 2.5]]
SMALL = [[2, 2], [2.3, 2.5], [2.1, 2.5]]  # under the hook, touching (2, 2)


def with_lobe_at_corner(lobe, low=0.0):
    """The square (low, low)-(2, 2) with ``lobe`` hanging from its corner (2, 2)."""
    return np.array([[low, low], [2, low], *lobe, [2, 2], [low, 2]], float)


def assert_chains_end_at_the_intersection_vertices(dec):
    core = {tuple(p) for p in dec.core.tolist()}
    for part in dec.parts:
        np.testing.assert_array_equal(part.c0[[0, -1]], part.c1[[0, -1]])
        np.testing.assert_array_equal(part.intersection, part.c1[[0, -1]])
        assert {tuple(p) for p in part.c0.tolist()} <= core


def assert_parts_tile_the_shapes(dec, a, b):
    """Core and parts cover each shape exactly once (weakly simple rings too)."""
    core = Polygon(dec.core)
    for shape, kind in ((a, "vanish"), (b, "grow")):
        total = core.area + sum(p.area for p in dec.parts if p.kind == kind)
        assert total == pytest.approx(region(shape).area)
        for p in dec.parts:
            if p.kind == kind:
                piece = region(p.ring)
                assert piece.area == pytest.approx(p.area)
                assert piece.intersection(core).area < 1e-12
                assert piece.difference(region(shape)).area < 1e-12


# -- messages ----------------------------------------------------------------

def test_a_bad_shape_is_named_in_the_message():
    line = [[0, 0], [1, 1], [2, 2]]
    with pytest.raises(InvalidShapeError, match=r"^source: "):
        decompose(line, square())
    with pytest.raises(InvalidShapeError, match=r"^target: "):
        decompose(square(), line)


# -- the overlap and the core -------------------------------------------------

@pytest.mark.parametrize("size, offset", [(0.01, (0, 0)), (1.0, (3, -7)), (100.0, (-50, 20))])
def test_an_overlap_below_the_area_tolerance_is_no_overlap(size, offset):
    # Squares of side `size` overlapping in a sliver. The tolerance is 1e-12
    # of the squared diagonal of both (5 size**2): relative to their size,
    # whatever the units, and independent of where they are.
    s, at = size, np.multiply(offset, size)
    limit = 1e-12 * 5 * s * s
    for share, overlaps in ((0.8, False), (1.25, True)):
        other = square(s * (1 - share * limit / s**2), 0, s) + at  # overlap area share * limit
        if overlaps:
            dec = decompose(square(0, 0, s) + at, other)
            assert Polygon(dec.core).area == pytest.approx(share * limit, rel=1e-3)
        else:
            with pytest.raises(NoOverlapError):
                decompose(square(0, 0, s) + at, other)


def test_same_shapes_give_a_core_and_no_parts():
    dec = decompose(square(), square())
    np.testing.assert_array_equal(dec.core, square())
    assert dec.parts == () and dec.vanishing == () and dec.growing == ()
    np.testing.assert_array_equal(dec.candidates, [4.0])


def test_the_core_starts_at_its_lowest_x_then_lowest_y_vertex():
    # a diamond over a square: the core's leftmost vertices are (0, 1) and
    # (0, 3); it starts at (0, 1) and runs counter-clockwise
    diamond = [[2, -1], [5, 2], [2, 5], [-1, 2]]
    dec = decompose(square(0, 0, 4), diamond)
    np.testing.assert_array_equal(dec.core[0], [0, 1])
    np.testing.assert_array_equal(dec.core[1], [1, 0])
    assert Polygon(dec.core).exterior.is_ccw
    assert Polygon(dec.core).area == pytest.approx(14.0)


# -- point contacts -----------------------------------------------------------

def test_a_part_touching_the_core_in_one_point():
    a = with_lobe_at_corner(TRIANGLE)
    b = square(-1, -1, 3)
    dec = decompose_rings(a, b)
    np.testing.assert_array_equal(dec.core, square())
    lobe, grow = dec.parts
    assert (lobe.id, lobe.kind, lobe.contact, lobe.span) == (0, "vanish", "point", (2, 2))
    np.testing.assert_array_equal(lobe.c0, [[2, 2], [2, 2]])  # C0 is the point, twice
    np.testing.assert_array_equal(lobe.c1, [[2, 2], [3, 2], [3, 3], [2, 2]])  # the lobe, closed
    assert (lobe.n0, lobe.n1) == (0, 2)
    assert lobe.area == pytest.approx(0.5)
    np.testing.assert_array_equal(lobe.intersection, [[2, 2], [2, 2]])
    assert (grow.id, grow.kind, grow.contact, grow.span) == (1, "grow", "chain", (3, 5))
    assert_chains_end_at_the_intersection_vertices(dec)
    assert_parts_tile_the_shapes(dec, a, b)


def test_a_point_contact_at_the_last_core_vertex():
    # the lobe hangs from (0, 2), the last vertex of the core ring
    a = np.array([[0, 0], [2, 0], [2, 2], [0, 2], [-0.5, 3], [-1, 2.5], [0, 2]], float)
    b = np.array([[0, -1], [3, -1], [3, 2], [0, 2]], float)
    dec = decompose_rings(a, b)
    np.testing.assert_array_equal(dec.core, square())
    grow, lobe = dec.parts
    assert (grow.kind, grow.contact, grow.span) == ("grow", "chain", (0, 2))
    assert (lobe.kind, lobe.contact, lobe.span) == ("vanish", "point", (3, 3))
    np.testing.assert_array_equal(lobe.c1, [[0, 2], [-0.5, 3], [-1, 2.5], [0, 2]])
    assert_parts_tile_the_shapes(dec, a, b)


@pytest.mark.parametrize("offset", [(0.0, 0.0), (-2.0, -4.0), (7.0, -3.0)])
def test_point_contacts_at_one_vertex_go_counter_clockwise_around_it(offset):
    # Both lobes touch the core corner (2, 2). Counter-clockwise from the core
    # edge coming into (2, 2), the hook leaves first (east), then the small
    # lobe (north-east), although the hook curls over the small one; the
    # chain of the big growing part comes last. Moving both shapes moves
    # nothing else.
    t = np.array(offset)
    a = with_lobe_at_corner(HOOK) + t
    b = np.array([[-1, -1], [2, -1], *SMALL, [2, 2], [-1, 2]], float) + t
    dec = decompose_rings(a, b)
    hook, small, grow = dec.parts
    assert [p.id for p in dec.parts] == [0, 1, 2]
    assert (hook.kind, hook.contact, hook.span) == ("vanish", "point", (2, 2))
    assert (small.kind, small.contact, small.span) == ("grow", "point", (2, 2))
    assert (grow.kind, grow.contact, grow.span) == ("grow", "chain", (3, 5))
    np.testing.assert_allclose(hook.c1, np.vstack([HOOK, HOOK[:1]]) + t)
    np.testing.assert_allclose(small.c1, np.vstack([SMALL, SMALL[:1]]) + t)
    assert hook.area == pytest.approx(1.375) and small.area == pytest.approx(0.05)
    assert_chains_end_at_the_intersection_vertices(dec)
    assert_parts_tile_the_shapes(dec, a, b)


def test_point_contacts_come_before_a_chain_starting_at_the_same_vertex():
    # B covers the core and the strip above it: its chain starts at (2, 2),
    # where the vanishing triangle touches the core
    a = with_lobe_at_corner(TRIANGLE)
    b = np.array([[0, 0], [2, 0], [2, 3], [0, 3]], float)
    dec = decompose_rings(a, b)
    lobe, strip = dec.parts
    assert (lobe.kind, lobe.contact, lobe.span) == ("vanish", "point", (2, 2))
    assert (strip.kind, strip.contact, strip.span) == ("grow", "chain", (2, 3))
    np.testing.assert_array_equal(strip.c1, [[2, 2], [2, 3], [0, 3], [0, 2]])
    assert_parts_tile_the_shapes(dec, a, b)


def test_shapes_sharing_the_core_outline_touch_it_in_points_only():
    # Both shapes are the square (0, 0)-(2, 2) with lobes: every core edge is
    # on both outlines, so each lobe is a point contact. At (2, 0), counter-
    # clockwise from the edge back to (0, 0), the source's lobe (south-west)
    # comes before the target's (north-east); at (0, 2), from the edge back
    # to (2, 2), the source's lobe (north-west) before the target's (west,
    # south of west).
    a = np.array([[0, 0], [2, 0], [1, -0.6], [1.5, -1], [2, 0], [2, 2], [0, 2], [-0.5, 3],
                  [-1, 2.8], [0, 2]], float)
    b = np.array([[0, 0], [2, 0], [3, 0.5], [2.6, 1], [2, 0], [2, 2], [0, 2], [-1, 1.8],
                  [-0.8, 1.2], [0, 2]], float)
    dec = decompose_rings(a, b)
    np.testing.assert_array_equal(dec.core, square())
    assert [(p.kind, p.contact, p.span) for p in dec.parts] == [
        ("vanish", "point", (1, 1)), ("grow", "point", (1, 1)),
        ("vanish", "point", (3, 3)), ("grow", "point", (3, 3))]
    np.testing.assert_array_equal(dec.parts[0].c1, [[2, 0], [1, -0.6], [1.5, -1], [2, 0]])
    np.testing.assert_array_equal(dec.parts[1].c1, [[2, 0], [3, 0.5], [2.6, 1], [2, 0]])
    np.testing.assert_array_equal(dec.parts[2].c1, [[0, 2], [-0.5, 3], [-1, 2.8], [0, 2]])
    np.testing.assert_array_equal(dec.parts[3].c1, [[0, 2], [-1, 1.8], [-0.8, 1.2], [0, 2]])
    assert_parts_tile_the_shapes(dec, a, b)


def test_a_part_that_does_not_touch_the_core_is_refused():
    # a figure of eight: the upper square touches the lower one at (2, 2),
    # away from the core (the lower square's corner under the target)
    a = np.array([[0, 0], [2, 0], [2, 2], [4, 2], [4, 4], [2, 4], [2, 2], [0, 2]], float)
    with pytest.raises(UnsupportedShapeError,
                       match=r"^a part does not touch the core; the outlines are not simple$"):
        decompose_rings(a, square(-1, -1))


# -- outlines passing a vertex twice ------------------------------------------

def test_a_notch_pinched_off_at_a_vertex_stays_out_of_the_part():
    # The source is the square (0, 0)-(4, 4) less a triangular notch hanging
    # from (2, 4); the target covers its bottom strip and reaches into it from
    # above with a hook, so the vanishing part is two faces (the hook's tip is
    # in both shapes) whose outline passes (2, 4) twice. C1 must go round the
    # notch, or the part would fill it in.
    a = np.array([[0, 0], [4, 0], [4, 4], [2, 4], [2.5, 3], [1.5, 3], [2, 4], [0, 4]], float)
    b = np.array([[-1, -1], [5, -1], [5, 5], [3, 5], [3, 2], [3.5, 2], [3.5, 4.5],
                  [4.5, 4.5], [4.5, 1], [-1, 1]], float)
    dec = decompose_rings(a, b)
    np.testing.assert_array_equal(dec.core, [[0, 0], [4, 0], [4, 1], [0, 1]])
    np.testing.assert_array_equal(dec.candidates, [4.0, 1.0])
    vanish, grow = dec.parts
    assert (vanish.kind, vanish.contact, vanish.span) == ("vanish", "chain", (2, 3))
    np.testing.assert_array_equal(vanish.c1, [[4, 1], [4, 4], [3.5, 4], [3, 4], [2, 4],
                                              [2.5, 3], [1.5, 3], [2, 4], [0, 4], [0, 1]])
    assert vanish.area == pytest.approx(16 - 0.5 - 4)
    # the growing part runs down into the source and back
    assert (grow.kind, grow.contact, grow.span) == ("grow", "chain", (3, 6))
    np.testing.assert_array_equal(grow.c1, [[0, 1], [-1, 1], [-1, -1], [5, -1], [5, 5],
                                            [3, 5], [3, 4], [3, 2], [3.5, 2], [3.5, 4],
                                            [3.5, 4.5], [4.5, 4.5], [4.5, 1], [4, 1]])
    assert_chains_end_at_the_intersection_vertices(dec)
    assert_parts_tile_the_shapes(dec, a, b)


def test_notches_at_both_intersection_vertices_open_and_close_c1():
    # Notches hang from both ends of the vanishing part's contact chain
    # (4, 1) and (0, 1), and the target's hook makes that part two faces, so
    # its outline passes each intersection vertex twice. C1 leaves v_I0 into
    # its notch and ends with the notch at v_I1.
    a = np.array([[0, 0], [4, 0], [4, 1], [3.5, 2], [3.8, 2.5], [4, 1], [4, 4], [0, 4],
                  [0, 1], [0.2, 2.5], [0.5, 2], [0, 1]], float)
    b = np.array([[-1, -1], [5, -1], [5, 5], [3, 5], [3, 3], [3.3, 3], [3.3, 4.5], [4.5, 4.5],
                  [4.5, 1], [-1, 1]], float)
    dec = decompose_rings(a, b)
    vanish, grow = dec.parts
    assert (vanish.kind, vanish.contact, vanish.span) == ("vanish", "chain", (2, 3))
    np.testing.assert_array_equal(vanish.c1, [[4, 1], [3.5, 2], [3.8, 2.5], [4, 1], [4, 4],
                                              [3.3, 4], [3, 4], [0, 4], [0, 1], [0.2, 2.5],
                                              [0.5, 2], [0, 1]])
    assert (grow.kind, grow.contact, grow.span) == ("grow", "chain", (3, 6))
    assert_chains_end_at_the_intersection_vertices(dec)
    assert_parts_tile_the_shapes(dec, a, b)


# -- several chains, and faces in both shapes side by side --------------------

def test_a_part_with_two_chains_takes_the_longest_as_c0():
    # The source runs up and down the segment (2, 0)-(2, 1) (a slit, as two
    # outlines closer than rounding give): the pieces of the overlap on both
    # sides, the core (1, 0)-(2, 1) and (2, 0)-(3, 2), share that edge. The
    # right piece is in the vanishing part on the right and in the growing
    # part; on the shared edge the vanishing part is the core's neighbour.
    # The growing part then meets the core below (two edges) and above (one
    # edge): the longer chain is C0, the other stays on C1.
    a = np.array([[0, 0], [1.5, 0], [4, 0], [4, 3], [2, 3], [2, 1], [2, 0], [2, 1], [1, 1],
                  [1, 3], [0, 3]], float)
    b = np.array([[1, -1], [3, -1], [3, 2], [1, 2]], float)
    dec = decompose_rings(a, b, core=(1.5, 0.5))
    np.testing.assert_array_equal(dec.core, [[1, 0], [1.5, 0], [2, 0], [2, 1], [1, 1]])
    np.testing.assert_array_equal(dec.candidates, [2.0, 1.0])
    grow, right, left = dec.parts
    assert (grow.kind, grow.contact, grow.span) == ("grow", "chain", (0, 2))
    np.testing.assert_array_equal(grow.c0, [[1, 0], [1.5, 0], [2, 0]])
    np.testing.assert_array_equal(grow.c1, [[1, 0], [1, -1], [3, -1], [3, 0], [3, 2], [2, 2],
                                            [1, 2], [1, 1], [2, 1], [2, 0]])
    assert (right.kind, right.contact, right.span) == ("vanish", "chain", (2, 3))
    np.testing.assert_array_equal(right.c1, [[2, 0], [3, 0], [4, 0], [4, 3], [2, 3], [2, 2],
                                             [2, 1]])
    assert (left.kind, left.contact, left.span) == ("vanish", "chain", (4, 5))
    assert (grow.area, right.area, left.area) == pytest.approx((5.0, 6.0, 3.0))
    assert_chains_end_at_the_intersection_vertices(dec)
    assert_parts_tile_the_shapes(dec, a, b)


# -- one shape inside the other -------------------------------------------------

def test_a_shape_inside_touching_the_outline_is_cut_open_at_the_touching_point():
    # The triangle touches the square's corner (0, 0): the cut has no length,
    # so C1 goes once round the square from that corner and back to it.
    outer, inner = square(s=4), np.array([[0, 0], [2, 1], [1, 2]], float)
    dec = decompose(outer, inner)
    np.testing.assert_array_equal(dec.source, outer)
    np.testing.assert_array_equal(dec.target, inner)
    np.testing.assert_array_equal(dec.core, inner)
    (part,) = dec.parts
    assert (part.kind, part.contact, part.span) == ("vanish", "cut", (0, 3))
    np.testing.assert_array_equal(part.c0, [[0, 0], [2, 1], [1, 2], [0, 0]])
    np.testing.assert_array_equal(part.c1, [[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]])
    assert part.area == pytest.approx(16 - 1.5)


def test_a_part_around_the_core_with_another_part_touching_it_is_refused():
    # The target's lower lobe lies in the square and touches its top edge at
    # (2, 4), where its upper lobe, outside, touches too: the square's part
    # surrounds the core, and the upper lobe touches the core in a point.
    lobes = np.array([[2, 4], [1, 2], [3, 2], [2, 4], [3, 5], [1, 5]], float)
    with pytest.raises(UnsupportedShapeError,
                       match=r"^one shape surrounds the core and other parts touch it too; "
                             r"move the shapes so that their outlines cross$"):
        decompose_rings(square(s=4), lobes)


#: A square that reaches a square hole of its own through a slit from its left edge.
SLIT_HOLE = np.array([[0, 0], [6, 0], [6, 6], [0, 6], [0, 3], [4, 3], [4, 3.5], [5, 3.5],
                      [5, 2.5], [4, 2.5], [4, 3], [0, 3]], float)


def test_a_part_around_the_core_with_a_hole_of_its_own_is_refused():
    # the target lies inside the source, away from the source's hole
    a = SLIT_HOLE
    with pytest.raises(UnsupportedShapeError,
                       match=r"^a part around the core has several outer outlines$"):
        decompose_rings(a, square(1, 1, 1))


def test_a_core_with_a_hole_is_refused():
    # the target covers the source's hole
    a = SLIT_HOLE
    with pytest.raises(UnsupportedShapeError,
                       match=r"^the core has a hole; this cannot happen for simple polygons$"):
        decompose_rings(a, square(3, 1, 3))
