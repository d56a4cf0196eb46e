"""The supermesh: exact overlay of two triangulations, tiling both inputs."""

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import Delaunay

from mesh3d.errors import InvalidMeshError, OverlayError
from mesh3d.mesh import boundary_loop, check_disc, euler_characteristic, unique_edges
from mesh3d.overlay import overlay_triangulations, supermesh
from mesh3d.predicates import orient2d, orient2d_xy

from ..conftest import delaunay_disc


def square_grid(n, diagonal="/"):
    """The unit square in n x n cells (n a power of two: exact coordinates)."""
    xs, ys = np.meshgrid(np.arange(n + 1) / n, np.arange(n + 1) / n)
    uv = np.column_stack([xs.ravel(), ys.ravel()])
    F = []
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            b, c, d = a + 1, a + n + 2, a + n + 1
            F += [(a, b, c), (a, c, d)] if diagonal == "/" else [(a, b, d), (b, c, d)]
    return uv, np.array(F, np.int64)


def areas2(uv, F):
    q = uv[F]
    return 0.5 * ((q[:, 1, 0] - q[:, 0, 0]) * (q[:, 2, 1] - q[:, 0, 1])
                  - (q[:, 1, 1] - q[:, 0, 1]) * (q[:, 2, 0] - q[:, 0, 0]))


def areas3(P, F):
    return 0.5 * np.linalg.norm(np.cross(P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]]), axis=1)


def assert_disc_topology(faces, n_vertices):
    """Manifold, consistently oriented, one boundary loop, Euler characteristic 1, all used."""
    he = np.stack([faces, np.roll(faces, -1, axis=1)], axis=2).reshape(-1, 2)
    assert len(np.unique(he, axis=0)) == len(he)  # each directed edge once: oriented, manifold
    assert np.array_equal(np.unique(faces), np.arange(n_vertices))
    boundary_loop(faces)  # raises unless one loop holds every boundary edge
    assert euler_characteristic(faces) == 1


def assert_overlay(ov, uv_a, F_a, uv_b, F_b):
    """Invariants of an overlay with exact input coordinates."""
    F_a, F_b = np.asarray(F_a), np.asarray(F_b)
    s = orient2d(ov.uv[ov.faces[:, 0]], ov.uv[ov.faces[:, 1]], ov.uv[ov.faces[:, 2]])
    assert (s > 0).all(), "a flipped or flat supermesh face"
    d = check_disc(ov.uv, ov.faces)  # manifold, oriented, one boundary loop
    assert euler_characteristic(d.faces) == 1
    for ids, w, fmap, F, uv in ((ov.a_ids, ov.a_weights, ov.face_a, F_a, uv_a),
                                (ov.b_ids, ov.b_weights, ov.face_b, F_b, uv_b)):
        # every corner of a supermesh face lies on the closure of its input face
        cids, cw = ids[ov.faces], w[ov.faces]  # (M, 3 corners, 3 slots)
        on = (cids[:, :, :, None] == F[fmap][:, None, None, :]).any(axis=3)
        assert (on | (cw == 0)).all()
        # and the faces in each input face tile it
        got = np.bincount(fmap, weights=areas2(ov.uv, ov.faces), minlength=len(F))
        np.testing.assert_allclose(got, areas2(uv, F), rtol=1e-12, atol=1e-15)
        # the combination of input vertices is the supermesh vertex
        np.testing.assert_allclose((w[:, :, None] * uv[ids]).sum(axis=1), ov.uv, atol=1e-12)


