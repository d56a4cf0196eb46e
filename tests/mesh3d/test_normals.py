"""t-variant normals (mesh3d.normals): exactness, known answers, degeneracy, dtypes, checks."""

import doctest
from types import SimpleNamespace

import matplotlib.cbook
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import mesh3d.normal_interpolation
import mesh3d.normals
from growmorph.errors import GrowmorphError, InvalidOptionError
from mesh3d.errors import InvalidMeshError
from mesh3d.normals import (
    TVariantNormals,
    VertexNormals,
    face_normal_coefficients,
    reference_face_normals,
    reference_vertex_normals,
)

# -- factories: fresh arrays every call --------------------------------------------------


def grid_faces(ny, nx):
    """Faces of a (ny, nx) vertex grid, counter-clockwise seen from +z."""
    idx = np.arange(ny * nx).reshape(ny, nx)
    a, b = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel()
    c, d = idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    return np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])


def grid(ny, nx, z=None):
    """A flat (z = 0) or height-field grid of unit spacing: (vertices, faces)."""
    y, x = np.mgrid[0:ny, 0:nx].astype(np.float64)
    zz = np.zeros_like(x) if z is None else np.asarray(z, dtype=np.float64)
    return np.column_stack([x.ravel(), y.ravel(), zz.ravel()]), grid_faces(ny, nx)


def dem():
    """The terrain that ships with matplotlib: (344, 403) elevations in metres."""
    with np.load(matplotlib.cbook.get_sample_data("jacksboro_fault_dem.npz",
                                                  asfileobj=False)) as data:
        return data["elevation"].astype(np.float64)


def terrain_pair(ny=40, nx=50):
    """One terrain crop deformed into another crop, with a smooth sideways warp."""
    e = dem()
    v0, f = grid(ny, nx, e[:ny, :nx] / 30.0)
    v1, _ = grid(ny, nx, e[-ny:, -nx:][::-1] / 30.0)
    x, y = v1[:, 0].copy(), v1[:, 1].copy()
    v1[:, 0] = x + 2.0 * np.sin(y / 7.0)
    v1[:, 1] = y + 2.0 * np.cos(x / 9.0)
    return v0, v1, f


def random_pair(seed, ny=6, nx=7, amount=0.4):
    """A bumpy grid and a random displacement of every vertex."""
    rng = np.random.default_rng(seed)
    v0, f = grid(ny, nx, rng.normal(size=(ny, nx)))
    return v0, v0 + amount * rng.normal(size=v0.shape), f


def single_flip():
    """One triangle whose third corner passes through the first at t = 1/2."""
    v0 = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    v1 = np.array([[0.0, 0, 0], [1, 0, 0], [0, -1, 0]])
    return v0, v1, np.array([[0, 1, 2]])


def angle_deg(a, b):
    """Angles in degrees between rows (robust; NaN if a row is zero)."""
    return mesh3d.normal_interpolation.angles(a, b)


def rotation(axis, angle):
    axis = np.asarray(axis, dtype=np.float64)
    axis = axis / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def cofactor(a):
    """Cofactor matrix det(A) A^-T: how area vectors (unnormalised normals) transform."""
    return np.linalg.det(a) * np.linalg.inv(a).T


def raw_vertex(tv, t):
    """The unnormalised vertex polynomial c0 + t c1 + t^2 c2 (float64)."""
    c = tv.vertex_coefficients.astype(np.float64)
    return c[0] + t * c[1] + t * t * c[2]


def raw_reference(v, f):
    """Unnormalised area-weighted vertex normals, summed face by face with np.add.at."""
    fn = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    out = np.zeros_like(v)
    for c in range(3):
        np.add.at(out, f[:, c], fn)
    return out


# -- exactness ---------------------------------------------------------------------------------


def test_face_normals_equal_the_cross_product_at_every_time():
    v0, v1, f = terrain_pair()
    tv = TVariantNormals(v0, v1, f)
    ts = np.linspace(-0.5, 1.5, 21)
    got = tv.face(ts)
    assert got.shape == (21, len(f), 3)
    for k, t in enumerate(ts):
        ref = reference_face_normals(v0 + t * (v1 - v0), f)
        np.testing.assert_allclose(got[k], ref, rtol=0, atol=1e-11 * np.abs(ref).max())


