"""Cubic (monotone PCHIP) evaluation of VertexPaths against independent oracles.

The oracle is scipy's ``PchipInterpolator``, path by path, evaluated at the
times clipped to the path's knots: a vertex rests at its first point before
its first knot and at its last point after its last (scipy extrapolates
instead). Segments of no duration, which scipy refuses, are checked piece by
piece (see :func:`jump_reference`).
"""

import re
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import PchipInterpolator

from growmorph import InvalidOptionError, VertexPaths


def pchip_reference(times, points, ts):
    """``(T, D)`` positions of one path (strictly increasing times) by scipy, resting outside."""
    inside = np.clip(ts, times[0], times[-1])
    return PchipInterpolator(times, points, axis=0)(inside)


def padded(times, points, counts, rng=None):
    """VertexPaths from per-path arrays, padded past each count.

    With ``rng`` the padding is arbitrary (later times, random points) instead
    of the last knot repeated: knots past a path's count must not be used.
    """
    m, k, d = len(times), int(max(counts)), points[0].shape[1]
    tt, pp = np.empty((m, k)), np.empty((m, k, d))
    for r, (t, p, n) in enumerate(zip(times, points, counts)):
        tt[r, :n], pp[r, :n] = t, p
        if rng is None:
            tt[r, n:], pp[r, n:] = t[-1], p[-1]
        else:
            tt[r, n:] = t[-1] + np.cumsum(rng.uniform(0.1, 1.0, k - n))
            pp[r, n:] = rng.normal(size=(k - n, d)) * 10
    return VertexPaths(tt, pp, np.asarray(counts))


def random_knots(rng, n):
    """Strictly increasing knot times on about [0, 1], spaced unevenly (gap ratios past 1e4)."""
    gaps = rng.uniform(0.05, 1.0, n - 1) * rng.choice([0.02, 1.0, 30.0], n - 1)
    t = np.concatenate([[0.0], np.cumsum(gaps)])
    return t / t[-1] * rng.uniform(0.5, 1.5) + rng.uniform(-0.3, 0.3)


def random_points(rng, n, d, kind):
    """Points of one path: ``normal`` (extrema anywhere) or ``steps`` (small integers: flat
    stretches, slopes of 0 and sign changes next to the ends)."""
    if kind == "normal":
        return rng.normal(size=(n, d))
    return rng.integers(-2, 3, size=(n, d)).astype(np.float64)


def ragged_paths(seed, m, d, kind, arbitrary_padding=False):
    rng = np.random.default_rng(seed)
    counts = rng.integers(2, 9, m)
    times = [random_knots(rng, n) for n in counts]
    points = [random_points(rng, n, d, kind) for n in counts]
    vp = padded(times, points, counts, rng if arbitrary_padding else None)
    # frames: a grid past both ends, and every knot time (an unsorted mix)
    ts = np.concatenate([np.linspace(-0.5, 1.9, 97), np.concatenate(times)])
    rng.shuffle(ts)
    return vp, times, points, ts


@pytest.mark.parametrize("kind", ["normal", "steps"])
@pytest.mark.parametrize("d", [2, 3])
@pytest.mark.parametrize("seed", range(4))
def test_cubic_matches_scipy_pchip_path_by_path_on_many_ragged_rows(seed, d, kind):
    vp, times, points, ts = ragged_paths(seed, 40, d, kind, arbitrary_padding=seed % 2 == 1)
    out = vp.evaluate(ts, "cubic")
    assert out.shape == (len(ts), 40, d)
    for r, (t, p) in enumerate(zip(times, points)):
        np.testing.assert_allclose(out[:, r], pchip_reference(t, p, ts), rtol=0, atol=1e-12,
                                   err_msg=f"path {r} ({len(t)} knots)")