def test_triangle_against_split_triangle():
    uv_a = np.array([[0, 0], [1, 0], [0, 1.]])
    uv_b = np.array([[0, 0], [1, 0], [0, 1], [0.25, 0.25]])
    F_b = [[0, 1, 3], [1, 2, 3], [2, 0, 3]]
    ov = overlay_triangulations(uv_a, [[0, 1, 2]], uv_b, F_b)
    assert len(ov.uv) == 4 and len(ov.faces) == 3 and len(ov.crossing_edges) == 0
    assert sorted(map(tuple, np.sort(ov.faces, axis=1))) == sorted(map(tuple, np.sort(F_b, 1)))
    assert ov.face_a.tolist() == [0, 0, 0]
    assert ov.b_vertex.tolist() == [0, 1, 2, 3] and ov.a_vertex.tolist() == [0, 1, 2, -1]
    assert_overlay(ov, uv_a, [[0, 1, 2]], uv_b, F_b)
    # and the other way round
    ov = overlay_triangulations(uv_b, F_b, uv_a, [[0, 1, 2]])
    assert len(ov.uv) == 4 and len(ov.faces) == 3
    assert_overlay(ov, uv_b, F_b, uv_a, [[0, 1, 2]])


def test_triangle_against_triangle_split_on_an_edge():
    uv_a = np.array([[0, 0], [1, 0], [0, 1.]])
    uv_b = np.array([[0, 0], [1, 0], [0, 1], [0.5, 0.5]])
    F_b = [[0, 1, 3], [0, 3, 2]]
    ov = overlay_triangulations(uv_a, [[0, 1, 2]], uv_b, F_b)
    assert len(ov.uv) == 4 and len(ov.faces) == 2
    np.testing.assert_array_equal(ov.a_weights[3], [0.5, 0.5, 0.0])  # on the edge (1, 2)
    assert_overlay(ov, uv_a, [[0, 1, 2]], uv_b, F_b)


def test_crossing_diagonals():
    uv, F_a = square_grid(1, "/")
    _, F_b = square_grid(1, "\\")
    ov = overlay_triangulations(uv, F_a, uv, F_b)
    assert len(ov.uv) == 5 and len(ov.faces) == 4 and len(ov.crossing_edges) == 1
    np.testing.assert_array_equal(ov.uv[4], [0.5, 0.5])
    assert_overlay(ov, uv, F_a, uv, F_b)


@pytest.mark.parametrize("n", [2, 4, 8])
def test_grids_with_opposite_diagonals(n):
    uv, F_a = square_grid(n, "/")
    _, F_b = square_grid(n, "\\")
    ov = overlay_triangulations(uv, F_a, uv, F_b)
    # every B edge runs along A edges (grid lines) or crosses one A diagonal at a cell centre
    assert len(ov.crossing_edges) == n * n
    assert len(ov.uv) == (n + 1) ** 2 + n * n and len(ov.faces) == 4 * n * n
    assert_overlay(ov, uv, F_a, uv, F_b)


@pytest.mark.parametrize("diagonal", ["/", "\\"])
def test_a_grid_against_its_refinement(diagonal):
    """Vertices on edges and edges along edges everywhere."""
    uv_a, F_a = square_grid(2, "/")
    uv_b, F_b = square_grid(4, diagonal)
    ov = overlay_triangulations(uv_a, F_a, uv_b, F_b)
    assert_overlay(ov, uv_a, F_a, uv_b, F_b)
    if diagonal == "/":  # the fine grid refines the coarse one: the overlay is the fine grid
        assert len(ov.uv) == len(uv_b) and len(ov.faces) == len(F_b)
        assert len(ov.crossing_edges) == 0


def test_vertex_exactly_on_an_edge_of_the_other():
    uv_b, F_b = square_grid(4, "/")
    # A: the same grid with the midpoint of one diagonal added (splitting its two faces)
    k = 10  # face (a, b, c) with its diagonal (a, c)
    a, b, c = F_b[k]
    d = F_b[k + 1][2]
    uv_a = np.vstack([uv_b, 0.5 * (uv_b[a] + uv_b[c])])
    m = len(uv_b)
    F_a = np.vstack([np.delete(F_b, [k, k + 1], axis=0),
                     [[a, b, m], [b, c, m], [c, d, m], [d, a, m]]])
    ov = overlay_triangulations(uv_a, F_a, uv_b, F_b)
    assert len(ov.uv) == len(uv_a) and len(ov.faces) == len(F_a)
    assert_overlay(ov, uv_a, F_a, uv_b, F_b)


