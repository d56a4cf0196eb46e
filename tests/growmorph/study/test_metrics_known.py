"""Known answers of the study metrics, worked out by hand on squares and rectangles.

Each morph here is built from vertex paths whose frames are known exactly, so
every metric can be compared with a number, not just a sign.
"""

from types import SimpleNamespace

import numpy as np
import pytest

from growmorph import PathMorph, VertexPaths
from growmorph.morphs import Morph
from growmorph.study import metrics as M

from ...conftest import square


def through(*shapes, times=None):
    """A morph whose vertices run straight from each shape to the next, at ``times``."""
    shapes = [np.asarray(s, float) for s in shapes]
    times = np.linspace(0.0, 1.0, len(shapes)) if times is None else np.asarray(times, float)
    vp = VertexPaths(np.tile(times, (len(shapes[0]), 1)), np.stack(shapes, axis=1))
    return PathMorph(shapes[0], shapes[-1], vp, "test")


def box(x0, y0, x1, y1):
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], float)


class Rotation(Morph):
    """Not a path morph: the shape turns by ``angle * t`` about the origin."""

    def __init__(self, ring, angle):
        ring = np.asarray(ring, float)
        self.ring, self.angle = ring, angle
        super().__init__(ring, self._turned(np.array([1.0]))[0], "test-rotation")

    @property
    def n_vertices(self):
        return len(self.ring)

    def _turned(self, ts):
        a = self.angle * ts
        c, s = np.cos(a)[:, None], np.sin(a)[:, None]
        x, y = self.ring[:, 0], self.ring[:, 1]
        return np.stack([c * x - s * y, s * x + c * y], axis=2)

    def _evaluate(self, ts):
        return self._turned(ts)


def figure_eight(end_x=-2.0):
    """Vertex 1 of the square (0, 0)-(2, 2) runs straight from (2, 0) to (end_x, 1)."""
    sq = square()
    end = sq.copy()
    end[1] = [end_x, 1.0]
    return through(sq, end)


def test_crossing_share_counts_the_inner_frames_after_the_crossing():
    # Vertex 1 is at (2 - 4t, t): on the left edge at t = 0.5 (touching, not
    # counted), through it after; of the 19 inner frames t = k/20 those with
    # k = 11..19 cross.
    m = figure_eight()
    assert M.crossing_share(m, 21) == (9, pytest.approx(9 / 19))
    assert M.crossing_share(m) == (9, pytest.approx(9 / 19))  # 21 frames by default
    # three frames: one inner frame, crossed (x = 2 - 6 * 0.5 = -1)
    assert M.crossing_share(figure_eight(-4.0), 3) == (1, 1.0)
    assert M.crossing_share(figure_eight(-4.0), 2) == (0, 0.0)


def test_invalid_share_counts_touching_and_crossing_inner_frames():
    # GEOS rejects the frames from t = 0.5 (vertex on the edge) on: k = 100..199 of 1..199
    m = figure_eight()
    assert M.invalid_share(m, 201) == (100, pytest.approx(100 / 199))
    assert M.invalid_share(m) == (100, pytest.approx(100 / 199))  # 201 frames by default
    assert M.invalid_share(m, 2) == (0, 0.0)  # no inner frame
    assert M.invalid_share(through(square(), square() * 0.5), 11) == (0, 0.0)


def test_first_crossing_time_passes_its_tolerance_on():
    m = figure_eight()
    assert M.first_crossing_time(m) == pytest.approx(0.5, abs=1e-12)
    # with a tolerance as large as the shape nothing counts as crossing
    assert M.first_crossing_time(m, eps=10.0) is None


def test_area_curve_of_a_shape_that_thins_in_the_middle():
    # areas 4 (square), 1 (half size), 16 (double): the smaller end is 4
    m = through(square(), square() * 0.5, square() * 2.0)
    a = M.area_curve(m, 3)
    np.testing.assert_allclose(a["areas"], [4.0, 1.0, 16.0])
    assert a["min_area_ratio"] == pytest.approx(0.25)
    assert a["monotonic"] is False
    assert len(M.area_curve(m)["areas"]) == 65  # 65 frames by default
    grow = M.area_curve(through(square(), square() * 2.0), 5)
    shrink = M.area_curve(through(square() * 2.0, square()), 5)
    assert grow["monotonic"] is True and shrink["monotonic"] is True
    assert shrink["min_area_ratio"] == pytest.approx(1.0)