def test_cubic_rests_before_the_first_and_after_the_last_knot():
    # scipy would extrapolate the end cubics; a vertex rests instead
    t = np.array([0.2, 0.4, 0.9])
    p = np.array([[0.0, 1.0], [1.0, 3.0], [4.0, 2.0]])
    vp = VertexPaths(t[None], p[None])
    ts = np.array([-5.0, 0.0, 0.2, 0.9, 1.0, 7.0])
    out = vp.evaluate(ts, "cubic")[:, 0]
    np.testing.assert_array_equal(out[:3], np.broadcast_to(p[0], (3, 2)))
    np.testing.assert_allclose(out[3:], np.broadcast_to(p[-1], (3, 2)), rtol=0, atol=1e-15)
    far = PchipInterpolator(t, p, axis=0)(ts[[0, -1]])  # what extrapolation would give
    assert not np.allclose(far, p[[0, -1]])


def test_paths_of_two_knots_only_are_straight_lines_in_cubic_mode():
    # K = 2: no knot past the end one for the three-point end condition to look at
    rng = np.random.default_rng(6)
    times = np.sort(rng.uniform(0, 1, (5, 2)), axis=1)
    points = rng.normal(size=(5, 2, 2))
    ts = np.linspace(-0.5, 1.5, 41)
    np.testing.assert_allclose(VertexPaths(times, points).evaluate(ts, "cubic"),
                               VertexPaths(times, points).evaluate(ts), rtol=0, atol=1e-12)


def test_an_unknown_interpolation_is_refused_by_its_parameter_name():
    vp = VertexPaths([[0.0, 1.0]], [[[0.0, 0.0], [1.0, 1.0]]])
    with pytest.raises(InvalidOptionError, match="^" + re.escape(
            "interpolation: expected one of ('linear', 'cubic'), got 'spline'")):
        vp.evaluate([0.5], "spline")


def test_no_paths_give_frames_of_no_vertices():
    empty = VertexPaths.from_lists([], [])
    for mode in ("linear", "cubic"):
        assert empty.evaluate([0.0, 0.5, 1.0], mode).shape == (3, 0, 2)


def test_two_knot_paths_are_straight_lines_in_cubic_mode():
    rng = np.random.default_rng(5)
    times = [np.sort(rng.uniform(0, 1, 2)) for _ in range(9)]
    points = [rng.normal(size=(2, 3)) for _ in range(9)]
    # mixed with longer paths, so that K > 2 and the end slopes see padding
    times.append(np.array([0.0, 0.3, 0.5, 1.0]))
    points.append(rng.normal(size=(4, 3)))
    vp = padded(times, points, [len(t) for t in times])
    ts = np.linspace(-0.2, 1.2, 71)
    cubic = vp.evaluate(ts, "cubic")
    for r in range(9):
        t, p = times[r], points[r]
        u = np.clip((ts - t[0]) / (t[1] - t[0]), 0, 1)[:, None]
        np.testing.assert_allclose(cubic[:, r], p[0] + u * (p[1] - p[0]), rtol=0, atol=1e-12)
    np.testing.assert_allclose(cubic[:, 9], pchip_reference(times[9], points[9], ts), atol=1e-12)


# End slopes: scipy's three-point condition s = ((2 h0 + h1) d0 - h0 d1) / (h0 + h1)
# (h0, d0 the end segment's duration and slope, h1, d1 the next one's), set to 0
# when its sign differs from d0's and capped at 3 d0 when d0 and d1 differ in sign.
END_CASES = {
    # name: (knot times, values of one coordinate), end slope at the first knot
    "three-point": ([0.0, 1.0, 2.0], [0.0, 2.0, 3.0]),       # s = (3 * 2 - 1) / 2 = 2.5
    "sign flips to 0": ([0.0, 1.0, 2.0], [0.0, 1.0, 5.0]),   # s = (3 - 4) / 2 < 0 -> 0
    "capped at 3 d0": ([0.0, 1.0, 2.0], [0.0, 1.0, -9.0]),   # s = (3 + 10) / 2 > 3 -> 3
    "not capped": ([0.0, 1.0, 3.0], [0.0, 1.0, 0.0]),        # s = (4 + 0.5) / 3, d1 < 0
    "flat end": ([0.0, 1.0, 2.0], [1.0, 1.0, 4.0]),          # d0 = 0: s = -d1 / 2 -> 0
    "flat next": ([0.0, 0.5, 2.0], [0.0, 1.0, 1.0]),         # d1 = 0: s = 2.5 * 2 / 2
}
END_SLOPES = {"three-point": 2.5, "sign flips to 0": 0.0, "capped at 3 d0": 3.0,
              "not capped": 1.5, "flat end": 0.0, "flat next": 2.5}


