"""The certificate's compiled loops, step by step: each against an oracle or a known answer."""

import json
import os
import subprocess
import sys
import textwrap
from collections import Counter

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import growmorph
from growmorph import PathMorph, VertexPaths
from growmorph._certificate_kernels import COLLAPSED_END, EDGE_ROW, LOOK_CLOSER, TRACED, VERTEX_ROW
from growmorph._certificate_kernels import contacts_compiled as contacts
from growmorph._certificate_kernels import crossing_candidates_compiled as crossing_candidates
from growmorph._certificate_kernels import crossings_after_compiled as crossings_after
from growmorph._certificate_kernels import edge_pieces_compiled as edge_pieces
from growmorph._certificate_kernels import pair_order_compiled as pair_order
from growmorph._certificate_kernels import piece_contacts_compiled as piece_contacts
from growmorph._certificate_kernels import proper_compiled as proper
from growmorph._certificate_kernels import simplify_compiled as simplify
from growmorph._certificate_kernels import traced_end_compiled as traced_end
from growmorph._certificate_kernels import traces_compiled as traces
from growmorph._certificate_kernels import vertex_pieces_compiled as vertex_pieces
from growmorph.certificate import _ring_neighbours, _traces, first_crossing_time
from growmorph.tolerance import scale_of, tol

from ..conftest import square, star


def one_path(times, points):
    return (np.asarray([times], float), np.asarray([points], float), np.array([len(times)]))


# -- simplify ------------------------------------------------------------------------------


def test_a_knot_on_a_straight_path_at_constant_speed_is_dropped():
    t, x, y, c = simplify(*one_path([0, 0.5, 1], [[0, 0], [1, 1], [2, 2]]), 1.0)
    assert c.tolist() == [2]
    assert t.tolist() == [[0.0, 1.0]] and x.tolist() == [[0.0, 2.0]] and y.tolist() == [[0.0, 2.0]]


@pytest.mark.parametrize("middle", [
    [1.0, 1.2],        # a bend
    [0.5, 0.5],        # straight on, but slower then faster
])
def test_a_knot_where_the_motion_changes_stays(middle):
    t, x, y, c = simplify(*one_path([0, 0.5, 1], [[0, 0], middle, [2, 2]]), 1.0)
    assert c.tolist() == [3]
    assert x[0].tolist() == [0.0, middle[0], 2.0] and y[0].tolist() == [0.0, middle[1], 2.0]


def test_knots_next_to_a_segment_of_no_duration_stay():
    # a jump at t = 0.5: the velocities on either side are not compared
    times, points = [0, 0.5, 0.5, 1], [[0, 0], [1, 0], [1, 0], [2, 0]]
    t, x, y, c = simplify(*one_path(times, points), 1.0)
    assert c.tolist() == [4] and t[0].tolist() == times


def test_velocities_equal_to_the_tolerance_count_as_equal():
    # the second segment is faster by 1e-9 * scale per unit time in x: dropped;
    # by ten times that: kept
    scale = 10.0
    for extra, kept in ((0.5e-9 * scale, 2), (1e-8 * scale, 3)):
        pts = [[0, 0], [0.5, 0], [1.0 + 0.5 * extra, 0]]
        t, x, y, c = simplify(*one_path([0, 0.5, 1], pts), scale)
        assert c.tolist() == [kept]


def test_simplified_paths_are_padded_with_their_last_knot():
    times = np.array([[0, 0.5, 1, 1], [0, 0.3, 0.6, 1]], float)
    pts = np.zeros((2, 4, 2))
    pts[0, :, 0] = [0, 1, 2, 2]  # straight: 2 knots, counts 3 with padding
    pts[1, :, 0] = [0, 1, 0, 1]  # zigzag: all 4 stay
    t, x, y, c = simplify(times, pts, np.array([3, 4]), 1.0)
    assert c.tolist() == [2, 4]
    assert t[0].tolist() == [0, 1, 1, 1] and x[0].tolist() == [0, 2, 2, 2]
    assert x[1].tolist() == [0, 1, 0, 1]


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(st.floats(0.01, 1.0), st.integers(-2, 2), st.integers(-2, 2)),
                min_size=1, max_size=8),
       st.lists(st.floats(0, 1), min_size=1, max_size=20))
