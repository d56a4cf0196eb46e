"""As-rigid-as-possible morphs (Alexa et al. 2000): known answers (rigid motions, scalings, one
triangle), the flip guard, the end check, refusals."""

import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, Polygon

import growmorph
from growmorph.baselines import (
    ArapMorph,
    CompatibleTriangulation,
    CompatibleTriangulationError,
    _arap,
)
from growmorph.baselines._arap import (
    END_TOLERANCE,
    GUARD_FRAMES,
    GUARD_MARGIN,
    GUARD_RATIO,
    SOLVE_FRAMES,
    consistent_angles,
    polar_angles,
)
from growmorph.baselines._compatible import triangle_areas
from growmorph.errors import InvalidOptionError, UnsupportedShapeError

from ...conftest import square, star
from .test_compatible import star_shaped

TS = np.linspace(0, 1, 11)


def rot(theta):
    return np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])


def distances(v):
    return np.linalg.norm(v[:, None] - v[None], axis=2)


def el_shape():
    return np.array([[0, 0], [3, 0], [3, 1], [1, 1], [1, 4], [0, 4.]])


def spiral():
    """A spiral strip of 1.5 turns (about 3 x 2.6): far from rigid when mirrored."""
    t = np.linspace(0.3, 3 * np.pi, 60)
    r = 0.2 + 0.15 * t
    line = LineString(np.column_stack([r * np.cos(t), r * np.sin(t)]))
    return np.array(line.buffer(0.15, quad_segs=2).exterior.coords)[:-1]


def comb():
    """A comb of four teeth 3 long."""
    teeth = [p for i in range(3, -1, -1) for p in ([i + .5, 1], [i + .5, 4], [i, 4], [i, 1])]
    return np.array([[0, 0], [4, 0], [4, 1], *teeth], float)


def one_triangle(p, q):
    """A compatible triangulation of one triangle, counter-clockwise in ``p``."""
    f = np.array([[0, 1, 2]])
    return CompatibleTriangulation(f, np.asarray(p, float), np.asarray(q, float), np.arange(3),
                                   np.array([0, 1 / 3, 2 / 3]), f, f, 0, 0, 0, "sederberg")


def size(points):
    return np.ptp(points, axis=0).max()


def sampled_times():
    return np.linspace(0, 1, GUARD_FRAMES)[1:-1]


def quiet_morph(*args, **kw):
    """``growmorph.morph`` with the flip guard's warning kept out of the test log."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return growmorph.morph(*args, **kw)


@pytest.mark.parametrize("theta", [0.4, 2.0, 3.0, -2.9])
def test_rotated_copy_stays_congruent(theta):
    a = el_shape()  # no symmetry: the correspondence is the rotation's own
    m = growmorph.morph(a, a @ rot(theta).T + [5, -2], method="arap")
    d0 = distances(m.start)
    frames = m.mesh_frames(TS)
    for f in frames:
        assert np.abs(distances(f) - d0).max() < 1e-9
    half = m.mesh_frames([0.5])[0]
    c = half - half.mean(axis=0)
    # at t = 1/2 the shape is turned by exactly half the angle, the short way
    want = (m.start - m.start.mean(axis=0)) @ rot(theta / 2).T
    assert np.abs(c - want).max() < 1e-9


def test_scaled_copy_is_a_similarity_at_every_t():
    a = el_shape()
    m = growmorph.morph(a, 2.5 * a + [1, 1], method="arap")
    d0 = distances(m.start)
    off = ~np.eye(len(d0), dtype=bool)
    for t, f in zip(TS, m.mesh_frames(TS)):
        ratio = distances(f)[off] / d0[off]
        assert np.ptp(ratio) < 1e-9
        assert abs(ratio.mean() - (1 + 1.5 * t)) < 1e-9  # the stretch is linear in t


def test_translated_copy_translates():
    a = star(5)
    m = growmorph.morph(a, a + [3, 4], method="arap")
    for t, f in zip(TS, m.mesh_frames(TS)):
        assert np.abs(f - (m.start + t * np.array([3, 4]))).max() < 1e-9


def test_endpoints_are_the_outline_exactly(glyph_pair_list):
    for p in glyph_pair_list[:5]:
        m = growmorph.morph(p["source"], p["target"], method="arap")
        f = m.frames(5)
        ct = m.meta["triangulation"]
        assert np.array_equal(f[0], ct.source_points[ct.boundary])
        assert np.array_equal(f[-1], ct.target_points[ct.boundary])
        for ring, shape in ((f[0], p["source"]), (f[-1], p["target"])):
            ref = Polygon(shape)
            assert Polygon(ring).symmetric_difference(ref).area < 1e-9 * ref.area


def flipped_frames(m, ts):
    """Frames of ``ts`` in which some triangle of the morph's mesh is flat or clockwise."""
    areas = np.array([triangle_areas(f, m.faces) for f in m.mesh_frames(ts)])
    return np.flatnonzero((areas <= 0).any(axis=1))


