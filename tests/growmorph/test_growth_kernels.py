"""Compiled perimeter and half-line paths against the numpy code they replaced (the oracle)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from growmorph.core_increment._growth_kernels import level_walks_compiled
from growmorph.core_increment.growing import half_line, perimeter


def numpy_level_walks(c1, c0, through_midpoints):
    """The former ``growing._level_plan``, ``_level_table`` and ``_level_walks``."""
    n1, n0 = len(c1) - 2, len(c0) - 2
    d1, d0 = (n1 + 1) // 2, (n0 + 1) // 2
    if d0 >= d1:
        lowest = min(1, d1)
        e_side = list(range(1, d0 + 1))
        d_side = [max(e - (d0 - d1), lowest) for e in e_side]
    else:
        d_side = list(range(1, d1 + 1))
        e_side = [max(d - (d1 - d0), 0) for d in d_side]
    half = len(d_side)
    side = [0] * half + [1] * half
    d = d_side + d_side[::-1]
    e = e_side + e_side[::-1]
    if half and n1 % 2 == 1 and n0 % 2 == 1:
        del side[half], d[half], e[half]
    if not side:
        return np.zeros((0, 2, 2)), np.zeros(0, np.int64)
    table = np.concatenate([c0[d0:0:-1], c1[:d1 + 1],
                            c0[n0 + 1 - d0:n0 + 1], c1[n1 + 1 - d1:][::-1]])
    width = d0 + d1 + 1
    d, e = np.array(d), np.array(e)
    counts = d + e + 1
    q = np.arange(int(counts.max()))
    level = np.minimum(q - e[:, None], d[:, None]) + d0
    walk = table[level + (np.array(side) * width)[:, None]]
    if through_midpoints:
        mid = 0.5 * (table[:width] + table[width:])
        inner = (q > 0) & (q < (counts - 1)[:, None])
        walk[inner] = mid[level[inner]]
    return walk, counts


def chains(n1, n0, seed):
    rng = np.random.default_rng(seed)
    return rng.normal(size=(n1 + 2, 2)) * 10.0, rng.normal(size=(n0 + 2, 2)) * 0.1


@pytest.mark.parametrize("midpoints", [False, True])
def test_every_small_case_like_numpy(midpoints):
    for n1 in range(9):
        for n0 in range(9):
            c1, c0 = chains(n1, n0, 10 * n1 + n0)
            walk, counts = level_walks_compiled(c1, c0, midpoints)
            want_walk, want_counts = numpy_level_walks(c1, c0, midpoints)
            assert walk.shape == want_walk.shape and counts.dtype == np.int64
            assert walk.tobytes() == want_walk.tobytes()
            assert counts.tolist() == want_counts.tolist()


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 40), st.integers(0, 40), st.integers(0, 2**31), st.booleans())
def test_random_chains_like_numpy(n1, n0, seed, midpoints):
    c1, c0 = chains(n1, n0, seed)
    walk, counts = level_walks_compiled(c1, c0, midpoints)
    want_walk, want_counts = numpy_level_walks(c1, c0, midpoints)
    assert walk.tobytes() == want_walk.tobytes() and walk.shape == want_walk.shape
    assert counts.tolist() == want_counts.tolist()


def test_known_perimeter_walk_of_a_three_vertex_arc_on_a_one_vertex_chain():
    c1 = np.array([[0.0, 0.0], [0.0, 1.0], [1.0, 2.0], [2.0, 1.0], [2.0, 0.0]])
    c0 = np.array([[0.0, 0.0], [1.0, -0.5], [2.0, 0.0]])
    g = perimeter(c1, c0)
    # D1 = 2 > D0 = 1: the C1 levels 1, 2, 1 end at the C0 levels 0, 1, 0; the middle
    # vertex walks from the middle C0 vertex along side 0 and up C1
    assert g.counts.tolist() == [2, 4, 2]
    assert g.points[1, :4].tolist() == [[1.0, -0.5], [0.0, 0.0], [0.0, 1.0], [1.0, 2.0]]
    assert g.points[0, :2].tolist() == [[0.0, 0.0], [0.0, 1.0]]
    assert g.points[2, :2].tolist() == [[2.0, 0.0], [2.0, 1.0]]
    h = half_line(c1, c0)
    # between the ends: the midpoints of the level's two vertices
    assert h.points[1, :4].tolist() == [[1.0, -0.5], [1.0, 0.0], [1.0, 1.0], [1.0, 2.0]]


def test_no_moving_vertex_for_two_empty_chains():
    c = np.array([[0.0, 0.0], [1.0, 0.0]])
    walk, counts = level_walks_compiled(c, c.copy(), False)
    assert walk.shape == (0, 2, 2) and counts.shape == (0,)
