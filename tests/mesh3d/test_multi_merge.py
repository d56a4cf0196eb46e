"""merge: one supermesh on which each of several disc meshes is a frame (thesis 4.5)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from growmorph.errors import InvalidOptionError
from mesh3d.errors import InvalidMeshError
from mesh3d.mesh import boundary_loop, euler_characteristic
from mesh3d.multi_merge import MergedMesh, merge
from mesh3d.overlay import supermesh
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
@given(seeds=st.lists(st.integers(0, 10_000), min_size=3, max_size=5, unique=True))
def test_random_delaunay_discs(seeds):
    # distinct inputs; an input equal to an earlier one is the known bug below
    mm = merge(seeded_discs(seeds))
    assert mm.n_inputs == len(seeds)
    assert_reproduces_every_input(mm)


@pytest.mark.xfail(strict=True, reason="known bug: merging a disc equal to an earlier input, "
                   "after a different one, leaves 8 flipped or flat faces in the supermesh "
                   "(found by hypothesis; not fixed yet)")
def test_an_input_equal_to_an_earlier_one_after_a_different_one():
    assert_reproduces_every_input(merge(seeded_discs([1, 2607, 2607])))


@pytest.mark.parametrize("seeds", [[2607, 2607, 1], [2607, 2607, 2607], [5, 5, 9]])
def test_inputs_equal_to_the_one_before_them_merge(seeds):
    assert_reproduces_every_input(merge(seeded_discs(seeds)))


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
