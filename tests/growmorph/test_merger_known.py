"""Merging and timing (8.2.5) on hand-built parts, with every knot and time known."""

import numpy as np
import pytest

from growmorph import InvalidOptionError
from growmorph.core_increment.decomposition import Decomposition, Part
from growmorph.core_increment.growing import GrowthPaths, grow
from growmorph.core_increment.merger import block_times, merge

CORE = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
# the square (1, 0)-(2, 1) vanishes into the core's right edge, the square
# (0, 1)-(1, 2) grows out of its top edge; C1 has two inner vertices, C0 none
RIGHT = Part(0, "vanish", np.array([[1, 0], [1, 1]], float),
             np.array([[1, 0], [2, 0], [2, 1], [1, 1]], float), (1, 2), "chain", 1.0)
TOP = Part(1, "grow", np.array([[1, 1], [0, 1]], float),
           np.array([[1, 1], [1, 2], [0, 2], [0, 1]], float), (2, 3), "chain", 1.0)


def two_paths():
    """Path 0: (0, 0) -> (1, 0); path 1: (0, 0) -> (0, 1) -> (3, 1), padded."""
    points = np.array([[[0, 0], [1, 0], [1, 0]], [[0, 0], [0, 1], [3, 1]]], float)
    return GrowthPaths(points, np.array([2, 3]))


def test_steps_timing_of_a_growing_part():
    times, points, counts = block_times(two_paths(), "steps", False, (0.0, 1.0))
    # two steps for the longest path: each step takes half the interval
    np.testing.assert_allclose(times, [[0, 0.5, 0.5], [0, 0.5, 1]])
    np.testing.assert_array_equal(points, two_paths().points)
    assert counts.tolist() == [2, 3]


def test_steps_timing_of_a_vanishing_part_plays_it_backwards():
    times, points, _ = block_times(two_paths(), "steps", True, (0.0, 1.0))
    np.testing.assert_allclose(times, [[0.5, 1, 1], [0, 0.5, 1]])
    np.testing.assert_array_equal(points, [[[1, 0], [0, 0], [0, 0]],
                                           [[3, 1], [0, 1], [0, 0]]])


def test_arc_timing_moves_every_vertex_at_one_speed():
    # path lengths 1 and 1 + 3: the longest takes the interval, speed 1/4
    times, _, _ = block_times(two_paths(), "arc", False, (0.0, 1.0))
    np.testing.assert_allclose(times, [[0, 0.25, 0.25], [0, 0.25, 1]])
    times, _, _ = block_times(two_paths(), "arc", True, (0.0, 1.0))
    np.testing.assert_allclose(times, [[0.75, 1, 1], [0, 0.75, 1]])


def test_a_window_scales_the_times():
    times, _, _ = block_times(two_paths(), "steps", False, (0.5, 1.0))
    np.testing.assert_allclose(times, [[0.5, 0.75, 0.75], [0.5, 0.75, 1]])
    times, _, _ = block_times(two_paths(), "arc", True, (0.0, 0.5))
    np.testing.assert_allclose(times, [[0.375, 0.5, 0.5], [0, 0.375, 0.5]])


def test_radii_set_the_time_whatever_the_timing():
    g = two_paths()
    g = GrowthPaths(g.points, g.counts, radii=np.array([[0, 2, 2], [0, 1, 4]], float))
    for timing in ("steps", "arc"):
        times, _, _ = block_times(g, timing, False, (0.0, 1.0))
        np.testing.assert_allclose(times, [[0, 0.5, 0.5], [0, 0.25, 1]])


def test_paths_that_do_not_move_fall_back_to_steps():
    still = GrowthPaths(np.zeros((2, 3, 2)), np.array([2, 3]))
    times, _, _ = block_times(still, "arc", False, (0.0, 1.0))
    np.testing.assert_allclose(times, [[0, 0.5, 0.5], [0, 0.5, 1]])
    single = GrowthPaths(np.zeros((1, 1, 2)), np.array([1]))  # one knot: no step at all
    times, _, _ = block_times(single, "steps", False, (0.0, 1.0))
    np.testing.assert_allclose(times, [[0.0]])


def merged(schedule="simultaneous", parts=(RIGHT, TOP), timing="steps"):
    dec = Decomposition(CORE, CORE, CORE, (RIGHT, TOP), np.array([1.0]))
    growth = {p.id: grow("perimeter", p.c1, p.c0) for p in parts}
    return merge(dec, growth, timing=timing, schedule=schedule)


def test_merge_splices_the_parts_into_the_core_ring():
    vp = merged()
    f = vp.evaluate([0.0, 0.5, 1.0])
    # the core's corners stay; each part's two moving vertices sit at its splice
    np.testing.assert_allclose(f[0], [[0, 0], [1, 0], [2, 0], [2, 1], [1, 1], [1, 1], [0, 1],
                                      [0, 1]])
    np.testing.assert_allclose(f[1], [[0, 0], [1, 0], [1.5, 0], [1.5, 1], [1, 1], [1, 1.5],
                                      [0, 1.5], [0, 1]])
    np.testing.assert_allclose(f[2], [[0, 0], [1, 0], [1, 0], [1, 1], [1, 1], [1, 2], [0, 2],
                                      [0, 1]])
    # fixed vertices have two equal knots at t = 0 and t = 1
    fixed = [0, 1, 4, 7]
    assert vp.counts[fixed].tolist() == [2] * 4
    np.testing.assert_array_equal(vp.times[fixed, :2], [[0, 1]] * 4)


