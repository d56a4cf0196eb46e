"""Vertex snapping in the parametric domain (mesh3d.vertex_snapping) and its use in the merge."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import Delaunay

from growmorph.errors import InvalidOptionError
from mesh3d.mesh import boundary_loop, euler_characteristic, unique_edges
from mesh3d.mesh_morph import morph
from mesh3d.overlay import supermesh
from mesh3d.predicates import orient2d
from mesh3d.samples import terrain_disc
from mesh3d.vertex_snapping import DEFAULT_FRACTION, snap_to_vertices

from ..conftest import delaunay_disc

SQUARE = [[0, 0], [1, 0], [1, 1], [0, 1]]


def areas3(P, F):
    return 0.5 * np.linalg.norm(np.cross(P[F[:, 1]] - P[F[:, 0]], P[F[:, 2]] - P[F[:, 0]]), axis=1)


def areas2(uv, F):
    q = uv[F]
    return 0.5 * ((q[:, 1, 0] - q[:, 0, 0]) * (q[:, 2, 1] - q[:, 0, 1])
                  - (q[:, 1, 1] - q[:, 0, 1]) * (q[:, 2, 0] - q[:, 0, 0]))


def ccw(uv, F):
    return orient2d(uv[F[:, 0]], uv[F[:, 1]], uv[F[:, 2]]) > 0


def assert_exact_supermesh(sm, A, B):
    """Exact tiling of both inputs, every vertex on both, nothing flipped or flat, a disc."""
    for (V, F), pts, fmap, vf, vb in ((A, sm.source_points, sm.source_face,
                                       sm.vertex_source_face, sm.vertex_source_bary),
                                      (B, sm.target_points, sm.target_face,
                                       sm.vertex_target_face, sm.vertex_target_bary)):
        got = np.bincount(fmap, weights=areas3(pts, sm.faces), minlength=len(F))
        np.testing.assert_allclose(got, areas3(V, F), rtol=1e-9, atol=0)
        on = (vb[:, :, None] * V[F[vf]]).sum(axis=1)
        diag = np.linalg.norm(V.max(axis=0) - V.min(axis=0))
        assert np.abs(on - pts).max() <= 1e-9 * diag
    assert ccw(sm.uv, sm.faces).all(), "a flipped or flat face in the domain"
    assert euler_characteristic(sm.faces) == 1
    boundary_loop(sm.faces)
    assert np.array_equal(np.unique(sm.faces), np.arange(len(sm.uv)))


def face_identity(sm, A, B):
    """The Euler count Fa + Fb + 2X + 2C - 2S_i - S_b + 2 of the supermesh's faces."""
    bnd = np.zeros(len(sm.uv), bool)
    bnd[boundary_loop(sm.faces)] = True
    shared = (sm.source_vertex >= 0) & (sm.target_vertex >= 0)
    X = sm.n_crossings
    C = int(((sm.source_vertex < 0) & (sm.target_vertex < 0)).sum()) - X
    si, sb = int((shared & ~bnd).sum()), int((shared & bnd).sum())
    return len(A[1]) + len(B[1]) + 2 * X + 2 * C - 2 * si - sb + 2


def square_with_centre(centre, z=0.0):
    """The unit square fanned from one interior vertex."""
    V = np.array([[*p, 0.0] for p in SQUARE] + [[*centre, z]])
    F = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
    return V, F


def jittered_copy(seed, n_inner=40, amount=0.02, retriangulate=True):
    """A random disc and a copy with its inner points moved a little (re-triangulated)."""
    V, F = delaunay_disc(seed, n_boundary=12, n_inner=n_inner)
    rng = np.random.default_rng(seed + 1)
    W = V.copy()
    W[12:, :2] += rng.uniform(-amount, amount, (len(V) - 12, 2))
    W[:, 2] = 0.3 * np.sin(3 * W[:, 0]) * np.cos(2 * W[:, 1])
    G = F
    if retriangulate:
        G = Delaunay(W[:, :2]).simplices
        q = W[G, :2]
        cw = ((q[:, 1, 0] - q[:, 0, 0]) * (q[:, 2, 1] - q[:, 0, 1])
              - (q[:, 1, 1] - q[:, 0, 1]) * (q[:, 2, 0] - q[:, 0, 0])) < 0
        G = np.where(cw[:, None], G[:, ::-1], G)
    return (V, F), (W, G)


