"""Decompositions of simple shapes worked out by hand: every chain, span and area."""

import numpy as np
import pytest
from shapely.geometry import Polygon

from growmorph import InvalidOptionError, NoOverlapError, decompose

from ..conftest import square


def test_two_overlapping_squares_chain_by_chain():
    # (0,0)-(2,2) and (1,1)-(3,3): the core is (1,1)-(2,2), counter-clockwise
    # from its lowest-x, lowest-y corner; core edges 1, 2 border the target
    # only, edges 3, 0 the source only.
    dec = decompose(square(), square(1, 1))
    np.testing.assert_array_equal(dec.core, [[1, 1], [2, 1], [2, 2], [1, 2]])
    np.testing.assert_array_equal(dec.source, square())
    np.testing.assert_array_equal(dec.target, square(1, 1))
    np.testing.assert_array_equal(dec.candidates, [1.0])
    grow, vanish = dec.parts
    assert (grow.id, grow.kind, grow.contact, grow.span) == (0, "grow", "chain", (1, 3))
    assert (vanish.id, vanish.kind, vanish.contact, vanish.span) == (1, "vanish", "chain", (3, 5))
    np.testing.assert_array_equal(grow.c0, [[2, 1], [2, 2], [1, 2]])
    np.testing.assert_array_equal(grow.c1, [[2, 1], [3, 1], [3, 3], [1, 3], [1, 2]])
    np.testing.assert_array_equal(vanish.c0, [[1, 2], [1, 1], [2, 1]])
    np.testing.assert_array_equal(vanish.c1, [[1, 2], [0, 2], [0, 0], [2, 0], [2, 1]])
    assert grow.area == pytest.approx(3.0) and vanish.area == pytest.approx(3.0)
    np.testing.assert_array_equal(grow.intersection, [[2, 1], [1, 2]])
    np.testing.assert_array_equal(grow.ring, [[2, 1], [3, 1], [3, 3], [1, 3], [1, 2], [2, 2]])
    assert dec.vanishing == (vanish,) and dec.growing == (grow,)
    assert grow.summary() == {"id": 0, "kind": "grow", "contact": "chain", "n0": 1, "n1": 3,
                              "area": pytest.approx(3.0)}
    s = dec.summary()
    assert s["core_vertices"] == 4 and s["core_area"] == pytest.approx(1.0)
    assert [p["id"] for p in s["parts"]] == [0, 1]


def test_the_parts_and_the_core_tile_both_shapes():
    dec = decompose(square(), square(1, 1))
    core = Polygon(dec.core)
    for shape, kind in ((square(), "vanish"), (square(1, 1), "grow")):
        pieces = [Polygon(p.ring) for p in dec.parts if p.kind == kind]
        union = core.union(pieces[0])
        assert union.symmetric_difference(Polygon(shape)).area < 1e-12
        assert core.intersection(pieces[0]).area < 1e-12


def test_a_shape_inside_the_other_is_cut_open_at_the_nearest_point():
    # The diamond's left corner (0.5, 2) is nearest the square (0,0)-(4,4):
    # the cut runs to (0, 2), which is inserted into the square's left edge.
    diamond = np.array([[0.5, 2], [2, 1.5], [3, 2], [2, 2.5]], float)
    dec = decompose(square(s=4), diamond)
    (part,) = dec.parts
    assert (part.kind, part.contact, part.span) == ("vanish", "cut", (0, 4))
    np.testing.assert_array_equal(dec.core, diamond)
    np.testing.assert_array_equal(part.c0, np.vstack([diamond, diamond[:1]]))
    np.testing.assert_array_equal(part.c1, [[0.5, 2], [0, 2], [0, 0], [4, 0], [4, 4], [0, 4],
                                            [0, 2], [0.5, 2]])
    assert part.area == pytest.approx(16 - 1.25)
    np.testing.assert_array_equal(dec.candidates, [1.25])
    # the other way round the part grows, with the same chains
    (back,) = decompose(diamond, square(s=4)).parts
    assert back.kind == "grow"
    np.testing.assert_array_equal(back.c1, part.c1)


def test_choosing_the_core():
    u = [[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3]]  # a U
    bar = [[-1, 2], [4, 2], [4, 2.6], [-1, 2.6]]  # over both arms: two pieces of 0.6
    by_index = decompose(u, bar, core=np.int64(1))
    by_point = decompose(u, bar, core=(2.5, 2.3))
    first = decompose(u, bar, core=0)
    assert {Polygon(by_index.core).centroid.x, Polygon(first.core).centroid.x} == {0.5, 2.5}
    np.testing.assert_array_equal(by_point.core, [[2, 2], [3, 2], [3, 2.6], [2, 2.6]])
    with pytest.raises(InvalidOptionError,
                       match=r"^core: the shapes overlap in 2 piece\(s\), so core must be in "
                             r"0\.\.1; got -1$"):
        decompose(u, bar, core=-1)
    with pytest.raises(InvalidOptionError, match=r"^core: the shapes overlap in 2 piece\(s\)"):
        decompose(u, bar, core=2)
    with pytest.raises(InvalidOptionError, match=r"expected None, an index or an \(x, y\) point"):
        decompose(u, bar, core=True)  # a bool is not an index
    with pytest.raises(InvalidOptionError, match=r"^core: the point \(10, 10\) is not in"):
        decompose(u, bar, core=(10, 10))
    # a point on the piece's outline counts as in it
    np.testing.assert_array_equal(decompose(u, bar, core=(3, 2)).core, by_point.core)


def test_no_overlap_message():
    with pytest.raises(NoOverlapError, match=r"^source and target do not overlap \(their "
                                              r"intersection has no area\); move the shapes"):
        decompose(square(), square(2, 0))


def test_shapes_given_clockwise_or_closed_give_the_same_decomposition():
    a = decompose(square(), square(1, 1))
    cw = square()[::-1]
    closed = np.vstack([square(1, 1), square(1, 1)[:1]])
    b = decompose(cw, closed)
    np.testing.assert_array_equal(a.core, b.core)
    for p, q in zip(a.parts, b.parts):
        np.testing.assert_array_equal(p.c1, q.c1)
        np.testing.assert_array_equal(p.c0, q.c0)