def test_no_glyph_pair_flips_a_triangle_and_the_guard_is_why(glyph_pair_list):
    """No triangle turns over in 201 frames of 20 glyph pairs; without the flip
    guard (equal weights, the paper's energy) some pairs do (3 of these 20 measured)."""
    ts = np.linspace(0, 1, 201)
    unguarded = []
    for k, p in enumerate(glyph_pair_list[:20]):
        m = growmorph.morph(p["source"], p["target"], method="arap")
        assert len(flipped_frames(m, ts)) == 0, (k, p["name"])
        assert m.meta["guard_flipped_frames"] == 0
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # the unguarded flips say so
            plain = ArapMorph(m.source, m.target, m.triangulation, guard=0)
        assert plain.guard_rounds == 0 and np.ptp(plain.weights) == 0
        if len(flipped_frames(plain, ts)):
            unguarded.append(k)
            assert m.guard_rounds > 0 and np.ptp(m.weights) > 0
            assert m.meta["guard_rounds"] == m.guard_rounds
    assert unguarded, "the guard had nothing to do: this test no longer tests it"


def test_guarded_frames_do_not_flip_between_the_samples(glyph_pair_list):
    """The guard looks at 39 frames; in 4001 frames of the glyph pairs it reweighted
    (6, 1, 2, 5 and 2 rounds here, and one exhausted after 12) no triangle is flat or
    flipped, and where it is not exhausted the sampled frames keep the margin."""
    dense = np.linspace(0, 1, 4001)
    guarded = 0
    for k in (0, 1, 5, 16, 17, 18):
        p = glyph_pair_list[k]
        m = growmorph.morph(p["source"], p["target"], method="arap")
        guarded += m.guard_rounds > 0
        assert (m.frame_determinants(dense) > 0).all(), p["name"]
        ratio = m.frame_determinants(sampled_times()) / m.ideal_determinants(sampled_times())
        assert m.guard_exhausted == bool((ratio < GUARD_MARGIN).any()), p["name"]
    assert guarded == 6, "fewer pairs need the guard: pick others"


def test_batched_frames_equal_single_frames():
    m = growmorph.morph(star(6), el_shape(), method="arap")
    # more than two solves' worth of frames, and a part, in no order, the ends among them
    ts = [0.1, 0.5, 0.77, 0.0, 0.3, 1.0, 0.2, 0.9, 0.6, *np.linspace(0.95, 0.05, 10)]
    assert len(ts) > 2 * SOLVE_FRAMES
    batch = m.mesh_frames(ts)
    for t, f in zip(ts, batch):
        assert np.abs(m.mesh_frames([t])[0] - f).max() < 1e-12
    assert m.frames(7).shape == (7, m.n_vertices, 2)
    assert m.at(0.5).shape == (m.n_vertices, 2)


def test_polar_angles_known():
    a = rot(0.7) @ np.array([[2.0, 0.5], [0.5, 1.0]])
    theta, s = polar_angles(a[None])
    assert abs(theta[0] - 0.7) < 1e-12
    assert np.abs(s[0] - [[2.0, 0.5], [0.5, 1.0]]).max() < 1e-12


