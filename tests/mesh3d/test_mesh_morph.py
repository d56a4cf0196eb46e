"""MeshMorph: from the source surface to the target, attributes by the face maps."""

import numpy as np
import pytest
import trimesh

from growmorph.errors import InvalidOptionError
from growmorph.morphs import PathMorph
from mesh3d.mesh_morph import MeshMorph, morph

from ..conftest import delaunay_disc


def pair():
    return delaunay_disc(1), delaunay_disc(2, n_inner=60, height=1.0)


def test_is_a_path_morph_from_source_to_target():
    A, B = pair()
    m = morph(A, B)
    assert isinstance(m, MeshMorph) and isinstance(m, PathMorph)
    n = m.n_vertices
    assert m.faces.shape[1] == 3 and m.topology is m.faces
    assert m.frames(5).shape == (5, n, 3) and m.at(0.3).shape == (n, 3)
    assert m.at([0.1, 0.2]).shape == (2, n, 3)
    np.testing.assert_array_equal(m.at(0), m.supermesh.source_points)
    np.testing.assert_array_equal(m.at(1), m.supermesh.target_points)
    np.testing.assert_allclose(m.at(0.25), 0.75 * m.at(0) + 0.25 * m.at(1), atol=1e-15)
    assert m.meta["source_face"].shape == (len(m.faces),)
    assert m.meta["target_face"].shape == (len(m.faces),)
    assert m.meta["uv"].shape == (n, 2)
    # the input vertices are where they were
    sv = m.meta["source_vertex"]
    np.testing.assert_array_equal(m.at(0)[sv >= 0], A[0][sv[sv >= 0]])
    tv = m.meta["target_vertex"]
    np.testing.assert_array_equal(m.at(1)[tv >= 0], B[0][tv[tv >= 0]])
    assert "MeshMorph" in repr(m)


def test_morph_of_a_mesh_into_itself_stands_still():
    A = delaunay_disc(4)
    m = morph(A, A)
    assert m.n_vertices == len(A[0])
    np.testing.assert_array_equal(m.at(0.5), m.at(0))


def test_face_attributes_follow_the_face_maps():
    A, B = pair()
    mat_a = np.arange(len(A[1])) % 3
    mat_b = 10 + np.arange(len(B[1])) % 4
    col_a = np.tile([1.0, 0.0, 0.0], (len(A[1]), 1))
    col_b = np.tile([0.0, 0.0, 1.0], (len(B[1]), 1))
    m = morph(A, B, face_attributes={"material": (mat_a, mat_b), "color": (col_a, col_b)})
    f0, f1 = m.meta["source_face"], m.meta["target_face"]
    np.testing.assert_array_equal(m.attributes(0)["material"], mat_a[f0])
    np.testing.assert_array_equal(m.attributes(0.49)["material"], mat_a[f0])
    np.testing.assert_array_equal(m.attributes(0.5)["material"], mat_b[f1])
    np.testing.assert_allclose(m.attributes(0.25)["color"], [[0.75, 0, 0.25]] * len(f0))


def test_per_vertex_attributes_are_carried_by_barycentric_coordinates():
    """A field linear on each input face is reproduced at every supermesh corner."""
    A, B = pair()

    def field(p):
        return np.column_stack([2 * p[:, 0] - p[:, 2], p[:, 1] + 0.5])

    m = morph(A, B, corner_attributes={"f": (field(A[0]), field(B[0]))})
    s = m.attributes(0)["f"]
    assert s.shape == (len(m.faces), 3, 2)
    np.testing.assert_allclose(s, field(m.at(0)[m.faces.ravel()]).reshape(-1, 3, 2), atol=1e-12)
    e = m.attributes(1)["f"]
    np.testing.assert_allclose(e, field(m.at(1)[m.faces.ravel()]).reshape(-1, 3, 2), atol=1e-12)
    np.testing.assert_allclose(m.attributes(0.5)["f"], 0.5 * (s + e))


def test_per_corner_attributes_keep_their_seams():
    """A per-corner attribute constant per face (a seam on every edge) stays per face."""
    A, B = pair()
    ca = np.repeat(np.arange(len(A[1]), dtype=float)[:, None, None], 3, axis=1)
    cb = np.zeros((len(B[1]), 3, 1))
    m = morph(A, B, corner_attributes={"id": (ca, cb)})
    got = m.attributes(0)["id"][:, :, 0]
    np.testing.assert_allclose(got, np.repeat(m.meta["source_face"][:, None], 3, axis=1),
                               atol=1e-12)


def test_trimesh_colours_become_a_corner_attribute():
    A, B = pair()
    ta = trimesh.Trimesh(*A, process=False, face_colors=[255, 0, 0, 255])
    tb = trimesh.Trimesh(*B, process=False)
    tb.visual.vertex_colors = np.tile([0, 255, 0, 255], (len(B[0]), 1))
    m = morph(ta, tb)
    c = m.attributes(0.5)["color"]
    np.testing.assert_allclose(c, np.broadcast_to([0.5, 0.5, 0.0, 1.0], c.shape), atol=1e-12)


def test_attribute_shapes_are_checked():
    A, B = pair()
    with pytest.raises(InvalidOptionError, match="face attribute 'x'"):
        morph(A, B, face_attributes={"x": (np.zeros(3), np.zeros(len(B[1])))})
    with pytest.raises(InvalidOptionError, match="corner attribute 'y'"):
        morph(A, B, corner_attributes={"y": (np.zeros(3), np.zeros(len(B[0])))})


def test_never_changes_the_callers_arrays():
    A, B = pair()
    copies = [x.copy() for x in (*A, *B)]
    morph(A, B).at(0.5)[:] = 0
    for x, y in zip((*A, *B), copies):
        np.testing.assert_array_equal(x, y)


def test_normals_are_exact_for_the_linear_motion():
    from mesh3d.normals import reference_vertex_normals

    m = morph(*pair())
    for t in (0.0, 0.3, 1.0):
        np.testing.assert_allclose(m.normals(t), reference_vertex_normals(m.at(t), m.faces),
                                   atol=1e-12)
    assert m.normals([0.2, 0.8]).shape == (2, m.n_vertices, 3)


def test_first_contact_of_a_morph_that_never_touches_itself_is_none():
    m = morph(*pair())
    assert m.first_contact() is None
