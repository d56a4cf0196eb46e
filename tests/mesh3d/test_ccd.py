"""Continuous collision detection (mesh3d.ccd): constructed contacts, degenerate
families, exact (Fraction) checks near the decision boundary, meshes."""

import importlib.util
from fractions import Fraction as Fr
from pathlib import Path

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from mesh3d import ccd
from mesh3d.ccd import (
    NEAR,
    edge_edge,
    edge_edge_cubic,
    first_contact,
    point_triangle,
    point_triangle_cubic,
    triangle_triangle,
)
from mesh3d.ccd_cases import edge_edge_queries, point_triangle_queries
from mesh3d.ccd_geom import (
    point_segment_distance,
    point_triangle_distance,
    segment_segment_distance,
    triangles_intersect,
)
from mesh3d.ccd_poly import bands, bracketed_root, critical_points, deflate, horner, rejects
from mesh3d.errors import InvalidMeshError

_spec = importlib.util.spec_from_file_location("ccd_oracle",
                                               Path(__file__).with_name("test_ccd_oracle.py"))
exact = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(exact)

A, B, C = np.array([0.0, 0, 0]), np.array([1.0, 0, 0]), np.array([0.0, 1, 0])


def size_of(q):
    q = np.asarray(q).reshape(-1, 3)
    return float(np.linalg.norm(q.max(0) - q.min(0)))


def tri_distance(T, U):
    """Distance of two triangles (3, 3): the smallest of the 6 point-face and 9
    edge-edge distances."""
    T, U = np.asarray(T), np.asarray(U)
    ds = []
    for k in range(3):
        ds.append(point_triangle_distance(T[k][None], U[0][None], U[1][None], U[2][None])[0])
        ds.append(point_triangle_distance(U[k][None], T[0][None], T[1][None], T[2][None])[0])
        for m in range(3):
            ds.append(segment_segment_distance(T[k][None], T[(k + 1) % 3][None], U[m][None],
                                               U[(m + 1) % 3][None])[0])
    return min(ds)


def dist_at(kind, q, t):
    """Float distance of the query's primitives at time t; q (8, 3)."""
    x = [q[2 * j] + t * (q[2 * j + 1] - q[2 * j]) for j in range(4)]
    x = [y[None] for y in x]
    if kind == "pt":
        return float(point_triangle_distance(*x)[0])
    return float(segment_segment_distance(*x)[0])


# --- the polynomial machinery --------------------------------------------------------------


def test_bracketed_root_converges_where_newton_alone_stalls():
    # (t - 1/2)**3: f' = 0 at the root; t**3 - 2t + 2 style cycles; flat tails
    c = np.array([[-0.125, 0.75, -1.5, 1.0],      # (t - 0.5)**3
                  [-1e-3, 0.0, 0.0, 1.0],         # t**3 - 1e-3: root 0.1
                  [-0.5, 1.0, 0.0, 0.0]])         # linear
    r = bracketed_root(c, np.ones(3), np.zeros(3), np.zeros(3), np.ones(3))
    np.testing.assert_allclose(r, [0.5, 0.1, 0.5], atol=2e-6)
    np.testing.assert_allclose(r[1:], [0.1, 0.5], atol=1e-15)


def test_critical_points_and_deflation():
    cp = np.sort(critical_points(np.array([[0.0, -3.0, 0.0, 1.0]])), axis=1)
    np.testing.assert_allclose(cp, [[-1.0, 1.0]])
    q = deflate(np.array([[-6.0, 11.0, -6.0, 1.0]]), np.array([1.0]))
    np.testing.assert_allclose(q, [[6.0, -5.0, 1.0, 0.0]])


def test_bands_hold_every_root_in_order():
    rng = np.random.default_rng(3)
    r = rng.uniform(-0.2, 1.2, (500, 3))
    lead = rng.choice([-1.0, 1.0], 500) * rng.uniform(0.5, 3, 500)
    c = np.stack([-r.prod(1), r[:, 0] * r[:, 1] + r[:, 1] * r[:, 2] + r[:, 0] * r[:, 2],
                  -r.sum(1), np.ones(500)], axis=1) * lead[:, None]
    eps = np.full(500, 1e-12)
    valid, a, b = bands(c, eps, np.zeros(500), np.ones(500))
    assert valid.shape == a.shape == b.shape == (500, 3)
    for i in range(500):
        inside = [x for x in r[i] if 0 <= x <= 1]
        got = [(a[i, j], b[i, j]) for j in range(3) if valid[i, j]]
        for x in inside:  # every root in some band
            assert any(lo - 1e-12 <= x <= hi + 1e-12 for lo, hi in got), (r[i], got)
        for lo, hi in got:  # every band small or holding a root
            assert lo <= hi
            assert any(lo - 1e-6 <= x <= hi + 1e-6 for x in r[i])
        starts = [lo for lo, _ in got]
        assert starts == sorted(starts)


def test_rejects_never_drop_a_root():
    rng = np.random.default_rng(4)
    c = rng.normal(size=(4000, 4))
    rej = rejects(c, np.full(4000, 1e-12))
    t = np.linspace(0, 1, 2001)
    vals = np.stack([horner(c, np.full(4000, x)) for x in t], axis=1)
    has_root = (vals.min(1) <= 0) & (vals.max(1) >= 0)
    assert not (rej & has_root).any()
    assert rej.sum() > 1000  # and it rejects a lot


# --- tables 7.1 and 7.2: degree reduction ------------------------------------------------------


