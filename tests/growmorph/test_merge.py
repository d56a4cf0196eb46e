"""Merging on hand-built decompositions: cases real simple polygons rarely produce."""

import numpy as np
from shapely.geometry import Polygon

from growmorph import proper_crossings
from growmorph.core_increment.decomposition import Decomposition, Part
from growmorph.core_increment.growing import grow
from growmorph.core_increment.merger import merge

from ..conftest import region_error

CORE = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)


def point_part(pid, tip_a, tip_b, kind="vanish"):
    """A triangle touching the core only at its corner (1, 1)."""
    c1 = np.array([[1, 1], tip_a, tip_b, [1, 1]], float)
    return Part(pid, kind, np.array([[1, 1], [1, 1]], float), c1, (2, 2), "point", 0.0)


def morph_of(parts):
    dec = Decomposition(CORE, CORE, CORE, tuple(parts), np.array([1.0]))
    growth = {p.id: grow("perimeter", p.c1, p.c0) for p in parts}
    return merge(dec, growth)


def test_point_contact_part_is_spliced_and_closed_at_its_vertex():
    part = point_part(0, [2, 1.5], [1.5, 2])
    paths = morph_of([part])
    f = paths.evaluate([0.0, 0.5, 1.0])
    union = Polygon(CORE).union(Polygon(part.c1[:-1]))  # two pieces touching at (1, 1)
    assert abs(Polygon(f[0]).area - union.area) < 1e-12
    np.testing.assert_allclose(f[0], [[0, 0], [1, 0], [1, 1], [2, 1.5], [1.5, 2], [1, 1], [0, 1]])
    assert region_error(f[-1], CORE) < 1e-12
    # the vertex appears once for the core and once more to close the loop
    assert (f[0] == [1, 1]).all(axis=1).sum() == 2
    assert proper_crossings(f[1]) == 0


def test_two_point_contacts_at_one_vertex_keep_their_order():
    a = point_part(0, [2, 0.6], [2, 0.9])  # the one nearer the incoming core edge
    b = point_part(1, [1.6, 2], [1.2, 2])
    f = morph_of([a, b]).evaluate([0.0])[0]
    area = Polygon(CORE).area + Polygon(a.c1[:-1]).area + Polygon(b.c1[:-1]).area
    assert abs(Polygon(f).area - area) < 1e-12
    order = [tuple(p) for p in f]
    assert order.index((2.0, 0.6)) < order.index((1.6, 2.0))


def test_timing_spans_the_part_not_each_path():
    import growmorph

    # a part whose paths differ in length: with either timing the longest one
    # takes the whole interval and the shorter ones settle before it
    a = [[0, 0], [4, 0], [4, 1], [0, 1]]
    b = [[1, 0.5], [3, 0.5], [3, 4], [2, 5], [1, 4]]
    for timing in ("steps", "arc"):
        m = growmorph.morph(a, b, method="perimeter", timing=timing, schedule="sequential")
        vp = m.paths
        ends = vp.times[np.arange(len(vp)), vp.counts - 1]
        moving = np.any(vp.points != vp.points[:, :1], axis=(1, 2))
        grow_ends = ends[moving & (vp.times[:, 0] >= 0.5 - 1e-12)]
        assert grow_ends.max() == 1.0 and grow_ends.min() < 0.99, timing
