"""Growing paths worked out by hand from the level rules of the thesis (8.2.1-8.2.4).

The chains are the arc and base of tests/growmorph/test_growing.py: C1 an arc
above the x axis, C0 the x axis from (-1, 0) to (1, 0). Every path is written
out knot by knot as the C1 / C0 vertices it visits.
"""

import numpy as np
import pytest

from growmorph import InvalidOptionError
from growmorph.core_increment.growing import GrowthPaths, grow, projection

from .test_growing import chains


def paths_of(g: GrowthPaths) -> list:
    """The paths as lists of points, without the padding."""
    return [g.points[i, : g.counts[i]] for i in range(len(g))]


def assert_paths(g, expected):
    got = paths_of(g)
    assert len(got) == len(expected)
    for i, (p, q) in enumerate(zip(got, expected)):
        np.testing.assert_allclose(p, np.asarray(q, float), atol=1e-15, err_msg=f"path {i}")
    # the padding repeats the last knot
    for i in range(len(g)):
        np.testing.assert_array_equal(g.points[i, g.counts[i]:],
                                      np.repeat(g.points[i, g.counts[i] - 1:g.counts[i]],
                                                g.points.shape[1] - g.counts[i], axis=0))


def test_perimeter_with_a_deeper_c1():
    # n1 = 3, n0 = 1: D1 = 2, D0 = 1. The level-1 vertices start at their
    # intersection vertex; the apex (level 2) at the C0 middle (level -1) and
    # walks through v_I0. Both have a middle vertex, so the apex is one path.
    c1, c0 = chains(3, 1)
    g = grow("perimeter", c1, c0)
    assert_paths(g, [[c1[0], c1[1]],
                     [c0[1], c0[0], c1[1], c1[2]],
                     [c1[4], c1[3]]])
    assert g.counts.tolist() == [2, 4, 2] and g.radii is None and g.closed is False


def test_perimeter_with_a_deeper_c0():
    # n1 = 2, n0 = 3: D1 = 1, D0 = 2. Each level-1 vertex is repeated for the
    # C0 levels 1 and 2 of its side; C1 has no middle vertex, so the middle C0
    # vertex is reached from both sides.
    c1, c0 = chains(2, 3)
    g = grow("perimeter", c1, c0)
    assert_paths(g, [[c0[1], c0[0], c1[1]],
                     [c0[2], c0[1], c0[0], c1[1]],
                     [c0[2], c0[3], c0[4], c1[2]],
                     [c0[3], c0[4], c1[2]]])


def test_perimeter_of_a_single_edge_c1_repeats_the_intersection_vertex():
    # n1 = 0: the intersection vertices themselves cover C0 (levels 1, 2 each side)
    c1, c0 = chains(0, 4)
    g = grow("perimeter", c1, c0)
    assert_paths(g, [[c0[1], c0[0]], [c0[2], c0[1], c0[0]],
                     [c0[3], c0[4], c1[1]], [c0[4], c1[1]]])


def test_nothing_to_grow():
    c1, c0 = chains(0, 0)
    for method in ("perimeter", "half-line", "projection", "projection-2"):
        g = grow(method, c1, c0)
        assert len(g) == 0 and g.points.shape == (0, 2, 2) and g.counts.dtype == np.int64


def test_half_line_apex_of_a_deeper_c1():
    # as the perimeter case above, but the inner knots are the midpoints of each level
    c1, c0 = chains(3, 1)
    g = grow("half-line", c1, c0)
    mid0 = 0.5 * (c1[0] + c1[4])
    mid1 = 0.5 * (c1[1] + c1[3])
    assert_paths(g, [[c1[0], c1[1]],
                     [c0[1], mid0, mid1, c1[2]],
                     [c1[4], c1[3]]])


def test_projection_covers_skipped_c0_vertices_with_the_next_c1_vertex():
    # C1 vertices at 1/3, 2/3 of v_I0 v_I1; C0 vertices at 0.2, 0.4, 0.6, 0.8:
    # vertex 1 ends at C0 vertex 1; vertex 2 at C0 vertex 3 and also covers
    # the skipped vertex 2 and, being last, vertex 4.
    c1, c0 = chains(2, 4)
    assert_paths(grow("projection", c1, c0), [[c0[1], c1[1]], [c0[2], c1[2]], [c0[3], c1[2]],
                                               [c0[4], c1[2]]])
    proj = [[-1 / 3, 0.0], [1 / 3, 0.0]]
    assert_paths(grow("projection-2", c1, c0),
                 [[c0[1], proj[0], c1[1]], [c0[2], proj[1], c1[2]],
                  [c0[3], proj[1], c1[2]], [c0[4], proj[1], c1[2]]])


def test_projection_without_c0_or_without_c1():
    # no C0 vertices: C1 vertices end at their projections on the segment
    c1, c0 = chains(2, 0)
    assert_paths(grow("projection", c1, c0), [[[-1 / 3, 0], c1[1]], [[1 / 3, 0], c1[2]]])
    # no C1 vertices: each C0 vertex starts at its place on the segment
    c1, c0 = chains(0, 3)
    assert_paths(grow("projection", c1, c0), [[c0[1], [-0.5, 0]], [c0[2], [0, 0]],
                                               [c0[3], [0.5, 0]]])


def test_the_methods_are_told_apart_and_bad_names_refused():
    c1, c0 = chains(3, 3)
    counts = {m: grow(m, c1, c0).counts.tolist() for m in ("projection", "projection-2")}
    assert counts == {"projection": [2, 2, 2], "projection-2": [3, 3, 3]}
    with pytest.raises(InvalidOptionError, match="projection_steps: expected 1 or 2, got 3"):
        projection(c1, c0, steps=3)
    with pytest.raises(InvalidOptionError, match=r"^method: expected one of \('perimeter', "
                                                 r"'half-line', 'projection', 'projection-2', "
                                                 r"'geodesic'\), got 'spiral'$"):
        grow("spiral", c1, c0)
    # one step unless told otherwise
    assert projection(c1, c0).counts.tolist() == [2, 2, 2]