def test_identical_meshes_merge_into_themselves():
    V, F = delaunay_disc(11)
    sm = supermesh((V, F), (V, F))
    assert len(sm.uv) == len(V) and sm.n_crossings == 0 and sm.offset == 0.0
    np.testing.assert_array_equal(sm.source_vertex, np.arange(len(V)))
    np.testing.assert_array_equal(sm.target_vertex, np.arange(len(V)))
    same = sorted(map(tuple, np.sort(sm.faces, axis=1)))
    assert same == sorted(map(tuple, np.sort(F, axis=1)))
    np.testing.assert_array_equal(sm.source_face, sm.target_face)
    np.testing.assert_array_equal(sm.source_points, V)
    np.testing.assert_array_equal(sm.target_points, V)


def test_different_polygons_are_refused():
    uv, F = square_grid(2)
    with pytest.raises(OverlayError, match="do not cover"):
        overlay_triangulations(uv, F, uv * 0.5, F)


def test_input_errors_name_the_mesh():
    V, F = delaunay_disc(1)
    with pytest.raises(InvalidMeshError, match="^target mesh: expected a disc"):
        supermesh((V, F), trimesh.creation.icosphere(1))


def assert_supermesh(sm, A, B):
    """The issue's exactness targets, on the input surfaces."""
    for V, F, pts, fmap, vface, vbary, cbary in (
            (*A, sm.source_points, sm.source_face, sm.vertex_source_face, sm.vertex_source_bary,
             sm.corner_source_bary),
            (*B, sm.target_points, sm.target_face, sm.vertex_target_face, sm.vertex_target_bary,
             sm.corner_target_bary)):
        diag = np.linalg.norm(V.max(axis=0) - V.min(axis=0))
        got = np.bincount(fmap, weights=areas3(pts, sm.faces), minlength=len(F))
        np.testing.assert_allclose(got, areas3(V, F), rtol=1e-9)
        # each vertex on the surface: in its face, by its barycentric coordinates
        assert (vbary >= -1e-12).all() and (cbary >= -1e-12).all()
        np.testing.assert_allclose(vbary.sum(axis=1), 1.0, atol=1e-12)
        on = (vbary[:, :, None] * V[F[vface]]).sum(axis=1)
        assert np.abs(on - pts).max() <= 1e-9 * diag
        # each corner's coordinates in the face its supermesh face maps to give the same point
        corner = (cbary[:, :, :, None] * V[F[fmap]][:, None, :, :]).sum(axis=2)
        assert np.abs(corner - pts[sm.faces]).max() <= 1e-9 * diag
    s = orient2d(sm.uv[sm.faces[:, 0]], sm.uv[sm.faces[:, 1]], sm.uv[sm.faces[:, 2]])
    assert (s > 0).all()
    assert_disc_topology(sm.faces, len(sm.uv))
    keep = sm.source_vertex >= 0
    np.testing.assert_array_equal(sm.source_points[keep], A[0][sm.source_vertex[keep]])
    keep = sm.target_vertex >= 0
    np.testing.assert_array_equal(sm.target_points[keep], B[0][sm.target_vertex[keep]])


@settings(max_examples=20, deadline=None)
@given(seed_a=st.integers(0, 10_000), seed_b=st.integers(0, 10_000),
       weights=st.sampled_from(["mean-value", "tutte"]))
def test_random_delaunay_discs(seed_a, seed_b, weights):
    A = delaunay_disc(seed_a, n_boundary=10 + seed_a % 7, n_inner=30)
    B = delaunay_disc(seed_b, n_boundary=10 + seed_b % 5, n_inner=45)
    sm = supermesh(A, B, weights=weights)
    assert_supermesh(sm, A, B)
    assert sm.n_crossings > 0