def test_degree_reduction_point_triangle_table_7_1():
    z = np.zeros(3)
    # dyadic motions, so that equal motions stay equal in floating point
    p0, p1 = np.array([0.25, 0.25, 1.0]), np.array([0.375, 0.125, -1.0])
    b1, c1 = B + [0.125, 0.375, 0.25], C + [-0.25, 0.125, 0.5]
    # moving point, static plane: linear
    c, _ = point_triangle_cubic(p0, p1, A, A, B, B, C, C)
    assert c[0, 2] == 0 and c[0, 3] == 0 and c[0, 1] != 0
    # static point and plane: constant
    c, _ = point_triangle_cubic(p0, p0, A, A, B, B, C, C)
    assert (c[0, 1:] == 0).all()
    # translating plane: linear
    v = np.array([0.375, -0.125, 0.5])
    c, _ = point_triangle_cubic(p0, p1, A, A + v, B, B + v, C, C + v)
    assert c[0, 2] == 0 and c[0, 3] == 0
    # the point moves like vertex b: one degree less than a cubic
    d = b1 - B
    c, _ = point_triangle_cubic(p0, p0 + d, A, A + z + [0.125, 0, 0.25], B, b1, C, c1)
    assert c[0, 3] == 0 and c[0, 2] != 0
    # general motion: cubic
    c, _ = point_triangle_cubic(p0, p1, A, A + [0.125, 0, 0.25], B, b1, C, c1)
    assert c[0, 3] != 0


def test_degree_reduction_edge_edge_table_7_2():
    a0, b0 = np.array([0.0, 0, 0]), np.array([1.0, 0, 0])
    c0, d0 = np.array([0.5, -1, 1]), np.array([0.5, 1, 1])
    m = [np.array(x) for x in ([0.125, 0.25, -1], [0.375, -0.25, -2], [-0.125, 0.5, -1.5],
                               [0.25, 0.125, -0.5])]
    # static / static: constant
    c, _ = edge_edge_cubic(a0, a0, b0, b0, c0, c0, d0, d0)
    assert (c[0, 1:] == 0).all()
    # moving / static: quadratic at most
    c, _ = edge_edge_cubic(a0, a0 + m[0], b0, b0 + m[1], c0, c0, d0, d0)
    assert c[0, 3] == 0 and c[0, 2] != 0
    # one translating: quadratic
    c, _ = edge_edge_cubic(a0, a0 + m[0], b0, b0 + m[0], c0, c0 + m[2], d0, d0 + m[3])
    assert c[0, 3] == 0
    # both translating: linear
    c, _ = edge_edge_cubic(a0, a0 + m[0], b0, b0 + m[0], c0, c0 + m[2], d0, d0 + m[2])
    assert c[0, 3] == 0 and c[0, 2] == 0
    # an end of each moving alike (b like c): one degree less
    c, _ = edge_edge_cubic(a0, a0 + m[0], b0, b0 + m[1], c0, c0 + m[1], d0, d0 + m[3])
    assert c[0, 3] == 0 and c[0, 2] != 0
    c, _ = edge_edge_cubic(a0, a0 + m[0], b0, b0 + m[1], c0, c0 + m[2], d0, d0 + m[3])
    assert c[0, 3] != 0


def test_cubic_matches_the_triple_product():
    rng = np.random.default_rng(9)
    q = rng.normal(size=(8, 50, 3))
    c, eps = point_triangle_cubic(*q)
    for t in (0.0, 0.3, 1.0):
        x = [q[2 * j] + t * (q[2 * j + 1] - q[2 * j]) for j in range(4)]
        f = np.einsum("ij,ij->i", np.cross(x[2] - x[1], x[3] - x[1]), x[0] - x[1])
        np.testing.assert_allclose(horner(c, np.full(50, t)), f, atol=1e-12)
    assert (eps > 0).all()


# --- generic constructed contacts ---------------------------------------------------------------


@pytest.mark.parametrize("kind", ["pt", "ee"])
def test_generic_contacts_are_found_never_late(kind):
    rng = np.random.default_rng(11)
    gen, fn = ((point_triangle_queries, point_triangle) if kind == "pt"
               else (edge_edge_queries, edge_edge))
    q, tc = gen(rng, 3000)
    res = fn(*q)
    assert res.hit.shape == res.toi.shape == (3000,)
    assert res.hit.all()
    assert (res.toi <= tc + 1e-12).all()
    assert (res.toi >= 0).all()
    close = np.abs(res.toi - tc) <= 1e-9
    assert close.mean() > 0.8
    for i in np.flatnonzero(~close):  # an earlier real contact
        assert dist_at(kind, q[:, i], res.toi[i]) < 1e-6 * size_of(q[:, i])


@pytest.mark.parametrize("kind", ["pt", "ee"])
def test_generic_contacts_match_the_exact_oracle(kind):
    rng = np.random.default_rng(12)
    gen, fn, orc = ((point_triangle_queries, point_triangle, exact.first_contact_pt)
                    if kind == "pt" else (edge_edge_queries, edge_edge, exact.first_contact_ee))
    q, _ = gen(rng, 40)
    res = fn(*q)
    for i in range(40):
        o = orc(q[:, i])
        assert o not in ("ambiguous", "degenerate")
        assert o is not None
        assert Fr(float(res.toi[i])) <= o[1]           # never later
        assert float(o[0]) - res.toi[i] <= 1e-9        # and close to it