def test_vertex_normals_equal_recomputed_ones_to_1e_9_degrees_at_101_times():
    v0, v1, f = terrain_pair(60, 70)
    tv = TVariantNormals(v0, v1, f)
    ts = np.linspace(0.0, 1.0, 101)
    got = tv.vertex(ts)
    assert got.shape == (101, len(v0), 3) and got.dtype == np.float64
    worst = 0.0
    for k, t in enumerate(ts):
        ref = reference_vertex_normals(tv.at(t), f)
        worst = max(worst, float(np.nanmax(angle_deg(got[k], ref))))
    assert worst <= 1e-9
    np.testing.assert_allclose(np.linalg.norm(got, axis=2), 1.0, atol=1e-14)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), t=st.floats(-1.0, 2.0))
def test_vertex_polynomial_is_the_sum_of_face_normals(seed, t):
    v0, v1, f = random_pair(seed)
    tv = TVariantNormals(v0, v1, f)
    vt = v0 + t * (v1 - v0)
    ref = raw_reference(vt, f)
    scale = np.abs(tv.vertex_coefficients).sum(axis=0).max()
    np.testing.assert_allclose(raw_vertex(tv, t), ref, rtol=0, atol=1e-12 * scale)
    # and the unit normals agree wherever the normal is not tiny next to its terms
    got, bad = tv.vertex(t, return_mask=True)
    length = np.linalg.norm(ref, axis=1)
    live = length > 1e-6 * scale
    assert not bad[live].any()
    np.testing.assert_allclose(got[live], ref[live] / length[live, None], atol=1e-8)


def test_many_times_at_once_equal_one_time_at_a_time():
    v0, v1, f = random_pair(3)
    tv = TVariantNormals(v0, v1, f)
    ts = [0.0, 0.3, 0.3, 1.0, -0.2]
    many, bad = tv.vertex(ts, return_mask=True)
    assert many.shape == (5, len(v0), 3) and bad.shape == (5, len(v0))
    for k, t in enumerate(ts):
        np.testing.assert_array_equal(many[k], tv.vertex(t))
        np.testing.assert_array_equal(tv.face(ts)[k], tv.face(t))
    assert tv.vertex(0.5).shape == (len(v0), 3)
    assert tv.vertex(np.float64(0.5)).shape == (len(v0), 3)
    assert tv.vertex(np.array(0.5)).shape == (len(v0), 3)
    assert tv.vertex([]).shape == (0, len(v0), 3)
    np.testing.assert_allclose(tv.at([0.0, 0.25, 1.0]), [v0, 0.75 * v0 + 0.25 * v1, v1],
                               atol=1e-15)
    np.testing.assert_allclose(tv.at(0.25), 0.75 * v0 + 0.25 * v1, atol=1e-15)


def test_blocks_cover_every_vertex(monkeypatch):
    # the per-frame kernels run in blocks: a block size that does not divide N
    v0, v1, f = random_pair(11, 9, 11)
    whole = TVariantNormals(v0, v1, f).vertex([0.2, 0.7])
    monkeypatch.setattr(mesh3d.normals, "_BLOCK", 7)
    tv = TVariantNormals(v0, v1, f)
    np.testing.assert_array_equal(tv.vertex([0.2, 0.7]), whole)
    np.testing.assert_allclose(tv.face(0.4), reference_face_normals(tv.at(0.4), f),
                               atol=1e-12)
    np.testing.assert_allclose(reference_vertex_normals(tv.at(0.2), f), whole[0], atol=1e-12)


def test_coefficients_are_eq_6_4_in_absolute_positions():
    v0, v1, f = random_pair(5)
    c = face_normal_coefficients(v0, v1, f)
    assert c.shape == (3, len(f), 3)
    p = [v0[f[:, k]] for k in range(3)]
    d = [(v1 - v0)[f[:, k]] for k in range(3)]
    x = np.cross
    c0 = x(p[1], p[2]) - x(p[1], p[0]) - x(p[0], p[2])
    c1 = (x(d[1], p[2]) + x(p[1], d[2]) - (x(d[1], p[0]) + x(p[1], d[0]))
          - (x(d[0], p[2]) + x(p[0], d[2])))
    c2 = x(d[1], d[2]) - x(d[1], d[0]) - x(d[0], d[2])
    np.testing.assert_allclose(c, np.stack([c0, c1, c2]), atol=1e-12)


