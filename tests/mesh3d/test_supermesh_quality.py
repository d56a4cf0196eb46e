"""Supermesh quality (thesis 4.4): PN point insertion, auxiliary edge flips, feature edges."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from growmorph.errors import InvalidOptionError
from mesh3d.edge_flips import flip_auxiliary_edges, min_angles
from mesh3d.feature_edges import dihedral_angles, drop_artificial_vertices, keep_feature_edges
from mesh3d.mesh import boundary_loop, euler_characteristic
from mesh3d.mesh_morph import morph
from mesh3d.overlay import supermesh
from mesh3d.pn_triangles import input_vertex_normals, pn_control_points, pn_points
from mesh3d.predicates import orient2d
from mesh3d.samples import terrain_disc

from ..conftest import delaunay_disc


def areas3(P, F):
    return 0.5 * np.linalg.norm(np.cross(P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]]), axis=1)


def assert_tiles(points, faces, fmap, V, F):
    """The faces mapped to each input face sum to its area (relative 1e-9)."""
    got = np.bincount(fmap, weights=areas3(points, faces), minlength=len(F))
    np.testing.assert_allclose(got, areas3(V, F), rtol=1e-9, atol=0)


def assert_valid_domain(sm):
    q = sm.uv[sm.faces]
    assert (orient2d(q[:, 0], q[:, 1], q[:, 2]) > 0).all(), "a flipped or flat face in the domain"
    assert euler_characteristic(sm.faces) == 1
    boundary_loop(sm.faces)  # one loop
    assert np.array_equal(np.unique(sm.faces), np.arange(len(sm.uv)))


def interior_half_edges(sm):
    """Every interior supermesh edge once: (key, half-edge h, its two faces a and b).

    ``key = min * n + max`` of its vertices; ``h`` indexes the flat corners
    (edge ``u[h] -> w[h]``).
    """
    f = sm.faces
    n = len(sm.uv)
    u, w = f.ravel(), np.roll(f, -1, axis=1).ravel()
    key = np.minimum(u, w) * n + np.maximum(u, w)
    order = np.argsort(key, kind="stable")
    same = np.nonzero(key[order][1:] == key[order][:-1])[0]
    return key[order][same], order[same], order[same] // 3, order[same + 1] // 3, u, w


def input_edge_pieces(sm):
    """Supermesh edges on an input edge: the faces on their two sides differ in a face map."""
    key, _, a, b, _, _ = interior_half_edges(sm)
    on = (sm.source_face[a] != sm.source_face[b]) | (sm.target_face[a] != sm.target_face[b])
    return set(key[on].tolist())


def edge_length_on(sm, fmap, points):
    """Total length of the supermesh edges between faces with different ``fmap``."""
    _, h, a, b, u, w = interior_half_edges(sm)
    on = fmap[a] != fmap[b]
    return np.linalg.norm(points[u[h[on]]] - points[w[h[on]]], axis=1).sum()


def interior_edge_length(V, F):
    from mesh3d.mesh import unique_edges

    e, eoh = unique_edges(F)
    inner = np.bincount(eoh.ravel(), minlength=len(e)) == 2
    return np.linalg.norm(V[e[inner, 0]] - V[e[inner, 1]], axis=1).sum()


def pair(seed_a, seed_b):
    return (delaunay_disc(seed_a, n_boundary=10 + seed_a % 7, n_inner=30),
            delaunay_disc(seed_b, n_boundary=10 + seed_b % 5, n_inner=45))


# --- PN triangles ------------------------------------------------------------------------

def test_pn_patch_of_a_sphere_octant_is_nearer_the_sphere_than_the_flat_face():
    P = np.eye(3)[None]  # the octant triangle of the unit sphere, normals = positions
    bary = np.array([[1 / 3, 1 / 3, 1 / 3], [0.5, 0.5, 0.0], [0.2, 0.3, 0.5]])
    flat = bary @ P[0]
    curved = pn_points(np.repeat(P, 3, axis=0), np.repeat(P, 3, axis=0), bary)
    r_flat = np.linalg.norm(flat, axis=1)
    r_pn = np.linalg.norm(curved, axis=1)
    assert (np.abs(r_pn - 1) < 0.6 * np.abs(r_flat - 1)).all()  # a 90-degree patch: far off
    # the edge midpoint by hand: b = (P0 + P1) / 8 + 3 (b210 + b120) / 8 with
    # b210 = (2 P0 + P1 - ((P1 - P0) . N0) N0) / 3 = (3 P0 + P1) / 3 for N0 = P0
    b210 = (3 * P[0, 0] + P[0, 1]) / 3
    b120 = (3 * P[0, 1] + P[0, 0]) / 3
    np.testing.assert_allclose(curved[1], (P[0, 0] + P[0, 1]) / 8 + 3 * (b210 + b120) / 8,
                               atol=1e-15)


def test_pn_control_points_of_parallel_normals_are_the_flat_face():
    rng = np.random.default_rng(3)
    P = rng.normal(size=(5, 3, 3))
    n = np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0])
    n /= np.linalg.norm(n, axis=1)[:, None]
    N = np.repeat(n[:, None], 3, axis=1)
    b = pn_control_points(P, N)
    for (i, j, k), c in b.items():
        np.testing.assert_allclose(c, (i * P[:, 0] + j * P[:, 1] + k * P[:, 2]) / 3, atol=1e-12)
    bary = rng.dirichlet([1, 1, 1], size=5)
    np.testing.assert_allclose(pn_points(P, N, bary), np.einsum("kc,kcd->kd", bary, P),
                               atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(0.0, 1.0))
def test_pn_edge_curves_agree_across_an_edge(seed, s):
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(4, 3))
    nrm = rng.normal(size=(4, 3))
    nrm /= np.linalg.norm(nrm, axis=1)[:, None]
    # faces (0, 1, 2) and (1, 0, 3) share edge 0-1, listed in opposite orders
    P = p[[[0, 1, 2], [1, 0, 3]]]
    N = nrm[[[0, 1, 2], [1, 0, 3]]]
    got = pn_points(P, N, np.array([[1 - s, s, 0.0], [s, 1 - s, 0.0]]))
    np.testing.assert_allclose(got[0], got[1], atol=1e-12)
    corners = pn_points(np.repeat(P[:1], 3, axis=0), np.repeat(N[:1], 3, axis=0), np.eye(3))
    np.testing.assert_array_equal(corners, P[0])


def test_input_vertex_normals_are_unit_and_point_up_on_a_terrain():
    V, F = terrain_disc(n=10)
    N = input_vertex_normals((V, F), V, F)
    np.testing.assert_allclose(np.linalg.norm(N, axis=1), 1.0, atol=1e-12)
    assert (N[:, 2] > 0).all()


def test_morph_on_pn_triangles_keeps_input_vertices_and_lies_on_the_patches():
    A, B = pair(5, 6)
    flat = morph(A, B)
    m = morph(A, B, pn_triangles=True)
    assert len(m.faces) == len(flat.faces) and m.meta["exact"] == ()
    sm = m.supermesh
    for (V, F), pts, flat_pts, vf, vb, iv in (
            (A, m.at(0), flat.at(0), sm.vertex_source_face, sm.vertex_source_bary,
             m.meta["source_vertex"]),
            (B, m.at(1), flat.at(1), sm.vertex_target_face, sm.vertex_target_bary,
             m.meta["target_vertex"])):
        np.testing.assert_array_equal(pts[iv >= 0], V[iv[iv >= 0]])  # input vertices stay
        N = input_vertex_normals((V, F), V, F)
        np.testing.assert_allclose(pts, pn_points(V[F[vf]], N[F[vf]], vb), atol=1e-12)
        moved = np.linalg.norm(pts - flat_pts, axis=1)
        assert moved[iv < 0].max() > 1e-4  # new vertices leave the flat faces


def test_pn_triangles_of_flat_meshes_change_nothing():
    def flat(p, seed, h):
        return np.zeros(len(p))

    A = delaunay_disc(1, heights=flat)
    B = delaunay_disc(2, n_inner=50, heights=flat)
    np.testing.assert_allclose(morph(A, B, pn_triangles=True).at(0), morph(A, B).at(0),
                               atol=1e-15)


# --- flips of auxiliary edges --------------------------------------------------------------

def combined_min_angle(sm):
    return np.minimum(min_angles(sm.source_points, sm.faces),
                      min_angles(sm.target_points, sm.faces))


@settings(max_examples=15, deadline=None)
@given(seed_a=st.integers(0, 10_000), seed_b=st.integers(0, 10_000))
def test_flips_keep_the_tiling_and_every_input_edge(seed_a, seed_b):
    A, B = pair(seed_a, seed_b)
    sm = supermesh(A, B)
    out, rep = flip_auxiliary_edges(sm)
    assert len(out.faces) == len(sm.faces) and rep.flips <= rep.auxiliary * rep.rounds
    np.testing.assert_array_equal(out.source_face, sm.source_face)
    np.testing.assert_array_equal(out.target_face, sm.target_face)
    assert_valid_domain(out)
    assert_tiles(out.source_points, out.faces, out.source_face, *A)
    assert_tiles(out.target_points, out.faces, out.target_face, *B)
    assert input_edge_pieces(out) == input_edge_pieces(sm)
    # the corners' barycentric coordinates still give the corners
    for cb, fmap, (V, F), pts in ((out.corner_source_bary, out.source_face, A, out.source_points),
                                  (out.corner_target_bary, out.target_face, B, out.target_points)):
        np.testing.assert_allclose(np.einsum("mjk,mkd->mjd", cb, V[F[fmap]]), pts[out.faces],
                                   atol=1e-12)
    before, after = combined_min_angle(sm), combined_min_angle(out)
    assert after.min() >= before.min() - 1e-12
    assert np.sort(after)[: len(after) // 10].sum() >= np.sort(before)[: len(before) // 10].sum()


def test_flips_raise_small_angles_on_a_terrain_pair():
    A, B = terrain_disc(n=14), terrain_disc("topobathy.npz", 13)
    sm = supermesh(A, B)
    out, rep = flip_auxiliary_edges(sm)
    assert rep.flips > 0 and rep.auxiliary > 0
    before, after = combined_min_angle(sm), combined_min_angle(out)
    assert np.quantile(after, 0.05) > np.quantile(before, 0.05)
    m = morph(A, B, flip_edges=True)
    np.testing.assert_array_equal(m.faces, out.faces)
    assert m.meta["flips"] == rep


def test_identical_meshes_have_no_auxiliary_edges():
    A = delaunay_disc(4)
    out, rep = flip_auxiliary_edges(supermesh(A, A))
    assert rep == (0, 0, 0)


def test_fixed_edges_are_not_flipped():
    A, B = terrain_disc(n=14), terrain_disc("topobathy.npz", 13)
    sm = supermesh(A, B)
    e = np.concatenate([sm.faces[:, [0, 1]], sm.faces[:, [1, 2]], sm.faces[:, [2, 0]]])
    out, rep = flip_auxiliary_edges(sm, fixed=e)
    assert rep.flips == 0 and rep.auxiliary == 0
    np.testing.assert_array_equal(out.faces, sm.faces)


# --- feature edges ---------------------------------------------------------------------------

def test_dihedral_angles():
    N = np.array([[0, 0, 1.0], [0, 1, 0], [0, 0, 1], [0, 0, -1]])
    np.testing.assert_allclose(dihedral_angles(N, [0, 0, 0], [1, 2, 3]), [90, 0, 180])


@settings(max_examples=15, deadline=None)
@given(seed_a=st.integers(0, 10_000), seed_b=st.integers(0, 10_000),
       angle=st.sampled_from([2.0, 10.0, 30.0]))
def test_feature_edges_keep_the_source_exact(seed_a, seed_b, angle):
    A, B = pair(seed_a, seed_b)
    sm = supermesh(A, B)
    out, rep = keep_feature_edges(sm, A, B, angle, "target")
    assert_valid_domain(out)
    assert len(out.faces) == len(sm.faces) - 2 * rep.removed  # every removal is interior
    assert_tiles(out.source_points, out.faces, out.source_face, *A)
    # every source edge is still there: the pieces between different source faces add up
    # to the source's interior edges, length for length
    np.testing.assert_allclose(edge_length_on(out, out.source_face, out.source_points),
                               interior_edge_length(*A), rtol=1e-9)
    # kept vertices are where they were on both inputs; every source vertex is kept
    np.testing.assert_array_equal(out.target_points, sm.target_points[rep.vertices])
    np.testing.assert_array_equal(out.source_points, sm.source_points[rep.vertices])
    assert (out.source_vertex >= 0).sum() == len(A[0])


def test_feature_angle_zero_keeps_every_edge_of_curved_meshes():
    A, B = pair(7, 8)
    sm = supermesh(A, B)
    out, rep = keep_feature_edges(sm, A, B, 0.0, "both")
    # no input edge is flat, so only the vertices on no input edge go
    clean, rem = drop_artificial_vertices(sm, A[1], B[1])
    assert rep.removed == rem.removed > 0 and rep.kept_vertices == rem.stuck == 0
    np.testing.assert_array_equal(out.faces, clean.faces)
    np.testing.assert_array_equal(out.source_face, clean.source_face)


@settings(max_examples=15, deadline=None)
@given(seed_a=st.integers(0, 10_000), seed_b=st.integers(0, 10_000))
def test_dropping_artificial_vertices_keeps_everything_exact(seed_a, seed_b):
    A, B = pair(seed_a, seed_b)
    sm = supermesh(A, B)
    out, rem = drop_artificial_vertices(sm, A[1], B[1])
    assert len(out.faces) == len(sm.faces) - 2 * rem.removed
    assert_valid_domain(out)
    for fmap, pts, (V, F) in ((out.source_face, out.source_points, A),
                              (out.target_face, out.target_points, B)):
        assert_tiles(pts, out.faces, fmap, V, F)
        np.testing.assert_allclose(edge_length_on(out, fmap, pts), interior_edge_length(V, F),
                                   rtol=1e-9)
    # the removed vertices are in neither input; the input vertices all stay
    gone = np.setdiff1d(np.arange(len(sm.uv)), rem.vertices)
    assert ((sm.source_vertex[gone] < 0) & (sm.target_vertex[gone] < 0)).all()
    assert (out.source_vertex >= 0).sum() == len(A[0])
    assert (out.target_vertex >= 0).sum() == len(B[0])
    assert out.n_crossings <= sm.n_crossings
    # corners' barycentric coordinates still give the corners
    for cb, fmap, (V, F), pts in ((out.corner_source_bary, out.source_face, A, out.source_points),
                                  (out.corner_target_bary, out.target_face, B, out.target_points)):
        np.testing.assert_allclose(np.einsum("mjk,mkd->mjd", cb, V[F[fmap]]), pts[out.faces],
                                   atol=1e-12)


def test_flat_target_leaves_the_source_mesh():
    """A flat target with the same boundary: none of its edges is a feature, so the
    supermesh is the source mesh, vertex for vertex and face for face."""
    def bowl(p, seed, h):
        return h * (1 - (p * p).sum(axis=1)) * np.cos(3 * p[:, 0] + seed)

    def flat(p, seed, h):
        return np.zeros(len(p))

    A = delaunay_disc(3, n_boundary=16, n_inner=40, jitter=0, heights=bowl)
    B = delaunay_disc(3, n_boundary=16, n_inner=25, jitter=0, heights=flat)
    np.testing.assert_allclose(A[0][:16], B[0][:16], atol=1e-15)  # one boundary
    sm = supermesh(A, B)
    assert len(sm.faces) > len(A[1])
    out, rep = keep_feature_edges(sm, A, B, 1.0, "target")
    assert rep.kept_vertices == 0 and rep.feature_target == 0
    assert len(out.uv) == len(A[0]) and len(out.faces) == len(A[1])
    got = {tuple(sorted(f)) for f in out.source_vertex[out.faces].tolist()}
    assert got == {tuple(sorted(f)) for f in A[1].tolist()}
    assert_tiles(out.source_points, out.faces, out.source_face, *A)


def test_feature_edges_on_both_remove_more():
    A, B = terrain_disc(n=16), terrain_disc("topobathy.npz", 15)
    sm = supermesh(A, B)
    one, r1 = keep_feature_edges(sm, A, B, 10.0, "target")
    both, r2 = keep_feature_edges(sm, A, B, 10.0, "both")
    assert len(both.faces) < len(one.faces) < len(sm.faces)
    assert_valid_domain(both)
    # the kept vertices keep their exact places; the face maps are faces of the inputs
    assert both.source_face.max() < len(A[1]) and both.target_face.max() < len(B[1])
    m = morph(A, B, feature_angle=10.0, approximate="both", flip_edges=True)
    assert len(m.faces) == len(both.faces) and m.meta["exact"] == ()
    assert m.meta["adaptive"].removed == r2.removed


def test_feature_angle_is_checked():
    A, B = pair(1, 2)
    sm = supermesh(A, B)
    for bad in (-1, "steep", float("nan")):
        with pytest.raises(InvalidOptionError, match="feature_angle"):
            keep_feature_edges(sm, A, B, bad)
    with pytest.raises(InvalidOptionError, match="approximate"):
        morph(A, B, feature_angle=5, approximate="source")


def test_attributes_follow_the_reduced_supermesh():
    A, B = terrain_disc(n=12), terrain_disc("topobathy.npz", 11)
    height = (A[0][:, 2], B[0][:, 2])
    material = (np.arange(len(A[1])) % 3, np.arange(len(B[1])) % 5)
    m = morph(A, B, feature_angle=10.0, approximate="both", flip_edges=True,
              corner_attributes={"height": height}, face_attributes={"material": material})
    at0, at1 = m.attributes(0.0), m.attributes(1.0)
    assert at0["height"].shape == (len(m.faces), 3)
    assert at0["material"].shape == (len(m.faces),) and at1["material"].max() < 5
    # per-vertex heights interpolated at the corners come back close to the corners' heights
    # (exactly where a face still lies in one input face)
    for got, P in ((at0["height"], m.at(0)), (at1["height"], m.at(1))):
        assert np.abs(got - P[m.faces][:, :, 2]).max() < 0.05
