"""Compatible triangulations (thesis 4.2.4): valid in both polygons, same faces, outline kept."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, Polygon

from growmorph.baselines import compatible_triangulation
from growmorph.baselines._compatible import (
    UNSHARED,
    _spread_repeats,
    interior_diagonals,
    joint_triangles,
    outline_pairs,
    polygon_triangles,
    triangle_areas,
)
from growmorph.errors import InvalidOptionError, UnsupportedShapeError
from growmorph.geometry import as_ring, signed_area
from mesh3d.predicates import orient2d

from ...conftest import circle, square, star


def check_valid(ct, source, target):
    """Both vertex arrays triangulate their polygon: ccw (exact), areas sum, outline on it."""
    for pts, shape in ((ct.source_points, source), (ct.target_points, target)):
        poly = Polygon(as_ring(shape))
        f = ct.faces
        assert (orient2d(pts[f[:, 0]], pts[f[:, 1]], pts[f[:, 2]]) > 0).all()
        assert abs(triangle_areas(pts, f).sum() / poly.area - 1) < 1e-9
        outline = Polygon(pts[ct.boundary])
        assert outline.is_valid
        assert outline.symmetric_difference(poly).area < 1e-9 * poly.area
        # every input vertex is an outline vertex
        ring = as_ring(shape)
        got = {tuple(p) for p in pts[ct.boundary].tolist()}
        assert all(tuple(p) in got for p in ring.tolist())
    # one mesh: every vertex used, every inner edge in two faces, outline edges in one
    assert set(np.unique(ct.faces)) == set(range(len(ct.source_points)))
    e = np.sort(np.concatenate([ct.faces[:, [0, 1]], ct.faces[:, [1, 2]], ct.faces[:, [2, 0]]]),
                axis=1)
    _, count = np.unique(e, axis=0, return_counts=True)
    assert count.max() <= 2
    assert (count == 1).sum() == len(ct.boundary)


def test_square_to_rectangle_known():
    ct = compatible_triangulation(square(), [[0, 0], [3, 0], [3, 1], [0, 1]])
    assert len(ct.boundary) == 4 and ct.n_crossings == 0 and len(ct.faces) == 2
    check_valid(ct, square(), [[0, 0], [3, 0], [3, 1], [0, 1]])


@pytest.mark.parametrize("correspondence_method", ["sederberg", "merging"])
@pytest.mark.parametrize("triangulation", ["joint", "delaunay"])
def test_glyph_pairs_are_compatible(glyph_pair_list, correspondence_method, triangulation):
    for p in glyph_pair_list[:6]:
        ct = compatible_triangulation(p["source"], p["target"], correspondence_method,
                                      triangulation=triangulation)
        check_valid(ct, p["source"], p["target"])


def test_without_improvement_is_the_overlay_and_still_valid(glyph_pair_list):
    p = glyph_pair_list[0]
    raw = compatible_triangulation(p["source"], p["target"], improve=False)
    check_valid(raw, p["source"], p["target"])
    assert raw.flips == raw.collapses == 0
    assert len(raw.source_points) == len(raw.boundary) + raw.n_crossings
    better = compatible_triangulation(p["source"], p["target"])
    assert len(better.source_points) == len(better.boundary) + better.n_crossings \
        - better.collapses


def test_same_polygon_twice_needs_no_crossing():
    s = star(9)
    ct = compatible_triangulation(s, s)
    assert ct.n_crossings == 0
    assert np.array_equal(ct.source_faces, ct.target_faces)
    assert np.array_equal(ct.source_points, ct.target_points)


def test_joint_triangles_agree_when_one_triangulation_fits_both():
    p = circle(12)
    q = circle(12) * [2.0, 0.5]  # an affine image: every triangle of one fits the other
    fa, fb = joint_triangles(p, q)
    assert sorted(map(tuple, fa.tolist())) == sorted(map(tuple, fb.tolist()))
    assert len(fa) == 10


def test_interior_diagonals_refuse_chords_along_the_outline():
    ring = np.array([[0, 0], [1, 0], [2, 0], [2, 1], [0, 1.]])  # vertex 1 on a straight stretch
    ok = interior_diagonals(ring)
    assert not ok[0, 2]  # runs along the bottom edge
    assert ok[1, 3] and ok[1, 4]
    assert ok[0, 1] and ok[4, 0]  # edges
    faces = polygon_triangles(ring)
    assert len(faces) == 3
    assert (orient2d(ring[faces[:, 0]], ring[faces[:, 1]], ring[faces[:, 2]]) > 0).all()


def test_spread_repeats_known():
    pts = np.array([[0, 0], [1, 0], [1, 0], [1, 0], [1, 1.]])
    u = np.array([0.0, 0.2, 0.3, 0.4, 0.6])
    out = _spread_repeats(pts, u)
    assert out[2].tolist() == [1.0, 0.0]  # the middle of the run keeps the vertex
    assert np.allclose(out[1], [2 / 3, 0])  # on the edge before, at its parameter
    assert np.allclose(out[3], [1, 1 / 3])  # on the edge after
    assert np.array_equal(out[[0, 4]], pts[[0, 4]])


def test_outline_pairs_keep_the_correspondence_of_sederberg():
    a, b = as_ring(square()), as_ring(star(5))
    p, q, u = outline_pairs(a, b)
    assert len(p) == len(q) == len(u) and (np.diff(u) > 0).all() and u[0] == 0
    assert len(np.unique(p, axis=0)) == len(p) and len(np.unique(q, axis=0)) == len(q)


def test_refusals():
    holed = Polygon(square(s=4), [square(1, 1, 1)[::-1]])
    with pytest.raises(UnsupportedShapeError, match="no holes"):
        compatible_triangulation(holed, square())
    with pytest.raises(InvalidOptionError):
        compatible_triangulation(square(), star(), triangulation="ear")
    with pytest.raises(InvalidOptionError):
        compatible_triangulation(square(), star(), correspondence_method="linear")
    with pytest.raises(InvalidOptionError):
        compatible_triangulation(square(), star(), stiffness=2)


@pytest.mark.parametrize("a, b", [
    # found by hypothesis: points placed on one edge by merging, collinear only up to rounding
    ([[0.25980762, 1.15], [-0.37890625, 1.65628488], [-0.15625, 0.72936706]],
     [[0.28246817, 0.91256725], [-0.47139674, 1.38192126], [-1.375, 0.5],
      [0.35355339, 0.14644661]]),
    ([[1.0, 0.0], [-0.5, 0.8660254], [-0.5, -0.8660254]],
     [[0.5, 0.8660254], [-0.75, 1.29903811], [0.5, -0.8660254]]),
])
def test_points_on_one_edge_get_no_chord_between_them(a, b):
    for method in ("merging", "sederberg"):
        check_valid(compatible_triangulation(np.array(a), np.array(b), method), a, b)


@st.composite
def star_shaped(draw, n_max=14, n_min=3):
    n = draw(st.integers(n_min, n_max))
    radii = np.array(draw(st.lists(st.floats(0.3, 1.5), min_size=n, max_size=n)))
    # gaps between neighbours' angles stay under 180 degrees, so that the ring
    # winds counter-clockwise around the origin (a triangle of jitter 0.8 can
    # leave a gap of 216 degrees and run clockwise)
    top = 0.8 if n > 3 else 0.45
    jitter = np.array(draw(st.lists(st.floats(0.0, top), min_size=n, max_size=n)))
    a = (np.arange(n) + jitter) * 2 * np.pi / n
    ring = np.column_stack([np.cos(a), np.sin(a)]) * radii[:, None]
    shift = np.array([draw(st.floats(-1, 1)), draw(st.floats(-1, 1))])
    return ring + shift


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(star_shaped(), star_shaped(), st.sampled_from(["sederberg", "merging"]))
def test_random_star_shaped_pairs(a, b, correspondence_method):
    ct = compatible_triangulation(a, b, correspondence_method)
    check_valid(ct, a, b)


def _triangulations(i, j):
    """Every triangulation of the sub-polygon ``i..j`` as a list of triangles (brute force)."""
    if j - i < 2:
        yield []
        return
    for m in range(i + 1, j):
        for left in _triangulations(i, m):
            for right in _triangulations(m, j):
                yield [(i, m, j), *left, *right]


def _log_bad(ring, tri):
    a, b, c = ring[list(tri)]
    area = 0.5 * ((b - a)[0] * (c - a)[1] - (b - a)[1] * (c - a)[0])
    l2 = ((b - a) ** 2).sum() + ((c - b) ** 2).sum() + ((a - c) ** 2).sum()
    return np.log(l2 / (4 * np.sqrt(3) * area)) if area > 0 else np.inf


def _programme_cost(faces, own, other, va, vb):
    """The sum joint_triangles minimises for one ring, read from its docstring."""
    total = 0.0
    for tri in faces:
        sides = [(tri[0], tri[1]), (tri[1], tri[2]), (tri[0], tri[2])]
        if not all(va[s] for s in sides):
            return np.inf
        if all(vb[s] for s in sides):
            total += _log_bad(own, tri) + _log_bad(other, tri)
        else:
            total += 2 * _log_bad(own, tri) + UNSHARED
    return total


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(star_shaped(n_max=8), st.data())
def test_joint_triangles_are_optimal_by_brute_force(a, data):
    """Both triangulations minimise their programme's sum over all triangulations (K <= 8)."""
    k = len(a)
    b = data.draw(star_shaped(n_max=k, n_min=k))
    assert signed_area(a) > 0 and signed_area(b) > 0  # the programme takes ccw rings
    va, vb = interior_diagonals(a), interior_diagonals(b)
    fa, fb = joint_triangles(a, b)
    for faces, own, other, v_own, v_other in ((fa, a, b, va, vb), (fb, b, a, vb, va)):
        best = min(_programme_cost(t, own, other, v_own, v_other)
                   for t in _triangulations(0, k - 1))
        got = _programme_cost([tuple(sorted(f)) for f in faces], own, other, v_own, v_other)
        assert np.isfinite(got) and abs(got - best) <= 1e-9 * max(1.0, abs(best))