def test_simplified_paths_move_as_the_originals(steps, probes):
    # paths of integer steps: many repeat a velocity, so knots are dropped
    dt = np.array([s[0] for s in steps])
    times = np.concatenate([[0.0], np.cumsum(dt) / dt.sum()])
    times[-1] = 1.0
    step = np.array([[s[1], s[2]] for s in steps], float) * dt[:, None] / dt.sum()
    pts = np.concatenate([[[0.0, 0.0]], np.cumsum(step, axis=0)])
    vp = VertexPaths(times[None], pts[None])
    scale = scale_of(pts)
    t, x, y, c = simplify(vp.times, vp.points, vp.counts, scale)
    simple = VertexPaths(t, np.stack([x, y], axis=2), c)
    np.testing.assert_allclose(simple.evaluate(probes), vp.evaluate(probes), atol=1e-9 * scale)
    assert c[0] <= len(times)


# -- the exact search --------------------------------------------------------------------------


def candidates_of(m):
    vp = m.paths
    scale = scale_of(vp.points.reshape(-1, 2))
    nxt, prv = _ring_neighbours(m.rings, len(vp))
    t, x, y, c = simplify(vp.times, vp.points, vp.counts, scale)
    return crossing_candidates(t, x, y, c, nxt, prv, tol.collinear * scale, scale, 4)


def test_a_crossing_is_reported_with_its_vertex_edge_and_a_time_just_after():
    sq = square(0, 0, 1)
    end = sq.copy()
    end[2] = [-1.0, 0.5]  # vertex 2 passes through edge 3 -> 0 at t = 1/2
    vp = VertexPaths(np.tile([0.0, 1.0], (4, 1)), np.stack([sq, end], axis=1))
    t, v, e, after = candidates_of(PathMorph(sq, end, vp, "linear"))
    assert t.tolist() == pytest.approx([0.5], abs=1e-12)
    assert v.tolist() == [2] and e.tolist() == [3]
    assert 0.5 < after[0] <= 0.5 + 1e-6


@pytest.mark.parametrize("start, end", [
    ([1.0, 1.0], [1.0, 0.0]),   # comes down and touches the bottom edge at t = 1
    ([0.5, 0.0], [1.5, 0.0]),   # slides along the bottom edge, touching it throughout
])
def test_touching_and_sliding_along_an_edge_are_no_crossings(start, end):
    # the tip (vertex 4) of a notch cut into the top of a square
    a = np.array([[0, 0], [2, 0], [2, 2], [1.2, 2], start, [0.8, 2], [0, 2]], float)
    b = a.copy()
    b[4] = end
    m = PathMorph(a, b, VertexPaths(np.tile([0.0, 1.0], (7, 1)), np.stack([a, b], 1)), "linear")
    assert len(candidates_of(m)[0]) == 0
    assert first_crossing_time(m) is None