@pytest.mark.parametrize("kind", ["pt", "ee"])
def test_misses_with_a_margin_are_misses(kind):
    rng = np.random.default_rng(13)
    gen, fn, orc = ((point_triangle_queries, point_triangle, exact.first_contact_pt)
                    if kind == "pt" else (edge_edge_queries, edge_edge, exact.first_contact_ee))
    q, tc = gen(rng, 60, margin=1e-6)
    res = fn(*q)
    checked = 0
    for i in range(60):
        o = orc(q[:, i])
        if o is None:  # the exact answer: no contact at any root
            checked += 1
            assert not res.hit[i]
        elif isinstance(o, tuple):  # another root is a real contact
            assert res.hit[i] and Fr(float(res.toi[i])) <= o[1]
    assert checked >= 30


# --- exact checks near the decision boundary -----------------------------------------------------


def _dyadic(rng, shape, bits=10):
    return np.round(rng.uniform(-1, 1, shape) * 2 ** bits) / 2 ** bits


@pytest.mark.parametrize("offset", [-2.0 ** -30, 0.0, 2.0 ** -40, 2.0 ** -20, 2.0 ** -12])
def test_point_on_the_edge_boundary_exact(offset):
    """At t = 1/2 the point is exactly in the plane, ``offset`` (barycentric) outside
    the edge bc (negative: inside). All values are dyadic, so the positions at
    1/2 are exact; the oracle decides with fractions."""
    rng = np.random.default_rng(int(1e6 * abs(offset)) + 7)
    n_checked = 0
    for _ in range(12):
        a, b, c = _dyadic(rng, (3, 3))
        lam = np.array([-offset, 0.5 + offset / 2, 0.5 + offset / 2])  # exact in binary
        p = lam[0] * a + lam[1] * b + lam[2] * c
        xs = [p, a, b, c]
        v = _dyadic(rng, (4, 3), bits=6)
        q = np.array([y for x, d in zip(xs, v) for y in (x - d / 2, x + d / 2)])
        if not np.array_equal(q[1::2] - q[0::2], v):  # positions must be exact
            continue
        o = exact.first_contact_pt(q)
        res = point_triangle(*q[:, None, :])
        s = size_of(q)
        if isinstance(o, tuple):
            assert res.hit[0], (offset, o)
            assert Fr(float(res.toi[0])) <= o[1]
            n_checked += 1
        elif o is None:
            # exact miss: allowed only within the documented tolerance
            if res.hit[0]:
                d = min(dist_at("pt", q, t) for t in np.linspace(res.toi[0], 1, 50))
                assert d <= 2 * NEAR * s * 1.01 + 1e-13 or offset < 2.0 ** -30
            if offset >= 2.0 ** -20:
                assert not res.hit[0]
            n_checked += 1
    assert n_checked >= 8


@pytest.mark.parametrize("offset", [-2.0 ** -30, 0.0, 2.0 ** -40, 2.0 ** -20])
def test_edge_crossing_at_the_end_exact(offset):
    """At t = 1/2 the lines cross exactly at b + offset (b - a): past the end b by
    ``offset`` of the segment (negative: inside), dyadic throughout."""
    rng = np.random.default_rng(int(1e6 * abs(offset)) + 8)
    n_checked = 0
    for _ in range(12):
        a, b = _dyadic(rng, (2, 3))
        x = b + offset * (b - a)
        dvec = _dyadic(rng, 3, bits=4)
        c, d = x - dvec / 2, x + dvec / 2
        xs = [a, b, c, d]
        v = _dyadic(rng, (4, 3), bits=6)
        q = np.array([y for p, dv in zip(xs, v) for y in (p - dv / 2, p + dv / 2)])
        if not np.array_equal(q[1::2] - q[0::2], v):
            continue
        o = exact.first_contact_ee(q)
        if o == "ambiguous":
            continue
        res = edge_edge(*q[:, None, :])
        if isinstance(o, tuple):
            assert res.hit[0] and Fr(float(res.toi[0])) <= o[1]
        elif o is None and offset >= 2.0 ** -20:
            assert not res.hit[0]
        n_checked += 1
    assert n_checked >= 8


@settings(max_examples=40, deadline=None)
@given(st.lists(st.integers(-64, 64), min_size=24, max_size=24))
def test_random_small_integer_queries_agree_with_the_oracle(ints):
    """Coordinates on a coarse grid hit the degenerate cases often (coplanar,
    parallel, touching at t = 0 or 1); the exact oracle decides."""
    q = np.array(ints, dtype=np.float64).reshape(8, 3) / 16
    for kind, fn, orc in (("pt", point_triangle, exact.first_contact_pt),
                          ("ee", edge_edge, exact.first_contact_ee)):
        o = orc(q)
        res = fn(*q[:, None, :])
        if isinstance(o, tuple):
            assert res.hit[0], (kind, q.tolist(), o)
            assert Fr(float(res.toi[0])) <= o[1]
        elif o is None and res.hit[0]:  # a near miss may be reported: how near?
            d = min(dist_at(kind, q, t) for t in np.linspace(res.toi[0], 1, 400))
            assert d <= 1e-3 * size_of(q), (kind, q.tolist())


# --- degenerate families ------------------------------------------------------------------------


def test_coplanar_motion_point_enters_through_an_edge():
    res = point_triangle([-1, 0.2, 0], [1, 0.2, 0], A, A, B, B, C, C)
    assert res.hit[0] and abs(res.toi[0] - 0.5) < 1e-12
    # the triangle moves in its plane onto a static point (edge x + y = 1 + t)
    v = np.array([1.0, 0, 0])
    res = point_triangle([1.5, 0.2, 0], [1.5, 0.2, 0], A, A + v, B, B + v, C, C + v)
    assert res.hit[0] and abs(res.toi[0] - 0.7) < 1e-12
    # in the plane, passing by
    res = point_triangle([-1, -0.5, 0], [2, -0.5, 0], A, A, B, B, C, C)
    assert not res.hit[0] and np.isinf(res.toi[0])