def fan(ny, nx, vertex):
    """Ring of neighbours of a grid vertex, counter-clockwise, as vertex indices."""
    _, f = grid(ny, nx)
    faces = f[(f == vertex).any(axis=1)]
    # order the fan: each face (vertex, a, b) after rotation; chain a -> b
    nxt = {}
    for tri in faces:
        r = np.roll(tri, -int(np.flatnonzero(tri == vertex)[0]))
        nxt[int(r[1])] = int(r[2])
    start = next(a for a in nxt if a not in nxt.values()) if set(nxt) != set(nxt.values()) \
        else next(iter(nxt))
    ring = [start]
    while ring[-1] in nxt and nxt[ring[-1]] != start:
        ring.append(nxt[ring[-1]])
    closed = set(nxt) == set(nxt.values())
    return ring, closed


@pytest.mark.parametrize("vertex", [3 * 7 + 3, 3])  # an interior vertex, a boundary vertex
def test_vertex_coefficients_are_eq_6_27_and_for_closed_fans_eq_6_30_6_32(vertex):
    v0, v1, f = random_pair(7)
    d = v1 - v0
    tv = TVariantNormals(v0, v1, f)
    ring, closed = fan(6, 7, vertex)
    x = np.cross
    pts = [v0[vertex]] + [v0[i] for i in ring] + ([v0[ring[0]]] if closed else [])
    dd = [d[vertex]] + [d[i] for i in ring] + ([d[ring[0]]] if closed else [])
    m = len(pts)  # n + 2 points P_0 .. P_{n+1}
    c0 = sum(x(pts[i], pts[(i + 1) % m]) for i in range(m))
    c1 = sum(x(dd[i], pts[(i + 1) % m] - pts[(i - 1) % m]) for i in range(m))
    c2 = sum(x(dd[i], dd[(i + 1) % m]) for i in range(m))
    got = tv.vertex_coefficients[:, vertex]
    np.testing.assert_allclose(got, np.stack([c0, c1, c2]), atol=1e-11)
    assert closed == (vertex != 3)
    if closed:  # the ring alone: P_0 drops out (Eq. 6.30, 6.32)
        r = [v0[i] for i in ring]
        rd = [d[i] for i in ring]
        n = len(r)
        e0 = sum(x(r[i], r[(i + 1) % n]) for i in range(n))
        e1 = sum(x(rd[i], r[(i + 1) % n] - r[i - 1]) for i in range(n))
        e2 = sum(x(rd[i], rd[(i + 1) % n]) for i in range(n))
        np.testing.assert_allclose(got, np.stack([e0, e1, e2]), atol=1e-11)


# -- known answers ------------------------------------------------------------------------------


def test_a_rigidly_rotated_mesh_has_rotated_normals():
    v0, _, f = terrain_pair(20, 25)
    r = rotation([1.0, 2.0, 0.5], 1.1)
    centre = v0.mean(axis=0)
    v1 = (v0 - centre) @ r.T + centre + [3.0, -1.0, 2.0]
    tv = TVariantNormals(v0, v1, f)
    n0 = tv.vertex(0.0)
    np.testing.assert_allclose(tv.vertex(1.0), n0 @ r.T, atol=1e-12)
    # in between, the straight-line motion is the linear map A(t) = (1 - t) I + t R,
    # and normals move by its cofactor matrix (thesis 6.1.2)
    for t in (0.25, 0.5, 0.8):
        a = (1 - t) * np.eye(3) + t * r
        want = n0 @ cofactor(a).T
        want /= np.linalg.norm(want, axis=1, keepdims=True)
        np.testing.assert_allclose(tv.vertex(t), want, atol=1e-10)


@settings(max_examples=30, deadline=None)
@given(m=st.lists(st.floats(-2, 2), min_size=9, max_size=9), seed=st.integers(0, 1000))
def test_a_linear_map_moves_area_vectors_by_its_cofactor(m, seed):
    a = np.eye(3) + np.reshape(m, (3, 3))
    det = np.linalg.det(a)
    if abs(det) < 0.1 or np.linalg.cond(a) > 100:
        a = np.eye(3) + 0.1 * np.reshape(m, (3, 3))
    v0, _, f = random_pair(seed)
    tv = TVariantNormals(v0, v0 @ a.T, f)
    want = raw_vertex(tv, 0.0) @ cofactor(a).T
    np.testing.assert_allclose(raw_vertex(tv, 1.0), want,
                               atol=1e-10 * (1 + np.abs(want).max()))


