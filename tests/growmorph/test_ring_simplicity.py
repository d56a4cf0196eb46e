"""GEOS's simplicity test compiled (growmorph._ring_simplicity): GEOS's verdict, frame by frame."""

from fractions import Fraction

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

import growmorph
from growmorph._ring_simplicity import COLLAPSED, NOT_FINITE, NOT_SIMPLE, SIMPLE
from growmorph._ring_simplicity import (
    frames_simple_compiled as frames_simple,
)
from growmorph._ring_simplicity import (
    geos_orientation_compiled as geos_orientation,
)
from growmorph._ring_simplicity import (
    path_frames_simple_compiled as path_frames_simple,
)


def geos_verdicts(frames):
    """What GEOS says of each frame: its ring without repeats (cyclically), as a polygon."""
    out = []
    for frame in frames:
        ring = frame[np.any(frame != np.roll(frame, 1, axis=0), axis=1)]
        if len(ring) < 3:
            out.append(COLLAPSED)
        else:
            out.append(SIMPLE if shapely.is_simple(shapely.Polygon(ring)) else NOT_SIMPLE)
    return out


def verdicts(frames):
    return frames_simple(np.ascontiguousarray(frames, dtype=np.float64)).tolist()


SQUARE = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float)


@pytest.mark.parametrize("ring, want", [
    (SQUARE, SIMPLE),
    ([[0, 0], [2, 2], [2, 0], [0, 2]], NOT_SIMPLE),  # a bow tie
    ([[0, 0], [2, 0], [3, 0], [2, 0], [2, 2], [0, 2]], NOT_SIMPLE),  # a spike folding back
    ([[0, 0], [2, 0], [1, 0], [1, 2]], NOT_SIMPLE),  # neighbours overlapping
    ([[0, 0], [4, 0], [4, 4], [2, 0], [0, 4]], NOT_SIMPLE),  # a vertex on an edge's inside
    ([[0, 0], [2, 0], [1, 1], [2, 2], [0, 2], [1, 1]], NOT_SIMPLE),  # two vertices at one point
    ([[0, 0], [1, 0], [2, 0], [2, 2], [0, 2]], SIMPLE),  # straight runs are fine
    ([[0, 0], [2, 0], [1, 0]], NOT_SIMPLE),  # three points on a line
    ([[0, 0], [1, 0], [1, 0], [0, 0]], COLLAPSED),  # two distinct points
    ([[3, 3]] * 4, COLLAPSED),
])
def test_known_rings(ring, want):
    ring = np.array(ring, float)
    assert verdicts(ring[None]) == [want] == geos_verdicts(ring[None])


def test_the_ring_start_is_shared_by_its_first_and_last_segments_only():
    # the same ring started at every vertex: GEOS's verdict does not depend on the start
    ring = np.array([[0, 0], [3, 0], [3, 3], [1, 1], [0, 3]], float)
    for k in range(len(ring)):
        assert verdicts(np.roll(ring, k, axis=0)[None]) == [SIMPLE]
    touching = np.array([[0, 0], [3, 0], [3, 3], [0, 0], [0, 3], [-1, 1]], float)
    for k in range(len(touching)):
        assert verdicts(np.roll(touching, k, axis=0)[None]) == [NOT_SIMPLE]


grid_points = st.lists(st.tuples(st.integers(0, 4), st.integers(0, 4)), min_size=1, max_size=10)


@settings(max_examples=400, deadline=None)
@given(st.lists(grid_points, min_size=1, max_size=4))
def test_small_grid_rings_get_geos_verdict(rings):
    # small grids make touching, spikes, overlaps, crossings and collapses common;
    # several frames of one size check that each frame starts clean from the last
    m = max(len(r) for r in rings)
    frames = np.array([r + [r[-1]] * (m - len(r)) for r in rings], float)
    assert verdicts(frames) == geos_verdicts(frames)