# --- known answers -------------------------------------------------------------------------

def test_a_snapped_pair_becomes_one_shared_vertex():
    A = square_with_centre((0.5, 0.5))
    B = square_with_centre((0.6, 0.55), z=0.2)
    plain = supermesh(A, B, anchor=(0, 0), snap=0)
    assert plain.n_crossings > 0 and plain.n_snapped == 0
    sm = supermesh(A, B, anchor=(0, 0))  # snaps by default
    assert sm.n_snapped == 1 and sm.n_crossings == 0
    assert len(sm.uv) == 5 and len(sm.faces) == 4  # the two fans are one fan
    k = np.nonzero(sm.source_vertex == 4)[0]
    assert sm.target_vertex[k].tolist() == [4]
    # the shared vertex is the source's centre at t = 0 and the target's at t = 1, exactly
    np.testing.assert_array_equal(sm.source_points[k[0]], A[0][4])
    np.testing.assert_array_equal(sm.target_points[k[0]], B[0][4])
    np.testing.assert_array_equal(sm.source_face, sm.target_face)
    assert_exact_supermesh(sm, A, B)


def test_identical_meshes_still_merge_into_themselves():
    V, F = delaunay_disc(11)
    sm = supermesh((V, F), (V, F), snap=DEFAULT_FRACTION)
    assert len(sm.uv) == len(V) and sm.n_crossings == 0
    np.testing.assert_array_equal(sm.source_vertex, np.arange(len(V)))
    np.testing.assert_array_equal(sm.target_vertex, np.arange(len(V)))
    assert sorted(map(tuple, np.sort(sm.faces, axis=1))) == sorted(map(tuple, np.sort(F, axis=1)))
    np.testing.assert_array_equal(sm.source_points, V)
    np.testing.assert_array_equal(sm.target_points, V)
    m = morph((V, F), (V, F))
    assert len(m.faces) == len(F)


def thin_star(j):
    """A square whose inner vertex ``j`` sits just above the edge a -> b across it.

    Vertices: the corners 0..3, a = 4 at (0, 0.5), b = 5 at (1, 0.5), the
    inner vertex 6 at ``j``; the triangle (a, b, j) is flat-ish.
    """
    uv = np.array(SQUARE + [[0, 0.5], [1, 0.5], list(j)], float)
    F = np.array([[0, 1, 5], [0, 5, 4], [4, 5, 6], [5, 2, 6], [2, 3, 6], [3, 4, 6]])
    return uv, F


def hexagon_fan(i):
    """The same square (with a and b) fanned from one inner vertex 6 at ``i``."""
    uv = np.array(SQUARE + [[0, 0.5], [1, 0.5], list(i)], float)
    F = np.array([[0, 1, 6], [1, 5, 6], [5, 2, 6], [2, 3, 6], [3, 4, 6], [4, 0, 6]])
    return uv, F


def test_a_snap_that_would_flip_a_face_is_refused():
    uv_m, F_m = thin_star((0.5, 0.55))
    uv_f, F_f = hexagon_fan((0.5, 0.45))  # 0.1 away, well within half an edge (0.25)
    assert ccw(uv_m, F_m).all() and ccw(uv_f, F_f).all()
    s = snap_to_vertices(uv_f, F_f, uv_m, F_m, fraction=0.5)
    assert s.refused == 1 and len(s.moved) == 0
    np.testing.assert_array_equal(s.uv, uv_m)
    # the same move the other way round keeps every triangle counter-clockwise: made
    s = snap_to_vertices(uv_m, F_m, uv_f, F_f, fraction=0.5)
    assert s.moved.tolist() == [6] and s.onto.tolist() == [6] and s.refused == 0
    assert ccw(s.uv, F_f).all()