def test_a_translated_mesh_has_constant_normals_and_no_t_terms():
    v0, _, f = terrain_pair(12, 13)
    tv = TVariantNormals(v0, v0 + [5.0, -2.0, 7.0], f)
    c = tv.vertex_coefficients
    assert np.abs(c[1]).max() <= 1e-12 * np.abs(c[0]).max()
    assert np.abs(c[2]).max() <= 1e-12 * np.abs(c[0]).max()
    np.testing.assert_allclose(tv.vertex([0.0, 0.4, 1.0]), np.broadcast_to(
        tv.vertex(0.0), (3,) + v0.shape), atol=1e-13)


def test_a_flat_mesh_deforming_in_its_plane_keeps_its_normal():
    v0, f = grid(8, 9)
    rng = np.random.default_rng(1)
    v1 = v0.copy()
    v1[:, :2] = 1.7 * v1[:, :2] + 0.3 * rng.uniform(-1, 1, size=(len(v0), 2)) + [4, -3]
    tv = TVariantNormals(v0, v1, f)
    n = tv.vertex(np.linspace(0, 1, 11))
    assert (n[..., :2] == 0).all()
    np.testing.assert_allclose(n[..., 2], 1.0, rtol=0, atol=2e-16)
    assert (tv.face(np.linspace(0, 1, 11))[..., 2] > 0).all()


def test_a_face_passing_through_zero_area_has_a_zero_normal_then():
    v0, v1, f = single_flip()
    tv = TVariantNormals(v0, v1, f)
    np.testing.assert_array_equal(tv.face(0.5), [[0.0, 0.0, 0.0]])
    np.testing.assert_allclose(tv.face([0.25, 0.75]), [[[0, 0, 0.5]], [[0, 0, -0.5]]])
    n, bad = tv.vertex(0.5, return_mask=True)
    assert isinstance(tv.vertex(0.5, return_mask=True), VertexNormals)
    np.testing.assert_array_equal(n, np.zeros((3, 3)))  # zero rows, not NaN
    assert bad.tolist() == [True, True, True]
    n, bad = tv.vertex([0.25, 0.75], return_mask=True)
    np.testing.assert_array_equal(n[0], [[0, 0, 1]] * 3)
    np.testing.assert_array_equal(n[1], [[0, 0, -1]] * 3)
    assert not bad.any()
    assert tv.degenerate(0.5).all() and not tv.degenerate(0.4999).any()


def test_a_vertex_keeps_its_normal_from_neighbours_while_one_face_collapses():
    # two triangles on the edge 0-2; vertex 3 is only in the second, which collapses
    v0 = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])
    v1 = v0.copy()
    v1[3] = [1.0, 0.0, 0.0]  # crosses the diagonal 0-2 at t = 1/2
    f = np.array([[0, 1, 2], [0, 2, 3]])
    tv = TVariantNormals(v0, v1, f)
    np.testing.assert_array_equal(tv.face(0.5)[1], [0, 0, 0])
    n, bad = tv.vertex(0.5, return_mask=True)
    assert bad.tolist() == [False, False, False, True]
    np.testing.assert_array_equal(n[:3], [[0, 0, 1]] * 3)
    np.testing.assert_array_equal(n[3], [0, 0, 0])
    # the reference says the same
    ref, rbad = reference_vertex_normals(tv.at(0.5), f, return_mask=True)
    np.testing.assert_array_equal(rbad, bad)
    np.testing.assert_array_equal(ref, n)
    # the collapsing face flips: at t = 1 it points down, and vertex 0 feels both faces
    assert tv.vertex(1.0)[3].tolist() == [0.0, 0.0, -1.0]


def test_a_terrain_face_collapsing_midway_is_degenerate_only_at_its_vertices():
    v0, f = grid(5, 5, np.zeros((5, 5)))
    v1 = v0.copy()
    # move vertex 12 (centre) far down: nothing collapses, all faces keep a normal
    v1[12, 2] = -3.0
    tv = TVariantNormals(v0, v1, f)
    assert not tv.degenerate(np.linspace(0, 1, 11)).any()
    ref = reference_vertex_normals(tv.at(0.6), f)
    np.testing.assert_allclose(tv.vertex(0.6), ref, atol=1e-14)