def test_area_curve_ignores_rounding_of_a_translated_shape():
    # A translation keeps the area; its shoelace sums wobble by rounding both
    # ways, which must not break monotonicity. (Kept near the origin: the
    # wobble grows with the distance from it, and some 30 sizes away it
    # exceeds the slack area_curve allows today.)
    rng = np.random.default_rng(5)
    ring = np.column_stack([np.cos(np.linspace(0, 2 * np.pi, 40, endpoint=False)),
                            np.sin(np.linspace(0, 2 * np.pi, 40, endpoint=False))])
    ring *= rng.uniform(0.5, 1.0, (40, 1))
    m = through(ring + [3.0, 1.0], ring + [-2.0, 5.0])
    a = M.area_curve(m, 65)
    d = np.diff(a["areas"])
    assert (d > 0).any() and (d < 0).any()  # the premise: rounding goes both ways
    assert a["monotonic"] is True


def test_area_curve_of_a_collapsing_shape_has_no_ratio():
    m = through(square(), np.ones((4, 2)))
    a = M.area_curve(m, 5)
    assert np.isnan(a["min_area_ratio"]) and a["monotonic"] is True


def test_travel_sampled_for_morphs_without_paths():
    # The square (-1, -1)-(1, 1) turned half a turn: sampled at t = 0, 1/2, 1
    # every vertex moves along two chords of a quarter circle of radius
    # sqrt(2), each of length 2; the size is the diagonal 2 sqrt(2).
    m = Rotation(square() - 1.0, np.pi)
    assert M.travel(m, 3) == pytest.approx(4 * 2 * 2 / (2 * np.sqrt(2)))
    # finely sampled it tends to the arc length: 4 half circles of radius sqrt(2)
    assert M.travel(m) == pytest.approx(4 * np.pi * np.sqrt(2) / (2 * np.sqrt(2)), rel=1e-3)


def test_travel_of_paths_is_their_exact_length():
    # vertex 1 runs (2, 0) -> (2, 2) -> (2, 0): length 4; the size is the diagonal 2 sqrt(2)
    sq = square()
    mid = sq.copy()
    mid[1] = [2.0, 2.0]
    assert M.travel(through(sq, mid, sq)) == pytest.approx(4 / np.sqrt(8))


def test_edge_length_distortion_of_a_point_is_zero():
    point = np.zeros((4, 2))
    assert M.edge_length_distortion(through(point, point), 5) == 0.0


def test_edge_length_distortion_compares_neighbouring_vertices():
    # Vertex 2 of the square goes out to (4, 4) and back: edges 1-2 and 2-3
    # stretch from 2 to sqrt(20) and back (the diagonals are not edges).
    sq = square()
    out = sq.copy()
    out[2] = [4.0, 4.0]
    m = through(sq, out, sq)
    extra = np.sqrt(20) - 2.0  # at t = 1/2, for 2 of the 4 edges; the blend is 2
    assert M.edge_length_distortion(m, 3) == pytest.approx((2 * extra / 12) / 2.0)


def test_turning_distortion_known_answer():
    # Vertex 2 of the square moves to (1, 1): turning angles go from four
    # quarter turns to (pi/2, 3pi/4, 0, 3pi/4); the changes 0, pi/4, pi/2, pi/4.
    sq = square()
    dent = sq.copy()
    dent[2] = [1.0, 1.0]
    assert M.turning_distortion(through(sq, dent), 2) == pytest.approx(np.pi / 4)
    # every turn changes monotonically: over 64 steps of 65 frames (the default)
    # the changes add up to pi over the four vertices
    assert M.turning_distortion(through(sq, dent)) == pytest.approx(np.pi / (64 * 4))


def test_turning_distortion_skips_stacked_vertices():
    # A vertex stacked on (2, 0) slides up to (2, 1): the only changed turns
    # are at the ends of the zero-length edge, which are skipped.
    a = np.array([[0, 0], [2, 0], [2, 0], [2, 2], [0, 2]], float)
    b = np.array([[0, 0], [2, 0], [2, 1], [2, 2], [0, 2]], float)
    assert M.turning_distortion(through(a, b), 2) == 0.0
    point = np.zeros((4, 2))
    assert M.turning_distortion(through(point, point), 3) == 0.0


def test_endpoint_error_is_the_worse_end():
    sq = square()
    # at t = 0 the frame is off by 0.5 in x (error 2 / 4), at t = 1 by 0.25 (1 / 4)
    m = PathMorph(sq, sq, VertexPaths(np.tile([0.0, 1.0], (4, 1)),
                                      np.stack([sq + [0.5, 0.0], sq + [0.25, 0.0]], axis=1)),
                  "test")
    assert M.endpoint_error(m) == pytest.approx(0.5)
    m = PathMorph(sq, sq, VertexPaths(np.tile([0.0, 1.0], (4, 1)),
                                      np.stack([sq + [0.25, 0.0], sq + [0.5, 0.0]], axis=1)),
                  "test")
    assert M.endpoint_error(m) == pytest.approx(0.5)