def test_angles_are_unwrapped_across_neighbours():
    faces = np.array([[0, 1, 2], [1, 3, 2], [3, 4, 2]])
    theta = consistent_angles([3.1, -3.1, 3.0], faces)
    assert np.ptp(theta) < 0.2  # no neighbour turns the other way round
    assert -np.pi < np.mean(theta) <= np.pi


def test_all_angles_move_by_one_turn_into_the_short_way():
    # the walk puts -3.0 and -2.9 near 3.0 (3.28, 3.38); their mean is then past pi,
    # so all three move back by one turn
    faces = np.array([[0, 1, 2], [1, 3, 2], [3, 4, 2]])
    theta = consistent_angles([3.0, -3.0, -2.9], faces)
    assert np.abs(theta - [3.0 - 2 * np.pi, -3.0, -2.9]).max() < 1e-12


def test_a_half_turn_and_more_is_the_same_turn_everywhere():
    # a rotation near pi: the polar angles of the triangles fall on both sides of +-pi
    a = el_shape()
    m = growmorph.morph(a, a @ rot(np.pi - 1e-9).T, method="arap")
    assert np.ptp(m.theta) < 1e-6
    assert np.abs(m.theta - (np.pi - 1e-9)).max() < 1e-6  # the short way round


def test_refusals_and_registration():
    assert "arap" in growmorph.METHODS
    m = growmorph.morph(square(), star(), method="arap", correspondence_method="merging")
    assert isinstance(m, ArapMorph) and m.meta["correspondence"] == "merging"
    holed = Polygon(square(s=4), [square(1, 1, 1)[::-1]])
    with pytest.raises(UnsupportedShapeError, match="arap"):
        growmorph.morph(holed, square(), method="arap")
    with pytest.raises(InvalidOptionError):
        growmorph.morph(square(), star(), method="arap", correspondence_method="linear")
    with pytest.raises(InvalidOptionError):
        growmorph.morph(square(), star(), method="arap", bogus=1)


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(star_shaped(), st.floats(-3.0, 3.0), st.floats(0.3, 3.0))
def test_random_similarity_stays_similar(a, theta, scale):
    m = growmorph.morph(a, scale * a @ rot(theta).T + [1, 2], method="arap")
    d0 = distances(m.start)
    off = ~np.eye(len(d0), dtype=bool)
    for f in m.mesh_frames([0.25, 0.5, 0.75]):
        ratio = distances(f)[off] / d0[off]
        assert np.ptp(ratio) < 1e-8 * ratio.mean()


def test_one_triangle_follows_its_ideal_map():
    """One triangle has no neighbours to fit: every frame is its ideal map, the polar
    decomposition's angle and stretch interpolated, about its centroid, which moves
    on a straight line. The map here is no similarity."""
    stretch = np.array([[2.0, 0.6], [0.6, 0.7]])  # symmetric positive definite
    turn = 2.0
    p = np.array([[0.0, 0.0], [1.0, 0.0], [0.2, 1.5]]) + [3.0, -1.0]
    q = (p - p.mean(axis=0)) @ (rot(turn) @ stretch).T + [-2.0, 5.0]
    m = ArapMorph(p, q, one_triangle(p, q))
    assert abs(m.theta[0] - turn) < 1e-12
    assert np.abs(m.stretch[0] - stretch).max() < 1e-12
    ts = np.array([0.1, 0.37, 0.5, 0.9])
    for t, frame in zip(ts, m.mesh_frames(ts)):
        ideal = rot(t * turn) @ ((1 - t) * np.eye(2) + t * stretch)
        centre = (1 - t) * p.mean(axis=0) + t * q.mean(axis=0)
        assert np.abs(frame - ((p - p.mean(axis=0)) @ ideal.T + centre)).max() < 1e-12


