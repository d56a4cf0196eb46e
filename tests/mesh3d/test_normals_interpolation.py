"""Interpolated normals, error measures and quaternion correction (mesh3d.normal_interpolation)."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from growmorph.errors import InvalidOptionError
from mesh3d.errors import InvalidMeshError
from mesh3d.normal_interpolation import (
    FACE_METHODS,
    VERTEX_METHODS,
    QuaternionCorrection,
    aae,
    adh,
    angles,
    correction_quaternions,
    frame_quaternions,
    interpolate_face_normals,
    interpolate_vertex_normals,
    interpolation_error,
    lagrange,
    lerp,
    matrix_to_quaternion,
    qslerp,
    quaternion_normal,
    quaternion_slerp,
    rotate,
    slerp,
    spherical_de_casteljau,
)
from mesh3d.normals import TVariantNormals, reference_vertex_normals

_spec = importlib.util.spec_from_file_location(
    "_normals_factories", Path(__file__).with_name("test_normals.py"))
_factories = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_factories)
terrain_pair, random_pair, rotation = (_factories.terrain_pair, _factories.random_pair,
                                       _factories.rotation)

unit_vectors = st.lists(st.floats(-1, 1), min_size=3, max_size=3).filter(
    lambda v: np.linalg.norm(v) > 1e-3).map(lambda v: np.asarray(v) / np.linalg.norm(v))


def exact_faces(tv, ts):
    n = tv.face(ts)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


# -- the comparison of table 6.2 -------------------------------------------------------------


@pytest.mark.parametrize("method", FACE_METHODS)
def test_every_method_gives_the_exact_normal_at_both_ends(method):
    v0, v1, f = terrain_pair(12, 14)
    tv = TVariantNormals(v0, v1, f)
    got = interpolate_face_normals(tv, [0.0, 1.0], method)
    assert got.shape == (2, len(f), 3)
    assert float(np.nanmax(angles(got, exact_faces(tv, [0.0, 1.0])))) < 1e-6
    np.testing.assert_allclose(np.linalg.norm(got, axis=-1), 1.0, atol=1e-12)
    assert interpolate_face_normals(tv, 0.5, method).shape == (len(f), 3)


def test_errors_rank_as_in_table_6_2():
    v0, v1, f = terrain_pair(30, 35)
    tv = TVariantNormals(v0, v1, f)
    ts = np.linspace(0, 1, 21)
    exact = exact_faces(tv, ts)
    e = {m: interpolation_error(exact, interpolate_face_normals(tv, ts, m)) for m in FACE_METHODS}
    assert e["t-variant"] < 1e-6 * e["linear"]
    assert e["cubic"] < e["quadratic"] < e["linear"]
    assert e["cubic"] < 0.5 * e["linear"]
    assert e["de-casteljau"] < e["linear"]
    assert e["vector-slerp"] > 0 and e["quaternion-slerp"] > 0
    assert e["linear"] > 0


@pytest.mark.parametrize("method", VERTEX_METHODS)
def test_vertex_methods_end_at_the_exact_normals(method):
    v0, v1, f = terrain_pair(10, 11)
    tv = TVariantNormals(v0, v1, f)
    got = interpolate_vertex_normals(tv, [0.0, 0.4, 1.0], method)
    assert got.shape == (3, len(v0), 3)
    exact = tv.vertex([0.0, 0.4, 1.0])
    assert float(np.nanmax(angles(got[[0, 2]], exact[[0, 2]]))) < 1e-6
    if method == "t-variant":
        assert float(np.nanmax(angles(got[1], exact[1]))) < 1e-9
    else:
        assert float(np.nanmax(angles(got[1], exact[1]))) > 1e-6


def test_quadratic_through_unnormalised_face_normals_is_the_t_variant_cross_product():
    v0, v1, f = random_pair(8)
    tv = TVariantNormals(v0, v1, f)
    keys = tv.face([0.0, 0.5, 1.0])
    ts = np.linspace(-0.3, 1.3, 9)
    np.testing.assert_allclose(lagrange(keys, [0, 0.5, 1], ts, normalize=False), tv.face(ts),
                               atol=1e-12)


def test_bad_methods_and_key_times():
    tv = TVariantNormals(*random_pair(0))
    with pytest.raises(InvalidOptionError, match="method"):
        interpolate_face_normals(tv, 0.5, "bezier")
    with pytest.raises(InvalidOptionError, match="method"):
        interpolate_vertex_normals(tv, 0.5, "quaternion-slerp")
    with pytest.raises(InvalidOptionError, match="distinct"):
        lagrange([[0, 0, 1], [0, 1, 0]], [0.5, 0.5], 0.2)
    with pytest.raises(InvalidOptionError, match="one per key"):
        lagrange([[0, 0, 1], [0, 1, 0]], [0.0, 0.5, 1.0], 0.2)
    with pytest.raises(InvalidOptionError, match="at least 2"):
        spherical_de_casteljau([[0, 0, 1]], 0.2)
    with pytest.raises(InvalidMeshError, match="vectors"):
        slerp([0, 1], [1, 0], 0.5)


# -- Lagrange and SLERP ----------------------------------------------------------------------------


def test_linear_interpolation_is_eq_6_6_normalised():
    n0, n1 = np.array([0.0, 0, 2]), np.array([2.0, 0, 0])
    for t in (0.0, 0.2, 0.7, 1.0):
        want = n0 + t * (n1 - n0)
        np.testing.assert_allclose(lerp(n0, n1, t), want / np.linalg.norm(want))
    assert lerp(n0, n1, [0.1, 0.2]).shape == (2, 3)


@settings(max_examples=60, deadline=None)
@given(a=unit_vectors, b=unit_vectors, t=st.floats(0, 1))
def test_slerp_moves_at_constant_angular_speed_on_the_great_circle(a, b, t):
    n = slerp(a, b, t)
    np.testing.assert_allclose(np.linalg.norm(n), 1.0, atol=1e-12)
    total = angles(a, b, degrees=False)
    if np.sin(total) > 1e-6:
        np.testing.assert_allclose(angles(a, n, degrees=False), t * total, atol=1e-9)
        np.testing.assert_allclose(angles(n, b, degrees=False), (1 - t) * total, atol=1e-9)
        # on the plane of a and b
        assert abs(np.dot(np.cross(a, b), n)) < 1e-9
    # Eq. 6.7 where it is defined
    if 1e-3 < total < np.pi - 1e-3:
        want = (np.sin((1 - t) * total) * a + np.sin(t * total) * b) / np.sin(total)
        np.testing.assert_allclose(n, want, atol=1e-9)


def test_slerp_of_parallel_antiparallel_and_zero_vectors():
    z = np.array([0.0, 0, 1])
    np.testing.assert_allclose(slerp(z, 3 * z, [0, 0.5, 1]), [z, z, z])
    half = slerp(z, -z, 0.5)
    assert abs(np.linalg.norm(half) - 1) < 1e-12 and abs(half @ z) < 1e-12
    np.testing.assert_allclose(slerp(z, -z, 1.0), -z, atol=1e-12)
    np.testing.assert_array_equal(slerp(z, [0, 0, 0], 0.5), [0, 0, 0])


def test_de_casteljau_of_two_controls_is_slerp_and_it_ends_at_the_controls():
    a, b = np.array([[0.0, 0, 1], [0, 1, 0]]), np.array([[1.0, 0, 0], [0, 0, 1]])
    ts = np.linspace(0, 1, 5)
    np.testing.assert_allclose(spherical_de_casteljau([a, b], ts), slerp(a, b, ts), atol=1e-14)
    c = np.array([[0.0, 0, 1], [0, 1, 1], [1, 1, 0], [1, 0, 0]])
    got = spherical_de_casteljau(c, [0.0, 1.0])
    np.testing.assert_allclose(got, [[0, 0, 1], [1, 0, 0]], atol=1e-14)
    # the middle controls pull the curve but are not on it
    mid = spherical_de_casteljau(c, 1 / 3)
    assert angles(mid, c[1] / np.linalg.norm(c[1])) > 1


# -- quaternions


@settings(max_examples=60, deadline=None)
@given(axis=unit_vectors, angle=st.floats(-np.pi, np.pi))
def test_quaternions_round_trip_rotation_matrices(axis, angle):
    r = rotation(axis, angle)
    q = matrix_to_quaternion(r)
    np.testing.assert_allclose(np.linalg.norm(q), 1.0, atol=1e-12)
    assert q[0] >= 0  # of q and -q, the one with w >= 0
    np.testing.assert_allclose(quaternion_normal(q), r[:, 2], atol=1e-12)
    for v in np.eye(3):
        np.testing.assert_allclose(rotate(q, v), r @ v, atol=1e-12)
    want = np.concatenate([[np.cos(angle / 2)], axis * np.sin(angle / 2)])
    np.testing.assert_allclose(np.abs(q @ want), 1.0, atol=1e-9)  # q or -q


def test_qslerp_halves_a_rotation_and_takes_the_short_way():
    qz = matrix_to_quaternion(rotation([0, 0, 1], 2.0))
    ident = np.array([1.0, 0, 0, 0])
    np.testing.assert_allclose(rotate(qslerp(ident, qz, 0.5), [1, 0, 0]),
                               rotation([0, 0, 1], 1.0) @ [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(rotate(qslerp(ident, -qz, 0.5), [1, 0, 0]),
                               rotation([0, 0, 1], 1.0) @ [1, 0, 0], atol=1e-12)
    assert qslerp(ident, qz, [0, 0.5, 1]).shape == (3, 4)
    np.testing.assert_allclose(qslerp(ident, ident, 0.3), ident)


def test_frames_of_eq_6_8_to_6_10_are_rotations_with_the_face_normals():
    v0, v1, f = random_pair(12)
    tri0, tri1 = v0[f], v1[f]
    q0, q1, ok = frame_quaternions(tri0, tri1)
    assert ok.all() and q0.shape == (len(f), 4)
    tv = TVariantNormals(v0, v1, f)
    np.testing.assert_allclose(quaternion_normal(q0), exact_faces(tv, 0.0), atol=1e-10)
    np.testing.assert_allclose(quaternion_normal(q1), exact_faces(tv, 1.0), atol=1e-10)
    # b1 = M b0 lies in the final face: its tangent t1 = b1 x n1 is a combination of the edges
    e1 = tri0[:, 1] - tri0[:, 0]
    t0 = rotate(q0, [1.0, 0, 0])
    np.testing.assert_allclose(t0, e1 / np.linalg.norm(e1, axis=1, keepdims=True), atol=1e-10)


def test_quaternion_slerp_of_a_rigidly_rotating_face_is_the_rotation():
    tri0 = np.array([[[0.0, 0, 0], [1, 0.2, 0], [0.3, 1, 0.1]]])
    axis, angle = np.array([1.0, 1.0, 0.3]), 1.2
    tri1 = tri0 @ rotation(axis, angle).T
    for t in (0.25, 0.5, 0.9):
        want = rotation(axis, t * angle) @ np.cross(tri0[0, 1] - tri0[0, 0],
                                                     tri0[0, 2] - tri0[0, 0])
        np.testing.assert_allclose(quaternion_slerp(tri0, tri1, t)[0],
                                   want / np.linalg.norm(want), atol=1e-12)


def test_quaternion_slerp_falls_back_to_vector_slerp_without_a_frame():
    tri0 = np.array([[[0.0, 0, 0], [1, 0, 0], [2, 0, 0]],  # zero area at t = 0
                     [[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]])
    tri1 = np.array([[[0.0, 0, 0], [1, 0, 0], [0, 1, 0]],
                     [[0.0, 0, 0], [1, 0, 0], [0, 0, 1]]])
    _, _, ok = frame_quaternions(tri0, tri1)
    assert ok.tolist() == [False, True]
    n = quaternion_slerp(tri0, tri1, 0.5)
    np.testing.assert_array_equal(n[0], [0, 0, 0])  # no normal at t = 0: nothing to slerp
    np.testing.assert_allclose(n[1], [0, -np.sqrt(0.5), np.sqrt(0.5)], atol=1e-12)


# -- error measures


def test_angles_are_accurate_near_zero_and_180_degrees():
    a = np.array([1.0, 0, 0])
    tiny = 1e-10
    assert abs(angles(a, [np.cos(tiny), np.sin(tiny), 0], degrees=False) - tiny) < 1e-20
    assert angles(a, -a) == 180.0
    assert np.isnan(angles(a, [0, 0, 0]))


def test_interpolation_error_aae_and_adh_known_answers():
    exact = np.array([[0.0, 0, 1], [0, 0, 1], [1, 0, 0], [0, 0, 0]])
    approx = np.array([[0.0, 1, 1], [0, 0, 5], [0, 1, 0], [0, 0, 1]])
    assert interpolation_error(exact, approx) == pytest.approx(135.0)
    assert interpolation_error(exact, approx, degrees=False) == pytest.approx(0.75 * np.pi)
    assert aae(exact, approx) == pytest.approx(135.0)
    per_frame = aae(np.stack([exact, exact]), np.stack([approx, exact]))
    np.testing.assert_allclose(per_frame, [135.0, 0.0])
    h = adh(exact, approx, bin_width=40)  # angles 45, 0, 90; the zero vector is left out
    np.testing.assert_allclose(h.edges, [0, 40, 80, 120, 160, 180])
    np.testing.assert_allclose(h.fractions, [1 / 3, 1 / 3, 1 / 3, 0, 0])
    h = adh(np.stack([exact, exact]), np.stack([approx, exact]), bin_width=7)
    assert h.fractions.shape == (2, 26) and h.edges[-1] == 180
    np.testing.assert_allclose(h.fractions.sum(axis=1), 1.0)
    with pytest.raises(InvalidOptionError, match="bin_width"):
        adh(exact, approx, bin_width=0)


# -- quaternion correction (6.5)


@settings(max_examples=60, deadline=None)
@given(f=unit_vectors, e=unit_vectors, scale=st.floats(0.1, 10))
def test_correction_quaternions_turn_fake_onto_exact(f, e, scale):
    q = correction_quaternions(scale * f, e)
    np.testing.assert_allclose(rotate(q, f), e, atol=1e-9)


def test_correction_of_parallel_antiparallel_and_zero_vectors():
    z = np.array([0.0, 0, 1])
    np.testing.assert_allclose(correction_quaternions(z, 2 * z), [1, 0, 0, 0])
    np.testing.assert_allclose(rotate(correction_quaternions(z, -z), z), -z, atol=1e-12)
    np.testing.assert_allclose(correction_quaternions(z, [0, 0, 0]), [1, 0, 0, 0])


def test_quaternion_correction_ends_at_the_wanted_normals():
    rng = np.random.default_rng(2)
    fake0, fake1, exact0, exact1 = (rng.normal(size=(6, 3)) for _ in range(4))
    qc = QuaternionCorrection(fake0, exact0, fake1, exact1)
    got = qc(np.stack([fake0, fake1]), [0.0, 1.0])
    assert float(np.max(angles(got, np.stack([exact0, exact1])))) < 1e-9
    np.testing.assert_allclose(np.linalg.norm(got, axis=-1),
                               np.linalg.norm(np.stack([fake0, fake1]), axis=-1))
    assert qc.quaternions([0.2, 0.4]).shape == (2, 6, 4)
    with pytest.raises(InvalidMeshError, match="shape"):
        qc(fake0, [0.0, 1.0])
    with pytest.raises(InvalidMeshError, match="one shape"):
        QuaternionCorrection(fake0, exact0[:3], fake1, exact1)


def test_t_variant_normals_corrected_towards_angle_weights():
    # figure 6.10: mimic the angle weighting with area-weighted t-variant normals
    v0, v1, f = terrain_pair(25, 30)
    tv = TVariantNormals(v0, v1, f)
    want = [reference_vertex_normals(tv.at(t), f, "angle") for t in (0.0, 1.0)]
    c = tv.corrected(*want)
    ts = np.linspace(0, 1, 11)
    got = c.vertex(ts)
    assert got.shape == (11, len(v0), 3) and got.dtype == np.float64
    np.testing.assert_allclose(np.linalg.norm(got, axis=-1), 1.0, atol=1e-12)
    truth = np.stack([reference_vertex_normals(tv.at(t), f, "angle") for t in ts])
    corrected = aae(got, truth)
    plain = aae(tv.vertex(ts), truth)
    assert corrected[0] < 1e-6 and corrected[-1] < 1e-6  # zero at both ends
    assert plain[0] > 1 and plain[-1] > 1
    assert (corrected[1:3] < plain[1:3]).all() and (corrected[-3:-1] < plain[-3:-1]).all()
    h = adh(got[5], truth[5])
    assert h.fractions[0] > 0.5  # most normals within 3 degrees in the middle
    np.testing.assert_allclose(c.vertex(0.0), got[0])
    with pytest.raises(InvalidMeshError, match="one normal per vertex"):
        tv.corrected(want[0][:-1], want[1])
    c32 = TVariantNormals(v0, v1, f, dtype="float32").corrected(*want)
    assert c32.vertex(0.5).dtype == np.float32


# -- each method is the function it names (the contract of the comparison) ------------


def test_each_face_method_interpolates_the_exact_keys_it_names():
    v0, v1, f = random_pair(13)
    tv = TVariantNormals(v0, v1, f)
    ts = np.array([0.1, 0.45, 0.8])

    def keys(*times):
        return exact_faces(tv, np.array(times))

    want = {
        "linear": lerp(*keys(0.0, 1.0), ts),
        "quadratic": lagrange(keys(0.0, 0.5, 1.0), [0.0, 0.5, 1.0], ts),
        "cubic": lagrange(keys(0.0, 1 / 3, 2 / 3, 1.0), [0.0, 1 / 3, 2 / 3, 1.0], ts),
        "t-variant": exact_faces(tv, ts),
        "vector-slerp": slerp(*keys(0.0, 1.0), ts),
        "de-casteljau": spherical_de_casteljau(keys(0.0, 1 / 3, 2 / 3, 1.0), ts),
        "quaternion-slerp": quaternion_slerp(v0[f], v1[f], ts),
    }
    assert set(want) == set(FACE_METHODS)
    for method, w in want.items():
        np.testing.assert_allclose(interpolate_face_normals(tv, ts, method), w, atol=1e-12,
                                   err_msg=method)
    # the methods differ from each other in between
    got = {m: interpolate_face_normals(tv, ts, m) for m in FACE_METHODS}
    for a in FACE_METHODS:
        for b in FACE_METHODS:
            if a < b:
                assert np.abs(got[a] - got[b]).max() > 1e-6, (a, b)


def test_each_vertex_method_interpolates_exact_vertex_normals():
    v0, v1, f = random_pair(14)
    tv = TVariantNormals(v0, v1, f)
    ts = np.array([0.2, 0.7])
    k = tv.vertex
    want = {
        "linear": lerp(k(0.0), k(1.0), ts),
        "quadratic": lagrange(k([0.0, 0.5, 1.0]), [0.0, 0.5, 1.0], ts),
        "cubic": lagrange(k([0.0, 1 / 3, 2 / 3, 1.0]), [0.0, 1 / 3, 2 / 3, 1.0], ts),
        "t-variant": k(ts),
        "vector-slerp": slerp(k(0.0), k(1.0), ts),
        "de-casteljau": spherical_de_casteljau(k([0.0, 1 / 3, 2 / 3, 1.0]), ts),
    }
    assert set(want) == set(VERTEX_METHODS)
    for method, w in want.items():
        np.testing.assert_allclose(interpolate_vertex_normals(tv, ts, method), w, atol=1e-12,
                                   err_msg=method)


def test_lagrange_of_one_key_is_that_key():
    np.testing.assert_allclose(lagrange([[0.0, 0, 2]], [0.3], [0.0, 0.9]), [[0, 0, 1]] * 2)


def test_measures_in_radians_and_histogram_bins():
    a = np.array([[0.0, 0, 1], [1, 0, 0]])
    b = np.array([[0.0, 1, 0], [1, 0, 0]])
    assert aae(a, b, degrees=False) == pytest.approx(np.pi / 2)
    h = adh(a, b)  # 3-degree bins by default, as in figure 6.11
    assert len(h.edges) == 61 and h.edges[1] == 3.0 and h.edges[-1] == 180.0
    assert h.fractions[0] == 0.5 and h.fractions[30] == 0.5
    np.testing.assert_allclose(adh(a, b, bin_width=180).fractions, [1.0])
    assert adh(a, b, bin_width=0.5).fractions.shape == (360,)
    with pytest.raises(InvalidOptionError, match="bin_width"):
        adh(a, b, bin_width=181)


@pytest.mark.parametrize("call,match", [
    (lambda: slerp([0, 1], [0, 0, 1], 0.5), "^n0: expected an"),
    (lambda: slerp([0, 0, 1], [0, np.nan, 1], 0.5), "^n1: expected finite"),
    (lambda: angles([0, 0, 1], [0, 1]), "^b: expected an"),
    (lambda: lagrange([[0, 1]], [0.0], 0.5), "^keys: expected an"),
    (lambda: spherical_de_casteljau([[0, 1], [1, 0]], 0.5), "^controls: expected an"),
    (lambda: correction_quaternions([0, 0, 1], [np.inf, 0, 0]), "^exact: expected finite"),
    (lambda: QuaternionCorrection([[0, 0, 1]], [[0, 0, 1]], [[0, 0, 1]], [[0, 1]]),
     "^exact1: expected an"),
    (lambda: QuaternionCorrection([[0, 0, 1]], [[0, 0, 1]], [[0, 0, 1]],
                                  [[0, 0, 1], [0, 0, 1]]), "^QuaternionCorrection: expected"),
    (lambda: QuaternionCorrection([[0, 0, 1]] * 2, [[0, 0, 1]] * 2, [[0, 0, 1]] * 2,
                                  [[0, 0, 1]] * 2)(np.zeros((3, 3)), 0.5),
     "^fake: expected shape \\(2, 3\\)"),
])
def test_bad_vectors_are_named_in_the_message(call, match):
    with pytest.raises(InvalidMeshError, match=match):
        call()


def test_corrected_normals_check_their_targets():
    tv = TVariantNormals(*random_pair(0))
    good = tv.vertex(0.0)
    with pytest.raises(InvalidMeshError, match="^exact0: expected one normal per vertex"):
        tv.corrected(good[:3], good)
    with pytest.raises(InvalidMeshError, match="^exact1: expected finite"):
        tv.corrected(good, np.full_like(good, np.nan))