@pytest.mark.parametrize("name", list(END_CASES))
@pytest.mark.parametrize("end", ["first", "last"])
def test_the_end_slope_limiter_matches_scipy_at_either_end(name, end):
    t, y = (np.asarray(v, np.float64) for v in END_CASES[name])
    slope = END_SLOPES[name]
    if end == "last":  # the mirror image: the last knot's slope is the first's, negated
        t, y, slope = t[-1] - t[::-1], y[::-1], -slope
    ref = PchipInterpolator(t, y)
    knot = 0 if end == "first" else -1
    assert ref.derivative()(t[knot]) == pytest.approx(slope, abs=1e-12)  # the case is the one named
    # two coordinates (the second the first negated), a longer neighbour row and a
    # two-knot row, so that rows, counts and coordinates all matter
    long_t = np.array([0.0, 0.1, 0.5, 0.6, 2.0])
    long_y = np.array([[0.0, 1.0], [2.0, -1.0], [2.0, 0.5], [-1.0, 0.0], [3.0, 3.0]])
    vp = padded([long_t, t, t[[0, -1]]],
                [long_y, np.column_stack([y, -y]), np.column_stack([y, y])[[0, -1]]],
                [5, 3, 2])
    ts = np.linspace(t[0] - 0.5, t[-1] + 0.5, 61)
    out = vp.evaluate(ts, "cubic")
    np.testing.assert_allclose(out[:, 1], pchip_reference(t, np.column_stack([y, -y]), ts),
                               atol=1e-12)
    np.testing.assert_allclose(out[:, 0], pchip_reference(long_t, long_y, ts), atol=1e-12)
    alone = VertexPaths(t[None], y[None, :, None])  # K = 3: no padding to read past
    np.testing.assert_allclose(alone.evaluate(ts, "cubic")[:, 0],
                               pchip_reference(t, y[:, None], ts), atol=1e-12)
    # the end slope itself, by a one-sided difference at the end knot
    e = 1e-7
    near = t[0] + e if end == "first" else t[-1] - e
    pos = vp.evaluate([t[knot], near], "cubic")[:, 1, 0]
    assert (pos[1] - pos[0]) / (near - t[knot]) == pytest.approx(slope, abs=1e-5)


def test_a_local_extremum_or_flat_stretch_gets_slope_zero_and_no_overshoot():
    t = np.array([0.0, 0.3, 0.5, 0.8, 1.0, 1.4])
    y = np.array([[0.0, 1.0], [1.0, 1.0], [0.2, 1.0], [0.2, 2.0], [0.7, 0.0], [0.1, 0.0]])
    vp = VertexPaths(t[None], y[None])
    ts = np.linspace(0, 1.4, 281)
    out = vp.evaluate(ts, "cubic")[:, 0]
    np.testing.assert_allclose(out, pchip_reference(t, y, ts), atol=1e-12)
    assert out[:, 0].max() <= 1.0 and out[:, 0].min() >= 0.0  # the peak at t = 0.3 is the top
    flat = (ts >= 0.5) & (ts <= 0.8)
    np.testing.assert_array_equal(out[flat, 0], 0.2)  # exactly still on a flat stretch
    np.testing.assert_array_equal(out[ts <= 0.5, 1], 1.0)


@pytest.mark.parametrize("frames", [2, 3, 200])
def test_unsorted_cubic_frames_give_the_positions_of_the_sorted_ones(frames):
    vp, _, _, _ = ragged_paths(9, 12, 2, "normal")
    ts = np.sort(np.random.default_rng(2).uniform(-0.2, 1.2, frames))[::-1]  # descending
    ranks = np.argsort(np.argsort(ts))
    np.testing.assert_array_equal(vp.evaluate(ts, "cubic"),
                                  vp.evaluate(np.sort(ts), "cubic")[ranks])