def test_a_vertex_in_no_face_is_always_degenerate():
    v0, v1, f = single_flip()
    v0 = np.vstack([v0, [5.0, 5.0, 5.0]])
    v1 = np.vstack([v1, [6.0, 5.0, 5.0]])
    n, bad = TVariantNormals(v0, v1, f).vertex([0.0, 1.0], return_mask=True)
    assert bad[:, 3].all() and not bad[:, :3].any()
    assert (n[:, 3] == 0).all()
    for weighting in mesh3d.normals.WEIGHTINGS:
        ref, rbad = reference_vertex_normals(v0, f, weighting, return_mask=True)
        assert rbad.tolist() == [False, False, False, True] and (ref[3] == 0).all()


def test_degenerate_threshold_is_relative_to_size():
    # the same collapsing triangle at 1e-8 and at 1e8 scale: degenerate at t = 1/2 only
    for s in (1e-8, 1e8):
        v0, v1, f = single_flip()
        tv = TVariantNormals(s * v0, s * v1, f)
        assert tv.degenerate(0.5).all()
        assert not tv.degenerate([0.0, 0.49, 0.51, 1.0]).any()
        np.testing.assert_allclose(tv.vertex(0.49)[0], [0, 0, 1])
        for weighting in mesh3d.normals.WEIGHTINGS:
            n, bad = reference_vertex_normals(tv.at(0.49), f, weighting, return_mask=True)
            assert not bad.any()
            np.testing.assert_allclose(n, [[0, 0, 1]] * 3, atol=1e-12)
        assert reference_vertex_normals(tv.at(0.5), f, return_mask=True).degenerate.all()


def test_degenerate_means_within_tol_area_of_zero_area():
    # |n(t)| = |1 - 2t|: 2e-12 is below tol.area * size**2 (about 5e-12) but far above
    # rounding; 2e-9 is above both
    v0, v1, f = single_flip()
    tv = TVariantNormals(v0, v1, f)
    assert tv.degenerate(0.5 - 1e-12).all() and tv.degenerate(0.5 + 1e-12).all()
    assert not tv.degenerate([0.5 - 1e-9, 0.5 + 1e-9]).any()
    # the reference measures against the size of the mesh at t (about 1 here)
    ref = reference_vertex_normals(tv.at(0.5 - 2e-13), f, return_mask=True)
    assert ref.degenerate.all() and (ref.normals == 0).all()
    assert not reference_vertex_normals(tv.at(0.5 - 1e-11), f, return_mask=True).degenerate.any()


def test_degenerate_threshold_ignores_where_the_mesh_is():
    v0, v1, f = single_flip()
    far = [1e7, 0.0, 0.0]
    tv = TVariantNormals(v0 + far, v1 + far, f)
    assert not tv.degenerate([0.0, 0.4, 0.6, 1.0]).any()
    np.testing.assert_allclose(tv.vertex(0.4), [[0, 0, 1]] * 3)
    assert not reference_vertex_normals(v0 + far, f, return_mask=True).degenerate.any()


def test_the_size_of_the_motion_sets_the_tolerance():
    # a mesh shrinking to a point: just before t = 1 its area is below tol.area of the
    # size it had, so it is degenerate there, as it is at t = 1
    v0, _, f = single_flip()
    # |n(t)| = (1 - t)**2: 1e-12 at t = 1 - 1e-6, below tol.area * size**2 = 2e-12 and
    # far above rounding (about 6e-14)
    tv = TVariantNormals(v0, np.zeros_like(v0), f)
    assert tv.degenerate([1.0 - 1e-6, 1.0]).all()
    assert not tv.degenerate([0.0, 0.5, 0.99, 1.0 - 1e-5]).any()
    tv = TVariantNormals(np.zeros_like(v0), v0, f)  # and growing from a point
    assert tv.degenerate([0.0, 1e-6]).all() and not tv.degenerate([1e-5, 0.01, 1.0]).any()


# -- dtypes ----------------------------------------------------------------------------------------


