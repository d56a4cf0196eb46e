import re

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from growmorph import InvalidOptionError, VertexPaths


def two_paths():
    return VertexPaths.from_lists(
        [[0.0, 1.0], [0.2, 0.5, 0.8]],
        [[[0, 0], [2, 0]], [[0, 0], [1, 1], [2, 0]]],
    )


def test_linear_knots_and_rests():
    vp = two_paths()
    out = vp.evaluate([0.0, 0.1, 0.5, 0.65, 1.0])
    assert out.shape == (5, 2, 2)
    np.testing.assert_allclose(out[:, 0], [[0, 0], [0.2, 0], [1, 0], [1.3, 0], [2, 0]])
    # The second path rests before its first knot (0.2) and after its last (0.8).
    np.testing.assert_allclose(out[:, 1], [[0, 0], [0, 0], [1, 1], [1.5, 0.5], [2, 0]])


def test_unsorted_times_give_the_same_positions():
    vp = two_paths()
    ts = np.array([0.9, 0.1, 0.5, 0.3])
    ranks = np.argsort(np.argsort(ts))
    np.testing.assert_allclose(vp.evaluate(ts), vp.evaluate(np.sort(ts))[ranks])


def test_fixed_vertex_from_one_knot():
    vp = VertexPaths.from_lists([[0.5]], [[[3.0, 4.0]]])
    np.testing.assert_allclose(vp.evaluate([0, 0.5, 1])[:, 0], [[3, 4]] * 3)


def test_cubic_matches_scipy_pchip_on_one_path():
    rng = np.random.default_rng(1)
    t = np.sort(np.concatenate([[0, 1], rng.uniform(0, 1, 6)]))
    p = rng.normal(size=(8, 2))
    vp = VertexPaths(t[None], p[None])
    ts = np.linspace(0, 1, 101)
    ref = PchipInterpolator(t, p, axis=0)(ts)
    np.testing.assert_allclose(vp.evaluate(ts, "cubic")[:, 0], ref, atol=1e-12)


def test_cubic_with_two_knots_is_linear_and_padding_is_ignored():
    vp = VertexPaths.from_lists([[0, 1], [0, 0.3, 0.6, 1.0]],
                                [[[0, 0], [1, 2]], [[0, 0], [1, 0], [1, 1], [2, 1]]])
    ts = np.linspace(0, 1, 11)
    np.testing.assert_allclose(vp.evaluate(ts, "cubic")[:, 0], vp.evaluate(ts)[:, 0])
    ref = PchipInterpolator([0, 0.3, 0.6, 1.0], [[0, 0], [1, 0], [1, 1], [2, 1]], axis=0)(ts)
    np.testing.assert_allclose(vp.evaluate(ts, "cubic")[:, 1], ref, atol=1e-12)


def test_many_paths_against_a_loop():
    rng = np.random.default_rng(7)
    times, points = [], []
    for _ in range(50):
        k = int(rng.integers(1, 9))
        times.append(np.sort(rng.uniform(0, 1, k)))
        points.append(rng.normal(size=(k, 2)))
    vp = VertexPaths.from_lists(times, points)
    ts = rng.uniform(-0.1, 1.1, 40)
    out = vp.evaluate(ts)
    for i, (t, p) in enumerate(zip(times, points)):
        ref = np.column_stack([np.interp(ts, t, p[:, 0]), np.interp(ts, t, p[:, 1])])
        np.testing.assert_allclose(out[:, i], ref, atol=1e-12)


def test_bad_interpolation_name():
    with pytest.raises(InvalidOptionError, match="interpolation"):
        two_paths().evaluate([0.5], "quadratic")


def test_start_end_travel():
    vp = two_paths()
    np.testing.assert_allclose(vp.start(), [[0, 0], [0, 0]])
    np.testing.assert_allclose(vp.end(), [[2, 0], [2, 0]])
    np.testing.assert_allclose(vp.travel(), [2, 2 * np.sqrt(2)])