def test_a_snap_that_would_nearly_flatten_a_face_is_refused():
    uv_m, F_m = thin_star((0.5, 0.6))
    uv_f, F_f = hexagon_fan((0.5, 0.52))  # triangle (a, b, j) would keep a fifth of its area
    s = snap_to_vertices(uv_f, F_f, uv_m, F_m, fraction=0.5)
    assert s.refused == 1 and len(s.moved) == 0
    s = snap_to_vertices(uv_f, F_f, uv_m, F_m, fraction=0.5, min_area_ratio=0.1)
    assert s.moved.tolist() == [6]
    np.testing.assert_array_equal(s.uv[6], uv_f[6])


def test_reach_is_a_fraction_of_the_shortest_edge():
    sq = np.array(SQUARE + [[0.5, 0.5]], float)
    fan = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
    off = sq.copy()
    off[4] += (0.2, 0.0)  # shortest edge at the moved centre: |(0.7, 0.5) - (1, 0)| = 0.583
    assert len(snap_to_vertices(sq, fan, off, fan, fraction=0.3).moved) == 0  # reach 0.175
    assert len(snap_to_vertices(sq, fan, off, fan, fraction=0.4).moved) == 1  # reach 0.233
    assert len(snap_to_vertices(sq, fan, off, fan, fraction=0.0).moved) == 0


def test_each_fixed_vertex_takes_one_moving_vertex_the_nearest():
    fixed = np.array(SQUARE + [[0.5, 0.5]], float)
    fan = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
    # two inner vertices near the one fixed centre: the nearer one wins
    uv = np.array(SQUARE + [[0.45, 0.5], [0.58, 0.5]], float)
    F = np.array([[0, 1, 4], [1, 5, 4], [1, 2, 5], [2, 3, 5], [3, 4, 5], [3, 0, 4]])
    assert ccw(uv, F).all()
    s = snap_to_vertices(fixed, fan, uv, F, fraction=1.0)
    assert s.moved.tolist() == [4] and s.onto.tolist() == [4]


def test_boundary_vertices_and_masked_vertices_stay():
    (V, F), (W, G) = jittered_copy(3, retriangulate=False)
    uv_a, uv_b = V[:, :2], W[:, :2]
    s = snap_to_vertices(uv_a, F, uv_b, G, fraction=1.0)
    assert len(s.moved) > 0
    np.testing.assert_array_equal(s.uv[:12], uv_b[:12])  # the boundary
    keep = np.ones(len(W), bool)
    keep[s.moved[0]] = False
    t = snap_to_vertices(uv_a, F, uv_b, G, fraction=1.0, movable=keep)
    assert s.moved[0] not in t.moved
    u = snap_to_vertices(uv_a, F, uv_b, G, fraction=1.0, targets=np.zeros(len(V), bool))
    assert len(u.moved) == 0


def test_boundary_vertices_neither_move_nor_are_targets():
    sq = np.array(SQUARE + [[0.5, 0.5]], float)
    fan = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
    big = np.array([[-1, -1], [2, -1], [2, 2], [-1, 2], [0.05, 0.0]], float)
    s = snap_to_vertices(big, fan, sq, fan, fraction=0.5)  # corner 0 is 0.05 from big's centre
    assert len(s.moved) == 0
    np.testing.assert_array_equal(s.uv, sq)
    s = snap_to_vertices(sq, fan, big, fan, fraction=0.5)  # nor is a boundary vertex a target
    assert len(s.moved) == 0