def test_coplanar_motion_through_a_vertex_and_edges_in_plane():
    res = point_triangle([2, 0, 0], [0.5, 0, 0], A, A, B, B, C, C)
    assert res.hit[0] and abs(res.toi[0] - 2 / 3) < 1e-12
    # coplanar edges: cd sweeps in the plane over ab's end b
    res = edge_edge(A, A, B, B, [2, -1, 0], [0, -1, 0], [2, 1, 0], [0, 1, 0])
    assert res.hit[0] and abs(res.toi[0] - 0.5) < 1e-12
    res = edge_edge(A, A, B, B, [2, -1, 0], [1.5, -1, 0], [2, 1, 0], [1.5, 1, 0])
    assert not res.hit[0]


def test_parallel_edges():
    res = edge_edge(A, A, B, B, [0.5, 1, 0], [0.5, -1, 0], [1.5, 1, 0], [1.5, -1, 0])
    assert res.hit[0] and abs(res.toi[0] - 0.5) < 1e-12
    # parallel, a plane apart: never touch
    res = edge_edge(A, A, B, B, [0.5, 1, 1e-3], [0.5, -1, 1e-3], [1.5, 1, 1e-3], [1.5, -1, 1e-3])
    assert not res.hit[0]
    # parallel, overlapping in y but not in x
    res = edge_edge(A, A, B, B, [1.5, 1, 0], [1.5, -1, 0], [2.5, 1, 0], [2.5, -1, 0])
    assert not res.hit[0]
    # collinear, sliding into each other: c reaches b at t = 2/3
    res = edge_edge(A, A, B, B, [2, 0, 0], [0.5, 0, 0], [3, 0, 0], [1.5, 0, 0])
    assert res.hit[0] and abs(res.toi[0] - 2 / 3) < 1e-12


def test_zero_motion():
    res = point_triangle(*[[0.2, 0.2, 0]] * 2, A, A, B, B, C, C)
    assert res.hit[0] and res.toi[0] == 0
    res = point_triangle(*[[0.2, 0.2, 1e-3]] * 2, A, A, B, B, C, C)
    assert not res.hit[0]
    res = edge_edge(A, A, B, B, [0.5, -1, 0], [0.5, -1, 0], [0.5, 1, 0], [0.5, 1, 0])
    assert res.hit[0] and res.toi[0] == 0
    res = edge_edge(A, A, B, B, [0.5, -1, 1e-3], [0.5, -1, 1e-3], [0.5, 1, 1e-3], [0.5, 1, 1e-3])
    assert not res.hit[0]


def test_touching_at_t0_and_t1():
    for p0, p1, want in (([0.2, 0.2, 0], [0.2, 0.2, 1], 0.0), ([0.2, 0.2, 1], [0.2, 0.2, 0], 1.0),
                         ([0, 0, 1], [0, 0, 0], 1.0), ([0.5, 0.5, 1], [0.5, 0.5, 0], 1.0)):
        res = point_triangle(p0, p1, A, A, B, B, C, C)
        assert res.hit[0] and res.toi[0] <= want and want - res.toi[0] < 1e-12
    res = edge_edge(A, A, B, B, [0.5, -1, 1], [0.5, -1, 0], [0.5, 1, 1], [0.5, 1, 0])
    assert res.hit[0] and 1 - res.toi[0] < 1e-12
    res = edge_edge(A, A, B, B, [1, -1, 1], [1, -1, 0], [1, 1, 1], [1, 1, 0])  # at the end b
    assert res.hit[0] and 1 - res.toi[0] < 1e-12
    # just missing at t = 1 by far more than the tolerance
    res = point_triangle([0.2, 0.2, 1], [0.2, 0.2, 1e-6], A, A, B, B, C, C)
    assert not res.hit[0]


def test_point_moving_like_a_vertex_and_tangent_contact():
    # the point rides with vertex a, above the tilting triangle: f = 1 - 0.8 t > 0
    d = np.array([0.0, 0, -2])
    res = point_triangle([0.2, 0.2, 1], [0.2, 0.2, -1], A, A + d, B, B, C, C)
    assert not res.hit[0]
    # a point grazing the plane (double root) inside the triangle at t = 1/2:
    # the triangle bends so that the point touches it and leaves
    res = point_triangle([0.25, 0.25, 0], [0.25, 0.25, 0], A + [0, 0, -1], A + [0, 0, 1],
                         B + [0, 0, -1], B + [0, 0, 1], C + [0, 0, -1], C + [0, 0, 1])
    assert res.hit[0] and abs(res.toi[0] - 0.5) < 1e-9


def test_tolerance_is_relative_to_size():
    """The same near miss, scaled by 1e-6 and by 1e6, and moved far away: same answers."""
    base = np.array([[0.2, 0.2, 1], [0.2, 0.2, -1], A, A, B, B, C, C], dtype=np.float64)
    outside = base.copy()
    outside[:2, 0] = [-1e-6, -1e-6]  # crosses the plane 1e-6 outside edge ca
    for s in (1e-6, 1.0, 1e6):
        for shift in (0.0, 1e3):
            r_in = point_triangle(*(base * s + shift * s)[:, None])
            r_out = point_triangle(*(outside * s + shift * s)[:, None])
            assert r_in.hit[0] and abs(r_in.toi[0] - 0.5) < 1e-9
            assert not r_out.hit[0]