@pytest.mark.parametrize("frames", [3, 3000])  # the small and the large evaluation
def test_a_segment_of_no_duration_is_over_at_once(frames):
    # the last two knots share a time: from then on the vertex is at the last knot
    vp = VertexPaths([[0.0, 0.5, 0.5]], [[[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]]])
    ts = np.linspace(0.0, 1.0, frames)
    out = vp.evaluate(ts)[:, 0]
    assert (out[ts >= 0.5] == [1.0, 2.0]).all()
    assert np.allclose(out[ts < 0.5], np.column_stack([2 * ts[ts < 0.5], 0 * ts[ts < 0.5]]))


def random_paths(seed, dim=2, zero_durations=False):
    """Padded random paths (some with segments of no duration)."""
    rng = np.random.default_rng(seed)
    m, k = int(rng.integers(1, 30)), int(rng.integers(2, 7))
    times = np.sort(rng.uniform(0, 1, (m, k)), axis=1)
    if zero_durations and k > 2:
        times[:, 2] = times[:, 1]
    counts = rng.integers(2, k + 1, m)
    points = rng.normal(size=(m, k, dim))
    for r in range(m):
        times[r, counts[r]:] = times[r, counts[r] - 1]
        points[r, counts[r]:] = points[r, counts[r] - 1]
    return VertexPaths(times, points, counts), rng


def reference(vp, ts):
    """Linear positions by np.interp, path by path (a knot of no duration: its later point)."""
    out = np.empty((len(ts), len(vp), vp.dim))
    for r in range(len(vp)):
        t, p = vp.times[r, :vp.counts[r]], vp.points[r, :vp.counts[r]]
        for c in range(vp.dim):
            out[:, r, c] = np.interp(ts, t, p[:, c])
    return out


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("seed", range(25))
def test_few_and_many_frames_agree_with_interpolation_and_each_other(seed, dim):
    vp, rng = random_paths(seed, dim, zero_durations=seed % 2 == 0)
    few = np.sort(np.concatenate([[0.0, 1.0], vp.times.ravel()[:4], rng.uniform(-0.2, 1.2, 6)]))
    many = np.sort(np.concatenate([few, rng.uniform(0, 1, 4000)]))  # past the small path
    direct = vp.evaluate(few)  # a fresh object
    np.testing.assert_allclose(direct, reference(vp, few), atol=1e-12)
    many_out = vp.evaluate(many)
    np.testing.assert_allclose(many_out, reference(vp, many), atol=1e-12)
    # a frame's position does not depend on the other frames asked for, nor on
    # what was evaluated before: the same bits
    np.testing.assert_array_equal(vp.evaluate(few), direct)
    np.testing.assert_array_equal(many_out[np.searchsorted(many, few)], direct)


@pytest.mark.parametrize("frames", [3, 5000])
def test_a_vertex_is_exactly_at_its_knot_and_exactly_still_at_rest(frames):
    vp, _ = random_paths(7)
    ts = np.concatenate([vp.times[:, 1], np.linspace(0, 1, frames)])
    order = np.argsort(ts)
    out = vp.evaluate(ts[order])[np.argsort(order)]
    rows = np.arange(len(vp))
    np.testing.assert_array_equal(out[rows, rows], vp.points[rows, 1])  # at knot 1: bit-exact
    sampled = out[len(vp):]
    late = sampled[ts[len(vp):] >= vp.times.max()]
    np.testing.assert_array_equal(late, np.broadcast_to(vp.end(), late.shape))