def test_the_matching_is_greedy_nearest_first_and_one_to_one():
    from mesh3d.vertex_snapping import _candidates

    rng = np.random.default_rng(7)
    pts = rng.uniform(0.1, 0.9, (60, 2))
    ring = np.array(SQUARE, float)
    uv_f = np.vstack([ring, pts])
    uv_m = np.vstack([ring, pts + rng.normal(0, 0.03, pts.shape)])
    F_f, F_m = Delaunay(uv_f).simplices, Delaunay(uv_m).simplices
    j, i = _candidates(uv_f, F_f, uv_m, F_m, 1.0, np.ones(64, bool), np.ones(64, bool))
    assert len(j) > 20
    assert len(set(j.tolist())) == len(j) and len(set(i.tolist())) == len(i)
    # brute force, in plain loops: each moving inner vertex's three nearest fixed inner
    # vertices, in reach when closer than the shorter of the two vertices' shortest edges;
    # then greedily the relatively nearest free pair
    def shortest(uv, F):
        out = np.full(len(uv), np.inf)
        for f in F.tolist():
            for a, b in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0])):
                d = float(np.hypot(*(uv[a] - uv[b])))
                out[a], out[b] = min(out[a], d), min(out[b], d)
        return out

    sf, sm = shortest(uv_f, F_f), shortest(uv_m, F_m)
    pairs = []
    for a in range(4, 64):
        d = np.hypot(*(uv_f[4:] - uv_m[a]).T)
        for b in (np.argsort(d, kind="stable")[:3] + 4).tolist():
            rel = d[b - 4] / min(sf[b], sm[a])
            if rel < 1:
                pairs.append((rel, a, b))
    want, used_a, used_b = [], set(), set()
    for _, a, b in sorted(pairs):
        if a not in used_a and b not in used_b:
            want.append((a, b))
            used_a.add(a)
            used_b.add(b)
    assert list(zip(j.tolist(), i.tolist())) == want


@pytest.mark.parametrize("kwargs", [{"fraction": -0.1}, {"fraction": 1.5},
                                    {"fraction": float("nan")}, {"fraction": "half"},
                                    {"min_area_ratio": 0.0}, {"min_area_ratio": 2.0}])
def test_bad_options_are_refused(kwargs):
    uv, F = hexagon_fan((0.5, 0.5))
    with pytest.raises(InvalidOptionError, match=next(iter(kwargs))):
        snap_to_vertices(uv, F, uv, F, **kwargs)


def test_morph_refuses_a_bad_snap():
    A, B = jittered_copy(2)
    for bad in (-0.5, 2, "far"):
        with pytest.raises(InvalidOptionError, match="fraction"):
            morph(A, B, snap=bad)


def test_masks_of_the_wrong_length_are_refused():
    uv, F = hexagon_fan((0.5, 0.5))
    with pytest.raises(InvalidOptionError, match="movable"):
        snap_to_vertices(uv, F, uv, F, movable=np.ones(3, bool))


def test_smaller_terrains_meet_the_face_target():
    """The benchmark's 3.1k-face terrain pair: 4.92x the inputs' faces without, under 4.5x with."""
    A = terrain_disc("jacksboro_fault_dem.npz", 45)
    B = terrain_disc("topobathy.npz", 44)
    nf = len(A[1]) + len(B[1])
    plain = supermesh(A, B, snap=0)
    sm = supermesh(A, B)
    assert len(plain.faces) > 4.5 * nf
    assert len(sm.faces) <= 4.5 * nf
    assert sm.n_crossings < plain.n_crossings and sm.n_snapped > 0
    assert len(sm.faces) == face_identity(sm, A, B)
    assert_exact_supermesh(sm, A, B)


def test_morph_snaps_by_default():
    A, B = jittered_copy(5)
    m = morph(A, B)
    off = morph(A, B, snap=0)
    assert m.meta["n_snapped"] > 0 and off.meta["n_snapped"] == 0
    assert len(m.faces) < len(off.faces)
    assert m.meta["n_crossings"] < off.meta["n_crossings"]
    # the ends still lie exactly on the inputs and tile them
    for t, (V, F), fmap in ((0.0, A, m.meta["source_face"]), (1.0, B, m.meta["target_face"])):
        got = np.bincount(fmap, weights=areas3(m.at(t), m.faces), minlength=len(F))
        np.testing.assert_allclose(got, areas3(V, F), rtol=1e-9, atol=0)


