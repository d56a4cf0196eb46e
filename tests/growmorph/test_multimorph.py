"""ShapeSpace (thesis 5.3): combinations, the morph dot product, the Gram projection, PCA."""

import functools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from growmorph import InvalidOptionError, InvalidShapeError
from growmorph.multimorph import (
    ShapeSpace,
    gram_matrix,
    independent_indices,
    morph_distance,
    morph_dot,
    morph_norm,
    pca,
)

from ..conftest import circle, square, star


@functools.cache
def letter_a_set():
    """The letter A in every font shipped with matplotlib (names, shapely polygons), once."""
    from growmorph.multimorph.fonts import letter_set

    return letter_set("A")


@pytest.fixture
def letter_a():
    return letter_a_set()


def random_shapes(seed, k=4, n=12, d=2):
    """``k`` generic (hence affinely independent) shapes of ``n`` vertices."""
    rng = np.random.default_rng(seed)
    return rng.normal(size=(k, n, d))


weights_of = st.integers(2, 7).flatmap(
    lambda k: st.lists(st.floats(-2, 2), min_size=k, max_size=k))


# -- known answers of the issue ------------------------------------------------------------
@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), w=weights_of, d=st.sampled_from([2, 3]))
def test_project_recovers_the_weights_of_an_affine_combination(seed, w, d):
    k = len(w)
    S = ShapeSpace(random_shapes(seed, k, 10, d))
    assert S.is_independent
    w = np.array(w)
    w[0] = 1.0 - w[1:].sum()  # affine
    np.testing.assert_allclose(S.project(S.combine(w)), w, rtol=0, atol=1e-12)
    assert S.error(S.combine(w)) < 1e-12


def test_project_recovers_weights_on_real_glyphs(letter_a):
    names, shapes = letter_a
    S = ShapeSpace(shapes[:10], vertices=400)
    assert S.is_independent and S.shapes.shape == (10, 400, 2)
    rng = np.random.default_rng(1)
    w = rng.dirichlet(np.ones(10), size=5)
    np.testing.assert_allclose(S.project(S.combine(w)), w, rtol=0, atol=1e-12)


def test_pca_of_affine_combinations_of_three_shapes_has_rank_two_about_their_mean():
    base = random_shapes(3, 3, 15)
    rng = np.random.default_rng(4)
    w = rng.dirichlet(np.ones(3), size=20)
    combos = np.einsum("mk,knd->mnd", w, base)
    p = pca(combos)
    assert p.rank == 2
    assert p.components.shape == (2, 15, 2) and p.scores.shape == (20, 2)
    np.testing.assert_allclose(p.mean, combos.mean(axis=0), atol=1e-12)
    # the components span the plane of the morphing vectors of the three shapes
    plane = (base[1:] - base[0]).reshape(2, -1)
    comps = p.components.reshape(2, -1)
    residual = comps - comps @ np.linalg.pinv(plane) @ plane
    assert np.abs(residual).max() < 1e-10
    # orthonormal in the morph dot product, variance decreasing, shapes rebuilt exactly
    np.testing.assert_allclose(morph_dot(p.components[:, None], p.components[None]),
                               np.eye(2), atol=1e-12)
    assert p.variance[0] >= p.variance[1] > 0
    np.testing.assert_allclose(p.shape(p.scores), combos, atol=1e-12)
    np.testing.assert_allclose(p.coordinates(combos), p.scores, atol=1e-12)
    assert p.explained()[-1] == pytest.approx(1.0)


def test_pca_of_one_shape_and_of_a_line():
    one = pca(square()[None])
    assert one.rank == 0 and one.components.shape == (0, 4, 2)
    line = pca(np.stack([square(), square(1, 0), square(3, 0)]))
    assert line.rank == 1
    # the variance along the line: x offsets 0, 1, 3 for every vertex (N = 4 of them)
    assert line.variance[0] == pytest.approx(4 * np.var([0, 1, 3], ddof=1))


def test_pca_of_glyphs_finds_the_average_letter(letter_a):
    _, shapes = letter_a
    S = ShapeSpace(shapes, vertices=300)
    p = S.pca()
    assert p.rank == len(shapes) - 1  # generic shapes: the hull has full dimension
    np.testing.assert_allclose(p.mean, S.combine(np.full(len(S), 1 / len(S))), atol=1e-12)
    assert np.all(np.diff(p.variance) <= 0)
    assert p.explained()[2] > 0.6  # a few principal variations say most of it