def test_symmetric_caps_share_their_pole():
    """Both poles land on the centre up to 1e-16: one vertex, not a cloud of slivers."""
    def cap(sub, z):
        s = trimesh.creation.icosphere(sub)
        return s.submesh([np.nonzero(s.triangles_center[:, 2] < z)[0]], append=True)

    a, b = cap(2, 0.3), cap(3, -0.2)
    A = (np.asarray(a.vertices), np.asarray(a.faces))
    B = (np.asarray(b.vertices), np.asarray(b.faces))
    sm = supermesh(A, B)
    pole_a = np.argmin(A[0][:, 2])
    pole_b = np.argmin(B[0][:, 2])
    i = np.nonzero(sm.source_vertex == pole_a)[0]
    assert sm.target_vertex[i].tolist() == [pole_b]
    assert areas2(sm.uv, sm.faces).min() > 1e-12


def test_caps_of_spheres_with_an_anchor():
    def cap(sub, z):
        s = trimesh.creation.icosphere(sub)
        return s.submesh([np.nonzero(s.triangles_center[:, 2] < z)[0]], append=True)

    a, b = cap(2, 0.3), cap(3, -0.2)
    A = (np.asarray(a.vertices), np.asarray(a.faces))
    B = (np.asarray(b.vertices) * [1.0, 1.5, 0.7], np.asarray(b.faces))
    la, lb = check_disc(A).boundary, check_disc(B).boundary
    sm = supermesh(A, B, anchor=(la[3], lb[5]))
    assert_supermesh(sm, A, B)
    # the anchor pair is one supermesh vertex
    i = np.nonzero(sm.source_vertex == la[3])[0]
    assert sm.target_vertex[i].tolist() == [lb[5]]


def _orient_reference(a, b, c):
    from fractions import Fraction

    ax, ay, bx, by, cx, cy = map(Fraction, (*a, *b, *c))
    d = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    return (d > 0) - (d < 0)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False), min_size=4,
                max_size=4), st.floats(0, 1), st.integers(-4, 4))
def test_orient_is_exact_near_a_line(coords, s, ulps):
    """Points a few ulps off the line through a and b: the float determinant is noise."""
    from mesh3d.predicates import orient

    a, b = tuple(coords[:2]), tuple(coords[2:])
    c = [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])]
    for _ in range(abs(ulps)):
        c[1] = float(np.nextafter(c[1], np.inf if ulps > 0 else -np.inf))
    c = tuple(c)
    want = _orient_reference(a, b, c)
    assert orient(a, b, c) == want
    assert orient2d(np.array([a]), np.array([b]), np.array([c])).tolist() == [want]
    xy = [np.array([v]) for v in (*a, *b, *c)]
    assert orient2d_xy(*xy).tolist() == [want]


def test_a_vertex_an_ulp_beside_an_edge():
    """A target vertex 2**-52 off a source edge: its edges cross the source edge, exactly."""
    uv_a, F_a = square_grid(2, "/")
    uv_b = uv_a.copy()
    centre = 4  # (0.5, 0.5), on the diagonal of A's lower-left cell... move it off by an ulp
    uv_b[centre] = [0.5, np.nextafter(0.5, 0.0)]  # below A's horizontal edge y = 0.5
    ov = overlay_triangulations(uv_a, F_a, uv_b, F_a)
    # every A edge at the centre vertex is now crossed or passed by B edges near it
    assert len(ov.crossing_edges) > 0
    for ids, w, fmap, F, uv in ((ov.a_ids, ov.a_weights, ov.face_a, F_a, uv_a),
                                (ov.b_ids, ov.b_weights, ov.face_b, F_a, uv_b)):
        got = np.bincount(fmap, weights=areas2(ov.uv, ov.faces), minlength=len(F))
        np.testing.assert_allclose(got, areas2(uv, F), rtol=1e-12, atol=1e-15)
        cids, cw = ids[ov.faces], w[ov.faces]
        on = (cids[:, :, :, None] == F[fmap][:, None, None, :]).any(axis=3)
        assert (on | (cw == 0)).all()
    assert_disc_topology(ov.faces, len(ov.uv))


def test_clockwise_input_is_refused():
    uv, F = square_grid(2)
    with pytest.raises(OverlayError, match="target face \\[0\\] is clockwise"):
        overlay_triangulations(uv, F, uv, np.vstack([F[:1, ::-1], F[1:]]))