def test_inputs_are_checked_and_not_changed():
    q = np.array([[0.2, 0.2, 1], [0.2, 0.2, -1], A, A, B, B, C, C], dtype=np.float64)
    keep = q.copy()
    point_triangle(*q)
    assert np.array_equal(q, keep)
    with pytest.raises(InvalidMeshError, match="shape"):
        point_triangle(q[0, :2], *q[1:])
    with pytest.raises(InvalidMeshError, match="finite"):
        edge_edge(np.array([np.nan, 0, 0]), *q[1:])
    with pytest.raises(InvalidMeshError, match="ndim"):
        edge_edge(np.zeros((2, 2, 3)), *q[1:])
    with pytest.raises(InvalidMeshError, match="length"):
        point_triangle(np.zeros((2, 3)), np.zeros((3, 3)), *q[2:])
    with pytest.raises(InvalidMeshError):
        triangle_triangle(np.zeros((2, 3)), np.zeros((2, 3)), np.zeros((2, 3)), np.zeros((2, 3)))


def test_vectorised_equals_one_by_one():
    rng = np.random.default_rng(21)
    q, _ = point_triangle_queries(rng, 30)
    qm, _ = point_triangle_queries(rng, 30, margin=1e-3)
    q = np.concatenate([q, qm], axis=1)
    res = point_triangle(*q)
    for i in range(60):
        one = point_triangle(*q[:, i])
        assert one.hit[0] == res.hit[i]
        assert one.toi[0] == res.toi[i] or (np.isinf(one.toi[0]) and np.isinf(res.toi[i]))


def _mixed_queries(kind, rng, k):
    """Generic contacts, misses by 1e-6 and 1e-9, contacts at t = 0 and 1, near-coplanar and
    small-integer (degenerate) queries, as one (8, n, 3) array."""
    gen = point_triangle_queries if kind == "pt" else edge_edge_queries
    parts = [gen(rng, k)[0], gen(rng, k, margin=1e-6)[0], gen(rng, k, margin=1e-9)[0],
             gen(rng, k, tc=np.zeros(k))[0], gen(rng, k, tc=np.ones(k))[0],
             gen(rng, k, speed=1e-7)[0]]
    ints = rng.integers(-4, 5, (8, k, 3)) / 4.0
    parts.append(ints)
    q = np.concatenate(parts, axis=1)
    flat = q.copy()
    flat[..., 2] *= 1e-9  # nearly coplanar motion
    return np.concatenate([q, flat], axis=1)


@pytest.mark.parametrize("kind", ["pt", "ee"])
def test_fast_path_agrees_with_the_careful_path(kind):
    """The usual rows are solved by newton_band and one distance test per band; the
    careful path (bands, then _earliest) on every row must agree: the same hits, and
    times within the band's width (both are never later than the contact)."""
    rng = np.random.default_rng(31)
    q = _mixed_queries(kind, rng, 400)
    k = ccd._PT if kind == "pt" else ccd._EE
    fast = ccd._solve(k, q)
    slow = ccd._solve(k, q, fast=False)
    assert np.array_equal(fast.hit, slow.hit)
    both = fast.hit
    assert np.abs(fast.toi[both] - slow.toi[both]).max() <= 1e-12


@pytest.mark.parametrize("kind", ["pt", "ee"])
def test_blocks_equal_one_call(kind, monkeypatch):
    rng = np.random.default_rng(32)
    q = _mixed_queries(kind, rng, 100)
    fn = point_triangle if kind == "pt" else edge_edge
    whole = fn(*q)
    monkeypatch.setattr(ccd, "CHUNK", 97)
    blocks = fn(*q)
    assert np.array_equal(whole.hit, blocks.hit)
    assert np.array_equal(whole.toi, blocks.toi)


def test_newton_band_encloses_the_band():
    """Where newton_band confirms a band, |f| > eps just outside it (exactly, with
    fractions) and f changes sign inside: the band holds the root."""
    from mesh3d.ccd_poly import newton_band
    rng = np.random.default_rng(33)
    r = rng.uniform(0, 1, (3, 2000))
    scale = rng.uniform(0.1, 10, 2000)
    # scale * (t - r0)(t - r1)(t - r2) around its root r0 (the rows with a clear sign
    # change there)
    c3 = scale
    c2 = -scale * r.sum(0)
    c1 = scale * (r[0] * r[1] + r[1] * r[2] + r[0] * r[2])
    c0 = -scale * r.prod(0)
    lo = r[0] - 0.3 * np.abs(r[0] - r[1:]).min(0)
    hi = r[0] + 0.3 * np.abs(r[0] - r[1:]).min(0)
    f = lambda t: ((c3 * t + c2) * t + c1) * t + c0  # noqa: E731
    flo, fhi = f(lo), f(hi)
    s = np.where(fhi >= flo, 1.0, -1.0)
    eps = 1e-14 * scale
    use = (s * flo < -eps) & (s * fhi > eps)
    ok, ta, tb = newton_band(c0[use], c1[use], c2[use], c3[use], s[use], lo[use], hi[use],
                             s[use] * flo[use], s[use] * fhi[use], eps[use])
    assert ok.mean() > 0.99
    for i in np.flatnonzero(ok)[:200]:
        j = np.flatnonzero(use)[i]
        cs = [Fr(float(x)) for x in (c0[j], c1[j], c2[j], c3[j])]

        def fx(t, cs=cs):
            t = Fr(float(t))
            return ((cs[3] * t + cs[2]) * t + cs[1]) * t + cs[0]
        sg, e = Fr(float(s[j])), Fr(float(eps[j]))
        assert ta[i] == lo[j] or sg * fx(ta[i]) < -e
        assert tb[i] == hi[j] or sg * fx(tb[i]) > e
        assert ta[i] <= r[0, j] <= tb[i] or abs(r[0, j] - 0.5 * (ta[i] + tb[i])) < 1e-12