def test_float32_is_close_to_float64_and_half_the_memory():
    v0, v1, f = terrain_pair()
    t64 = TVariantNormals(v0, v1, f)
    t32 = TVariantNormals(v0, v1, f, dtype="float32")
    assert t32.nbytes * 2 == t64.nbytes
    t32.face(0.0)
    t64.face(0.0)
    assert t32.nbytes * 2 == t64.nbytes
    ts = np.linspace(0, 1, 11)
    n32, bad32 = t32.vertex(ts, return_mask=True)
    assert n32.dtype == np.float32 and t32.face(0.5).dtype == np.float32
    assert t32.vertex_coefficients.dtype == np.float32
    assert not bad32.any()
    assert float(np.nanmax(angle_deg(n32.astype(np.float64), t64.vertex(ts)))) < 1e-3
    np.testing.assert_allclose(np.linalg.norm(n32, axis=2), 1.0, atol=1e-6)
    assert TVariantNormals(v0, v1, f, dtype=np.float32).dtype == np.float32


def third_collapse(offset=0.0):
    """A tilted triangle whose third corner crosses the first edge at t = 1/3 (not a float)."""
    r = rotation([1.0, 2.0, 0.5], 1.1)
    v0 = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]) @ r.T + offset
    v1 = np.array([[0.0, 0, 0], [1, 0, 0], [0, -2, 0]]) @ r.T + offset
    return v0, v1, np.array([[0, 1, 2]])


@pytest.mark.parametrize("dtype", ["float64", "float32"])
def test_a_face_collapsing_between_floats_is_degenerate_and_exactly_zero(dtype):
    v0, v1, f = third_collapse([0.1, 0.2, 0.3])
    tv = TVariantNormals(v0, v1, f, dtype=dtype)
    third = np.asarray(1 / 3, dtype=dtype)
    raw = tv.face(third)
    assert 0 < np.abs(raw).max() < 1e-6  # rounding leaves a tiny normal ...
    n, bad = tv.vertex(third, return_mask=True)
    assert bad.all()  # ... which counts as none
    assert (n == 0).all() and n.dtype == np.dtype(dtype)
    assert not tv.degenerate([0.3, 0.37]).any()
    up = np.cross(v0[1] - v0[0], v0[2] - v0[0])
    np.testing.assert_allclose(tv.vertex(0.3), [up] * 3, atol=1e-6)


def test_nbytes_counts_the_coefficients():
    v0, v1, f = random_pair(2)
    tv = TVariantNormals(v0, v1, f)
    base = tv.nbytes
    assert base == 9 * 8 * len(v0) + 8 * len(v0)  # coefficients + per-vertex threshold
    tv.face(0.0)
    assert tv.nbytes == base + 9 * 8 * len(f)
    assert "vertices=42 faces=60 dtype=float64 coefficients=0.0 MB" in repr(tv)
    big = TVariantNormals(*terrain_pair(60, 70))
    assert f"coefficients={big.nbytes / 1e6:.1f} MB" in repr(big) and big.nbytes > 1e5


# -- reference weightings


def test_reference_weightings_known_answer():
    # vertex 0 in two faces: a right angle of area 1 (normal +z) and an angle of
    # atan(1/2) of area 1/2 (normal +x)
    v = np.array([[0.0, 0, 0], [2, 0, 0], [0, 1, 0], [0, 2, 1]])
    f = np.array([[0, 1, 2], [0, 2, 3]])

    def unit(x):
        x = np.asarray(x, dtype=np.float64)
        return x / np.linalg.norm(x)

    small = np.arctan(0.5)
    want = {"area": unit([1, 0, 2]), "inverse-area": unit([2, 0, 1]), "equal": unit([1, 0, 1]),
            "angle": unit([small, 0, np.pi / 2])}
    for weighting, w in want.items():
        np.testing.assert_allclose(reference_vertex_normals(v, f, weighting)[0], w, atol=1e-14)
    # vertex 2 is the third corner of one face (angle atan(2)) and the second of the
    # other (135 degrees)
    np.testing.assert_allclose(reference_vertex_normals(v, f, "angle")[2],
                               unit([0.75 * np.pi, 0, np.arctan(2.0)]), atol=1e-14)
    # every scheme gives the +z normal on a flat grid, and faces of zero area count zero
    g, gf = grid(4, 4)
    g[5] = g[6]  # the faces on the edge 5-6 have zero area
    g[5, 2] = g[6, 2] = 0.0
    assert (np.linalg.norm(reference_face_normals(g, gf), axis=1) == 0).sum() == 2
    for weighting in mesh3d.normals.WEIGHTINGS:
        n, bad = reference_vertex_normals(g, gf, weighting, return_mask=True)
        assert not bad.any()
        np.testing.assert_allclose(n, [[0, 0, 1]] * len(g), atol=1e-14)