# Segments of no duration -------------------------------------------------------------


def jump_reference(times, points, ts):
    """Cubic positions of a path with segments of no duration (jumps), piece by piece.

    The path is cut at every jump; between jumps the vertex follows scipy's
    PCHIP through the piece's knots, coming to rest at a jump and leaving
    from rest after it (each piece is given an extra knot at its jumping
    end, repeating the end point a vanishing time away, which makes scipy's
    slope there 0). At a jump's time the vertex is already past it.
    """
    cuts = np.flatnonzero(np.diff(times) == 0) + 1
    pieces = np.split(np.arange(len(times)), cuts)
    eps = 1e-9
    out = np.empty((len(ts), points.shape[1]))
    for i, t in enumerate(ts):
        # the last piece that has begun (every piece begins at or after the previous)
        piece = pieces[0]
        for q in pieces[1:]:
            if times[q[0]] <= t:
                piece = q
        if len(piece) == 1:
            out[i] = points[piece[0]]
            continue
        pt, pp = times[piece], points[piece]
        if piece[0] > 0:
            pt, pp = np.concatenate([[pt[0] - eps], pt]), np.concatenate([pp[:1], pp])
        if piece[-1] < len(times) - 1:
            pt, pp = np.concatenate([pt, [pt[-1] + eps]]), np.concatenate([pp, pp[-1:]])
        out[i] = PchipInterpolator(pt, pp, axis=0)(np.clip(t, times[piece[0]], times[piece[-1]]))
    return out


def test_a_cubic_segment_of_no_duration_is_over_at_once():
    # the last two knots share a time: from then on the vertex is at the last knot
    vp = VertexPaths([[0.0, 0.5, 0.5]], [[[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]]])
    ts = np.linspace(0.0, 1.0, 21)
    out = vp.evaluate(ts, "cubic")[:, 0]
    np.testing.assert_array_equal(out[ts >= 0.5], np.broadcast_to([1.0, 2.0], out[ts >= 0.5].shape))
    # before it, a quadratic ease-out: end slope 2 d0 (the next segment's h and d are 0),
    # slope 0 at the jump
    u = ts[ts < 0.5] / 0.5
    np.testing.assert_allclose(out[ts < 0.5], np.column_stack([u * (2 - u), 0 * u]), atol=1e-15)


@pytest.mark.parametrize("times, points", [
    ([0.0, 0.0, 0.5, 1.0], [[0.0], [2.0], [3.0], [1.0]]),               # a jump at the start
    ([0.0, 0.4, 0.4, 1.0], [[0.0], [1.0], [-1.0], [0.0]]),              # in the middle, 2 + 2
    ([0.0, 0.2, 0.4, 0.4, 0.7, 1.0], [[0.0], [1.0], [3.0], [-1.0], [2.0], [2.5]]),  # 3 + 3
    ([0.0, 0.3, 0.3, 0.3, 1.0], [[1.0], [0.0], [5.0], [2.0], [3.0]]),   # three knots at once
    ([0.0, 0.3, 0.3, 0.6, 0.6, 1.0], [[1.0], [0.0], [5.0], [2.0], [0.0], [4.0]]),  # two jumps
    ([0.0, 0.5, 0.5, 0.5], [[0.0], [1.0], [3.0], [2.0]]),               # three at once at the end
    ([0.0, 0.0, 0.0, 0.5, 1.0], [[0.0], [1.0], [3.0], [2.0], [0.0]]),   # at the start
    ([0.5, 0.5, 0.5], [[1.0], [2.0], [3.0]]),                           # nothing but jumps
])
def test_cubic_paths_with_jumps_come_to_rest_at_each_jump(times, points):
    t, p = np.asarray(times), np.asarray(points, np.float64)
    p = np.column_stack([p[:, 0], -2 * p[:, 0]])
    # the path with jumps among plain rows (offsets) and after a longer one (padding)
    rng = np.random.default_rng(len(times))
    other_t = np.linspace(0, 1, 9)
    other_p = rng.normal(size=(9, 2))
    vp = padded([other_t, t, other_t[:3]], [other_p, p, other_p[:3]], [9, len(t), 3])
    ts = np.concatenate([np.linspace(-0.1, 1.1, 49), t])
    out = vp.evaluate(ts, "cubic")
    assert np.isfinite(out).all()
    np.testing.assert_allclose(out[:, 1], jump_reference(t, p, ts), rtol=0, atol=1e-7)
    np.testing.assert_allclose(out[:, 0], pchip_reference(other_t, other_p, ts), atol=1e-12)
    np.testing.assert_allclose(out[:, 2], pchip_reference(other_t[:3], other_p[:3], ts), atol=1e-12)
    # at a jump's time and after it the vertex is at the jump's later point
    for j in np.flatnonzero(np.diff(t) == 0):
        later = np.flatnonzero(t == t[j]).max()
        np.testing.assert_allclose(vp.evaluate([t[j]], "cubic")[0, 1], p[later], atol=1e-15)