def test_plane_distance_tests_match_the_distances():
    """The plane-wise within tests decide as the distances do: exactly, away from
    tol's rounding; segment ends passed by a little (the early bound of the lines'
    closest points) included."""
    from mesh3d.ccd_geom import (
        point_triangle_within_planes,
        segment_segment_within,
        segment_segment_within_planes,
    )
    rng = np.random.default_rng(34)
    n = 20000
    q, _ = edge_edge_queries(rng, n, margin=0.0)
    qm = [edge_edge_queries(rng, n, margin=m)[0] for m in (1e-9, 3e-9, 1e-8, 1e-6)]
    for qq in [q] + qm:
        t = rng.uniform(0, 1, n)
        x = [qq[2 * j] + t[:, None] * (qq[2 * j + 1] - qq[2 * j]) for j in range(4)]
        d = segment_segment_distance(*x)
        for tol in (1e-9, 2e-9, 1e-8, 1e-6):
            tl = np.full(n, tol)
            got = segment_segment_within_planes(*[y.T for y in x], tl)
            assert np.array_equal(got, segment_segment_within(*x, tl))
            far = d > tol * (1 + 1e-6)
            near = d <= tol * (1 - 1e-6)
            assert not got[far].any() and got[near].all()
    # at the edge-edge cubic's roots, the lines meet: the early bound decides there
    for m in (1e-9, 2e-9, 5e-9, 1e-6):
        qq, tc = edge_edge_queries(rng, n, margin=m)
        x = [qq[2 * j] + tc[:, None] * (qq[2 * j + 1] - qq[2 * j]) for j in range(4)]
        d = segment_segment_distance(*x)
        tl = np.full(n, 2e-9 * size_of(qq[:, 0]))
        got = segment_segment_within_planes(*[y.T for y in x], tl)
        assert np.array_equal(got, d <= tl)
    for m in (0.0, 1e-9, 1e-6):
        qq, tc = point_triangle_queries(rng, n, margin=m)
        x = [qq[2 * j] + tc[:, None] * (qq[2 * j + 1] - qq[2 * j]) for j in range(4)]
        d = point_triangle_distance(*x)
        for tol in (1e-9, 1e-8, 1e-6):
            tl = np.full(n, tol)
            got = point_triangle_within_planes(*[y.T for y in x], tl)
            assert np.array_equal(got, ccd.point_triangle_within(*x, tl))
            assert not got[d > tol * (1 + 1e-6)].any() and got[d <= tol * (1 - 1e-6)].all()


def _exact_seg_dist2(a, b, c, d):
    """Squared distance of segments ab, cd (3-vectors of floats), exactly (fractions)."""
    a, b, c, d = ([Fr(float(x)) for x in p] for p in (a, b, c, d))
    u = [b[i] - a[i] for i in range(3)]
    v = [d[i] - c[i] for i in range(3)]
    w = [a[i] - c[i] for i in range(3)]

    def dot(x, y):
        return sum(x[i] * y[i] for i in range(3))

    def q(s, t):
        g = [w[i] + s * u[i] - t * v[i] for i in range(3)]
        return dot(g, g)

    def clamp(x):
        return min(max(x, Fr(0)), Fr(1))

    uu, uv, vv, uw, vw = dot(u, u), dot(u, v), dot(v, v), dot(u, w), dot(v, w)
    cands = []
    den = uu * vv - uv * uv
    if den > 0:
        s = (uv * vw - vv * uw) / den
        t = (uu * vw - uv * uw) / den
        if 0 <= s <= 1 and 0 <= t <= 1:
            cands.append(q(s, t))
    for s in (Fr(0), Fr(1)):  # t optimal for this s: v.(w + s u - t v) = 0
        cands.append(q(s, clamp((vw + s * uv) / vv) if vv else Fr(0)))
    for t in (Fr(0), Fr(1)):  # s optimal: u.(w + s u - t v) = 0
        cands.append(q(clamp((t * uv - uw) / uu) if uu else Fr(0), t))
    return min(cands)


def test_segment_bound_is_conservative_exactly():
    """Where the lines meet (at the edge-edge cubic's roots) just past a segment's end,
    the plane-wise test's early bound decides; the exact distance (fractions) agrees:
    every 'farther than tol' is, and every 'within' is within. Nearly parallel edges
    (0.01 to 0.05 rad) included, near the bound's threshold."""
    from mesh3d.ccd_geom import segment_segment_within_planes
    rng = np.random.default_rng(35)
    rows = []
    for m in (5e-10, 1e-9, 1.5e-9, 2e-9, 3e-9, 1e-8):
        qq, tc = edge_edge_queries(rng, 150, margin=m)
        x = [qq[2 * j] + tc[:, None] * (qq[2 * j + 1] - qq[2 * j]) for j in range(4)]
        rows.append(x)
    # nearly parallel: cd turned towards ab by a small angle, crossing near b
    k = 150
    a = rng.uniform(-1, 1, (k, 3))
    b = rng.uniform(-1, 1, (k, 3))
    ab = (b - a) / np.linalg.norm(b - a, axis=1, keepdims=True)
    perp = np.cross(ab, rng.normal(size=(k, 3)))
    perp /= np.linalg.norm(perp, axis=1, keepdims=True)
    ang = rng.uniform(0.01, 0.05, (k, 1))
    dirc = np.cos(ang) * ab + np.sin(ang) * perp
    x0 = b + rng.uniform(0.5e-9, 4e-9, (k, 1)) * ab
    rows.append([a, b, x0 - 0.3 * dirc, x0 - 1.3 * dirc])
    n_far = n_in = 0
    for x in rows:
        tol = np.full(len(x[0]), 1e-9)
        got = segment_segment_within_planes(*[y.T for y in x], tol)
        for i in range(len(tol)):
            d2 = _exact_seg_dist2(x[0][i], x[1][i], x[2][i], x[3][i])
            t2 = Fr(float(tol[i])) ** 2
            if got[i]:
                assert d2 <= t2 * Fr(1000001, 1000000), i
                n_in += 1
            else:
                assert d2 > t2 * Fr(999999, 1000000), i
                n_far += 1
    assert n_far > 100 and n_in > 20