def test_cubic_on_many_paths_matches_scipy_pchip_path_by_path():
    # several rows (offsets into the flat knots) and ragged counts
    rng = np.random.default_rng(3)
    times, points = [], []
    for _ in range(7):
        k = int(rng.integers(3, 9))
        times.append(np.sort(np.concatenate([[0, 1], rng.uniform(0, 1, k - 2)])))
        points.append(rng.normal(size=(k, 2)))
    vp = VertexPaths.from_lists(times, points)
    ts = np.linspace(0, 1, 57)
    out = vp.evaluate(ts, "cubic")
    for i, (t, p) in enumerate(zip(times, points)):
        np.testing.assert_allclose(out[:, i], PchipInterpolator(t, p, axis=0)(ts), atol=1e-12)


@pytest.mark.parametrize("frames", [5, 64, 65, 3000])
def test_frames_up_to_the_last_knots_time_agree_with_interpolation(frames):
    # the last frame is the time of every path's last knot: knots that first
    # count at the last frame must count there and nowhere else
    vp, _ = random_paths(11)
    ts = np.linspace(0.0, float(vp.times.max()), frames)
    want = reference(vp, ts)
    np.testing.assert_allclose(vp.evaluate(ts), want, atol=1e-12)


@pytest.mark.parametrize("times, points, counts", [
    (np.zeros(3), np.zeros((1, 3, 2)), None),            # times not (M, K)
    (np.zeros((1, 3)), np.zeros((3, 2)), None),          # points not (M, K, D)
    (np.zeros((1, 3)), np.zeros((1, 4, 2)), None),       # K differs
    (np.zeros((2, 3)), np.zeros((1, 3, 2)), None),       # M differs
])
def test_paths_of_mismatched_shapes_are_refused_with_both_shapes(times, points, counts):
    t, p = np.asarray(times).shape, np.asarray(points).shape
    with pytest.raises(ValueError, match=re.escape(
            f"expected times (M, K) and points (M, K, D), got {t} and {p}")):
        VertexPaths(times, points, counts)


@pytest.mark.parametrize("counts", [[3], [2, 3, 3], [1, 3], [2, 4], [[2, 3]]])
def test_counts_out_of_range_or_of_the_wrong_shape_are_refused(counts):
    with pytest.raises(ValueError, match=re.escape("counts must be (M,) with 2 <= count <= K")):
        VertexPaths(np.zeros((2, 3)), np.zeros((2, 3, 2)), counts)


def test_paths_keep_float_knots_and_int_counts_whatever_they_are_given():
    vp = VertexPaths([[0, 1]], [[[0, 0], [1, 2]]])
    assert vp.times.dtype == vp.points.dtype == np.float64 and vp.counts.dtype == np.int64
    assert vp.counts.tolist() == [2]
    vp = VertexPaths([[0, 1, 1]], [[[0, 0], [1, 2], [1, 2]]], counts=np.array([2.0]))
    assert vp.counts.dtype == np.int64
    empty = VertexPaths.from_lists([], [])
    assert empty.points.shape == (0, 2, 2) and empty.dim == 2
    one = VertexPaths.from_lists([[0, 1]], [[[0, 0, 0], [1, 1, 1]]])
    assert one.dim == 3 and one.points.dtype == np.float64


@pytest.mark.parametrize("used", [False, True])
@pytest.mark.parametrize("interpolation", ["linear", "cubic"])
def test_no_times_give_no_frames(used, interpolation):
    vp, _ = random_paths(3)
    if used:  # whatever an evaluation caches
        vp.evaluate(np.linspace(0, 1, 100), interpolation)
    assert vp.evaluate([], interpolation).shape == (0, len(vp), vp.dim)


@pytest.mark.parametrize("interpolation", ["linear", "cubic"])
def test_a_nan_time_does_not_move_the_others(interpolation):
    # np.diff(ts) < 0 is False next to a NaN: the times must still be sorted
    vp, _ = random_paths(4)
    got = vp.evaluate([0.7, np.nan, 0.2], interpolation)
    np.testing.assert_array_equal(got[[0, 2]], vp.evaluate([0.7, 0.2], interpolation))
    assert np.isnan(got[1]).all()