# -- combinations (5.3.1, 5.3.2) ------------------------------------------------------------
def test_combine_is_affine_and_linear_scales_about_the_origin():
    S = ShapeSpace(random_shapes(0))
    w = np.array([0.1, 0.2, 0.3, 0.4])
    one = S.combine(w)
    np.testing.assert_allclose(one, np.tensordot(w, S.shapes, 1), atol=1e-14)
    # a linear combination is the affine one of the normalised weights, scaled (Eq. 5.8)
    np.testing.assert_allclose(S.combine(2 * w), 2 * one, atol=1e-14)
    assert S.combine(np.stack([w, 2 * w])).shape == (2, 12, 2)
    # the unit weights give the basis shapes themselves
    for i in range(4):
        np.testing.assert_array_equal(S.combine(np.eye(4)[i]), S.shapes[i])


def test_convex_combinations_stay_in_the_hull_of_corresponding_vertices():
    S = ShapeSpace(random_shapes(5, 3, 8))
    w = np.random.default_rng(0).dirichlet(np.ones(3), size=50)
    out = S.combine(w)
    lo, hi = S.shapes.min(axis=0), S.shapes.max(axis=0)
    assert (out >= lo - 1e-12).all() and (out <= hi + 1e-12).all()


def test_combine_writes_into_out_without_temporaries():
    S = ShapeSpace(random_shapes(1))
    w = np.random.default_rng(2).dirichlet(np.ones(4), size=7)
    out = np.empty((7, 12, 2))
    assert S.combine(w, out=out) is out
    np.testing.assert_allclose(out, S.combine(w))


def test_morphing_vectors_from_a_zero_element_shape_add_up_like_the_fingers():
    """Thesis 5.5.2: sparse vectors of disjoint vertices add, which a convex combination cannot."""
    neutral = circle(12)
    bent = []
    for part in (slice(0, 3), slice(4, 7), slice(8, 11)):
        s = neutral.copy()
        s[part] *= 0.5
        bent.append(s)
    S = ShapeSpace([neutral, *bent])
    np.testing.assert_array_equal(S.add_vectors([0, 0, 0]), neutral)
    v = S.vectors()
    assert v.shape == (3, 12, 2)
    assert (np.abs(v).sum(axis=2) > 0).sum(axis=1).tolist() == [3, 3, 3]
    both = S.add_vectors([1, 1, 0])
    expected = neutral.copy()
    expected[0:3] *= 0.5
    expected[4:7] *= 0.5
    np.testing.assert_allclose(both, expected, atol=1e-15)
    # out of the convex hull: its projection needs weights summing past one
    w = S.project(both)
    np.testing.assert_allclose(w, [-1, 1, 1, 0], atol=1e-12)
    # another zero element: the same affine space
    np.testing.assert_allclose(S.add_vectors([1, 0, 0], zero=1), S.shapes[0], atol=1e-15)


# -- the morph dot product (5.3.3) -------------------------------------------------------------
@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), a=st.floats(-3, 3), b=st.floats(-3, 3))
def test_morph_dot_is_an_inner_product(seed, a, b):
    u, v, w = random_shapes(seed, 3, 9, 3)
    assert morph_dot(u, v) == pytest.approx(morph_dot(v, u))
    assert morph_dot(a * u + b * v, w) == pytest.approx(a * morph_dot(u, w) + b * morph_dot(v, w),
                                                        abs=1e-9)
    assert morph_dot(u, u) > 0
    assert morph_norm(u) == pytest.approx(np.linalg.norm(u.ravel()))
    # the distance is a metric: zero only for equal shapes, triangle inequality
    assert morph_distance(u, u) == 0
    assert morph_distance(u, w) <= morph_distance(u, v) + morph_distance(v, w) + 1e-12


def test_distance_sees_positions_only():
    """Thesis 5.3.3: a translated (or scaled) copy is far, though the same shape."""
    s = square()
    S = ShapeSpace([s, s + [3.0, 4.0]])
    assert S.distance(s, s + [3.0, 4.0]) == pytest.approx(5.0 * np.sqrt(4))


