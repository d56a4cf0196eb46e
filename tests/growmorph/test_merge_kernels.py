"""Compiled knot times and the stacked ring against the numpy code they replaced (the oracle)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from growmorph.core_increment._merge_kernels import (
    BLOCK,
    PIECE_COLUMNS,
    RUN,
    part_times_compiled,
    stack_pieces_compiled,
)
from growmorph.core_increment.growing import GrowthPaths
from growmorph.core_increment.merger import block_times


def numpy_block_times(g, timing, vanish, window):
    """The former ``merger.block_times``."""
    n, k = g.points.shape[:2]
    q = np.arange(k)[None, :]
    last = g.counts[:, None] - 1
    idx = np.maximum(last - q, 0) if vanish else np.minimum(q, last)
    points = g.points[np.arange(n)[:, None], idx] if vanish else g.points
    cum = None
    if g.radii is not None:
        cum = g.radii
    elif timing == "arc":
        seg = np.sqrt((np.diff(g.points, axis=1) ** 2).sum(axis=2))
        cum = np.zeros((n, k))
        np.cumsum(seg, axis=1, out=cum[:, 1:])
    if cum is not None and n and cum[:, -1].max() > 0:
        grown = np.take_along_axis(cum, idx, axis=1) / cum[:, -1].max()
    else:
        steps = float(last.max()) if n else 0.0
        grown = idx / steps if steps > 0 else idx.astype(np.float64)
    times = 1.0 - grown if vanish else grown
    lo, hi = window
    if (lo, hi) != (0.0, 1.0):
        times = lo + (hi - lo) * times
    return times, points, g.counts


@st.composite
def growth_paths(draw):
    n = draw(st.integers(1, 6))
    k = draw(st.integers(2, 7))
    counts = np.array(draw(st.lists(st.integers(2, k), min_size=n, max_size=n)), np.int64)
    seed = draw(st.integers(0, 2**31))
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(n, k, 2)) * draw(st.sampled_from([0.0, 1e-9, 1.0, 1e6]))
    for i, c in enumerate(counts):
        points[i, c:] = points[i, c - 1]  # padded with the last point
    radii = None
    if draw(st.booleans()):
        radii = np.cumsum(rng.uniform(0, 2, (n, k)), axis=1) * draw(st.sampled_from([0.0, 1.0]))
        for i, c in enumerate(counts):
            radii[i, c:] = radii[i, c - 1]
    return GrowthPaths(points, counts, radii)


WINDOWS = [(0.0, 1.0), (0.0, 0.5), (0.5, 1.0), (-0.0, 1.0)]


@settings(max_examples=150, deadline=None)
@given(growth_paths(), st.sampled_from(["steps", "arc"]), st.booleans(),
       st.sampled_from(WINDOWS))
def test_part_times_like_numpy(g, timing, vanish, window):
    times, points, counts = block_times(g, timing, vanish, window)
    want_times, want_points, want_counts = numpy_block_times(g, timing, vanish, window)
    assert times.tobytes() == want_times.tobytes() and times.shape == want_times.shape
    assert points.tobytes() == np.ascontiguousarray(want_points).tobytes()
    assert counts is g.counts and want_counts is g.counts


def test_known_steps_and_arc_times():
    points = np.array([[[0.0, 0.0], [3.0, 4.0], [3.0, 4.0]],
                       [[0.0, 0.0], [0.0, 1.0], [0.0, 3.0]]])
    g = GrowthPaths(points, np.array([2, 3]))
    steps, _, _ = block_times(g, "steps", False, (0.0, 1.0))
    assert steps.tolist() == [[0.0, 0.5, 0.5], [0.0, 0.5, 1.0]]
    arc, _, _ = block_times(g, "arc", False, (0.0, 1.0))
    assert arc.tolist() == [[0.0, 1.0, 1.0], [0.0, 0.2, 0.6]]
    back, played, _ = block_times(g, "steps", True, (0.5, 1.0))
    assert back.tolist() == [[0.75, 1.0, 1.0], [0.5, 0.75, 1.0]]  # C1 at 0.5, C0 at 1
    assert played[0].tolist() == [[3.0, 4.0], [0.0, 0.0], [0.0, 0.0]]


def test_a_nan_radius_falls_back_to_steps_as_numpy_did():
    points = np.zeros((2, 3, 2))
    radii = np.array([[0.0, 1.0, 2.0], [0.0, np.nan, np.nan]])
    g = GrowthPaths(points, np.array([3, 3]), radii)
    times, _, _ = block_times(g, "steps", False, (0.0, 1.0))
    assert times.tolist() == [[0.0, 0.5, 1.0], [0.0, 0.5, 1.0]]
    t2, _ = part_times_compiled(points, np.array([3, 3]), radii, True, False, False, 0.0, 1.0)
    assert t2.tobytes() == times.tobytes()


def numpy_stack(pieces):
    """The former ``merger._stack`` of (times, points, counts) or (None, fixed points, None)."""
    m = sum(len(c) if c is not None else len(p) for _, p, c in pieces)
    k = max([2] + [t.shape[1] for t, _, c in pieces if c is not None])
    times, points, counts = np.empty((m, k)), np.empty((m, k, 2)), np.empty(m, np.int64)
    r = 0
    for t, p, c in pieces:
        if c is None:
            n = len(p)
            times[r:r + n, 0] = 0.0
            times[r:r + n, 1:] = 1.0
            points[r:r + n] = p[:, None, :]
            counts[r:r + n] = 2
        else:
            n, kk = t.shape
            times[r:r + n, :kk] = t
            times[r:r + n, kk:] = t[:, -1:]
            points[r:r + n, :kk] = p
            points[r:r + n, kk:] = p[:, -1:]
            counts[r:r + n] = c
        r += n
    return times, points, counts


@settings(max_examples=60, deadline=None)
@given(st.lists(growth_paths(), min_size=0, max_size=4), st.integers(0, 2**31),
       st.sampled_from(["steps", "arc"]))
def test_stacked_pieces_like_numpy(blocks, seed, timing):
    rng = np.random.default_rng(seed)
    core = rng.normal(size=(12, 2))
    fixed, fixed_start, table, windows, old = [], [0], [], [], []
    at = at_r = 0
    for b, g in enumerate(blocks):
        run = rng.integers(0, 12, rng.integers(1, 4)).tolist()
        fixed += run
        fixed_start.append(len(fixed))
        table.append((RUN, b, 0, 0, 0, 0, 0))
        windows.append((0.0, 0.0))
        old.append((None, core[run], None))
        vanish, window = bool(rng.integers(2)), WINDOWS[rng.integers(len(WINDOWS))]
        n, k = g.points.shape[:2]
        table.append((BLOCK, b, n, k, at, at_r if g.radii is not None else -1, vanish))
        windows.append(window)
        old.append(numpy_block_times(g, timing, vanish, window))
        at += n * k
        at_r += n * k if g.radii is not None else 0
    flat = [g.points.reshape(-1, 2) for g in blocks]
    radii = [g.radii.ravel() for g in blocks if g.radii is not None]
    k = max([2] + [g.points.shape[1] for g in blocks])
    got = stack_pieces_compiled(
        core, np.array(fixed, np.int64), np.array(fixed_start, np.int64),
        np.array(table, np.int64).reshape(-1, PIECE_COLUMNS),
        np.array(windows, np.float64).reshape(-1, 2),
        np.concatenate(flat) if flat else np.zeros((0, 2)),
        np.concatenate(radii) if radii else np.zeros(0),
        np.concatenate([g.counts for g in blocks]) if blocks else np.zeros(0, np.int64),
        timing == "arc", k)
    want = numpy_stack(old) if old else (np.empty((0, 2)), np.empty((0, 2, 2)),
                                         np.empty(0, np.int64))
    for x, y in zip(got, want):
        assert x.shape == y.shape and x.tobytes() == y.tobytes()


@pytest.mark.parametrize("span", [(10, 14), (11, 12), (3, 15)])
def test_merge_covers_chains_that_pass_the_ring_start(span):
    from growmorph.core_increment.decomposition import Decomposition, Part
    from growmorph.core_increment.merger import merge

    n = 12
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    core = np.column_stack([np.cos(a), np.sin(a)])
    s, e = span
    c0 = core[np.arange(s, e + 1) % n]
    c1 = np.vstack([c0[:1], [[3.0, 3.0]], c0[-1:]])
    part = Part(0, "grow", c0, c1, span, "chain", 1.0)
    dec = Decomposition(core, core, core, (part,), np.array([1.0]))
    g = GrowthPaths(np.array([[c0[0], c1[1]]]), np.array([2]))
    paths = merge(dec, {0: g})
    inside = (e - s - 1)
    assert len(paths) == n - inside + 1  # the chain's inner vertices left, one moving vertex in