def test_point_location_by_walking_alone(monkeypatch):
    """Without the float hint every vertex is found by walking: the same supermesh."""
    import mesh3d.overlay

    A, B = delaunay_disc(21), delaunay_disc(22, n_inner=50)
    want = supermesh(A, B)
    monkeypatch.setattr(mesh3d.overlay, "_grid_hint", lambda T, pts: np.full(len(pts), -1))
    got = supermesh(A, B)
    np.testing.assert_array_equal(got.faces, want.faces)
    np.testing.assert_array_equal(got.uv, want.uv)
    assert_supermesh(got, A, B)


def polygon_disc(seed, n_boundary=16, n_inner=60):
    """A random Delaunay triangulation of the regular n-gon (one boundary for all seeds)."""
    rng = np.random.default_rng(seed)
    a = 2 * np.pi * np.arange(n_boundary) / n_boundary
    r = np.sqrt(rng.uniform(0, 0.8, n_inner))
    t = rng.uniform(0, 2 * np.pi, n_inner)
    p = np.vstack([np.column_stack([np.cos(a), np.sin(a)]),
                   np.column_stack([r * np.cos(t), r * np.sin(t)])])
    F = Delaunay(p).simplices
    F = np.where((areas2(p, F) < 0)[:, None], F[:, ::-1], F)
    return p, F


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_grid_hint_finds_the_face_of_every_inner_point(seed):
    """The float hint of point location: the face holding a point strictly inside one."""
    from mesh3d.overlay import _grid_hint, _Tri

    uv, F = polygon_disc(seed, n_inner=200)
    pts = np.random.default_rng(seed).uniform(-1, 1, (2000, 2))
    T = _Tri(uv, F)
    hint = _grid_hint(T, pts)
    s = np.stack([orient2d(uv[F[:, k]][None], uv[F[:, (k + 1) % 3]][None], pts[:, None])
                  for k in range(3)])  # (3, points, faces)
    inside = (s > 0).all(axis=0)
    holder = np.where(inside.any(axis=1), inside.argmax(axis=1), -1)
    strict = holder >= 0
    assert strict.sum() > 1000
    np.testing.assert_array_equal(hint[strict], holder[strict])


@pytest.mark.parametrize("case", ["random", "grids", "refined"])
def test_walking_every_edge_gives_the_same_supermesh(case):
    """The thesis's walk of every edge and the exact grid search agree cell by cell."""
    if case == "grids":
        (uv_a, F_a), (uv_b, F_b) = square_grid(4, "/"), square_grid(4, "\\")
    elif case == "refined":
        (uv_a, F_a), (uv_b, F_b) = square_grid(2, "/"), square_grid(8, "\\")
    else:
        (uv_a, F_a), (uv_b, F_b) = polygon_disc(3), polygon_disc(4, n_inner=90)
    fast = overlay_triangulations(uv_a, F_a, uv_b, F_b)
    slow = overlay_triangulations(uv_a, F_a, uv_b, F_b, walk=True)

    def cells(ov):
        out = {}
        for f, a, b in zip(ov.faces, ov.face_a, ov.face_b):
            out.setdefault((a, b), set()).update(map(tuple, ov.uv[f].tolist()))
        return out

    assert cells(fast) == cells(slow)
    assert len(fast.crossing_edges) == len(slow.crossing_edges) > 0 or case == "refined"
    assert_overlay(fast, uv_a, F_a, uv_b, F_b)
    n_edges = len(unique_edges(F_a)[0]) + len(unique_edges(F_b)[0])
    assert slow.n_walked == n_edges
    if case == "random":
        # only the edges between shared boundary vertices (0..15) that the other mesh lacks
        # are walked (an edge of both meshes is one piece)
        ea, eb = (set(map(tuple, unique_edges(F)[0].tolist())) for F in (F_a, F_b))
        chords = [e for e in ea ^ eb if max(e) < 16]
        assert fast.n_walked == len(chords)