def test_gram_matrix_holds_all_dot_products():
    g = random_shapes(7, 3)
    G = gram_matrix(g)
    for i in range(3):
        for j in range(3):
            assert G[i, j] == pytest.approx(morph_dot(g[i], g[j]))


# -- projection and dependence (5.3.4, 5.5.3) ---------------------------------------------------
def test_dependent_set_the_thesis_example():
    """Figure 5.7: B3 = B0 + (B1 - B0) + (B2 - B0) makes the Gram matrix singular."""
    b0, b1, b2 = random_shapes(11, 3, 10)
    b3 = b0 + (b1 - b0) + (b2 - b0)
    S = ShapeSpace([b0, b1, b2, b3])
    assert not S.is_independent and S.basis.tolist() == [0, 1, 2] and S.dimension == 2
    G = gram_matrix(S.vectors())
    assert abs(np.linalg.det(G)) < 1e-9 * np.prod(np.diag(G))
    p = S.projection(b3)
    np.testing.assert_allclose(p.weights, [-1, 1, 1, 0], atol=1e-12)  # lambda_1 = lambda_2 = 1
    assert p.error < 1e-12 and p.basis.tolist() == [0, 1, 2]
    # the other choice: drop B1, and B1 = B0 - (B2 - B0) + (B3 - B0)
    assert S.independent([0, 2, 3, 1]).tolist() == [0, 2, 3]
    np.testing.assert_allclose(S.project(b1, basis=[0, 2, 3]), [1, 0, -1, 1], atol=1e-12)


def test_independent_indices_keeps_the_first_of_parallel_vectors():
    v = random_shapes(2, 2, 5)
    vectors = np.stack([v[0], 2 * v[0], v[1], v[0] - 3 * v[1]])
    assert independent_indices(vectors).tolist() == [0, 2]
    with pytest.raises(InvalidOptionError):
        independent_indices(vectors, tolerance=0)


def test_projection_onto_a_line_of_fish_like_shapes():
    """Thesis 5.5.3: five basis shapes, combinations of them projected on span(B1, B5)."""
    base = random_shapes(21, 5, 16)
    S = ShapeSpace(base)
    rng = np.random.default_rng(3)
    w = rng.dirichlet(np.ones(5), size=5)
    w[0], w[4] = [1, 0, 0, 0, 0], [0, 0, 0, 0, 1]
    shapes = S.combine(w)
    p = S.projection(shapes, basis=[0, 4])
    assert p.weights.shape == (5, 5)
    assert np.all(p.weights[:, 1:4] == 0)
    np.testing.assert_allclose(p.weights.sum(axis=1), 1, atol=1e-12)
    assert p.error[0] < 1e-12 and p.error[4] < 1e-12  # M1, M5 are exact
    assert (p.error[1:4] > 1e-3).all()
    # orthogonal: the residual is perpendicular to the subspace's morphing vector
    g = base[4] - base[0]
    np.testing.assert_allclose(morph_dot(shapes - p.shape, g), 0, atol=1e-9)
    # and closest: no other point of the line is nearer
    for i in range(1, 4):
        ts = np.linspace(-1, 2, 301)
        line = base[0][None] + ts[:, None, None] * g[None]
        assert p.error[i] <= morph_distance(line, shapes[i]).min() + 1e-12


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), k=st.integers(2, 6))
def test_projection_is_idempotent_and_its_residual_orthogonal(seed, k):
    S = ShapeSpace(random_shapes(seed, k, 7, 3))
    other = random_shapes(seed + 1, 1, 7, 3)[0]
    p = S.projection(other)
    again = S.projection(p.shape)
    np.testing.assert_allclose(again.weights, p.weights, atol=1e-10)
    assert again.error < 1e-10
    np.testing.assert_allclose(morph_dot(other - p.shape, S.vectors()), 0, atol=1e-9)


def test_inverse_morphing_function_of_a_morph():
    """Thesis 5.3.4: projecting on (A, B) gives the transition parameter of a shape between them."""
    import growmorph

    m = growmorph.morph(square(s=4), star(7, 1, 3), method="linear")
    S = ShapeSpace.from_morph(m, 5)
    assert S.dimension == 1  # the frames of a linear morph lie on one line
    w = S.project(m.at(0.3), basis=[0, 4])
    np.testing.assert_allclose(w, [0.7, 0, 0, 0, 0.3], atol=1e-12)