def test_improvement_leaves_no_bad_triangle_it_could_edit(glyph_pair_list, monkeypatch):
    """Run to its fixed point, the clean-up (which retries a triangle only after a change
    near it) leaves no triangle worse than BADNESS that a flip or a collapse would improve."""
    from growmorph.baselines import _slivers

    monkeypatch.setattr(_slivers, "SWEEPS", 1000)
    for p in glyph_pair_list[:6]:
        raw = compatible_triangulation(p["source"], p["target"], improve=False)
        k = len(raw.boundary)
        faces, pa, pb, _, _ = _slivers.improve_triangles(raw.faces, raw.source_points,
                                                         raw.target_points, k)
        mesh = _slivers._Mesh(faces, pa, pb)
        worst = np.maximum(_slivers.badness(pa, faces), _slivers.badness(pb, faces))
        for i in np.flatnonzero(worst > _slivers.BADNESS):
            f = mesh.faces[i]
            for e in range(3):
                u, v = f[e], f[(e + 1) % 3]
                assert not mesh.try_flip(u, v), (p["name"], f)
                for c, w in ((u, v), (v, u)):
                    assert not (c >= k and mesh.try_collapse(c, w)), (p["name"], f)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(star_shaped(n_max=24))
def test_corner_filter_refuses_only_what_geos_refuses(ring):
    """interior_diagonals' quick corner test before GEOS changes nothing: the answer is
    GEOS's own reading of every chord (inside the polygon, touching its outline nowhere)."""
    poly = Polygon(ring)
    ok = interior_diagonals(ring)
    k = len(ring)
    for i in range(k):
        for j in range(i + 2, k - (i == 0)):
            chord = LineString([ring[i], ring[j]])
            want = poly.contains(chord) and chord.relate_pattern(poly, "TFF******")
            assert ok[i, j] == want == ok[j, i], (i, j)


