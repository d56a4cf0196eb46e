"""disc_patch: geodesic balls cut out of meshes are topological discs."""

import numpy as np
import pytest
import trimesh

from mesh3d.errors import InvalidMeshError
from mesh3d.mesh import check_disc
from mesh3d.samples import disc_patch

from ..conftest import grid_mesh


@pytest.fixture(scope="module")
def sphere():
    s = trimesh.creation.icosphere(subdivisions=3)
    return np.asarray(s.vertices), np.asarray(s.faces)


def grid(n=8):
    return grid_mesh(n)


def geodesic(V, F, c):
    """Dijkstra distances from vertex c along the edges."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    edges = trimesh.Trimesh(V, F, process=False).edges_unique
    w = np.linalg.norm(V[edges[:, 0]] - V[edges[:, 1]], axis=1)
    g = coo_matrix((w, (edges[:, 0], edges[:, 1])), shape=(len(V), len(V)))
    return dijkstra(g, directed=False, indices=c)


def rows_of(P, V):
    """Indices into V of the patch's vertices (which are copies of some of V's)."""
    hit = (np.abs(P[:, None, :] - V[None, :, :]).max(axis=2) == 0)
    assert (hit.sum(axis=1) == 1).all()
    return hit.argmax(axis=1)


@pytest.mark.parametrize("radius", [0.2, 0.5, 1.0, 1.6, 2.4, 3.0])
def test_sphere_patches_are_discs(sphere, radius):
    V, F = sphere
    P, Q = disc_patch(V, F, 0, radius)
    d = check_disc(P, Q)
    assert Q.dtype == np.int64 and P.dtype == np.float64
    assert Q.min() == 0 and Q.max() == len(P) - 1
    assert len(d.boundary) >= 3
    # the faces are faces of the input, same orientation (outward normals kept)
    rows = rows_of(P, V)
    original = {tuple(np.roll(f, -int(np.argmin(f)))) for f in F.tolist()}
    for f in rows[Q].tolist():
        assert tuple(np.roll(f, -int(np.argmin(f)))) in original
    centroids = P[Q].mean(axis=1)
    normals = np.cross(P[Q[:, 1]] - P[Q[:, 0]], P[Q[:, 2]] - P[Q[:, 0]])
    assert ((normals * centroids).sum(axis=1) > 0).all()


def test_bigger_radius_more_faces(sphere):
    V, F = sphere
    counts = [len(disc_patch(V, F, 7, r)[1]) for r in (0.2, 0.5, 1.0, 1.6, 2.4)]
    assert counts == sorted(counts) and len(set(counts)) == len(counts)
    assert counts[-1] < len(F)


def test_patch_is_the_geodesic_ball(sphere):
    V, F = sphere
    r = 0.9
    P, Q = disc_patch(V, F, 3, r)
    # on a sphere a geodesic ball has no holes: the patch is exactly the faces within r
    dist = geodesic(V, F, 3)
    assert len(Q) == int((dist[F] <= r).all(axis=1).sum())
    assert (dist[rows_of(P, V)] <= r).all()
    assert 3 in rows_of(P, V)


def test_whole_closed_surface_shrinks_to_a_disc(sphere):
    V, F = sphere
    P, Q = disc_patch(V, F, 0, 100.0)  # the ball covers the whole sphere: not a disc
    check_disc(P, Q)
    assert len(F) - 10 < len(Q) < len(F)


def test_holes_are_filled_closed(sphere):
    V, F = sphere
    V = V.copy()
    nb = trimesh.Trimesh(V, F, process=False).vertex_neighbors[0]
    V[0] *= 4.0  # a spike: its tip is far along the edges, the ball around a neighbour has a hole
    c = nb[0]
    r = 0.8
    P, Q = disc_patch(V, F, c, r)
    check_disc(P, Q)
    dist = geodesic(V, F, c)
    assert dist[0] > r and (dist[nb] <= r).all()  # the raw ball has a hole at the spike
    assert 0 in rows_of(P, V)  # its faces were added back
    assert len(Q) == int((dist[F] <= r).all(axis=1).sum()) + len(nb)


def test_holes_are_filled_open():
    V, F = grid(10)
    mid = 5 * 11 + 5
    V[mid, 2] = 3.0  # a tall spike in the middle of a flat square
    P, Q = disc_patch(V, F, mid + 1, 0.45)
    check_disc(P, Q)
    dist = geodesic(V, F, mid + 1)
    assert dist[mid] > 0.45  # the raw ball has a hole at the spike
    assert mid in rows_of(P, V)
    assert len(Q) > 6


def test_hole_in_the_mesh_shrinks():
    V, F = grid(10)
    mid = 5 * 11 + 5
    keep = ~(F == mid).any(axis=1)  # an annulus: a hole around vertex mid, not fillable
    F = F[keep]
    used, inv = np.unique(F, return_inverse=True)
    V, F = V[used], inv.reshape(-1, 3)
    c = int(np.flatnonzero(used == mid + 2)[0])
    with pytest.raises(InvalidMeshError):
        check_disc(V, F)
    P, Q = disc_patch(V, F, c, 0.5)  # reaches around the hole: must shrink
    check_disc(P, Q)
    assert len(Q) < len(F)


def test_torus_gives_a_disc():
    t = trimesh.creation.torus(1.0, 0.3)
    P, Q = disc_patch(t.vertices, t.faces, 0, 50.0)
    check_disc(P, Q)
    assert len(Q) < len(t.faces)


def test_trimesh_arrays_and_lists(sphere):
    V, F = sphere
    a = disc_patch(V.tolist(), F.tolist(), np.int64(5), 1)
    b = disc_patch(V, F, 5, 1.0)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])


@pytest.mark.parametrize("center", [-1, 642, 1e9, 1.5, "0", None, True])
def test_bad_center(sphere, center):
    V, F = sphere
    with pytest.raises(InvalidMeshError, match="center"):
        disc_patch(V, F, center, 1.0)


@pytest.mark.parametrize("radius", [0, -1.0, float("nan"), float("inf"), "big", None])
def test_bad_radius(sphere, radius):
    V, F = sphere
    with pytest.raises(InvalidMeshError, match="radius"):
        disc_patch(V, F, 0, radius)


def test_radius_too_small(sphere):
    V, F = sphere
    with pytest.raises(InvalidMeshError, match="use at least"):
        disc_patch(V, F, 0, 0.01)


def test_bad_arrays(sphere):
    V, F = sphere
    with pytest.raises(InvalidMeshError, match="faces"):
        disc_patch(V, F[:, :2], 0, 1.0)
    with pytest.raises(InvalidMeshError, match="out of range"):
        disc_patch(V[:10], F, 0, 1.0)
    with pytest.raises(InvalidMeshError, match="vertices"):
        disc_patch(V[:, :1], F, 0, 1.0)


def test_vertex_on_no_face():
    V, F = grid(3)
    V = np.vstack([V, [[5.0, 5.0, 5.0]]])
    with pytest.raises(InvalidMeshError, match="on no face"):
        disc_patch(V, F, len(V) - 1, 1.0)


def test_no_disc_possible():
    # a regular tetrahedron: every radius that keeps a face keeps all four (closed)
    V = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], float)
    F = np.array([[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]])
    check_disc(V, F[:3])  # three faces would be a disc, but no ball gives them
    with pytest.raises(InvalidMeshError, match="no disc around vertex 0"):
        disc_patch(V, F, 0, 3.0)
