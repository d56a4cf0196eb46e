"""Disc parametrisation: the unit circle by arc length, one-to-one interiors."""

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from growmorph.errors import InvalidOptionError
from mesh3d.errors import InvalidMeshError, ParametrizationError
from mesh3d.mesh import check_disc
from mesh3d.parametrization import align_boundaries, boundary_fractions, flipped_faces, parametrize
from mesh3d.predicates import orient2d

from ..conftest import delaunay_disc as shared_disc


def delaunay_disc(seed, n_boundary=12, n_inner=40, height=0.5):
    """A random Delaunay disc in the plane, lifted to a height field without the seed's phase."""
    return shared_disc(seed, n_boundary, n_inner, height,
                       heights=lambda p, s, h: h * np.sin(3 * p[:, 0]) * np.cos(2 * p[:, 1]))


def cap(subdivisions=3, z=0.3):
    s = trimesh.creation.icosphere(subdivisions)
    keep = np.nonzero(s.triangles_center[:, 2] < z)[0]
    return s.submesh([keep], append=True)


#: A star whose cotangent weights fold it (found by a random search).
FOLDING_STAR = ([[0.5, 0, 0], [0, 1, 0], [-0.5, 0, 0], [0, -1, 0], [-0.63, -0.64, 0.44]],
                [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])


@pytest.mark.parametrize("weights", ["mean-value", "tutte"])
def test_boundary_on_the_unit_circle_by_arc_length(weights):
    m = cap()
    d = check_disc(m)
    uv = parametrize(m, weights=weights)
    b = uv[d.boundary]
    np.testing.assert_allclose(np.hypot(b[:, 0], b[:, 1]), 1.0, atol=1e-14)
    ang = np.unwrap(np.arctan2(b[:, 1], b[:, 0]))
    ang = ang - ang[0]
    np.testing.assert_allclose(ang / (2 * np.pi), boundary_fractions(d.vertices, d.boundary),
                               atol=1e-12)
    assert ang[0] == 0 and (np.diff(ang) > 0).all()  # counter-clockwise from angle 0
    assert len(flipped_faces(uv, d.faces)) == 0


def test_tutte_puts_each_interior_vertex_at_its_neighbours_mean():
    m = cap(2)
    d = check_disc(m)
    uv = parametrize(m, weights="tutte")
    inner = np.setdiff1d(np.arange(len(uv)), d.boundary)
    nb = m.vertex_neighbors
    for i in inner[:50]:
        np.testing.assert_allclose(uv[i], uv[nb[i]].mean(axis=0), atol=1e-12)


@pytest.mark.parametrize("weights", ["mean-value", "harmonic"])
def test_linear_precision_on_planar_meshes(weights):
    """Mean-value and cotangent weights reproduce an affine map of a planar mesh."""
    V, F = delaunay_disc(3, height=0.0)
    d = check_disc(V, F)
    affine = np.array([[0.7, 0.2], [-0.1, 0.5]])
    want = V[:, :2] @ affine.T + [0.1, -0.2]
    uv = parametrize(V, F, weights, boundary_uv=want[d.boundary])
    np.testing.assert_allclose(uv, want, atol=1e-12)
    if weights == "mean-value":  # Tutte weights do not have linear precision
        tutte = parametrize(V, F, "tutte", boundary_uv=want[d.boundary])
        assert np.abs(tutte - want).max() > 1e-3


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), weights=st.sampled_from(["mean-value", "tutte"]))
def test_convex_weights_never_fold_a_random_disc(seed, weights):
    V, F = delaunay_disc(seed, height=2.0)
    uv = parametrize(V, F, weights)
    s = orient2d(uv[F[:, 0]], uv[F[:, 1]], uv[F[:, 2]])
    assert (s > 0).all()
    # one-to-one: the triangles' areas add up to the boundary polygon's
    q = uv[F]
    area = 0.5 * ((q[:, 1, 0] - q[:, 0, 0]) * (q[:, 2, 1] - q[:, 0, 1])
                  - (q[:, 1, 1] - q[:, 0, 1]) * (q[:, 2, 0] - q[:, 0, 0]))
    b = uv[check_disc(V, F).boundary]
    poly = 0.5 * np.sum(b[:, 0] * np.roll(b[:, 1], -1) - np.roll(b[:, 0], -1) * b[:, 1])
    assert area.sum() == pytest.approx(poly, rel=1e-12)