def test_before_a_first_jump_a_cubic_vertex_rests_at_its_first_point_as_a_linear_one():
    vp = VertexPaths([[0.2, 0.2, 0.6], [0.5, 0.5, 0.5]],
                     [[[0.0, 0.0], [1.0, 2.0], [3.0, 1.0]], [[1.0, 1.0], [2.0, 2.0], [3.0, 3.0]]])
    ts = np.array([-1.0, 0.0, 0.1, 0.4])
    np.testing.assert_array_equal(vp.evaluate(ts, "cubic")[:2, 0], [[0.0, 0.0]] * 2)
    np.testing.assert_array_equal(vp.evaluate(ts, "cubic")[:, 1], vp.evaluate(ts)[:, 1])


def test_after_its_last_knot_a_cubic_vertex_is_exactly_at_its_last_point():
    # as a linear one is: a morph's last frame is its target shape to the bit
    rng = np.random.default_rng(4)
    vp = VertexPaths(np.tile([0.0, 0.5, 1.0], (50, 1)), rng.normal(size=(50, 3, 2)))
    out = vp.evaluate([1.0, 2.0], "cubic")
    np.testing.assert_array_equal(out, np.broadcast_to(vp.end(), out.shape))


def test_cubic_evaluation_raises_no_floating_point_warnings():
    # jumps (alone, in pairs, at the ends), flat stretches and padding all divide by
    # zero somewhere inside; none of it may reach the caller
    vp = padded([np.array([0.0, 0.5, 0.5, 0.5]), np.array([0.0, 0.4, 0.4, 1.0]),
                 np.array([0.0, 1.0]), np.array([0.0, 0.2, 0.6, 1.0, 1.0, 1.0])],
                [np.array([[0.0], [1.0], [3.0], [2.0]]), np.array([[0.0], [1.0], [1.0], [1.0]]),
                 np.array([[1.0], [2.0]]), np.array([[0.0], [0.0], [1.0], [1.0], [2.0], [0.0]])],
                [4, 4, 2, 6])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = vp.evaluate(np.linspace(0.0, 1.5, 31), "cubic")
    assert np.isfinite(out).all()


# segment_index --------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(3))
def test_segment_index_counts_the_inner_knots_at_or_before_each_time(seed):
    rng = np.random.default_rng(seed)
    m, k = 30, 7
    times = np.sort(rng.integers(0, 12, (m, k)) / 10.0, axis=1)  # shared and repeated times
    counts = rng.integers(2, k + 1, m)
    for r in range(m):
        times[r, counts[r]:] = times[r, counts[r] - 1]
    vp = VertexPaths(times, np.zeros((m, k, 2)), counts)
    ts = np.sort(np.concatenate([np.unique(times), rng.uniform(-0.5, 1.7, 20)]))
    got = vp.segment_index(ts)
    assert got.shape == (len(ts), m)
    for r in range(m):
        t = times[r, :counts[r]]
        want = np.clip(np.searchsorted(t, ts, side="right") - 1, 0, counts[r] - 2)
        np.testing.assert_array_equal(got[:, r], want, err_msg=f"row {r}")