# --- static geometry -----------------------------------------------------------------------------


def test_static_distances():
    assert point_segment_distance(np.array([[2.0, 0, 0]]), A[None], B[None])[0] == 1.0
    assert point_triangle_distance(np.array([[0.2, 0.2, 0.5]]), A[None], B[None], C[None])[0] == 0.5
    d = point_triangle_distance(np.array([[2.0, 0, 0]]), A[None], B[None], 2 * B[None])
    assert d[0] == 0.0  # a degenerate triangle is its edges
    assert d[0] == 0.0
    d = segment_segment_distance(A[None], B[None], np.array([[2.0, 0, 0]]), np.array([[3.0, 0, 0]]))
    assert d[0] == 1.0


def test_moller_static_test_against_sampling():
    rng = np.random.default_rng(5)
    ta = rng.uniform(-1, 1, (400, 3, 3))
    tb = rng.uniform(-1, 1, (400, 3, 3)) + rng.uniform(-1, 1, (400, 1, 3))
    got = triangles_intersect(ta, tb)
    # reference: an edge of one crosses the other triangle (for non-coplanar pairs)
    ref = np.zeros(400, dtype=bool)
    for i in range(3):
        for s, t in ((ta, tb), (tb, ta)):
            p0, p1 = s[:, i], s[:, (i + 1) % 3]
            hit, toi = point_triangle(p0, p1, t[:, 0], t[:, 0], t[:, 1], t[:, 1], t[:, 2], t[:, 2])
            ref |= hit
    assert np.array_equal(got, ref)
    assert 20 < got.sum() < 380


def test_moller_coplanar_up_to_rounding():
    """Two triangles of one tilted plane (coordinates rounded off it): apart, or
    sharing a corner; as a terrain grid has them."""
    def lift(xy):
        xy = np.asarray(xy, dtype=np.float64)
        return np.column_stack([xy, 0.3 * xy[:, 0] + 0.7 * xy[:, 1] + 0.1])
    s = 0.987654321
    a = lift([[69.17, 20.0], [69.17 + s, 20.0], [69.17 + s, 21.0]])
    b = lift([[69.17, 21.0], [69.17 + s, 22.0], [69.17, 22.0]])
    assert not triangles_intersect(a[None], b[None])[0]
    assert not triangles_intersect(b[None], a[None])[0]
    c = lift([[69.17 + s, 21.0], [69.17 + 2 * s, 22.0], [69.17 + s, 22.0]])  # a's corner
    assert triangles_intersect(a[None], c[None])[0]
    d = lift([[69.5, 20.2], [69.9, 20.2], [69.9, 20.6]])  # inside a
    assert triangles_intersect(a[None], d[None])[0] and triangles_intersect(d[None], a[None])[0]


# --- triangles and meshes ------------------------------------------------------------------------


def _sampled_first(tri_a0, tri_a1, tri_b0, tri_b1, n):
    """The first of ``n`` frames in which Moller's test finds the two triangles meeting."""
    t = np.linspace(0, 1, n)[:, None, None]
    hit = triangles_intersect(tri_a0 + t * (tri_a1 - tri_a0), tri_b0 + t * (tri_b1 - tri_b0))
    return float(t[np.argmax(hit), 0, 0]) if hit.any() else None


def test_triangle_triangle_against_sampling():
    rng = np.random.default_rng(31)
    n_hits = 0
    for _ in range(60):
        a0 = rng.uniform(-1, 1, (1, 3, 3))
        b0 = rng.uniform(-1, 1, (1, 3, 3)) + [[[0, 0, 2.5]]]
        a1 = a0 + rng.normal(0, 0.6, (1, 3, 3))
        b1 = b0 + rng.normal(0, 0.6, (1, 3, 3)) - [[[0, 0, 2.5]]]
        res = triangle_triangle(a0, a1, b0, b1)
        ts = _sampled_first(a0, a1, b0, b1, 400)
        if ts is not None:
            assert res.hit[0] and res.toi[0] <= ts + 1e-12
            n_hits += 1
        if res.hit[0]:  # touching at the reported time (within the tolerance)
            t = res.toi[0]
            assert tri_distance((a0 + t * (a1 - a0))[0], (b0 + t * (b1 - b0))[0]) < 1e-8
    assert n_hits > 10


