"""Compiled knot times and the stacked ring against the numpy code they replaced (the oracle)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from growmorph.core_increment._merge_kernels import (
    BLOCK,
    CHAIN,
    CUT,
    PART_COLUMNS,
    PIECE_COLUMNS,
    POINT,
    RUN,
    part_times_compiled,
    ring_pieces_compiled,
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


@pytest.mark.parametrize("radii", [
    np.array([[0.0, 1.0, 2.0], [0.0, np.nan, np.nan]]),  # NaN: steps, as numpy did
    np.array([[0.0, np.nan, np.nan], [0.0, 1.0, 2.0]]),  # the NaN first
    np.zeros((2, 3)),  # nothing moves: steps
    None,
])
@pytest.mark.parametrize("timing, vanish", [("steps", False), ("arc", True), ("arc", False)])
def test_a_stacked_block_s_times_are_its_block_times(radii, timing, vanish):
    # stack_pieces writes a block's times itself: the same numbers as block_times, padded
    points = np.array([[[0.0, 0.0], [3.0, 4.0], [3.0, 4.0]], [[0.0, 0.0], [0.0, 1.0], [0.0, 3.0]]])
    g = GrowthPaths(points, np.array([2, 3]), radii)
    window = (0.5, 1.0)
    got = stack_pieces_compiled(
        np.zeros((1, 2)), np.zeros(0, np.int64), np.zeros(1, np.int64),
        np.array([[BLOCK, 0, 2, 3, 0, -1 if radii is None else 0, vanish]], np.int64),
        np.array([window]), points.reshape(-1, 2),
        np.zeros(0) if radii is None else radii.ravel(), g.counts, timing == "arc", 5)
    times, pts, _ = block_times(g, timing, vanish, window)
    assert got[0].tobytes() == np.concatenate([times, times[:, -1:], times[:, -1:]], 1).tobytes()
    assert got[1].tobytes() == np.concatenate([pts, pts[:, -1:], pts[:, -1:]], 1).tobytes()


def python_ring_pieces(n, parts, part_windows):
    """The walk as ``merger.merge`` did it in Python before it was compiled."""
    covered = np.zeros(n, bool)
    starts = {}
    for p, row in enumerate(parts.tolist()):
        a, b = row[0], row[1]
        inside = b - a - 1
        if inside >= n:
            covered[:] = True
        elif inside > 0:
            lo = (a + 1) % n
            covered[lo:lo + inside] = True
            covered[:max(lo + inside - n, 0)] = True
        starts.setdefault(a % n, []).append(p)
    first = int(parts[0, 0]) % n if covered.all() else int(np.flatnonzero(~covered)[0])
    fixed, fixed_start, pieces, windows, blocks = [], [0], [], [], []
    at = [0, 0]

    def flush():
        if len(fixed) > fixed_start[-1]:
            pieces.append((RUN, len(fixed_start) - 1, 0, 0, 0, 0, 0))
            windows.append((0.0, 0.0))
            fixed_start.append(len(fixed))

    i = first
    while True:
        fixed.append(i)
        jump = None
        for p in starts.get(i, ()):
            a, b, contact, closed, rows, knots, has_radii, vanish = parts[p].tolist()
            if closed:
                fixed.pop()
            if rows:
                flush()
                pieces.append((BLOCK, len(blocks), rows, knots, at[0],
                               at[1] if has_radii else -1, vanish))
                windows.append(tuple(part_windows[p]))
                at[0] += rows * knots
                at[1] += rows * knots if has_radii else 0
                blocks.append(p)
            if contact == POINT or (contact == CUT and not closed):
                fixed.append(i)
            if contact in (CHAIN, CUT):
                jump = b % n
        i = (i + 1) % n if jump is None else jump
        while covered[i] and i != first:
            i = (i + 1) % n
        if i == first:
            break
    flush()
    return (np.array(fixed, np.int64), np.array(fixed_start, np.int64),
            np.array(pieces, np.int64).reshape(-1, PIECE_COLUMNS),
            np.array(windows, np.float64).reshape(-1, 2), np.array(blocks, np.int64))


@st.composite
def ring_parts(draw):
    """A core ring's parts in splice order: chains (apart, or overlapping
    one another's span), point contacts; or one part cut open around the ring
    (one shape inside the other), its paths replacing the ring or not."""
    n = draw(st.integers(3, 14))
    cut = draw(st.integers(0, 3)) == 0
    m = 1 if cut else draw(st.integers(0, 6))
    rows = []
    for _ in range(m):
        contact = CUT if cut else draw(st.sampled_from([CHAIN, CHAIN, POINT]))
        a = draw(st.integers(0, n - 1))
        b = a if contact == POINT else a + n if contact == CUT else a + draw(st.integers(1, n))
        closed = contact == CUT and draw(st.booleans())
        rows.append((a, b, contact, closed, draw(st.integers(0, 3)), draw(st.integers(2, 4)),
                     draw(st.booleans()), draw(st.booleans())))
    rows.sort(key=lambda r: r[0])
    table = np.array(rows, np.int64).reshape(-1, PART_COLUMNS)
    windows = np.array([(0.0, 0.5) if r[7] else (0.5, 1.0) for r in rows]).reshape(-1, 2)
    return n, table, windows


@settings(max_examples=300, deadline=None, derandomize=True)
@given(ring_parts())
def test_ring_pieces_is_the_python_walk(case):
    n, table, windows = case
    got = ring_pieces_compiled(n, table, windows)
    want = python_ring_pieces(n, table, windows)
    for x, y in zip(got, want):
        assert x.shape == y.shape and x.dtype == y.dtype and x.tobytes() == y.tobytes()


def test_ring_pieces_known_walk():
    # a chain over core vertices 1..3 and a point contact at 5 on a ring of 6
    table = np.array([(1, 3, CHAIN, 0, 2, 2, 0, 0), (5, 5, POINT, 0, 1, 3, 1, 1)], np.int64)
    fixed, fixed_start, pieces, windows, blocks = ring_pieces_compiled(
        6, table, np.array([(0.0, 1.0), (0.0, 0.5)]))
    assert fixed.tolist() == [0, 1, 3, 4, 5, 5]  # 2 covered; 5 closes the point part
    assert fixed_start.tolist() == [0, 2, 5, 6]
    assert pieces[:, 0].tolist() == [RUN, BLOCK, RUN, BLOCK, RUN]
    assert pieces[3].tolist() == [BLOCK, 1, 1, 3, 4, 0, 1]
    assert blocks.tolist() == [0, 1] and windows[3].tolist() == [0.0, 0.5]