def random_morph(rng, n=10, knots=4):
    """A star morphing through ``knots - 2`` random inner poses, at random knot times per vertex."""
    spread = [0.05] + [0.25] * (knots - 1)
    poses = [star(n // 2, 0.5, 1.0) + rng.normal(0, s, (n, 2)) for s in spread]
    times = np.sort(rng.uniform(0, 1, (n, knots)), axis=1)
    times[:, 0], times[:, -1] = 0.0, 1.0
    pts = np.stack(poses, axis=1)
    return PathMorph(pts[:, 0], pts[:, -1], VertexPaths(times, pts), "linear")


@pytest.mark.parametrize("seed", range(12))
def test_the_first_crossing_of_many_knot_morphs_is_where_dense_sampling_finds_it(seed):
    rng = np.random.default_rng(seed)
    m = random_morph(rng)
    t = first_crossing_time(m)
    ts = np.linspace(0, 1, 4001)
    hit = np.flatnonzero(growmorph.crossing_frames(m.frames(ts), inner_only=False))
    if len(hit):
        assert t is not None and t <= ts[hit[0]] + 1e-12
    if t is not None:
        # the outline is simple just before: nothing is missed earlier
        before = ts[ts < t - 1e-6]
        assert not growmorph.crossing_frames(m.frames(before), inner_only=False).any()


def test_every_reported_candidate_crosses_just_after():
    rng = np.random.default_rng(7)
    for _ in range(10):
        m = random_morph(rng, n=12, knots=3)
        t, v, e, after = candidates_of(m)
        for tt, vv, ee, aa in zip(t, v, e, after):
            assert tt < aa <= min(tt + 1e-6, 1.0)
            frame = m.frames([aa])[0]
            n = len(frame)
            edges = [((vv - 1) % n, vv), (vv, (vv + 1) % n)]
            f = (ee + 1) % n
            assert any(segments_cross(frame[p], frame[q], frame[ee], frame[f])
                       for p, q in edges if not {p, q} & {ee, f})


def segments_cross(p, q, a, b):
    def side(u, w, z):
        return np.sign((w[0] - u[0]) * (z[1] - u[1]) - (w[1] - u[1]) * (z[0] - u[0]))
    return side(p, q, a) * side(p, q, b) < 0 and side(a, b, p) * side(a, b, q) < 0


# -- traces and collapsed ------------------------------------------------------------------


def test_traces_walks_the_ring_once_and_refuses_what_is_not_the_input():
    sq = np.array(square(0, 0, 2), float)
    ring = np.array([[0, 0], [1, 0], [2, 0], [2, 2], [1, 2], [0.5, 2], [0, 2], [0, 1]], float)
    assert _traces(ring, sq)
    assert _traces(np.roll(ring, 5, axis=0), sq)
    missing = ring[[0, 1, 3, 4, 6]]          # the corner (2, 0) is not visited
    assert not _traces(missing, sq)
    back = ring.copy()
    back[5] = [1.5, 2]                        # goes back along the top edge: a spike
    assert not _traces(back, sq)
    twice = np.vstack([ring, [[1, 0]]])       # back to the bottom edge after the last corner
    assert not _traces(twice, sq)
    no_start = ring + 0.5                     # the input's first vertex is nowhere
    assert not _traces(no_start, sq)
    assert not _traces(ring[:2], sq)          # fewer vertices than the input
    assert not traces(ring, sq[:2], 1.0)      # an input of two vertices is no outline


def test_traces_measures_the_distance_off_an_edge_against_the_tolerance():
    sq = np.array(square(0, 0, 2), float)
    for off, ok in ((0.5e-3, True), (2e-3, False)):
        ring = np.array([[0, 0], [1, off], [2, 0], [2, 2], [0, 2]], float)
        assert bool(traces(ring, sq, 1e-3)) is ok


def test_an_end_frame_is_traced_after_its_repeats_go_and_looked_at_closer_otherwise():
    sq = np.array(square(0, 0, 2), float)
    stacked = np.array([[0, 0], [0, 0], [1, 0], [2, 0], [2, 2], [2, 2], [0, 2], [0, 0]], float)
    assert traced_end(stacked, sq, 1e-9) == TRACED  # repeats, the closing one too
    assert traced_end(np.roll(stacked, 3, axis=0), sq, 1e-9) == TRACED
    assert traced_end(stacked[::-1].copy(), sq, 1e-9) == LOOK_CLOSER  # the other way round
    nan = stacked.copy()
    nan[3, 1] = np.nan
    assert traced_end(nan, sq, 1e-9) == LOOK_CLOSER  # the caller says what is wrong
    assert traced_end(np.array([[0, 0], [2, 0], [2, 0], [0, 0]], float), sq, 1e-9) == COLLAPSED_END
    assert traced_end(np.zeros((1, 2)), sq, 1e-9) == COLLAPSED_END


# -- the same answers as plain Python ----------------------------------------------------


def test_the_kernels_give_the_same_answers_when_run_as_plain_python():
    if "MUTANT_UNDER_TEST" in os.environ:  # mutmut's trampolines are Python the JIT cannot take
        pytest.skip("under mutation testing the kernels run as plain Python only")
    script = textwrap.dedent("""
        import json, numpy as np, growmorph
        from growmorph import PathMorph, VertexPaths
        from growmorph.certificate import first_crossing_time
        sq = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float)
        through = sq.copy(); through[2] = [-2, 1]      # vertex 2 passes through edge 3-0
        morphs = [growmorph.morph(sq, sq + 1, method="geodesic"),
                  growmorph.morph(sq, [[0.5, -1], [1.5, 0.5], [0.5, 3], [-1, 0.5]]),
                  PathMorph(sq, through, VertexPaths(np.tile([0.0, 1.0], (4, 1)),
                                                     np.stack([sq, through], 1)), "linear")]
        out = []
        for m in morphs:
            v = growmorph.validity(m)
            out.append([first_crossing_time(m), v.certified, v.first_invalid_t, v.reason])
        print(json.dumps(out))
    """)
    results = []
    for disabled in ("0", "1"):
        env = dict(os.environ, NUMBA_DISABLE_JIT=disabled)
        run = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True,
                             text=True, timeout=600)
        assert run.returncode == 0, run.stderr
        results.append(run.stdout)
    assert results[0] == results[1]
    answers = json.loads(results[0])
    assert any(a[0] is None for a in answers) and any(a[0] is not None for a in answers)


# -- cases the broad and narrow phases must not drop -------------------------------------------


def linear_morph(start, end, knots=None):
    """Vertex paths through ``knots`` (a list of (times, poses)) or straight start -> end."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    if knots is None:
        times = np.tile([0.0, 1.0], (len(start), 1))
        pts = np.stack([start, end], axis=1)
    else:
        times, pts = knots
    return PathMorph(start, end, VertexPaths(times, pts), "linear")


NOTCH = np.array([[0, 0], [4, 0], [4, 4], [2.2, 4], [2, 1], [1.8, 4], [0, 4]], float)


@pytest.mark.parametrize("moving, to", [
    (0, [0.0, 3.0]),   # the edge's first end moves in y only, the other rests
    (1, [4.0, 3.0]),   # its second end moves in y only, the first rests
])
def test_an_edge_sweeping_over_a_vertex_at_rest_is_found(moving, to):
    # the bottom edge swings up through the notch's tip (2, 1), which rests:
    # its line meets x = 2 at height 1.5 t
    end = NOTCH.copy()
    end[moving] = to
    assert first_crossing_time(linear_morph(NOTCH, end)) == pytest.approx(2 / 3, abs=1e-12)


def born_or_dying_edge(dying):
    """The bottom edge grows from a point (or shrinks to one) while a vertex crosses it."""
    ring = np.array([[0, 0], [0, 0], [4, 4], [0.45, 4], [0.25, 0.5], [0.05, 4], [0, 4]], float)
    times = np.tile([0.0, 0.75, 1.0], (7, 1))
    pts = np.repeat(ring[:, None], 3, axis=1)
    if dying:  # vertex 1 goes back from (4, 0) to vertex 0; the tip crosses in the last piece
        pts[1] = [[4, 0], [1, 0], [0, 0]]
        pts[4] = [[0.25, 0.5], [0.25, 0.5], [0.25, -0.5]]
    else:      # vertex 1 leaves vertex 0 for (4, 0); the tip crosses in the first piece
        times[1] = times[4] = [0.0, 0.25, 1.0]
        pts[1] = [[0, 0], [1, 0], [4, 0]]
        pts[4] = [[0.25, 0.5], [0.25, -0.5], [0.25, -3.5]]
    return PathMorph(pts[:, 0], pts[:, -1], VertexPaths(times, pts), "linear")


@pytest.mark.parametrize("dying, when", [(False, 0.125), (True, 0.875)])
def test_an_edge_of_no_length_at_one_end_of_its_piece_can_still_be_crossed(dying, when):
    assert first_crossing_time(born_or_dying_edge(dying)) == pytest.approx(when, abs=1e-12)


def test_a_crossing_shorter_than_the_look_after_step_is_found():
    # the notch's tip pokes through the bottom edge for 1e-7 of time: the
    # look after the first contact must fall before the second
    a = np.array([[0, 0], [4, 0], [4, 1], [2.2, 1], [2, 0.5], [1.8, 1], [0, 1]], float)
    t = [0.0, 0.5, 0.5 + 1e-7, 0.5 + 2e-7, 1.0]
    times = np.tile(t, (7, 1))
    pts = np.repeat(a[:, None], 5, axis=1)
    pts[4, 2] = [2.0, -0.5]
    m = PathMorph(a, a, VertexPaths(times, pts), "linear")
    assert first_crossing_time(m) == pytest.approx(0.5 + 0.5e-7, abs=1e-13)


def test_a_vertex_that_starts_on_an_edge_and_crosses_it_later_in_the_same_piece():
    # vertex 3 starts on edge 0-1 (at its inside), while the edge turns down:
    # cross(b - a, q - a) = 2 t (0.5 - 2.5 t) + ... vanishes at t = 0 and t = 0.2
    start = np.array([[-1, 0], [1, 0], [1, 2], [0, 0], [-1, 2]], float)
    end = np.array([[-1, 0], [1, -2], [1, 2], [-2.5, -0.5], [-1, 2]], float)
    m = linear_morph(start, end)
    assert first_crossing_time(m) == pytest.approx(0.2, abs=1e-12)
    ts = np.linspace(0.0, 1.0, 1001)
    hits = growmorph.crossing_frames(m.frames(ts), inner_only=False)
    assert not hits[(ts > 0.001) & (ts < 0.199)].any() and hits[(ts > 0.201) & (ts < 0.25)].all()


def test_a_circle_turned_inside_out_crosses_where_dense_sampling_finds_it():
    # a circle turned inside out through its centre: a crossing among a few
    # hundred contacts (the room for more is tested with spinning_star below)
    n = 150
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    start = np.column_stack([np.cos(a), np.sin(a)])
    end = -start[::-1] * 0.5 + np.column_stack([np.zeros(n), np.linspace(0, 0.3, n)])
    m = linear_morph(start, end)
    t = first_crossing_time(m)
    ts = np.linspace(0.0, 1.0, 2001)
    hit = np.flatnonzero(growmorph.crossing_frames(m.frames(ts), inner_only=False))
    assert len(hit) and t is not None
    assert ts[hit[0]] - 1e-3 <= t <= ts[hit[0]] + 1e-12


# -- more known answers of the small kernels ---------------------------------------------------


def test_straight_knots_are_dropped_wherever_the_path_starts_in_time_and_space():
    t, x, y, c = simplify(*one_path([0.2, 0.5, 0.8], [[1, 1], [2, 2], [3, 3]]), 1.0)
    assert c.tolist() == [2] and t[0].tolist() == [0.2, 0.8] and x[0].tolist() == [1.0, 3.0]


def test_traces_takes_any_outline_start_and_slanted_edges():
    quad = np.array([[3, 1], [5, 2], [4, 4], [1, 3]], float)   # no two vertices share x or y
    ring = np.array([[3, 1], [4, 1.5], [5, 2], [4, 4], [2.5, 3.5], [1, 3], [2, 2]], float)
    assert _traces(ring, quad)
    assert _traces(quad, quad)                                # no extra vertex at all
    tri = quad[:3]
    assert _traces(np.array([[3, 1], [5, 2], [4.5, 3], [4, 4]], float), tri)
    beyond = np.array([[3, 1], [6, 2.5], [5, 2], [4, 4], [1, 3]], float)  # past the corner
    assert not _traces(beyond, quad)


def test_only_a_ring_of_three_distinct_vertices_can_be_valid():
    f = np.zeros((4, 4, 2))
    f[0, 0] = [1, 0]             # two distinct points
    f[1] = [[0, 0], [1, 0], [0, 0], [1, 0]]  # a segment there and back
    f[2] = [[0, 0], [1, 0], [0, 1], [0, 1]]  # a triangle with a repeat
    f[3, 1] = [0, 1e-300]        # two points a last bit apart
    assert growmorph.invalid_frames(f).tolist() == [True, True, False, True]



@pytest.mark.parametrize("dim", [1, 3])
def test_paths_that_are_not_2d_are_refused_not_read_past_their_end(dim):
    from growmorph.errors import UnsupportedShapeError

    times = np.tile([0.0, 0.5, 1.0], (4, 1))
    pts = np.random.default_rng(0).normal(size=(4, 3, dim))
    m = PathMorph(square(0, 0, 1), square(0, 0, 1), VertexPaths(times, pts), "linear")
    for check in (first_crossing_time, growmorph.validity):
        with pytest.raises(UnsupportedShapeError, match="2D vertex paths"):
            check(m)


# -- the steps of the crossing search -------------------------------------------------------


def pieces_of(m, slabs=4, widen=True):
    vp = m.paths
    scale = scale_of(vp.points.reshape(-1, 2))
    eps = tol.collinear * scale if widen else 0.0  # 0: boxes of both kinds start at equal x
    nxt, _ = _ring_neighbours(m.rings, len(vp))
    t, x, y, c = simplify(vp.times, vp.points, vp.counts, scale)
    grid = np.linspace(0.0, 1.0, slabs + 1)
    vrows, vown = vertex_pieces(t, x, y, c, grid, 3.0 * scale)
    erows, eown = edge_pieces(t, x, y, c, nxt, grid, 3.0 * scale, eps)
    return vrows, vown, erows, eown, nxt, eps, scale


def stacked_and_resting_morph(rng, n=12):
    """A random knot morph in which some vertices rest and some sit on their neighbour."""
    m = random_morph(rng, n=n, knots=3)
    times, pts = m.paths.times.copy(), m.paths.points.copy()
    for i in rng.choice(n, n // 3, replace=False):
        pts[i] = pts[i, :1]                      # at rest throughout
    for i in rng.choice(n - 1, n // 4, replace=False):
        times[i + 1], pts[i + 1] = times[i], pts[i]  # stacked on the vertex before it
    return PathMorph(pts[:, 0], pts[:, -1], VertexPaths(times, pts), "linear")


def contacts_of_every_pair(vrows, vown, erows, eown, nxt, eps, scale):
    """The contacts of every vertex piece with every edge piece whose box it meets,
    every pair tried: the oracle of the sweep (the narrow phase's arithmetic, written
    out once more). The boxes stay: far apart, an edge shrunk to a point has
    "roots" anywhere, which the look after would refuse."""
    found = Counter()
    roots = np.empty(2)
    for pv, v in zip(vrows, vown):
        for pe, e in zip(erows, eown):
            lo, hi = max(pv[4], pe[4]), min(pv[5], pe[5])
            if v == e or v == nxt[e] or not hi > lo or (pv[10] == 0 and pe[14] == 0):
                continue
            if not (pv[0] <= pe[2] and pe[0] <= pv[2] and pv[1] <= pe[3] and pe[1] <= pv[3]):
                continue
            fv = [(lo - pv[4]) / (pv[5] - pv[4]), (hi - pv[4]) / (pv[5] - pv[4])]
            fe = [(lo - pe[4]) / (pe[5] - pe[4]), (hi - pe[4]) / (pe[5] - pe[4])]
            q = [(pv[6] + f * (pv[8] - pv[6]), pv[7] + f * (pv[9] - pv[7])) for f in fv]
            a = [(pe[6] + f * (pe[8] - pe[6]), pe[7] + f * (pe[9] - pe[7])) for f in fe]
            b = [(pe[10] + f * (pe[12] - pe[10]), pe[11] + f * (pe[13] - pe[11])) for f in fe]
            if q == a or q == b:
                continue
            n = contacts(*q[0], *q[1], *a[0], *a[1], *b[0], *b[1], eps, scale, roots)
            for r in roots[:n]:
                if r < 1.0 or hi >= 1.0:
                    found[(lo + r * (hi - lo), int(v), int(e))] += 1
    return found


def on_a_grid(m, step=0.25):
    """The same morph with every knot's position rounded to a grid: boxes that start,
    end and meet at equal coordinates, as axis-aligned outlines have."""
    pts = np.round(m.paths.points / step) * step
    return PathMorph(pts[:, 0], pts[:, -1], VertexPaths(m.paths.times, pts), "linear")


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([1, 4]), st.booleans())
def test_the_sweep_finds_the_contacts_of_every_pair_of_pieces(seed, slabs, grid):
    rng = np.random.default_rng(seed)
    m = stacked_and_resting_morph(rng) if seed % 2 else random_morph(rng, n=12, knots=3)
    tables = pieces_of(on_a_grid(m) if grid else m, slabs, widen=not grid)
    t, v, e = piece_contacts(*tables)
    # each pair of pieces once: the same contacts, as many times each
    assert Counter(zip(t.tolist(), v.tolist(), e.tolist())) == contacts_of_every_pair(*tables)


def test_piece_tables_are_sorted_by_their_boxes_left_side_and_keep_every_moving_edge():
    m = stacked_and_resting_morph(np.random.default_rng(3))
    vrows, vown, erows, eown, nxt, eps, scale = pieces_of(m)
    for rows in (vrows, erows):
        assert (np.diff(rows[:, 0]) >= 0).all()
        assert (rows[:, 0] <= rows[:, 2]).all() and (rows[:, 1] <= rows[:, 3]).all()
    assert vrows.shape[1] == VERTEX_ROW and erows.shape[1] == EDGE_ROW
    # no edge piece of zero length at both ends, and every vertex has pieces covering [0, 1]
    starts_apart = (erows[:, 6:8] != erows[:, 10:12]).any(1)
    ends_apart = (erows[:, 8:10] != erows[:, 12:14]).any(1)
    assert (starts_apart | ends_apart).all()
    # and every piece of an edge that has length at one of its ends is there:
    # cut at both ends' knots and the grid, placed by numpy
    t, x, y, c = simplify(m.paths.times, m.paths.points, m.paths.counts, scale)
    nxt, _ = _ring_neighbours(m.rings, len(m.paths))

    def at(i, s):
        return np.interp(s, t[i, :c[i]], x[i, :c[i]]), np.interp(s, t[i, :c[i]], y[i, :c[i]])

    want = Counter()
    for a in range(len(m.paths)):
        b = nxt[a]
        cuts = np.unique(np.r_[t[a, :c[a]], t[b, :c[b]], np.linspace(0, 1, 5)].clip(0, 1))
        for s0, s1 in zip(cuts[:-1], cuts[1:]):
            if at(a, s0) != at(b, s0) or at(a, s1) != at(b, s1):
                want[a] += 1
    assert Counter(eown.tolist()) == want
    for v in range(len(m.paths)):
        mine = vrows[vown == v]
        spans = sorted(zip(mine[:, 4], mine[:, 5]))
        assert spans[0][0] == 0.0 and spans[-1][1] == 1.0
        assert all(a[1] == b[0] for a, b in zip(spans, spans[1:]))


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 5), st.integers(0, 5),
                          st.sampled_from([0.0, 0.25, 0.5, 1.0])), max_size=40))
def test_contacts_are_ordered_by_vertex_edge_and_time_stably(rows):
    cv = np.array([r[0] for r in rows], np.int64)
    ce = np.array([r[1] for r in rows], np.int64)
    ct = np.array([r[2] for r in rows], np.float64)
    assert pair_order(cv, ce, ct, 6).tolist() == np.lexsort((ct, ce, cv)).tolist()


COORD = st.sampled_from([0.0, 1.0, -1.0, 2.0, 0.5, 0.1, 0.3, 1e-12, -1e-12, 3.0])


@settings(max_examples=400, deadline=None)
@given(st.lists(COORD, min_size=8, max_size=8), st.sampled_from([0.0, 1e-9, 0.1, 1.0]))
def test_a_proper_crossing_is_decided_as_by_the_margins_alone(c, eps):
    # the sign test before the lengths is only a shortcut: the verdict is the
    # margins' (each end of a segment strictly beyond eps * length of the other's line)
    px, py, qx, qy, ax, ay, bx, by = c

    def cross(ux, uy, wx, wy):
        return ux * wy - uy * wx
    o1 = cross(qx - px, qy - py, ax - px, ay - py)
    o2 = cross(qx - px, qy - py, bx - px, by - py)
    o3 = cross(bx - ax, by - ay, px - ax, py - ay)
    o4 = cross(bx - ax, by - ay, qx - ax, qy - ay)
    ea, eb = eps * np.hypot(qx - px, qy - py), eps * np.hypot(bx - ax, by - ay)
    want = (((o1 > ea and o2 < -ea) or (o1 < -ea and o2 > ea))
            and ((o3 > eb and o4 < -eb) or (o3 < -eb and o4 > eb)))
    assert proper(*c, eps) == want


def square_crossing_search(end_x=-1.0):
    """The square whose vertex 2 passes through edge 3 -> 0, at t = 1 / (1 - end_x), to
    (end_x, 0.5), as the look after sees it."""
    sq = square(0, 0, 1)
    end = sq.copy()
    end[2] = [end_x, 0.5]
    vp = VertexPaths(np.tile([0.0, 1.0], (4, 1)), np.stack([sq, end], axis=1))
    nxt, prv = _ring_neighbours([(0, 4)], 4)
    t, x, y, c = simplify(vp.times, vp.points, vp.counts, 2.0)
    return lambda ct, cv, ce: crossings_after(np.array(ct, float), np.array(cv, np.int64),
                                              np.array(ce, np.int64), t, x, y, c, nxt, prv,
                                              tol.collinear * 2.0)


def test_the_look_after_takes_each_contact_once_and_each_vertex_where_it_is():
    look = square_crossing_search()
    # both edges at vertex 2's contact, each seen twice: vertex 1's look must
    # not lend vertex 2 its neighbours' places (nor the other way round)
    t, v, e, after = look([0.5, 0.5, 0.5, 0.5], [1, 2, 1, 2], [3, 3, 3, 3])
    assert t.tolist() == [0.5, 0.5] and v.tolist() == [1, 2] and e.tolist() == [3, 3]
    assert (0.5 < after).all() and (after <= 0.5 + 1e-6).all()


def test_the_look_after_steps_past_a_next_root_closer_than_rounding():
    # a second root of the same pair one ulp later: half-way is no time at
    # all, so the look steps 1e-9 on, never back and never far (the vertex
    # is fast: 1e-9 later it is well past the edge; t0 a power of two, so
    # that t0 plus half an ulp rounds back to t0)
    look = square_crossing_search(end_x=-8191.0)
    t0 = 2.0 ** -13
    t, v, e, after = look([t0, np.nextafter(t0, 1.0)], [2, 2], [3, 3])
    assert t.tolist() == [t0, np.nextafter(t0, 1.0)]
    assert t0 < after[0] <= t0 + 2e-9 and t[1] < after[1] <= t[1] + 1e-6


def spinning_star(n=30, knots=40, turns=4.0):
    """A star whose inner vertices spin four turns around the centre: each sweeps
    past every outer edge again and again (1680 contacts)."""
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ts = np.linspace(0, 1, knots)
    r = np.where(np.arange(n) % 2 == 0, 1.0, 0.5)
    spin = np.where(np.arange(n) % 2 == 0, 0.0, 2 * np.pi * turns)
    angle = a[:, None] + spin[:, None] * ts[None]
    pts = np.stack([r[:, None] * np.cos(angle), r[:, None] * np.sin(angle)], axis=2)
    return PathMorph(pts[:, 0], pts[:, -1], VertexPaths(np.tile(ts, (n, 1)), pts), "linear")


def test_more_contacts_than_the_first_room_are_all_kept():
    # the sweep starts with room for 1024 contacts and grows it: none lost or changed
    tables = pieces_of(spinning_star())
    t, v, e = piece_contacts(*tables)
    assert len(t) > 1024
    assert Counter(zip(t.tolist(), v.tolist(), e.tolist())) == contacts_of_every_pair(*tables)