def test_reference_matches_a_plain_face_loop():
    v0, v1, f = random_pair(9)
    ref = raw_reference(v1, f)
    ref /= np.linalg.norm(ref, axis=1, keepdims=True)
    np.testing.assert_allclose(reference_vertex_normals(v1, f), ref, atol=1e-12)


# -- from_morph


def test_from_morph_uses_source_target_and_faces():
    v0, v1, f = random_pair(4)
    m = SimpleNamespace(source=v0, target=v1, faces=f)
    np.testing.assert_array_equal(TVariantNormals.from_morph(m).vertex(0.3),
                                  TVariantNormals(v0, v1, f).vertex(0.3))
    assert TVariantNormals.from_morph(m, dtype="float32").dtype == np.float32
    with pytest.raises(InvalidMeshError, match="got SimpleNamespace without 'faces'"):
        TVariantNormals.from_morph(SimpleNamespace(source=v0, target=v1))
    with pytest.raises(InvalidMeshError, match="same vertices.*m.at\\(0.0\\), m.at\\(1.0\\)"):
        TVariantNormals.from_morph(SimpleNamespace(source=v0, target=v1[:-1], faces=f))
    # a supermesh morph keeps its input meshes as source and target: fewer vertices
    # than its faces index
    with pytest.raises(InvalidMeshError, match="^from_morph: faces: expected vertex indices"):
        TVariantNormals.from_morph(SimpleNamespace(source=v0[:30], target=v1[:30], faces=f))


# -- inputs


def test_callers_arrays_are_never_changed_nor_shared():
    v0, v1, f = random_pair(6)
    copies = [v0.copy(), v1.copy(), f.copy()]
    tv = TVariantNormals(v0, v1, f)
    before = tv.vertex(0.4)
    tv.face(0.4)
    reference_vertex_normals(v0, f, "angle")
    face_normal_coefficients(v0, v1, f)
    for a, b in zip((v0, v1, f), copies):
        np.testing.assert_array_equal(a, b)
    fresh = TVariantNormals(v0, v1, f)
    want_at, want_face = fresh.at(0.3), fresh.face(0.3)
    fresh = TVariantNormals(v0, v1, f)
    v0 += 1.0
    v1[:] = 0.0
    f[:] = [0, 1, 2]
    np.testing.assert_array_equal(tv.vertex(0.4), before)
    np.testing.assert_array_equal(fresh.at(0.3), want_at)
    np.testing.assert_array_equal(fresh.face(0.3), want_face)


BAD_MESHES = [
    ("not numbers", lambda v, f: (["a", "b"], v, f), "v0: expected an \\(N, 3\\) array of"),
    ("1-D", lambda v, f: (v.ravel(), v, f), "v0: expected an \\(N, 3\\) array, got 1 dim"),
    ("2 columns", lambda v, f: (v[:, :2], v, f), "got shape \\(42, 2\\)"),
    ("NaN", lambda v, f: (np.where(np.arange(42)[:, None] == 4, np.nan, v), v, f),
     "finite coordinates.*first \\[4\\]"),
    ("inf in v1", lambda v, f: (v, np.where(v > 5, np.inf, v), f), "v1: expected finite"),
    ("v1 rows", lambda v, f: (v, v[:-2], f), "v1: expected the shape of v0"),
    ("faces float", lambda v, f: (v, v, f + 0.5), "faces: expected integer vertex indices"),
    ("faces bool", lambda v, f: (v, v, f > 3), "faces: expected an \\(F, 3\\) array of vertex"),
    ("faces strings", lambda v, f: (v, v, f.astype(str)), "dtype <U"),
    ("faces 1-D", lambda v, f: (v, v, f.ravel()), "faces: expected an \\(F, 3\\) array, got 1"),
    ("fractions 1-D", lambda v, f: (v, v, f.ravel() + 0.5), "got 1 dimension"),  # shape first
    ("faces ragged", lambda v, f: (v, v, [[0, 1, 2], [0, 1]]), "vertex indices, got list"),
    ("faces complex", lambda v, f: (v, v, f + 0j), "dtype complex128"),
    ("quads", lambda v, f: (v, v, np.column_stack([f, f[:, :1]])), "of triangles, got shape"),
    ("index too big", lambda v, f: (v, v, np.where(f == 41, 42, f)), "in \\[0, 41\\].*to 42"),
    ("negative", lambda v, f: (v, v, np.where(f == 0, -1, f)), "from -1"),
    ("repeated corner", lambda v, f: (v, v, np.vstack([f, [[1, 1, 2]]])),
     "repeated vertex in 1 face\\(s\\), first \\[60\\]"),
    ("repeated 1-2", lambda v, f: (v, v, np.vstack([f, [[3, 1, 1]]])), "repeated vertex in 1"),
    ("repeated 0-2", lambda v, f: (v, v, np.vstack([[[1, 3, 1]], f])), "first \\[0\\]"),
]


