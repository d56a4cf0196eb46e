"""As-rigid-as-possible morphs (Alexa et al. 2000): known answers for rigid motions and scalings."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

import growmorph
from growmorph.baselines import ArapMorph
from growmorph.baselines._arap import (
    GUARD_FRAMES,
    GUARD_MARGIN,
    GUARD_ROUNDS,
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
        plain = ArapMorph(m.source, m.target, m.triangulation, guard=0)
        assert plain.guard_rounds == 0 and np.ptp(plain.weights) == 0
        if len(flipped_frames(plain, ts)):
            unguarded.append(k)
            assert m.guard_rounds > 0 and np.ptp(m.weights) > 0
            assert m.meta["guard_rounds"] == m.guard_rounds
    assert unguarded, "the guard had nothing to do: this test no longer tests it"


def test_guarded_frames_keep_a_margin_on_the_sampled_frames(glyph_pair_list):
    """After the guard, every triangle's determinant in every sampled frame is at least
    GUARD_MARGIN of its ideal one, unless the guard ran out of rounds."""
    ts = np.linspace(0, 1, GUARD_FRAMES)[1:-1]
    for p in glyph_pair_list[:8]:
        m = growmorph.morph(p["source"], p["target"], method="arap")
        assert (m.ideal_determinants(ts) > 0).all()
        if m.guard_rounds < GUARD_ROUNDS:
            ratio = m.frame_determinants(ts) / m.ideal_determinants(ts)
            assert ratio.min() >= GUARD_MARGIN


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


def test_a_half_turn_and_more_is_the_same_turn_everywhere():
    # a rotation near pi: the polar angles of the triangles fall on both sides of +-pi
    a = el_shape()
    m = growmorph.morph(a, a @ rot(np.pi - 1e-9).T, method="arap")
    assert np.ptp(m.theta) < 1e-6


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
