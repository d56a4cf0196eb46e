"""Making shapes isomorphic (5.1), de Casteljau over any pairwise morph (5.4.2), curve export."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

import growmorph
from growmorph import InvalidOptionError, InvalidShapeError
from growmorph.multimorph import (
    ShapeSpace,
    common_resampling,
    de_casteljau,
    linear_morph,
    morph_function,
    sampled_morph,
)
from growmorph.multimorph.correspondence import best_shifts, resample_ring

from ..conftest import circle, region_error, square, star
from .test_multimorph import letter_a_set


@pytest.fixture
def letter_a():
    return letter_a_set()


# -- common resampling --------------------------------------------------------------------------
@settings(max_examples=40, deadline=None)
@given(n=st.integers(3, 12), seed=st.integers(0, 1000), count=st.integers(8, 200))
def test_resampled_points_lie_on_the_outline_equally_spaced(n, seed, count):
    rng = np.random.default_rng(seed)
    a = np.sort(rng.uniform(0, 2 * np.pi, n))
    ring = np.column_stack([np.cos(a), np.sin(a)]) * rng.uniform(0.5, 1.5, (n, 1))
    out = resample_ring(ring, count)
    assert out.shape == (count, 2)
    boundary = Polygon(ring).exterior
    from shapely import distance, points

    assert distance(boundary, points(out)).max() < 1e-9
    steps = np.hypot(*np.diff(np.vstack([out, out[:1]]), axis=0).T)
    assert steps.max() <= boundary.length / count + 1e-9  # chords are no longer than the arcs


def test_the_start_vertex_does_not_change_the_correspondence():
    ring = star(7, 0.6, 1.3)
    rolled = np.roll(ring, 5, axis=0)  # the same outline, starting elsewhere
    stack, layout = common_resampling([ring, rolled], 140)
    assert layout.rings == ((0, 140),) and layout.kinds == ("exterior",)
    # equal up to where the samples fall along the outline: < one sample spacing
    spacing = Polygon(ring).length / 140
    assert np.hypot(*(stack[0] - stack[1]).T).max() < spacing


def test_best_shifts_undo_a_roll():
    ring = resample_ring(star(5, 0.5, 1.0), 50)
    shifts = best_shifts(np.stack([np.roll(ring, -k, axis=0) for k in (0, 3, 17)]) + 4.0, ring)
    assert ((shifts + [0, 3, 17]) % 50).tolist() == [0, 0, 0]


def test_glyphs_with_holes_keep_their_counters(letter_a):
    names, shapes = letter_a
    assert len(names) >= 20  # DejaVu, STIX and Computer Modern faces
    stack, layout = common_resampling(shapes, 400)
    assert stack.shape == (len(shapes), 400, 2)
    assert layout.kinds == ("exterior", "hole") and layout.structure == (1,)
    (lo, hi), (hlo, hhi) = layout.rings
    assert lo == 0 and hi == hlo and hhi == 400 and hi > 2 * (hhi - hlo)
    from growmorph.geometry import signed_area

    for s, g in zip(stack, shapes):
        assert signed_area(s[lo:hi]) > 0 > signed_area(s[hlo:hhi])  # ccw outline, cw counter
        rebuilt = Polygon(s[lo:hi], [s[hlo:hhi]])
        assert rebuilt.symmetric_difference(g).area / g.area < 0.02


def test_every_ring_starts_at_its_best_shift_against_the_mean(letter_a):
    _, shapes = letter_a
    stack, layout = common_resampling(shapes, 300)
    for lo, hi in layout.rings:
        rings = stack[:, lo:hi]
        assert not best_shifts(rings, rings.mean(axis=0)).any()


def test_shapes_of_different_structure_are_refused_with_advice():
    holed = Polygon(square(s=4), [square(1, 1, 1)[::-1]])
    with pytest.raises(InvalidShapeError, match="structure.*from_morph"):
        common_resampling([square(), holed], 40)
    with pytest.raises(InvalidOptionError, match="at least 6"):
        common_resampling([holed, holed], 5)


# -- de Casteljau over pairwise morphs ------------------------------------------------------------
def test_de_casteljau_through_core_increment_pairs_is_a_curve_through_shapes():
    """The thesis's generalisation: growth morphs (vertex counts differ per pair) make a curve."""
    ctrl = [square(-1, -1, 2), circle(24, 1.25, 0.6, 0.2), star(5, 0.7, 1.4, 0.1, 0.4)]
    f = morph_function("geodesic")
    ts = np.linspace(0, 1, 5)
    raw = de_casteljau(f, ctrl, 0.5)
    assert raw.ndim == 2 and raw.shape[1] == 2  # the frame as the morphs made it
    frames = de_casteljau(f, ctrl, ts, vertices=120)
    assert frames.shape == (5, 120, 2)
    # it interpolates the first and the last shape
    assert region_error(frames[0], ctrl[0]) < 1e-2
    assert region_error(frames[-1], ctrl[-1]) < 1e-2
    # every frame is a valid outline, and the middle one is none of the controls
    for fr in frames:
        assert Polygon(fr).is_valid
    assert min(region_error(frames[2], c) for c in ctrl) > 0.05
    # consecutive frames start at matching vertices (no spin in the animation)
    steps = [np.hypot(*(b - a).T).mean() for a, b in zip(frames[:-1], frames[1:])]
    assert max(steps) < 0.5
    m = sampled_morph(frames, ts)
    np.testing.assert_allclose(m.at(0.25), frames[1], atol=1e-12)
    assert m.n_vertices == 120