@pytest.mark.parametrize("make,match", [b[1:] for b in BAD_MESHES], ids=[b[0] for b in BAD_MESHES])
def test_bad_meshes_are_refused_with_a_message(make, match):
    v, _, f = random_pair(0)
    a, b, c = make(v, f)
    with pytest.raises(InvalidMeshError, match=match) as info:
        TVariantNormals(a, b, c)
    assert isinstance(info.value, GrowmorphError) and isinstance(info.value, ValueError)
    if b is v:  # the functions on one mesh check the same
        with pytest.raises(InvalidMeshError, match=match.replace("v0", "v")):
            reference_vertex_normals(a, c)


def test_face_normal_coefficients_checks_its_inputs():
    v0, v1, f = random_pair(0)
    with pytest.raises(InvalidMeshError, match="^v0: expected finite"):
        face_normal_coefficients(np.full_like(v0, np.nan), v1, f)
    with pytest.raises(InvalidMeshError, match="^v1: expected an \\(N, 3\\)"):
        face_normal_coefficients(v0, v1[:, :2], f)
    with pytest.raises(InvalidMeshError, match="^v1: expected the shape of v0, \\(42, 3\\)"):
        face_normal_coefficients(v0, v1[:5], f)
    with pytest.raises(InvalidMeshError, match="^faces: expected vertex indices in"):
        face_normal_coefficients(v0, v1, f + 1)
    with pytest.raises(InvalidMeshError, match="^v: expected an \\(N, 3\\)"):
        reference_face_normals(v0[:, :2], f)


def test_integral_float_faces_are_taken():
    v0, v1, f = random_pair(1)
    np.testing.assert_array_equal(TVariantNormals(v0, v1, f.astype(float)).vertex(0.5),
                                  TVariantNormals(v0, v1, f).vertex(0.5))


@pytest.mark.parametrize("t,match", [(np.nan, "finite"), ([0.1, np.inf], "finite"),
                                     ([[0.1, 0.2]], "1-D"), ("soon", "a number")])
def test_bad_times_are_refused(t, match):
    tv = TVariantNormals(*random_pair(0))
    for call in (tv.vertex, tv.face, tv.at):
        with pytest.raises(InvalidOptionError, match=match):
            call(t)


def test_bad_options_are_refused():
    v0, v1, f = random_pair(0)
    with pytest.raises(InvalidOptionError, match="^dtype: expected one of"):
        TVariantNormals(v0, v1, f, dtype="float16")
    with pytest.raises(InvalidOptionError, match="^dtype: expected one of"):
        TVariantNormals(v0, v1, f, dtype="sixty-four")
    with pytest.raises(InvalidOptionError, match="^weighting: expected one of"):
        reference_vertex_normals(v0, f, "cotangent")


def test_an_empty_mesh_has_no_normals():
    tv = TVariantNormals(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3), dtype=int))
    assert tv.vertex(0.5).shape == (0, 3) and tv.face([0.1, 0.2]).shape == (2, 0, 3)
    n, bad = reference_vertex_normals(np.zeros((2, 3)), np.zeros((0, 3), int), return_mask=True)
    assert bad.all() and (n == 0).all()


# -- the docstrings' examples run (the default test paths do not collect mesh3d)


@pytest.mark.parametrize("module", [mesh3d.normals, mesh3d.normal_interpolation])
def test_docstring_examples(module):
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= 10 and result.failed == 0