steps = st.sampled_from([(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (2, 0), (0, 2)])


@settings(max_examples=400, deadline=None)
@given(st.lists(steps, min_size=3, max_size=40), st.booleans())
def test_grid_walks_get_geos_verdict(walk, transpose):
    # walks of axis-parallel steps: long monotone chains with flat runs, which meet
    # other chains exactly at their boxes' sides (ties at every bound)
    ring = np.cumsum(np.array(walk, float), axis=0)
    if transpose:
        ring = ring[:, ::-1]
    assert verdicts(ring[None]) == geos_verdicts(ring[None])


@settings(max_examples=300, deadline=None)
@given(st.integers(3, 12), st.integers(0, 2**32 - 1), st.sampled_from([1.0, 1e6, 1e-6, 3e12]))
def test_nearly_collinear_points_far_from_the_origin_get_geos_verdict(n, seed, size):
    # vertices put on other edges by floating-point interpolation are within a
    # rounding of their line: GEOS's filter cannot tell and its double-double decides
    rng = np.random.default_rng(seed)
    ring = rng.integers(0, 4, (n, 2)).astype(float)
    for k in rng.choice(n, size=min(3, n), replace=False):
        a, b = ring[rng.integers(n)], ring[rng.integers(n)]
        ring[k] = a + rng.random() * (b - a)
    ring = size * ring + size * np.array([7.3, -2.1])
    assert verdicts(ring[None]) == geos_verdicts(ring[None])


def test_the_frames_order_carries_over_without_changing_a_verdict():
    # a star turning and mirrored from frame to frame: the segments' order by their
    # left sides changes wholesale (the insertion gives up and sorts anew), vertices
    # stack and unstack; every frame must still be GEOS's
    a = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    r = np.where(np.arange(24) % 2, 0.4, 1.0)
    frames = []
    for k in range(40):
        turn = a + 0.15 * k
        ring = np.column_stack([r * np.cos(turn), r * np.sin(turn)])
        if k % 3 == 0:
            ring[:, 0] *= -1
        if k % 4 == 1:
            ring[5:9] = ring[5]  # a stack of four vertices
        if k % 5 == 2:
            ring[11] = ring[14]  # two vertices at one point: not simple
        frames.append(ring)
    frames = np.array(frames)
    got = verdicts(frames)
    assert got == geos_verdicts(frames)
    assert NOT_SIMPLE in got and SIMPLE in got


def test_every_frame_of_real_morphs_gets_geos_verdict(dev_pairs):
    ts = np.linspace(0.0, 1.0, 41)
    seen = {SIMPLE: 0, NOT_SIMPLE: 0}
    for pair in dev_pairs[:12]:
        for method in ("geodesic", "linear", "perimeter"):
            frames = growmorph.morph(pair["source"], pair["target"], method=method).frames(ts)
            got = verdicts(frames)
            assert got == geos_verdicts(frames), (pair["name"], method)
            for v in got:
                seen[v] = seen.get(v, 0) + 1
    assert seen[SIMPLE] > 100 and seen[NOT_SIMPLE] > 100  # both kinds were met


def test_the_frames_of_paths_are_tested_as_the_morph_evaluates_them(dev_pairs):
    ts = np.linspace(0.0, 1.0, 33)
    for pair in dev_pairs[:6]:
        for method in ("linear", "geodesic"):
            m = growmorph.morph(pair["source"], pair["target"], method=method)
            vp = m.paths
            got = path_frames_simple(ts, np.ascontiguousarray(vp.times),
                                     np.ascontiguousarray(vp.points),
                                     np.ascontiguousarray(vp.counts))
            assert got.tolist() == verdicts(m.frames(ts)), (pair["name"], method)


def exact_orientation(p1, p2, q):
    f = [Fraction(float(c)) for c in (*p1, *p2, *q)]
    det = (f[0] - f[4]) * (f[3] - f[5]) - (f[1] - f[5]) * (f[2] - f[4])
    return (det > 0) - (det < 0)


@settings(max_examples=500, deadline=None)
@given(st.lists(st.integers(-10**6, 10**6), min_size=4, max_size=4), st.integers(0, 1024),
       st.integers(-3, 3))
def test_the_orientation_is_exact_away_from_double_double_limits(coords, k, ulps):
    # a point on a segment's line up to a few ulps: the filter fails and the
    # double-double decides; for coordinates of a few dozen bits it is exact (GEOS's
    # is not exact arithmetic: for 1e-33 against 219 its sign may be wrong, and
    # that sign is the one the verdicts must follow)
    # a point on the segment, exactly (a few dozen bits each; a point much nearer the
    # origin than the ends, 1e-80 against 0.05, is beyond the double-double too)
    p1, p2 = np.array(coords[:2]) / 64.0, np.array(coords[2:]) / 64.0
    q = p1 + (k / 1024) * (p2 - p1)
    if ulps:  # off the line by a few ulps of the coordinates' size (not of a subnormal:
        # products of those underflow, and GEOS's filter then calls the point on the line)
        q[1] = q[1] + ulps * np.spacing(max(abs(q[1]), 1 / 64))
    assert geos_orientation(*p1, *p2, *q) == exact_orientation(p1, p2, q)


def test_the_orientation_of_exactly_collinear_points_is_zero():
    assert geos_orientation(0.0, 0.0, 1.0, 1.0, 3.0, 3.0) == 0
    assert geos_orientation(0.1, 0.2, 0.3, 0.6, 0.5, 1.0) == exact_orientation(
        (0.1, 0.2), (0.3, 0.6), (0.5, 1.0))
    assert geos_orientation(0.0, 0.0, 1.0, 0.0, 0.5, 1e-300) == 1
    assert geos_orientation(0.0, 0.0, 1.0, 0.0, 0.5, -1e-300) == -1
    # GEOS's, not exact: the filter's products underflow, and the point counts as on the line
    assert geos_orientation(0.0, 0.0, 1 / 64, 0.0, 0.0, 5e-324) == 0
    assert exact_orientation((0.0, 0.0), (1 / 64, 0.0), (0.0, 5e-324)) == 1


def test_repeats_are_dropped_cyclically_and_exactly():
    frames = np.array([
        [[0, 0], [1, 0], [1, 0], [1, 1], [0, 0]],  # the last repeats the first: a triangle
        [[2, 2], [2, 2], [2, 2], [2, 2], [2, 2]],  # one point
        [[0, 0], [0, 1e-300], [0, 0], [0, 0], [5, 5]],  # a difference in the last bit counts
        [[0, 0], [4, 0], [4, 0], [np.inf, 1], [0, 4]],
        [[0, 0], [4, 0], [4, 0], [4, np.nan], [0, 4]],
    ], float)
    assert verdicts(frames) == [SIMPLE, COLLAPSED, NOT_SIMPLE, NOT_FINITE, NOT_FINITE]
    assert verdicts(frames[:3]) == geos_verdicts(frames[:3])


def test_fewer_than_three_vertices_per_frame_are_collapsed():
    for m in (0, 1, 2):
        assert verdicts(np.zeros((3, m, 2))) == [COLLAPSED] * 3