# -- inputs ------------------------------------------------------------------------------------
def test_rings_of_different_counts_are_resampled_and_caller_arrays_kept():
    a, b = square(s=4), circle(50, 2)
    a0, b0 = a.copy(), b.copy()
    S = ShapeSpace([a, b], vertices=64)
    assert S.shapes.shape == (2, 64, 2) and S.rings == ((0, 64),)
    np.testing.assert_array_equal(a, a0)
    np.testing.assert_array_equal(b, b0)
    with pytest.raises(ValueError):
        S.shapes[0, 0, 0] = 1.0  # read-only
    auto = ShapeSpace([a, b])  # no count: the largest one
    assert auto.shapes.shape == (2, 50, 2)


def test_new_ring_of_another_count_is_conformed_before_projection():
    shapes = [star(6, 0.5, 1.0, phase=p) for p in (0.0, 0.1, 0.2)]
    S = ShapeSpace(shapes, vertices=120)
    new = star(6, 0.5, 1.0, phase=0.05)
    assert S.conform(new).shape == (120, 2)
    p = S.projection(new)
    assert p.weights.shape == (3,) and p.weights.sum() == pytest.approx(1.0)
    assert p.error < S.distance(S.shapes[0], S.shapes[2])


def test_meshes_share_their_faces():
    from ..conftest import grid_mesh

    V, F = grid_mesh(3)
    bumps = [V + [0, 0, h] * np.sin(np.pi * V[:, :1]) for h in (0.0, 0.5, 1.0)]
    S = ShapeSpace([(v, F) for v in bumps])
    np.testing.assert_array_equal(S.faces, F)
    assert S.rings is None and S.shapes.shape == (3, len(V), 3)
    assert S.dimension == 1
    np.testing.assert_allclose(S.project(S.combine([0.5, 0.25, 0.25]), basis=[0, 2]),
                               [0.625, 0, 0.375], atol=1e-12)
    with pytest.raises(InvalidShapeError, match="connectivity"):
        ShapeSpace([(V, F), (V, F[::-1])])
    with pytest.raises(InvalidOptionError):
        ShapeSpace([(V, F), (V, F)], vertices=10)
    stack = ShapeSpace(np.stack(bumps), faces=F)
    np.testing.assert_array_equal(stack.faces, F)


def test_a_supermesh_of_several_meshes_is_taken_with_its_frames():
    from types import SimpleNamespace

    from ..conftest import grid_mesh

    V, F = grid_mesh(2)
    frames = np.stack([V, V * 2, V + [0, 0, 1]])
    S = ShapeSpace(SimpleNamespace(frames=frames, faces=F, uv=V[:, :2]))
    np.testing.assert_array_equal(S.shapes, frames)
    np.testing.assert_array_equal(S.faces, F)


def test_a_mesh_morph_gives_isomorphic_frames():
    import mesh3d

    from ..conftest import delaunay_disc

    a, b = delaunay_disc(1), delaunay_disc(2)
    m = mesh3d.morph(a, b)
    S = ShapeSpace.from_morph(m, 4)
    np.testing.assert_array_equal(S.faces, m.faces)
    assert S.shapes.shape == (4, m.n_vertices, 3)
    np.testing.assert_allclose(S.project(m.at(0.5), basis=[0, 3]), [0.5, 0, 0, 0.5], atol=1e-9)


@pytest.mark.parametrize("w, match", [([1, 0], r"\(3,\)"), ([[np.nan, 0, 1]], "finite")])
def test_bad_weights_say_what_was_expected(w, match):
    S = ShapeSpace(random_shapes(0, 3))
    with pytest.raises(InvalidOptionError, match=match):
        S.combine(w)


def test_bad_inputs_say_what_was_expected():
    with pytest.raises(InvalidShapeError, match="at least one"):
        ShapeSpace([])
    with pytest.raises(InvalidShapeError, match=r"\(N, D\)"):
        ShapeSpace([[1.0, 2.0], [3.0, 4.0]])
    S = ShapeSpace(random_shapes(0, 3))
    with pytest.raises(InvalidShapeError, match="shape of this space"):
        S.project(np.zeros((5, 3)))
    with pytest.raises(InvalidOptionError, match="shape index"):
        S.project(S.shapes[0], basis=[0, 7])
    with pytest.raises(InvalidOptionError, match="zero"):
        S.add_vectors([1, 1], zero=3)
