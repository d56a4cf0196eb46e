"""The growing methods on chains built by hand: every n0/n1 case of the thesis."""

import numpy as np
import pytest

from growmorph.core_increment.growing import GROWING_METHODS, grow


def chains(n1, n0):
    """C1 an arc above the x axis with n1 inner vertices, C0 the base with n0."""
    a = np.linspace(np.pi, 0, n1 + 2)
    c1 = np.column_stack([np.cos(a), 1.0 + np.sin(a)])
    c1[0], c1[-1] = [-1, 0], [1, 0]
    c0 = np.column_stack([np.linspace(-1, 1, n0 + 2), np.zeros(n0 + 2)])
    return c1, c0


def _arc_position(chain, p):
    """Position of point p on the polyline: edge index + fraction (NaN if off it)."""
    for i, (a, b) in enumerate(zip(chain[:-1], chain[1:])):
        d = b - a
        s = float(np.dot(p - a, d) / np.dot(d, d))
        if -1e-12 <= s <= 1 + 1e-12 and np.hypot(*(a + s * d - p)) < 1e-9:
            return i + min(max(s, 0.0), 1.0)
    return np.nan


CASES = [(3, 3), (4, 4), (2, 6), (3, 8), (7, 2), (8, 1), (5, 0), (0, 5), (1, 1), (6, 3)]


@pytest.mark.parametrize("method", GROWING_METHODS)
@pytest.mark.parametrize("n1, n0", CASES)
def test_paths_start_on_c0_cover_it_and_end_on_c1(method, n1, n0):
    c1, c0 = chains(n1, n0)
    g = grow(method, c1, c0)
    first = g.points[:, 0]
    last = g.points[np.arange(len(g)), g.counts - 1]
    # Every C1 vertex is reached, in order along C1 (duplicates allowed;
    # geodesic growth also ends vertices on C1's edges, where it densifies).
    if n1:
        along = [_arc_position(c1, p) for p in last]
        assert np.all(np.diff(along) >= -1e-12)
        ends = {tuple(np.round(p, 12)) for p in last}
        assert all(tuple(np.round(v, 12)) in ends for v in c1[1:-1])
        if method != "geodesic":
            assert all(np.isclose(a, np.round(a)) for a in along)
    # Paths start on the base (C0 is the x axis here), in order along it, and
    # every C0 vertex is a start, so the collapsed part lies exactly on C0.
    np.testing.assert_allclose(first[:, 1], 0, atol=1e-15)
    assert np.all(np.diff(first[:, 0]) >= -1e-12)
    if method.startswith("projection") and n0 == 0:
        return  # ends at projections on the segment, which is C0 itself
    starts = {tuple(np.round(p, 12)) for p in first}
    for v in c0[1:-1]:
        assert tuple(np.round(v, 12)) in starts


def test_perimeter_equal_counts_maps_level_to_level():
    c1, c0 = chains(4, 4)
    g = grow("perimeter", c1, c0)
    assert len(g) == 4
    # Vertex k of C1 starts at vertex k of C0 and walks through v_I (d + e steps).
    np.testing.assert_allclose(g.points[:, 0], c0[1:-1])
    assert g.counts.tolist() == [3, 5, 5, 3]
    np.testing.assert_allclose(g.points[0, :3], [c0[1], c0[0], c1[1]])


def test_perimeter_more_c0_duplicates_level_one():
    c1, c0 = chains(2, 6)  # D1 = 1, D0 = 3: the level-1 vertices cover 3 C0 vertices each
    g = grow("perimeter", c1, c0)
    last = g.points[np.arange(len(g)), g.counts - 1]
    assert len(g) == 6
    np.testing.assert_allclose(last, [c1[1]] * 3 + [c1[2]] * 3)


def test_perimeter_fewer_c0_ends_at_intersection_vertices():
    c1, c0 = chains(7, 2)  # D1 = 4, D0 = 1
    g = grow("perimeter", c1, c0)
    first = g.points[:, 0]
    # Levels 1..3 on each side end (start, when growing) at v_I0 / v_I1.
    np.testing.assert_allclose(first[:3], [c0[0]] * 3)
    np.testing.assert_allclose(first[-3:], [c0[-1]] * 3)
    assert len(g) == 8  # the apex is duplicated: its two sides end at different C0 vertices


def test_half_line_goes_through_midpoints():
    c1, c0 = chains(3, 3)
    g = grow("half-line", c1, c0)
    apex = g.points[1, : g.counts[1]]
    # From the C0 middle, through the midpoints of levels -1, 0, 1, to the apex.
    np.testing.assert_allclose(apex[0], c0[2])
    np.testing.assert_allclose(apex[1], 0.5 * (c0[1] + c0[3]))
    np.testing.assert_allclose(apex[2], 0.5 * (c0[0] + c0[4]))
    np.testing.assert_allclose(apex[3], 0.5 * (c1[1] + c1[3]))
    np.testing.assert_allclose(apex[4], c1[2])


def test_projection_recent_c0_vertex_rule():
    c1, c0 = chains(3, 1)  # C1 at 1/4, 2/4, 3/4; C0 at 1/2
    g = grow("projection-2", c1, c0)
    np.testing.assert_allclose(g.points[:, 0], [c0[1]] * 3)
    np.testing.assert_allclose(g.points[:, 1], [[-0.5, 0], [0, 0], [0.5, 0]])
    c1, c0 = chains(1, 3)  # C1 at 1/2; C0 at 1/4, 2/4, 3/4: duplicates cover them
    g = grow("projection", c1, c0)
    np.testing.assert_allclose(g.points[:, 0], c0[1:-1])
    assert g.counts.tolist() == [2, 2, 2]