# --- properties ----------------------------------------------------------------------------

@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), fraction=st.floats(0.05, 1.0),
       ratio=st.floats(0.01, 1.0), amount=st.sampled_from([0.005, 0.03, 0.1]))
def test_snapping_never_folds_and_moves_only_within_reach(seed, fraction, ratio, amount):
    (V, F), (W, G) = jittered_copy(seed, amount=amount)
    uv_a, uv_b = V[:, :2].copy(), W[:, :2].copy()
    before = uv_b.copy()
    s = snap_to_vertices(uv_a, F, uv_b, G, fraction=fraction, min_area_ratio=ratio)
    np.testing.assert_array_equal(uv_b, before)  # the caller's array is not changed
    assert ccw(s.uv, G).all()
    # snapped vertices sit on their fixed vertex bit for bit, one to one
    np.testing.assert_array_equal(s.uv[s.moved], uv_a[s.onto])
    assert len(np.unique(s.onto)) == len(s.onto)
    # no other vertex moved, and no boundary vertex
    still = np.setdiff1d(np.arange(len(W)), s.moved)
    np.testing.assert_array_equal(s.uv[still], uv_b[still])
    edges, eoh = unique_edges(G)
    bnd = edges[np.bincount(eoh.ravel(), minlength=len(edges)) == 1].ravel()
    assert not np.isin(s.moved, bnd).any()
    # within reach: fraction of the shortest edge at the moving vertex
    length = np.linalg.norm(uv_b[edges[:, 0]] - uv_b[edges[:, 1]], axis=1)
    shortest = np.full(len(W), np.inf)
    np.minimum.at(shortest, edges.ravel(), np.repeat(length, 2))
    step = np.linalg.norm(s.uv[s.moved] - uv_b[s.moved], axis=1)
    assert (step < fraction * shortest[s.moved]).all()
    # every touched triangle kept its share of area
    assert (areas2(s.uv, G) >= ratio * areas2(uv_b, G) * (1 - 1e-12)).all()


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 10_000), fraction=st.floats(0.05, 1.0),
       jitter=st.booleans(), weights=st.sampled_from(["mean-value", "tutte"]))
def test_snapped_supermesh_tiles_exactly_on_random_delaunay_discs(seed, fraction, jitter,
                                                                  weights):
    if jitter:
        A, B = jittered_copy(seed, amount=0.03)
    else:
        A = delaunay_disc(seed, n_boundary=10 + seed % 7, n_inner=30)
        B = delaunay_disc(seed + 1, n_boundary=10 + seed % 5, n_inner=45)
    plain = supermesh(A, B, weights=weights, snap=0)
    sm = supermesh(A, B, weights=weights, snap=fraction)
    assert_exact_supermesh(sm, A, B)
    assert len(sm.faces) == face_identity(sm, A, B)
    shared = int(((sm.source_vertex >= 0) & (sm.target_vertex >= 0)).sum())
    assert shared >= sm.n_snapped
    if not sm.n_snapped:
        assert len(sm.faces) == len(plain.faces)
    # the thesis's walk of every edge gives the same supermesh on the snapped domain
    slow = supermesh(A, B, weights=weights, snap=fraction, walk=True)
    assert len(slow.faces) == len(sm.faces) and slow.n_crossings == sm.n_crossings

    def cells(s):
        """Each cell (source face, target face): its corners in the domain and its area."""
        out = {}
        for f, a, b, x in zip(s.faces, s.source_face, s.target_face,
                              areas3(s.source_points, s.faces)):
            corners, area = out.get((a, b), (set(), 0.0))
            out[(a, b)] = (corners | set(map(tuple, s.uv[f].tolist())), area + x)
        return {k: (c, round(float(x), 9)) for k, (c, x) in out.items()}

    assert cells(slow) == cells(sm)