def test_sequential_schedule_vanishes_then_grows():
    f = merged("sequential").evaluate([0.25, 0.5, 0.75])
    # t = 1/4: the right part half gone, the top one not started
    np.testing.assert_allclose(f[0][2:7], [[1.5, 0], [1.5, 1], [1, 1], [1, 1], [0, 1]])
    np.testing.assert_allclose(f[1][2:7], [[1, 0], [1, 1], [1, 1], [1, 1], [0, 1]])
    np.testing.assert_allclose(f[2][2:7], [[1, 0], [1, 1], [1, 1], [1, 1.5], [0, 1.5]])


def test_a_part_left_out_stays_on_its_chain_and_one_kind_takes_the_whole_interval():
    vp = merged("sequential", parts=(RIGHT,))
    assert len(vp) == 6  # the top part adds no vertices
    f = vp.evaluate([0.5, 1.0])
    np.testing.assert_allclose(f[0], [[0, 0], [1, 0], [1.5, 0], [1.5, 1], [1, 1], [0, 1]])
    np.testing.assert_allclose(f[1], [[0, 0], [1, 0], [1, 0], [1, 1], [1, 1], [0, 1]])


@pytest.mark.parametrize("opts, match", [
    ({"timing": "slow"}, r"^timing: expected one of \('steps', 'arc'\), got 'slow'$"),
    ({"schedule": "later"},
     r"^schedule: expected one of \('simultaneous', 'sequential'\), got 'later'$"),
])
def test_bad_timing_or_schedule(opts, match):
    dec = Decomposition(CORE, CORE, CORE, (RIGHT, TOP), np.array([1.0]))
    with pytest.raises(InvalidOptionError, match=match):
        merge(dec, {}, **opts)


def test_arc_timing_counts_lengths_not_steps():
    # both paths wait a step, then move 0.5 and 0.25: short, and still not still
    g = GrowthPaths(np.array([[[0, 0], [0, 0], [0.5, 0]], [[0, 0], [0, 0], [0.25, 0]]]),
                    np.array([3, 3]))
    times, _, _ = block_times(g, "arc", False, (0.0, 1.0))
    np.testing.assert_allclose(times, [[0, 0, 1], [0, 0, 0.5]])
    times, _, _ = block_times(g, "steps", False, (0.0, 1.0))
    np.testing.assert_allclose(times, [[0, 0.5, 1], [0, 0.5, 1]])


def test_a_part_without_paths():
    empty = GrowthPaths(np.zeros((0, 2, 2)), np.zeros(0, np.int64))
    for timing in ("steps", "arc"):
        times, points, counts = block_times(empty, timing, True, (0.0, 1.0))
        assert times.shape == (0, 2) and points.shape == (0, 2, 2) and len(counts) == 0


def test_merge_pads_shorter_paths_with_their_last_knot_and_keeps_the_timing():
    dec = Decomposition(CORE, CORE, CORE, (RIGHT, TOP), np.array([1.0]))
    growth = {0: grow("perimeter", RIGHT.c1, RIGHT.c0), 1: two_paths()}
    vp = merge(dec, growth, timing="arc")
    assert vp.times.shape == (8, 3) and vp.counts.tolist() == [2, 2, 2, 2, 2, 2, 3, 2]
    # the vanishing part's two-knot paths, padded
    np.testing.assert_array_equal(vp.times[2:4, 2], vp.times[2:4, 1])
    np.testing.assert_array_equal(vp.points[2:4, 2], vp.points[2:4, 1])
    # the growing part's paths keep the arc timing of their block
    np.testing.assert_allclose(vp.times[5:7, :], [[0, 0.25, 0.25], [0, 0.25, 1]])
    # two knots everywhere: no padding column
    assert merged().times.shape == (8, 2)


def test_a_part_around_the_core_closes_at_its_cut():
    from growmorph import decompose

    diamond = np.array([[0.5, 2], [2, 1.5], [3, 2], [2, 2.5]], float)
    dec = decompose(np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float), diamond)
    (part,) = dec.parts
    vp = merge(dec, {0: grow("perimeter", part.c1, part.c0)})
    f0 = vp.evaluate([0.0])[0]
    # the cut vertex starts the ring and closes the loop around the core; the
    # other core vertices are inside the contact chain (ends of paths)
    assert (f0 == [0.5, 2]).all(axis=1).sum() == 2
    assert len(vp) == 1 + len(grow("perimeter", part.c1, part.c0)) + 1
    from shapely.geometry import Polygon

    assert abs(Polygon(f0).buffer(0).area - 16.0) < 1e-9
