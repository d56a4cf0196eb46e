"""merge: one supermesh on which each of several disc meshes is a frame (thesis 4.5)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from growmorph.errors import InvalidOptionError
from mesh3d.errors import InvalidMeshError
from mesh3d.exact_contacts import points_near_edges
from mesh3d.mesh import boundary_loop, euler_characteristic
from mesh3d.multi_merge import MergedMesh, merge
from mesh3d.overlay import SNAP_UV, supermesh
from mesh3d.predicates import orient2d
from mesh3d.samples import terrain_disc

from ..conftest import delaunay_disc


def areas3(P, F):
    return 0.5 * np.linalg.norm(np.cross(P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]]), axis=1)


def assert_reproduces_every_input(mm):
    q = mm.uv[mm.faces]
    assert (orient2d(q[:, 0], q[:, 1], q[:, 2]) > 0).all()
    assert euler_characteristic(mm.faces) == 1
    boundary_loop(mm.faces)
    assert np.array_equal(np.unique(mm.faces), np.arange(mm.n_vertices))
    assert mm.frames.shape == (mm.n_inputs, mm.n_vertices, 3)
    for k, (V, F) in enumerate(mm.inputs):
        P = mm.frame(k)
        fmap = mm.meta["input_faces"][k]
        assert fmap.shape == (len(mm.faces),) and fmap.min() >= 0 and fmap.max() < len(F)
        # the faces of each input face tile it
        got = np.bincount(fmap, weights=areas3(P, mm.faces), minlength=len(F))
        np.testing.assert_allclose(got, areas3(V, F), rtol=1e-9, atol=0)
        # every corner lies in its input face: barycentric coordinates in [0, 1], summing to 1
        tri = V[F[fmap]]
        e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
        nrm = np.cross(e1, e2)
        diag = np.linalg.norm(np.ptp(V, axis=0))
        for c in range(3):
            d = P[mm.faces[:, c]] - tri[:, 0]
            off = np.abs(np.einsum("md,md->m", d, nrm)) / np.linalg.norm(nrm, axis=1)
            assert off.max() <= 1e-9 * diag
            # coordinates by the normal equations of e1, e2
            g11, g12, g22 = (e1 * e1).sum(1), (e1 * e2).sum(1), (e2 * e2).sum(1)
            r1, r2 = (d * e1).sum(1), (d * e2).sum(1)
            det = g11 * g22 - g12 * g12
            b1, b2 = (g22 * r1 - g12 * r2) / det, (g11 * r2 - g12 * r1) / det
            assert min(b1.min(), b2.min(), (1 - b1 - b2).min()) >= -1e-9
        # every input vertex is a vertex of the frame, bit for bit
        dist, _ = cKDTree(P).query(V)
        assert (dist == 0).all()


def test_two_meshes_are_their_supermesh():
    A, B = delaunay_disc(1), delaunay_disc(2, n_inner=50)
    mm = merge([A, B])
    sm = supermesh(A, B)
    assert isinstance(mm, MergedMesh) and mm.meta["stages"] == 1
    np.testing.assert_array_equal(mm.faces, sm.faces)
    np.testing.assert_array_equal(mm.frame(0), sm.source_points)
    np.testing.assert_array_equal(mm.frame(1), sm.target_points)
    np.testing.assert_array_equal(mm.meta["input_faces"][1], sm.target_face)
    assert_reproduces_every_input(mm)


def test_copies_of_one_mesh_merge_into_it():
    A = delaunay_disc(3)
    mm = merge([A, A, A, A, A])
    assert mm.n_vertices == len(A[0]) and len(mm.faces) == len(A[1])
    assert mm.meta["stages"] == 3  # 5 inputs -> 3 groups -> 2 -> 1: ceil(log2 5)
    for k in range(5):
        np.testing.assert_array_equal(np.sort(mm.frame(k), axis=0), np.sort(A[0], axis=0))
    for fmap in mm.meta["input_faces"]:  # one supermesh face per input face
        np.testing.assert_array_equal(np.sort(fmap), np.arange(len(A[1])))
    assert_reproduces_every_input(mm)


def test_four_terrain_discs():
    meshes = [terrain_disc("jacksboro_fault_dem.npz", 10), terrain_disc("topobathy.npz", 9),
              terrain_disc("jacksboro_fault_dem.npz", 7), terrain_disc("topobathy.npz", 8)]
    mm = merge(meshes)
    assert mm.n_inputs == 4 and mm.meta["stages"] == 2 and len(mm.meta["offsets"]) == 1
    assert len(mm.faces) > max(len(F) for _, F in meshes)
    assert_reproduces_every_input(mm)
    assert "4 inputs" in repr(mm)


def seeded_discs(seeds):
    return [delaunay_disc(s, n_boundary=8 + s % 6, n_inner=12 + s % 9) for s in seeds]


@settings(max_examples=12, deadline=None)
@given(seeds=st.lists(st.integers(0, 10_000), min_size=3, max_size=5))
def test_random_delaunay_discs(seeds):
    mm = merge(seeded_discs(seeds))
    assert mm.n_inputs == len(seeds)
    assert_reproduces_every_input(mm)


def assert_no_rounding_close_vertices(mm):
    """No two vertices within SNAP_UV in the domain: coincidences were made exact."""
    gap, _ = cKDTree(mm.uv).query(mm.uv, k=2)
    assert gap[:, 1].min() > SNAP_UV


# A disc equal to an earlier input after a different one: the earlier copy's edge between two
# boundary points (the same chord in both groups) is cut by the other input's crossings, which
# lie on it only up to rounding (the first example left 8 flipped or flat faces). [2607, 5, 5, 7]:
# the chord cut differently in both groups; [2607, 11, 100, 2607]: a fan edge of a split runs
# along a cut edge of the other group; [5, 1, 5, 42, 1]: three stages; [11, 7, 7, 11]: two
# groups equal up to the rounding of the rotation (vertex on vertex).
@pytest.mark.parametrize("seeds", [[1, 2607, 2607], [5, 42, 5], [7, 5, 5], [2607, 5, 5, 7],
                                   [2607, 11, 100, 2607], [5, 1, 5, 42, 1], [11, 7, 7, 11]])
def test_an_input_equal_to_an_earlier_one_after_a_different_one(seeds):
    mm = merge(seeded_discs(seeds))
    assert_reproduces_every_input(mm)
    assert_no_rounding_close_vertices(mm)


def test_a_terrain_disc_in_both_pairs():
    # the topobathy disc is the second input of the first pair and the first of the second:
    # its chords are cut by the crossings of a different disc in each (this left flat faces)
    jack, topo = "jacksboro_fault_dem.npz", "topobathy.npz"
    mm = merge([terrain_disc(jack, 10), terrain_disc(topo, 9), terrain_disc(topo, 9),
                terrain_disc(jack, 7)])
    assert mm.meta["stages"] == 2
    assert_reproduces_every_input(mm)
    assert_no_rounding_close_vertices(mm)


@pytest.mark.parametrize("seeds", [[2607, 2607, 1], [2607, 2607, 2607], [5, 5, 9]])
def test_inputs_equal_to_the_one_before_them_merge(seeds):
    assert_reproduces_every_input(merge(seeded_discs(seeds)))


@settings(max_examples=15, deadline=None)
@given(seeds=st.lists(st.sampled_from([1, 5, 7, 11, 42, 2607]), min_size=3, max_size=5))
def test_discs_from_a_small_pool_repeat_often(seeds):
    mm = merge(seeded_discs(seeds))
    assert mm.n_inputs == len(seeds)
    assert_reproduces_every_input(mm)
    assert_no_rounding_close_vertices(mm)


# A quadrilateral cut by one diagonal (X) and by the other (Y), no interior vertices: every edge
# of X and Y is a chord of the disc, and their supermesh has the two diagonals' crossing.
QUAD = np.array([[0, 0, 0], [1.3, 0.1, 0.2], [1.1, 0.9, -0.1], [-0.2, 1.2, 0.3]])
QUAD_X, QUAD_Y = (QUAD, [[0, 1, 2], [0, 2, 3]]), (QUAD, [[0, 1, 3], [1, 2, 3]])


@pytest.mark.parametrize("order", ["XYX", "XYY", "YXY", "YXX", "XYYX", "XYXY"])
def test_a_repeated_chord_meets_the_crossing_on_it(order):
    # the third input's diagonal passes through the pair's crossing, up to rounding (the
    # overlay made a sixth vertex and a sliver face there); it is one vertex now, and the
    # supermesh is the pair's, four faces around the crossing
    meshes = [{"X": QUAD_X, "Y": QUAD_Y}[c] for c in order]
    mm = merge(meshes)
    assert_reproduces_every_input(mm)
    sm = supermesh(QUAD_X, QUAD_Y)
    assert (len(sm.uv), len(sm.faces), sm.n_crossings) == (5, 4, 1)
    assert (mm.n_vertices, len(mm.faces)) == (5, 4)
    for k, c in enumerate(order):  # inputs equal to the first X (Y) map faces alike
        first = order.index(c)
        np.testing.assert_array_equal(mm.meta["input_faces"][k], mm.meta["input_faces"][first])
        np.testing.assert_allclose(mm.frame(k), mm.frame(first), rtol=0, atol=1e-12)


# A pentagon fanned from corner 0 (X), from corner 1 (Y) and from corner 2 (Z): three crossings
# in X + Y; X's middle face gets crossings on two of its edges when X comes again, and X and Z,
# distinct, share the chord (0, 2), which X + Y cuts.
PENTAGON = np.column_stack([np.cos([0, 1.3, 2.2, 3.5, 4.9]) * [1, 1.2, 0.9, 1.1, 1],
                            np.sin([0, 1.3, 2.2, 3.5, 4.9]) * [1, 1.2, 0.9, 1.1, 1], np.zeros(5)])


def pentagon_fan(k):
    return PENTAGON, [[k, (k + i) % 5, (k + i + 1) % 5] for i in (1, 2, 3)]


PENTAGON_FANS = {"X": pentagon_fan(0), "Y": pentagon_fan(1), "Z": pentagon_fan(2)}


@pytest.mark.parametrize("order", ["XYX", "XYY", "YXY", "XYZX", "XYXZ", "XYZ"])
def test_pentagon_fans_repeated(order):
    mm = merge([PENTAGON_FANS[c] for c in order])
    assert_reproduces_every_input(mm)
    assert_no_rounding_close_vertices(mm)
    # the pair's supermesh (three crossings) is in the result, vertex for vertex
    sm = supermesh(PENTAGON_FANS[order[0]], PENTAGON_FANS[order[1]])
    assert (len(sm.uv), len(sm.faces), sm.n_crossings) == (8, 9, 3)
    assert set(map(tuple, sm.uv.tolist())) <= set(map(tuple, mm.uv.tolist()))


def test_points_near_edges_rule():
    # two triangles with the diagonal (0, 2); SNAP_UV is the reach
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1.]])
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    pts = np.array([[0.25, 0.25 + 1e-16],  # on the diagonal, up to rounding: near
                    [0.5, 0.5],  # on it exactly: near
                    [0.5, 0.5 + 1e-9],  # too far from it
                    [1e-13, 1e-13],  # at an end: the vertices' business
                    [1.5, 1.5],  # beyond an end
                    [1, 1.],  # a vertex already
                    [0.5, 1e-17]])  # on the edge (0, 1)
    edges, _, e, p, t = points_near_edges(uv, faces, pts)
    got = sorted((tuple(edges[i].tolist()), int(j)) for i, j in zip(e, p))
    assert got == [((0, 1), 6), ((0, 2), 0), ((0, 2), 1)]
    np.testing.assert_allclose(np.sort(t), [0.25, 0.5, 0.5], atol=1e-15)


def near_by_brute_force(uv, faces, pts):
    """points_near_edges' rule over every (edge, point) pair: (edge row, point row) set."""
    from mesh3d.mesh import unique_edges

    edges, _ = unique_edges(faces)
    out = set()
    vertices = {tuple(q) for q in uv.tolist()}
    for i, (u, w) in enumerate(edges.tolist()):
        a, d = uv[u], uv[w] - uv[u]
        length = np.hypot(*d)
        for j, q in enumerate(pts):
            r = q - a
            t = (r @ d) / length ** 2
            ends = min(np.hypot(*r), np.hypot(*(q - uv[w])))
            if (abs(d[0] * r[1] - d[1] * r[0]) <= SNAP_UV * length and 0 < t < 1
                    and ends > SNAP_UV and tuple(q.tolist()) not in vertices):
                out.add((i, j))
    return out


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10**6), n=st.integers(3, 40), k=st.integers(0, 30))
def test_points_near_edges_finds_what_a_search_of_every_pair_finds(seed, n, k):
    from scipy.spatial import Delaunay

    rng = np.random.default_rng(seed)
    uv = rng.uniform(-1, 1, (n, 2)) * rng.choice([1e-3, 1.0, 1e3])
    faces = Delaunay(uv).simplices
    edges = np.unique(np.sort(np.vstack([faces[:, [0, 1]], faces[:, [1, 2]],
                                         faces[:, [2, 0]]]), axis=1), axis=0)
    # points on edges up to rounding, a little off them, vertices, and anywhere
    pick = edges[rng.integers(0, len(edges), k)]
    f = rng.uniform(0, 1, (k, 1))
    on = uv[pick[:, 0]] * (1 - f) + uv[pick[:, 1]] * f
    off = on + rng.normal(0, 1, (k, 2)) * rng.choice([0.0, 1e-14, 1e-12, 1e-6], (k, 1))
    pts = np.vstack([on, off, uv[rng.integers(0, n, 3)], rng.uniform(-1, 1, (k, 2))])
    got_edges, _, e, p, t = points_near_edges(uv, faces, pts)
    assert set(zip(e.tolist(), p.tolist())) == near_by_brute_force(uv, faces, pts)
    a, b = uv[got_edges[e, 0]], uv[got_edges[e, 1]]
    np.testing.assert_allclose(a + t[:, None] * (b - a), pts[p], atol=1e-9 * np.abs(uv).max())


def test_points_near_edges_of_nothing_is_nothing():
    uv = np.array([[0, 0], [1, 0], [0, 1.]])
    faces = np.array([[0, 1, 2]])
    for pts in (np.empty((0, 2)), np.array([[0.5, 0.5]])):
        for f in (faces, np.empty((0, 3), np.int64)):
            edges, _, e, p, t = points_near_edges(uv, f, pts)
            if len(pts) and len(f):
                assert (len(e), len(p), len(t)) == (1, 1, 1)  # (0.5, 0.5) is on the edge 1-2
                continue
            assert e.shape == p.shape == t.shape == (0,)
            assert e.dtype == p.dtype == np.int64 and t.dtype == np.float64


def test_arguments_are_checked():
    A = delaunay_disc(1)
    with pytest.raises(InvalidOptionError, match="at least two"):
        merge([A])
    with pytest.raises(InvalidMeshError, match="input 1"):
        merge([A, ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2], [0, 2, 1]])])
    mm = merge([A, A])
    with pytest.raises(InvalidOptionError, match="out of range"):
        mm.frame(2)
    with pytest.raises(InvalidOptionError, match="weights"):
        merge([A, A], weights="cubic")