def test_harmonic_folds_are_reported_with_the_face():
    with pytest.raises(ParametrizationError, match="face 2 is flipped") as info:
        parametrize(*FOLDING_STAR, weights="harmonic")
    assert "mean-value" in str(info.value)
    uv = parametrize(*FOLDING_STAR)  # mean-value weights do not fold it
    assert len(flipped_faces(uv, np.array(FOLDING_STAR[1]))) == 0


def test_options_are_checked():
    V, F = delaunay_disc(1)
    with pytest.raises(InvalidOptionError, match="weights"):
        parametrize(V, F, "cotan")
    n = len(check_disc(V, F).boundary)
    square_ish = np.column_stack([np.cos(np.linspace(0, 2 * np.pi, n, endpoint=False)),
                                  np.sin(np.linspace(0, 2 * np.pi, n, endpoint=False))])
    with pytest.raises(InvalidOptionError, match="strictly convex"):
        parametrize(V, F, boundary_uv=square_ish[::-1])
    with pytest.raises(InvalidOptionError, match=rf"\({n}, 2\)"):
        parametrize(V, F, boundary_uv=square_ish[:-1])
    with pytest.raises(InvalidMeshError, match="closed surface"):
        parametrize(trimesh.creation.icosphere(1))


def test_never_changes_the_callers_arrays():
    V, F = delaunay_disc(2)
    V0, F0 = V.copy(), F.copy()
    parametrize(V, F)
    np.testing.assert_array_equal(V, V0)
    np.testing.assert_array_equal(F, F0)


def _reindexed(V, F, shift):
    """The same mesh with vertex indices rotated, so its loop starts elsewhere."""
    n = len(V)
    perm = (np.arange(n) + shift) % n  # new index of old vertex i
    V2 = np.empty_like(V)
    V2[perm] = V
    return V2, perm[F]


def test_alignment_of_identical_and_reindexed_meshes():
    V, F = delaunay_disc(5)
    a = check_disc(V, F)
    assert align_boundaries(a, a) == 0.0
    b = check_disc(*_reindexed(V, F, 7))
    off = align_boundaries(a, b)
    # the target's first boundary vertex is the source vertex at fraction f: it must go there
    first_old = (b.boundary[0] - 7) % len(V)
    fa = boundary_fractions(a.vertices, a.boundary)
    want = fa[np.nonzero(a.boundary == first_old)[0][0]]
    assert abs((off - want + 0.5) % 1.0 - 0.5) < 1.5 / 1024
    exact = align_boundaries(a, b, anchor=(first_old, b.boundary[0]))
    assert exact == pytest.approx(want, abs=1e-15)


def test_anchor_must_be_on_the_boundaries():
    V, F = delaunay_disc(5)
    a = check_disc(V, F)
    inner = np.setdiff1d(np.arange(len(V)), a.boundary)[0]
    with pytest.raises(InvalidOptionError, match="not on the target's boundary"):
        align_boundaries(a, a, anchor=(a.boundary[0], inner))
    with pytest.raises(InvalidOptionError, match="anchor"):
        align_boundaries(a, a, anchor="left")


def test_alignment_of_a_symmetric_disc_with_itself_is_no_rotation():
    n = 8
    a = 2 * np.pi * np.arange(n) / n
    V = np.vstack([np.column_stack([np.cos(a), np.sin(a), np.zeros(n)]), [[0, 0, 0.5]]])
    F = [[k, (k + 1) % n, n] for k in range(n)]
    d = check_disc(V, F)
    assert align_boundaries(d, d) == 0.0
