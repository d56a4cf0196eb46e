"""GEOS's simplicity test compiled (growmorph._ring_simplicity): GEOS's verdict, frame by frame."""

from fractions import Fraction

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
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
from growmorph._ring_simplicity import (
    segments_meet_badly_compiled as segments_meet_badly,
)


def geos_verdicts(frames):
    """What GEOS says of each frame: its ring without repeats (cyclically), as a polygon."""
    out = []
    for frame in frames:
        ring = frame[np.any(frame != np.roll(frame, 1, axis=0), axis=1)]
        if len(ring) < 3:
            out.append(COLLAPSED)
        else:
            with np.errstate(over="ignore", invalid="ignore"):  # GEOS at 1e300 overflows, as meant
                simple = shapely.is_simple(shapely.Polygon(ring))
            out.append(SIMPLE if simple else NOT_SIMPLE)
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


@settings(max_examples=500, deadline=None)
@given(st.integers(3, 12), st.integers(0, 2**32 - 1),
       st.sampled_from([1.0, 1e6, 1e-6, 3e12, 1e300, 1e160, 1e155, 1e-160, 1e-300]))
def test_nearly_collinear_points_far_from_the_origin_get_geos_verdict(n, seed, size):
    # vertices put on other edges by floating-point interpolation are within a
    # rounding of their line: GEOS's filter cannot tell and its double-double decides;
    # at 1e155 and beyond the filter's products overflow, below 1e-160 they underflow
    rng = np.random.default_rng(seed)
    ring = rng.integers(0, 4, (n, 2)).astype(float)
    for k in rng.choice(n, size=min(3, n), replace=False):
        a, b = ring[rng.integers(n)], ring[rng.integers(n)]
        ring[k] = a + rng.random() * (b - a)
    ring = size * ring + size * np.array([7.3, -2.1])
    assert verdicts(ring[None]) == geos_verdicts(ring[None])


def all_pairs_verdict(ring):
    """Reference without chains: every pair of segments whose boxes meet, by the same
    pair classification (pairs inside a chain never fail it, so none may be left out)."""
    ring = ring[np.any(ring != np.roll(ring, 1, axis=0), axis=1)]
    n = len(ring)
    r = np.vstack([ring, ring[:1]])
    lo, hi = np.minimum(r[:-1], r[1:]), np.maximum(r[:-1], r[1:])
    for i in range(n):
        for j in range(i + 1, n):
            if np.any(lo[i] > hi[j]) or np.any(lo[j] > hi[i]):
                continue
            neighbours = j - i == 1 or (i == 0 and j == n - 1)
            if segments_meet_badly(*r[i], *r[i + 1], *r[j], *r[j + 1], neighbours) != 0:
                return NOT_SIMPLE
    return SIMPLE


cells = st.lists(st.lists(st.booleans(), min_size=6, max_size=6), min_size=6, max_size=6)


def outline_of(grid):
    """The outline of the largest piece of a union of unit cells: a simple rectilinear ring
    whose chains meet other chains exactly at their boxes' sides."""
    boxes = [shapely.box(i, j, i + 1, j + 1) for i, row in enumerate(grid)
             for j, on in enumerate(row) if on]
    if not boxes:
        return None
    u = shapely.union_all(boxes)
    if u.geom_type == "MultiPolygon":
        u = max(u.geoms, key=lambda g: g.area)
    return np.asarray(u.exterior.coords)[:-1]


@settings(max_examples=400, deadline=None)
@given(cells, st.integers(0, 10**6), st.integers(0, 10**6), st.integers(0, 2),
       st.integers(0, 10**6))
def test_one_touch_rings_get_geos_verdict(grid, i, j, how, start):
    # a simple outline, and the same outline with one vertex moved onto another vertex or
    # onto the middle of an edge elsewhere: often exactly one pair of segments meets, so a
    # pair the chain search leaves out (ties at a box side, an off-by-one in a run)
    # turns NOT_SIMPLE into SIMPLE
    ring = outline_of(grid)
    assume(ring is not None and len(ring) >= 4)
    n = len(ring)
    assert verdicts(ring[None]) == [SIMPLE] == geos_verdicts(ring[None])
    i, j = i % n, (i + 2 + j % (n - 3)) % n
    moved = ring.copy()
    if how == 0:
        moved[i] = ring[j]
    elif how == 1:
        moved[i] = (ring[j] + ring[(j + 1) % n]) / 2
    else:  # halfway to the other vertex: a spike or a crossing, often a collinear overlap
        moved[i] = (ring[i] + ring[j]) / 2
    moved = np.roll(moved, start % n, axis=0)
    assert verdicts(moved[None]) == geos_verdicts(moved[None])


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 5), st.integers(0, 5)), min_size=3, max_size=30),
       st.sampled_from([1.0, 0.5, 1e-3]))
def test_the_chain_search_finds_what_all_pairs_find(points, size):
    # no GEOS needed: the chain search against every pair with meeting boxes
    ring = size * np.array(points, float)
    assume(len(ring[np.any(ring != np.roll(ring, 1, axis=0), axis=1)]) >= 3)
    assert verdicts(ring[None]) == [all_pairs_verdict(ring)]


def test_coordinates_whose_products_overflow_get_geos_verdict():
    # GEOS 3.14's filter (Ozaki et al.: |det| >= 3.33e-16 |detleft + detright|) hands over
    # to the double-double when detleft and detright overflow to opposite infinities, where
    # the older filter (a bound of 1e-15) returned sign(inf); the double-double then says 0
    bow = np.array([[1.348711264653376e+300, 2.5504295784488745e+300],
                    [1.8665119823479082e+300, 5.22735570433608e+299],
                    [2.497537569792411e+300, 2.1674874767358627e+300],
                    [0.0, 1e+300]])
    assert geos_verdicts(bow[None]) == [SIMPLE]  # GEOS 3.14 (shapely 2.2)
    assert verdicts(bow[None]) == geos_verdicts(bow[None])
    assert verdicts(bow[None] * 2.0**-900) == geos_verdicts(bow[None] * 2.0**-900) == [NOT_SIMPLE]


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