def test_endpoint_error_fills_a_bow_tie_as_two_triangles():
    # the bow tie (0,0)-(2,2)-(2,0)-(0,2) fills two triangles of area 1 inside the square
    bow = np.array([[0, 0], [2, 2], [2, 0], [0, 2]], float)
    m = PathMorph(square(), square(), VertexPaths(np.tile([0.0, 1.0], (4, 1)),
                                                  np.stack([square(), bow], axis=1)), "test")
    assert M.endpoint_error(m) == pytest.approx(0.5)


def fake_core_increment(*shapes, parts):
    """A path morph carrying a decomposition: core (0,0)-(1,1), ``parts`` (kind, ring)."""
    m = through(*shapes)
    m.meta["decomposition"] = SimpleNamespace(
        core=box(0, 0, 1, 1), parts=[SimpleNamespace(kind=k, ring=r) for k, r in parts])
    return m


RIGHT, TOP, LEFT = box(1, 0, 2, 1), box(0, 1, 1, 2), box(-1, 0, 0, 1)


def test_growth_containment_of_a_clean_growth():
    # the right part vanishes, then the top one grows; the core stays covered
    m = fake_core_increment(box(0, 0, 2, 1), box(0, 0, 1, 1), box(0, 0, 1, 2),
                            parts=[("vanish", RIGHT), ("grow", TOP)])
    c = M.growth_containment(m, 3)
    assert c == {"core_covered": pytest.approx(1.0), "vanish_monotonic": True,
                 "grow_monotonic": True}
    assert M.growth_containment(m) == c  # 21 frames by default


def test_growth_containment_sees_a_part_coming_back_and_the_core_showing():
    # the right part goes and comes back; half the core shows at t = 1/2; the
    # part on the left is never touched (and must not hide the other's fault)
    m = fake_core_increment(box(0, 0, 2, 1), box(0, 0, 0.5, 1), box(0, 0, 2, 1),
                            parts=[("vanish", RIGHT), ("vanish", LEFT), ("grow", TOP)])
    c = M.growth_containment(m, 3)
    assert c["core_covered"] == pytest.approx(0.5)
    assert c["vanish_monotonic"] is False and c["grow_monotonic"] is True
    # a growing part that shrinks again
    m = fake_core_increment(box(0, 0, 1, 1), box(0, 0, 1, 2), box(0, 0, 1, 1),
                            parts=[("grow", TOP), ("grow", LEFT), ("vanish", RIGHT)])
    c = M.growth_containment(m, 3)
    assert c["grow_monotonic"] is False and c["vanish_monotonic"] is True
    assert c["core_covered"] == pytest.approx(1.0)


def noisy_plateau(grow=True):
    """Area 4 s^2 -> 16 s^2, then a translation (constant area up to rounding); or reversed."""
    rng = np.random.default_rng(3)
    a = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    ring = 10.0 * rng.uniform(0.5, 1.0, (40, 1)) * np.column_stack([np.cos(a), np.sin(a)])
    shapes = [ring, 2.0 * ring, 2.0 * ring + [25.0, -15.0]]
    return through(*(shapes if grow else shapes[::-1]))


@pytest.mark.parametrize("grow", [True, False])
def test_area_curve_is_monotonic_through_a_rounding_plateau(grow):
    a = M.area_curve(noisy_plateau(grow), 65)
    d = np.diff(a["areas"])
    plateau = d[32:] if grow else d[:32]
    lo = min(abs(a["areas"][0]), abs(a["areas"][-1]))
    # the premise: the plateau wobbles both ways, more than 1e-12 / lo (a wrong slack)
    assert (plateau > 1e-12 / lo).any() and (plateau < -1e-12 / lo).any()
    assert a["monotonic"] is True


def test_area_curve_with_exact_plateaus_is_monotonic():
    sq = square()
    assert M.area_curve(through(sq, 2 * sq, 2 * sq), 5)["monotonic"] is True
    assert M.area_curve(through(2 * sq, sq, sq), 5)["monotonic"] is True


def test_area_curve_ratio_of_an_inverted_frame_over_a_collapsed_end():
    # the square is mirrored (area -4) on its way to a point: -4 / 0
    sq = square()
    m = through(sq, sq * [-1.0, 1.0], np.zeros((4, 2)))
    with np.errstate(divide="ignore", invalid="ignore"):
        a = M.area_curve(m, 3)
    np.testing.assert_allclose(a["areas"], [4.0, -4.0, 0.0])
    assert np.isnan(a["min_area_ratio"])