def test_the_vertex_mean_moves_on_a_straight_line():
    a, b = star(6), el_shape() + [4.0, 1.0]  # dissimilar: the mesh bends on the way
    m = growmorph.morph(a, b, method="arap")
    ts = np.linspace(0, 1, 9)
    centres = m.mesh_frames(ts).mean(axis=1)
    want = (1 - ts)[:, None] * m.start.mean(axis=0) + ts[:, None] * m.end.mean(axis=0)
    assert np.abs(centres - want).max() < 1e-12 * size(m.end)


def end_cases(glyph_pair_list):
    cases = [(p["source"], p["target"], "sederberg") for p in glyph_pair_list[:6]]
    # reweighted up to the cap with merging (a plain solve missed the ends there)
    return cases + [(spiral(), spiral() * [-1, 1], "merging"), (comb(), comb() @ rot(2.5).T,
                                                                  "merging")]


def test_the_solve_itself_reproduces_both_ends(glyph_pair_list):
    """The frames at t = 0 and 1 are the inputs put in; the solve there, before that,
    must be as close (the end check), so frames just off the ends do not jump."""
    for a, b, corr in end_cases(glyph_pair_list):
        m = quiet_morph(a, b, method="arap", correspondence_method=corr)
        ends = m._solve(np.array([0.0, 1.0]))
        gaps = [np.abs(ends[0] - m.start).max() / size(m.start),
                np.abs(ends[1] - m.end).max() / size(m.end)]
        assert max(gaps) <= END_TOLERANCE and m.meta["end_gap"] == m.end_gap == max(gaps)
        near = m.mesh_frames([1e-12, 1 - 1e-12])
        assert np.abs(near[0] - m.start).max() < 1e-9 * size(m.start)
        assert np.abs(near[1] - m.end).max() < 1e-9 * size(m.end)
        assert m.weights.max() / m.weights.min() <= GUARD_RATIO * (1 + 1e-12)


def test_guard_with_merging_reports_what_it_left(glyph_pair_list):
    """With the merging correspondence the guard does not always win: the meta counts
    the sampled frames with a flat or flipped triangle, a warning says so, and
    ``guard_exhausted`` tells whether a triangle stayed below the margin."""
    cases = [(glyph_pair_list[k]["source"], glyph_pair_list[k]["target"]) for k in (0, 5, 7)]
    cases += [(spiral(), spiral() * [-1, 1]), (comb(), comb() @ rot(2.5).T)]
    flipped_any = 0
    for a, b in cases:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            m = growmorph.morph(a, b, method="arap", correspondence_method="merging")
        det = m.frame_determinants(sampled_times())
        flipped = int((det <= 0).any(axis=1).sum())
        assert m.meta["guard_flipped_frames"] == m.guard_flipped_frames == flipped
        said = [w for w in caught if issubclass(w.category, RuntimeWarning)
                and "flipped" in str(w.message)]
        assert len(said) == (flipped > 0)
        low = (det < GUARD_MARGIN * m.ideal_determinants(sampled_times())).any()
        assert m.meta["guard_exhausted"] == m.guard_exhausted == bool(low)
        assert m.guard_rounds > 0 and m.weights.max() / m.weights.min() <= GUARD_RATIO * 1.000001
        flipped_any += flipped > 0
    assert flipped_any, "the guard won everywhere: these cases no longer test the warning"


def test_the_guard_checks_after_its_last_round(glyph_pair_list):
    p = glyph_pair_list[0]  # the default guard takes 6 rounds here
    one = quiet_morph(p["source"], p["target"], method="arap", guard=1)
    assert one.guard_rounds == 1 and one.meta["guard_rounds"] == 1
    ratio = one.frame_determinants(sampled_times()) / one.ideal_determinants(sampled_times())
    assert one.guard_exhausted and ratio.min() < GUARD_MARGIN  # as checked after round 1
    assert len(np.unique(one.weights)) == 2  # the low triangles of round 1 raised once