def test_de_casteljau_without_resampling_returns_what_the_morphs_give():
    ctrl = [np.zeros((2, 2)), np.ones((2, 2))]
    out = de_casteljau(linear_morph, ctrl, [0.0, 0.5])
    assert isinstance(out, np.ndarray) and out.shape == (2, 2, 2)

    def grows(a, b, t):  # a morph whose vertex count depends on t, like core-increment's pairs
        return np.vstack([linear_morph(a, b, t)] * (1 + int(2 * t)))

    mixed = de_casteljau(grows, ctrl, [0.0, 0.5])
    assert isinstance(mixed, list) and [len(f) for f in mixed] == [2, 4]
    with pytest.raises(InvalidOptionError, match="function"):
        de_casteljau("linear", ctrl, 0.5)
    with pytest.raises(InvalidOptionError, match="vertices"):
        de_casteljau(linear_morph, ctrl, 0.5, vertices=2)
    with pytest.raises(InvalidShapeError, match="at least one"):
        de_casteljau(linear_morph, [], 0.5)


def test_frames_of_a_core_increment_morph_are_isomorphic():
    m = growmorph.morph(square(s=4), square(2, 1, 4), method="perimeter")
    S = ShapeSpace.from_morph(m, 9)
    assert S.shapes.shape == (9, m.n_vertices, 2) and S.rings == m.rings
    np.testing.assert_allclose(S.shapes[4], m.at(0.5))


# -- export through growmorph.io -------------------------------------------------------------------
def test_a_bezier_path_exports_as_animated_svg_and_gif(tmp_path, letter_a):
    from growmorph.io.raster import write_gif
    from growmorph.io.svg_out import animated_svg

    _, shapes = letter_a
    S = ShapeSpace(shapes[:4], vertices=160)
    m = S.bezier_morph()
    assert isinstance(m, growmorph.Morph) and m.method == "bezier"
    assert m.rings == S.rings and m.n_vertices == 160
    np.testing.assert_allclose(m.at(0.0), S.shapes[0], atol=1e-12)
    np.testing.assert_allclose(m.at(0.3), S.bezier(0.3), atol=1e-12)
    np.testing.assert_allclose(m.frames(3)[-1], S.shapes[3], atol=1e-12)
    svg = animated_svg(m, frames=12)
    assert svg.count("<animate") == 1 and 'fill-rule="evenodd"' in svg
    assert svg.count(";") >= 11 * 2  # 12 values and 12 key times
    path = write_gif(m, tmp_path / "path.gif", frames=6, size=64, progress=False)
    from PIL import Image

    with Image.open(path) as im:
        assert im.n_frames == 6
    rational = S.bezier_morph(weights=[1, 3, 3, 1])
    assert rational.method == "rational-bezier"