# Properties --------------------------------------------------------------------------


@st.composite
def cubic_paths(draw):
    """A few ragged paths of 2..6 knots, strictly increasing times, 1..3 coordinates."""
    m = draw(st.integers(1, 4))
    d = draw(st.integers(1, 3))
    value = st.floats(-100, 100, allow_nan=False, width=32)
    gap = st.floats(1e-3, 10.0, allow_nan=False)
    times, points = [], []
    for _ in range(m):
        n = draw(st.integers(2, 6))
        start = draw(st.floats(-10, 10))
        gaps = draw(st.lists(gap, min_size=n - 1, max_size=n - 1))
        times.append(start + np.concatenate([[0.0], np.cumsum(gaps)]))
        points.append(np.array(draw(st.lists(st.lists(value, min_size=d, max_size=d),
                                             min_size=n, max_size=n)), np.float64))
    return times, points


def within_each_segment(times, ts):
    """Index of the segment each time falls in, or -1 outside the knots."""
    j = np.searchsorted(times, ts, side="right") - 1
    return np.where((ts > times[0]) & (ts < times[-1]), j, -1)


@settings(max_examples=60, deadline=None)
@given(cubic_paths())
def test_cubic_never_overshoots_the_two_knots_it_joins_and_is_monotone_between(paths):
    times, points = paths
    vp = padded(times, points, [len(t) for t in times])
    u = np.linspace(0.0, 1.0, 33)
    ts = np.unique(np.concatenate([t[:-1, None] + u * np.diff(t)[:, None] for t in times]).ravel())
    out = vp.evaluate(ts, "cubic")
    assert np.isfinite(out).all()
    for r, (t, p) in enumerate(zip(times, points)):
        seg = within_each_segment(t, ts)
        scale = np.abs(p).max() + 1.0
        for j in range(len(t) - 1):
            x = out[seg == j, r]  # (S, D), time-sorted
            lo, hi = np.minimum(p[j], p[j + 1]), np.maximum(p[j], p[j + 1])
            assert (x >= lo - 1e-12 * scale).all() and (x <= hi + 1e-12 * scale).all()
            direction = np.sign(p[j + 1] - p[j])
            assert (np.diff(x, axis=0) * direction >= -1e-12 * scale).all()
            flat = direction == 0
            np.testing.assert_array_equal(x[:, flat], np.broadcast_to(p[j, flat], x[:, flat].shape))


@settings(max_examples=60, deadline=None)
@given(cubic_paths(), st.data())
def test_monotone_data_gives_a_monotone_path_per_coordinate(paths, data):
    times, points = paths
    # sort each coordinate of each path, up or down
    ups = []
    for i, p in enumerate(points):
        up = data.draw(st.lists(st.booleans(), min_size=p.shape[1], max_size=p.shape[1]))
        points[i] = np.where(up, np.sort(p, axis=0), -np.sort(-p, axis=0))
        ups.append(np.where(up, 1.0, -1.0))
    vp = padded(times, points, [len(t) for t in times])
    ts = np.sort(np.concatenate([np.linspace(min(t[0] for t in times) - 1,
                                             max(t[-1] for t in times) + 1, 301),
                                 np.concatenate(times)]))
    out = vp.evaluate(ts, "cubic")
    for r, p in enumerate(points):
        scale = np.abs(p).max() + 1.0
        assert (np.diff(out[:, r], axis=0) * ups[r] >= -1e-12 * scale).all()


@settings(max_examples=60, deadline=None)
@given(cubic_paths())
def test_cubic_hits_every_knot(paths):
    times, points = paths
    vp = padded(times, points, [len(t) for t in times])
    ts = np.concatenate(times)
    order = np.argsort(ts, kind="stable")
    out = vp.evaluate(ts[order], "cubic")[np.argsort(order)]
    at = 0
    for r, (t, p) in enumerate(zip(times, points)):
        hit = out[at: at + len(t), r]
        at += len(t)
        # every knot is hit bit for bit: where its segment starts (u = 0), and
        # the last one at u = 1 of the last segment
        np.testing.assert_array_equal(hit, p)