def test_no_round_when_reweighting_changes_nothing(monkeypatch):
    """When every triangle is low, raising them all leaves the weights as they were:
    the guard stops at once rather than refactorising the same matrix 12 times."""
    monkeypatch.setattr(_arap, "GUARD_MARGIN", 1e9)  # every triangle below the margin
    m = growmorph.morph(star(6), el_shape(), method="arap")
    assert m.guard_rounds == 0 and m.guard_exhausted and np.ptp(m.weights) == 0


def test_weights_that_lose_the_ends_are_dropped(monkeypatch, glyph_pair_list):
    """A reweighting whose solve misses the ends is undone: the morph keeps the last
    weights that passed (here equal ones) with their factorisation."""
    real = ArapMorph._factorise

    def strict(self, weights):
        real(self, weights)
        if np.ptp(weights) > 0:  # as if any reweighting lost the ends
            raise CompatibleTriangulationError("the ends missed")

    p = glyph_pair_list[0]
    plain = quiet_morph(p["source"], p["target"], method="arap", guard=0)
    monkeypatch.setattr(ArapMorph, "_factorise", strict)
    m = quiet_morph(p["source"], p["target"], method="arap")
    assert m.guard_rounds == 0 and m.guard_exhausted and np.ptp(m.weights) == 0
    assert np.abs(m.mesh_frames(TS) - plain.mesh_frames(TS)).max() < 1e-12


def test_triangles_too_thin_to_solve_on_are_refused():
    square_ = [[0, 0], [1, 0], [1, 1], [0, 1]]
    # a sliver 1e-6 high: a solve misses the source by half its size
    with pytest.raises(CompatibleTriangulationError, match="too thin"):
        growmorph.morph([[0, 0], [1, 0.5e-6], [2, 0], [2, 1e-6], [0, 1e-6]], square_,
                        method="arap")
    # 1e-8 high: the matrix is singular in floating point (SuperLU's RuntimeError)
    with pytest.raises(CompatibleTriangulationError, match="singular"):
        growmorph.morph([[0, 0], [1, 1e-9], [2, 0], [2, 1e-8], [0, 1e-8]], square_,
                        method="arap")


@pytest.mark.parametrize("side", ["source", "target"])
def test_a_triangle_flat_in_floating_point_is_refused(side):
    # counter-clockwise exactly (orient2d), but det of the edge vectors is 0.0 in floats
    flat = np.array([[0.7805487040095846, -0.5456848129332406],
                     [0.24637428937208483, -0.8319693128352303],
                     [0.4068475009776284, -0.7459655809580015]])
    good = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    p, q = (flat, good) if side == "source" else (good, flat)
    with pytest.raises(CompatibleTriangulationError, match=f"thin .* in the {side}"):
        ArapMorph(p, q, one_triangle(p, q))


def test_times_are_checked_as_at_checks_them():
    m = growmorph.morph(star(6), el_shape(), method="arap")
    for bad in ([np.nan], [0.5, np.inf]):
        with pytest.raises(InvalidOptionError):
            m.mesh_frames(bad)
        with pytest.raises(InvalidOptionError):
            m.frame_determinants(bad)
    with pytest.raises(InvalidOptionError):
        m.at(np.nan)
    clamped = m.mesh_frames([-1.0, 2.0])  # clamped to the ends, as at() does
    assert np.array_equal(clamped[0], m.start) and np.array_equal(clamped[1], m.end)
    assert np.array_equal(m.frame_determinants([2.0]), m.frame_determinants([1.0]))


def test_guard_is_an_option_of_morph(glyph_pair_list):
    p = glyph_pair_list[0]
    off = quiet_morph(p["source"], p["target"], method="arap", guard=0)
    assert off.guard_rounds == 0 and np.ptp(off.weights) == 0
    two = quiet_morph(p["source"], p["target"], method="arap", guard=2)
    assert two.guard_rounds == 2
    for bad in (-1, 1.5, True, "3"):
        with pytest.raises(InvalidOptionError, match="guard"):
            growmorph.morph(square(), star(), method="arap", guard=bad)
