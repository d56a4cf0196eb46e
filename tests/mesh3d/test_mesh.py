"""Mesh checks on entry: each failure says what is wrong and where."""

import numpy as np
import pytest
import trimesh

from growmorph.errors import GrowmorphError
from mesh3d.errors import InvalidMeshError
from mesh3d.mesh import (
    as_arrays,
    boundary_loop,
    check_disc,
    check_mesh,
    euler_characteristic,
    unique_edges,
)

from ..conftest import grid_mesh


def grid(n=4, m=3):
    return grid_mesh(n, m)


def cap(subdivisions=2, z=0.3):
    """An icosphere cut below height z: a disc."""
    s = trimesh.creation.icosphere(subdivisions)
    keep = np.nonzero(s.triangles_center[:, 2] < z)[0]
    return s.submesh([keep], append=True)


def moebius(n=12):
    u = 2 * np.pi * np.arange(n) / n
    V = []
    for j in (-0.3, 0.3):
        V.append(np.column_stack([(1 + j * np.cos(u / 2)) * np.cos(u),
                                  (1 + j * np.cos(u / 2)) * np.sin(u), j * np.sin(u / 2)]))
    V = np.concatenate(V)

    def p(i, j):
        return (i % n) + n * j if i < n else 0 + n * (1 - j)

    F = []
    for i in range(n):
        F += [(p(i, 0), p(i + 1, 0), p(i + 1, 1)), (p(i, 0), p(i + 1, 1), p(i, 1))]
    return V, np.array(F)


def test_accepts_pairs_trimesh_and_2d_vertices():
    V, F = grid()
    for mesh in [(V, F), (V.tolist(), F.tolist()), trimesh.Trimesh(V, F, process=False),
                 (V[:, :2], F)]:
        d = check_disc(mesh)
        assert d.vertices.shape == (len(V), 3) and d.vertices.dtype == np.float64
        assert d.faces.shape == F.shape and d.faces.dtype == np.int64
        np.testing.assert_array_equal(d.faces, F)
    d = check_disc(V, F.astype(np.float64))  # integral floats are indices too
    np.testing.assert_array_equal(d.faces, F)


def test_never_changes_the_callers_arrays():
    V, F = grid()
    V0, F0 = V.copy(), F.copy()
    d = check_disc(V, F)
    d.vertices[:] = 7
    d.faces[:] = 0
    np.testing.assert_array_equal(V, V0)
    np.testing.assert_array_equal(F, F0)


def test_boundary_loop_keeps_the_faces_on_its_left():
    V, F = grid(5, 4)
    loop = check_disc(V, F).boundary
    on_edge = np.nonzero((V[:, 0] % 1 == 0) | (V[:, 1] % 1 == 0))[0]
    assert sorted(loop.tolist()) == on_edge.tolist()
    p = V[loop, :2]
    area = 0.5 * np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])
    assert area == pytest.approx(1.0)  # counter-clockwise around the unit square
    steps = np.linalg.norm(np.diff(np.vstack([p, p[:1]]), axis=0), axis=1)
    np.testing.assert_allclose(steps[steps > 0.21], 0.25)  # consecutive: one grid step
    assert (steps < 0.34).all()


def test_cap_of_a_sphere_is_a_disc():
    m = cap()
    d = check_disc(m)
    assert euler_characteristic(d.faces) == 1
    assert len(d.boundary) == len(trimesh.grouping.group_rows(m.edges_sorted, require_count=1))


def test_unique_edges_and_euler():
    V, F = grid(3, 2)
    e, h = unique_edges(F)
    assert len(e) == (3 + 1) * 2 + (2 + 1) * 3 + 3 * 2  # horizontal + vertical + diagonals
    np.testing.assert_array_equal(np.sort(F[:, [0, 1]], axis=1), e[h[:, 0]])
    assert euler_characteristic(F) == 1


def _errors():
    V, F = grid()
    bad_nan = V.copy()
    bad_nan[5, 1] = np.nan
    flipped = F.copy()
    flipped[3] = flipped[3, ::-1]
    line = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0.]])
    torus = trimesh.creation.torus(1.0, 0.3, major_sections=12, minor_sections=8)
    holed = (torus.vertices, np.asarray(torus.faces)[1:])
    ring = trimesh.creation.annulus(0.5, 1.0, height=0.1)
    top = np.nonzero(ring.face_normals[:, 2] > 0.9)[0]
    annulus = ring.submesh([top], append=True)
    annulus.remove_unreferenced_vertices()
    return [
        ("box", "trimesh.Trimesh or a (vertices, faces) pair"),
        ((V[:, 0], F), "expected shape (N, 3) or (N, 2), got (20,)"),
        ((bad_nan, F), "non-finite coordinates at vertex 5"),
        ((V, np.zeros((2, 4), int)), "expected triangles, shape (F, 3), got (2, 4)"),
        ((V, F + 1), "out of range 0..19 in face"),
        ((V, np.vstack([F, [[1, 1, 2]]])), "vertex repeated) at face 24"),
        ((line, [[0, 1, 2], [0, 1, 3]]), "zero area at face 0"),
        ((V, np.vstack([F, F[[7]][:, [1, 2, 0]]])), "duplicate faces [7, 24]"),
        ((np.vstack([V, [[5, 5, 5]]]), F), "not used by any face: vertex 20"),
        ((np.eye(3).tolist() + [[1, 1, 1], [0, 0, -1]],
          [[0, 1, 2], [1, 0, 3], [0, 1, 4]]), "non-manifold edge [0, 1] is shared by 3 faces"),
        ((V, flipped), "faces are not consistently oriented"),
        (moebius(), "not orientable"),
        (([[0, 0, 0], [1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]], [[0, 1, 2], [0, 3, 4]]),
         "non-manifold vertex 0"),
        (([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 0, 0], [6, 0, 0], [5, 1, 0]],
          [[0, 1, 2], [3, 4, 5]]), "one connected piece"),
        (trimesh.creation.icosphere(1), "closed surface"),
        (annulus, "expected one boundary loop (a disc), got 2 loops"),
        (holed, "Euler characteristic V - E + F = 1), got -1"),
    ]


@pytest.mark.parametrize("mesh, message", _errors(),
                         ids=lambda x: x if isinstance(x, str) else None)
def test_errors_say_what_and_where(mesh, message):
    with pytest.raises(InvalidMeshError) as info:
        check_disc(mesh)
    assert message in str(info.value)
    assert isinstance(info.value, GrowmorphError)


def test_check_mesh_takes_closed_and_multi_piece_meshes():
    s = trimesh.creation.icosphere(1)
    V, F = check_mesh(s)
    assert len(F) == len(s.faces)
    with pytest.raises(InvalidMeshError, match="closed surface"):
        boundary_loop(F)


def test_as_arrays_rejects_non_numbers():
    with pytest.raises(InvalidMeshError, match="vertices"):
        as_arrays([["a", "b", "c"]] * 3, [[0, 1, 2]])
    with pytest.raises(InvalidMeshError, match="integer vertex indices"):
        as_arrays(np.eye(3), [[0, 1, 2.5]])