def test_travel_default_sampling_and_the_size_of_both_shapes():
    # 64 steps of pi/64 on circles of radius sqrt(2): chords 2 sqrt(2) sin(pi/128)
    m = Rotation(square() - 1.0, np.pi)
    assert M.travel(m) == pytest.approx(4 * 64 * 2 * np.sqrt(2) * np.sin(np.pi / 128)
                                        / (2 * np.sqrt(2)), rel=1e-12)
    # every vertex moves 2 to the right; the two squares span 4 x 2
    assert M.travel(through(square(), square(2.0, 0.0))) == pytest.approx(8 / np.sqrt(20))


def test_edge_length_distortion_when_both_ends_are_points():
    # no blended length at all: the unit is the length tolerance times the size
    point = np.zeros((4, 2))
    m = through(point, square(), point)
    unit = 1e-12 * np.sqrt(8)  # tol.length times the diagonal of the middle frame
    assert M.edge_length_distortion(m, 3) == pytest.approx((8 / 12) / unit)


def reference_turning_distortion(frames):
    """The mean change of turning angles, by atan2 of cross and dot products."""
    f = np.asarray(frames, float)
    e = np.roll(f, -1, axis=1) - f  # edge i leaves vertex i
    prev = np.roll(e, 1, axis=1)  # the edge arriving at vertex i
    cross = prev[..., 0] * e[..., 1] - prev[..., 1] * e[..., 0]
    dot = (prev * e).sum(axis=2)
    turn = np.arctan2(cross, dot)
    size = np.hypot(*(f.reshape(-1, 2).max(axis=0) - f.reshape(-1, 2).min(axis=0)))
    real = np.hypot(e[..., 0], e[..., 1]) > 1e-12 * size
    usable = real & np.roll(real, 1, axis=1)
    changes = []
    for t in range(len(f) - 1):
        for i in range(f.shape[1]):
            if usable[t, i] and usable[t + 1, i]:
                dt = turn[t + 1, i] - turn[t, i]
                changes.append(abs(np.arctan2(np.sin(dt), np.cos(dt))))
    return float(np.mean(changes)) if changes else 0.0


@pytest.mark.parametrize("seed", range(6))
def test_turning_distortion_agrees_with_a_reference(seed):
    # random vertex paths through three wild shapes: turns flip across +-pi
    rng = np.random.default_rng(seed)
    shapes = [rng.uniform(-1, 1, (7, 2)) for _ in range(3)]
    if seed % 2:  # a stacked vertex at the wrap-around in the first shape only
        shapes[0][-1] = shapes[0][0]
    m = through(*shapes)
    frames = m.frames(5)
    assert M.turning_distortion(m, 5) == pytest.approx(reference_turning_distortion(frames),
                                                       rel=1e-9)


def test_turning_distortion_sees_the_first_vertex_move():
    # vertex 0 of the square moves to (1, 1): the same dent as above, turned
    sq = square()
    dent = sq.copy()
    dent[0] = [1.0, 1.0]
    assert M.turning_distortion(through(sq, dent), 2) == pytest.approx(np.pi / 4)


def test_endpoint_error_keeps_the_pieces_of_a_bow_tie_with_a_spike():
    # GEOS repairs this frame into two triangles and a line: the triangles fill 2 of 4
    sq6 = np.array([[0, 0], [2, 0], [2, 0], [2, 2], [0, 2], [0, 2]], float)
    bow = np.array([[0, 0], [2, 2], [2, 0], [0, 2], [0, 0], [-1, 0]], float)
    m = PathMorph(square(), square(), VertexPaths(np.tile([0.0, 1.0], (6, 1)),
                                                  np.stack([sq6, bow], axis=1)), "test")
    assert M.endpoint_error(m) == pytest.approx(0.5)


def test_growth_containment_is_relative_to_the_core_area():
    # as above, all twice the size: the core has area 4
    m = fake_core_increment(box(0, 0, 4, 2), box(0, 0, 1, 2), box(0, 0, 4, 2),
                            parts=[("vanish", 2 * RIGHT), ("grow", 2 * TOP)])
    m.meta["decomposition"].core = box(0, 0, 2, 2)
    c = M.growth_containment(m, 3)
    assert c["core_covered"] == pytest.approx(0.5) and c["vanish_monotonic"] is False


def test_a_translation_far_from_the_origin_keeps_its_area_constant():
    import growmorph
    from growmorph.study import metrics

    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float) + 30.0
    m = growmorph.morph(sq, sq + [0.5, 0.2], method="linear")
    assert metrics.area_curve(m)["monotonic"]