#: Found by hypothesis (two random orders of the suite): a star and its translated copy,
#: whose arc-length parameters agree to a rounding step. Merging used to evaluate the copy at
#: the other's parameters, a step off its own vertices: one case lost 7 of the target's
#: vertices, the other had no triangulation at all.
TRANSLATED_STARS = [
    ([[0.3046875, 0.0], [0.27451395193901834, 0.132198951762381],
      [0.2169418695587791, 0.4504844339512096], [0.06779934706481455, 0.2970483482428994],
      [-0.3990240573865024, 0.6350431494212132], [-0.18996954900383287, 0.23821427981447788],
      [-0.48746395609091187, 0.11126046697815704], [-0.48746395609091187, -0.11126046697815692],
      [-0.5303300858899107, -0.5303300858899106], [-0.24770929646637546, -0.7079124977312756],
      [-0.0677993470648146, -0.2970483482428994], [0.39902405738650226, -0.6350431494212132],
      [0.39091574123401485, -0.31174490092936685], [0.7452841574199319, -0.08397335707748108]],
     (1.0, 0.0)),
    ([[1.0, 0.0], [0.9009688679024191, 0.4338837391175581],
      [0.2169418695587791, 0.4504844339512096], [0.22252093395631445, 0.9749279121818236],
      [-0.21694186955877903, 0.4504844339512096], [-0.6234898018587335, 0.7818314824680299],
      [-0.48746395609091187, 0.11126046697815704], [-0.48746395609091187, -0.11126046697815692],
      [-0.3909157412340148, -0.3117449009293669], [-0.21694186955877914, -0.4504844339512095],
      [-0.2225209339563146, -0.9749279121818236], [0.21694186955877898, -0.45048443395120963],
      [0.39091574123401485, -0.31174490092936685], [0.48746395609091175, -0.11126046697815732]],
     (0.0, 1.0)),
]


@pytest.mark.parametrize("ring, shift", TRANSLATED_STARS)
def test_a_translated_copy_keeps_its_own_vertices(ring, shift):
    from growmorph.baselines._merging import merged_rings

    a = as_ring(ring)
    b = as_ring(a + shift)
    p, q, _ = merged_rings(a, b)
    for own, points in ((a, p), (b, q)):
        got = {tuple(x) for x in points.tolist()}
        assert all(tuple(x) in got for x in own.tolist())
    ct = compatible_triangulation(a, b, "merging")
    check_valid(ct, a, b)


def test_translated_copies_of_random_stars_merge_onto_their_own_vertices():
    from growmorph.baselines._merging import merged_rings

    rng = np.random.default_rng(5)
    for _ in range(40):
        n = int(rng.integers(5, 15))
        ang = (np.arange(n) + rng.uniform(0, 0.8, n)) * 2 * np.pi / n
        a = as_ring(np.column_stack([np.cos(ang), np.sin(ang)]) * rng.uniform(0.3, 1.5, n)[:, None])
        b = as_ring(a + rng.choice([-1.0, 0.5, 1.0], 2))
        p, q, _ = merged_rings(a, b)
        assert len(p) == len(a) == len(b)  # the same shape: the same parameters
        assert {tuple(x) for x in b.tolist()} <= {tuple(x) for x in q.tolist()}