def test_triangle_triangle_early_reject_keeps_real_contacts():
    a = np.array([[[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]])
    b = np.array([[[0.2, 0.2, 1], [0.3, 0.2, 1], [0.2, 0.3, 1]]])
    assert triangle_triangle(a, a, b, b + [0, 0, 0.5]).hit[0] == np.False_
    res = triangle_triangle(a, a, b, b - [0, 0, 2])
    assert res.hit[0] and abs(res.toi[0] - 0.5) < 1e-12
    # edge through edge, no vertex inside a face
    c = np.array([[[0.5, -1, 1], [0.5, 1, 1], [3, 0, 1]]])
    res = triangle_triangle(a, a, c, c - [0, 0, 2])
    assert res.hit[0] and abs(res.toi[0] - 0.5) < 1e-12


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_triangle_triangle_touching_at_t1_from_either_side(side):
    """A vertex of B reaches A's face exactly at t = 1 (B's cubics are <= 0 or >= 0
    with a zero at the end: the early reject must keep them)."""
    a = np.array([[[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]])
    b = np.array([[[0.25, 0.25, 0], [0.5, 0.25, side], [0.25, 0.5, side]]])
    lift = np.array([0, 0, side])
    res = triangle_triangle(a, a, b + lift, b)
    assert res.hit[0] and 1 - res.toi[0] < 1e-12
    res = triangle_triangle(b + lift, b, a, a)  # the other order
    assert res.hit[0] and 1 - res.toi[0] < 1e-12
    res = triangle_triangle(a, a, b + 2 * lift, b + 1e-3 * lift)  # stops short
    assert not res.hit[0]


def _fold_morph(subdivisions=1):
    m = trimesh.creation.icosphere(subdivisions=subdivisions)
    v0 = np.array(m.vertices)
    v1 = v0.copy()
    top = v0[:, 2] > 0.2
    v1[top, 2] = -v0[top, 2] * 0.5 - 0.3  # the cap is pushed through the bottom
    return v0, v1, np.array(m.faces)


class _Morph:
    def __init__(self, v0, v1, faces):
        self.source, self.target, self.faces = v0, v1, faces


def test_first_contact_on_a_self_intersecting_morph_vs_sampling():
    v0, v1, f = _fold_morph()
    c = first_contact(_Morph(v0, v1, f))
    assert c is not None and 0 < c.time < 1
    i, j = c.faces
    assert not set(f[i]) & set(f[j])
    # sampled frames with Moller's test on all non-adjacent pairs
    fi, fj = np.triu_indices(len(f), 1)
    keep = ~(f[fi][:, :, None] == f[fj][:, None, :]).any(axis=(1, 2))
    fi, fj = fi[keep], fj[keep]
    first = None
    for t in np.linspace(0, 1, 1001):
        x = v0 + t * (v1 - v0)
        if triangles_intersect(x[f[fi]], x[f[fj]]).any():
            first = t
            break
    assert first is not None
    assert c.time <= first + 1e-12
    assert c.time >= first - 1 / 1000 - 1e-9
    # the pair reported touches at the reported time
    x = v0 + c.time * (v1 - v0)
    assert tri_distance(x[f[i]], x[f[j]]) < 1e-8
    # same answer from arrays
    assert first_contact(v0, v1, f) == c


def test_first_contact_none_on_a_morph_that_never_touches():
    m = trimesh.creation.icosphere(subdivisions=3)
    v0 = np.array(m.vertices)
    rng = np.random.default_rng(2)
    v1 = v0 * 1.5 + 0.02 * rng.normal(size=v0.shape) + [3.0, 0, 0]
    assert first_contact(v0, v1, m.faces) is None
    assert first_contact(v0, v0, m.faces) is None


def test_first_contact_on_terrain_that_folds():
    """A terrain patch (matplotlib's sample DEM) folded over itself."""
    from matplotlib import cbook
    data = cbook.get_sample_data("jacksboro_fault_dem.npz")  # an NpzFile
    dem = np.asarray(data["elevation"], dtype=np.float64)[:24, :24]
    ny, nx = dem.shape
    y, x = np.mgrid[0:ny, 0:nx].astype(np.float64)
    z = (dem - dem.mean()) / (dem.max() - dem.min()) * 3
    v0 = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    idx = np.arange(nx * ny).reshape(ny, nx)
    a, b = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel()
    c, d = idx[1:, :-1].ravel(), idx[1:, 1:].ravel()
    faces = np.concatenate([np.stack([a, b, d], 1), np.stack([a, d, c], 1)])
    assert first_contact(v0, v0 + [0, 0, 1.0], faces) is None
    # fold: the right half rotates over the left half about x = 11.5
    v1 = v0.copy()
    right = v0[:, 0] > 11.5
    v1[right, 0] = 23.0 - v0[right, 0]
    v1[right, 2] = -v0[right, 2] * 0.2 + 0.0
    c = first_contact(v0, v1, faces)
    assert c is not None
    x = v0 + c.time * (v1 - v0)
    i, j = c.faces
    assert tri_distance(x[faces[i]], x[faces[j]]) < 1e-8


def test_first_contact_input_errors():
    v = np.zeros((4, 3))
    with pytest.raises(InvalidMeshError, match="faces"):
        first_contact(v, v, [[0, 1, 7]])
    with pytest.raises(InvalidMeshError, match="same shape"):
        first_contact(v, np.zeros((5, 3)), [[0, 1, 2]])
    with pytest.raises(InvalidMeshError, match="source"):
        first_contact(object())
    assert first_contact(v, v, np.zeros((0, 3), dtype=int)) is None


def test_candidate_pairs_match_brute_force():
    rng = np.random.default_rng(8)
    lo = rng.uniform(0, 10, (300, 3))
    hi = lo + rng.uniform(0, 1.5, (300, 3))
    hi[:5] += 6.0  # a few big boxes
    got = [tuple(p) for p in ccd.candidate_pairs(lo, hi).tolist()]
    assert len(got) == len(set(got))
    got = set(got)
    i, j = np.triu_indices(300, 1)
    ok = np.all((lo[i] <= hi[j]) & (lo[j] <= hi[i]), axis=1)
    assert got == set(zip(i[ok].tolist(), j[ok].tolist()))
