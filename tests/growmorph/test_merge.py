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
