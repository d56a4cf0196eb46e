"""The arrangement's compiled ids and half-edges against the dictionary code they replaced."""

import numpy as np
import shapely
from hypothesis import given, settings

from growmorph._arrangement_kernels import face_cycles_compiled
from growmorph.arrangement import _geos_arrangement, arrange
from growmorph.geometry import as_ring

from ..conftest import overlapping_polygons, square, star


def dictionary_faces(coords, sizes, n_holes):
    """The former arrangement: ids by numpy's unique of x + iy, a dictionary of half-edges."""
    keep = np.ones(len(coords), bool)
    keep[np.cumsum(sizes) - 1] = False
    kept = coords[keep]
    _, first, inverse = np.unique(kept[:, 0] + 1j * kept[:, 1], return_index=True,
                                  return_inverse=True)
    inverse = inverse.ravel().astype(np.int64)
    bounds = np.concatenate([[0], np.cumsum(sizes - 1)])
    cycles = [inverse[bounds[i]:bounds[i + 1]] for i in range(len(sizes))]
    shells, holes, owner, half_edges = [], [], {}, []
    r = 0
    for fi, nh in enumerate(n_holes.tolist()):
        cycs = cycles[r:r + 1 + nh]
        r += 1 + nh
        edges = []
        for ids in cycs:
            lst = ids.tolist()
            edges.extend(zip(lst, lst[1:] + lst[:1]))
        for e in edges:
            owner[e] = fi
        shells.append(cycs[0])
        holes.append(cycs[1:])
        half_edges.append(edges)
    return kept[first], shells, holes, owner, half_edges


def geos_faces(a, b):
    noded = shapely.node(shapely.multilinestrings([shapely.linearrings(a),
                                                   shapely.linearrings(b)]))
    faces = shapely.orient_polygons(shapely.get_parts(shapely.polygonize([noded])))
    rings = shapely.get_rings(faces)
    return (shapely.get_coordinates(rings), shapely.get_num_coordinates(rings).astype(np.int64),
            shapely.get_num_interior_rings(faces).astype(np.int64))


def assert_same_as_dictionary(a, b):
    # GEOS's faces as the dictionary code had them; the direct overlay of
    # crossing rings (growmorph._crossing_faces) is compared with them in
    # assert_same_faces, up to the order of faces and where cycles start
    arr = _geos_arrangement(a, b)
    assert_same_faces(arrange(a, b), arr)
    points, shells, holes, owner, half_edges = dictionary_faces(*geos_faces(a, b))
    assert points.tobytes() == arr.points.tobytes()
    assert [s.tolist() for s in shells] == [s.tolist() for s in arr.shells]
    assert [[h.tolist() for h in hs] for hs in holes] == [[h.tolist() for h in hs]
                                                         for hs in arr.holes]
    assert owner == arr.owner and list(owner) == list(arr.owner)
    assert half_edges == arr.half_edges
    tails, heads = arr.ids.tolist(), arr.head.tolist()
    assert arr.twin_face.tolist() == [owner.get((v, u), -1) for u, v in zip(tails, heads)]
    assert arr.face.tolist() == [owner[(u, v)] for u, v in zip(tails, heads)]
    assert not arr.repeated


def assert_same_faces(arr, ref):
    """The same points, and the same faces (cycles of the same points up to their
    start, in a, in b, area to rounding) in any order."""
    assert {tuple(p) for p in arr.points} == {tuple(p) for p in ref.points}
    assert len(arr.points) == len(ref.points)

    def rows(x):
        out = []
        for f, shell in enumerate(x.shells):
            cycle = [tuple(x.points[v]) for v in shell]
            k = cycle.index(min(cycle))
            holes = sorted(tuple(sorted(tuple(x.points[v]) for v in h)) for h in x.holes[f])
            out.append((tuple(cycle[k:] + cycle[:k]), tuple(holes), bool(x.in_a[f]),
                        bool(x.in_b[f]), float(x.area[f])))
        return sorted(out)

    mine, theirs = rows(arr), rows(ref)
    assert [r[:4] for r in mine] == [r[:4] for r in theirs]
    np.testing.assert_allclose([r[4] for r in mine], [r[4] for r in theirs], rtol=1e-9,
                               atol=1e-13 * ref.area.sum())
    # the half-edges' twins agree: the same faces either side of every edge
    def sides(x):
        key = {}
        for f, (cycle, *_rest) in enumerate(rows(x)):
            for u, v in zip(cycle, cycle[1:] + cycle[:1]):
                key[(u, v)] = f
        return key

    assert sides(arr) == sides(ref)
    assert arr.repeated == ref.repeated


def test_two_squares_known_faces():
    arr = arrange(as_ring(square()), as_ring(square(1, 1)))
    assert len(arr.points) == 10  # 4 + 4 corners and the 2 crossings
    assert len(arr.shells) == 3 and arr.holes == [[], [], []]
    # every edge of the overlap square borders one of the other faces
    both = int(np.flatnonzero(arr.in_a & arr.in_b)[0])
    on_core = arr.face == both
    assert on_core.sum() == 4 and (arr.twin_face[on_core] >= 0).all()
    assert (arr.twin_face[on_core] != both).all()
    assert sorted(arr.area.tolist()) == [1.0, 3.0, 3.0]
    assert_same_as_dictionary(as_ring(square()), as_ring(square(1, 1)))


def test_containment_gives_a_hole():
    a, b = as_ring(square(0, 0, 4)), as_ring(square(1, 1, 1))
    arr = arrange(a, b)
    assert sum(len(h) for h in arr.holes) == 1
    assert_same_as_dictionary(a, b)


def test_star_over_circle_like_the_dictionary():
    assert_same_as_dictionary(as_ring(star(9)), as_ring(star(7, phase=0.3, x=0.2)))


@settings(max_examples=60, deadline=None)
@given(overlapping_polygons(wobble=True))
def test_random_overlaps_like_the_dictionary(pair):
    a, b = pair
    assert_same_as_dictionary(as_ring(a), as_ring(b))


def test_signed_zeros_are_one_vertex_with_its_first_coordinates():
    # one face, a triangle listed with -0.0 and closed with 0.0
    coords = np.array([[-0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
    points, ids, *_ = face_cycles_compiled(coords, np.array([4]), np.array([0]))
    assert ids.tolist() == [0, 2, 1]
    assert np.signbit(points[0, 0]) and points.tolist() == [[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]]


def test_a_half_edge_in_two_faces_is_reported_and_the_later_face_kept():
    tri = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]
    back = [[1.0, 0.0], [0.0, 0.0], [0.0, -1.0], [1.0, 0.0]]  # 0 -> 1 reversed: a true twin
    coords = np.array(tri + tri + back)
    out = face_cycles_compiled(coords, np.array([4, 4, 4]), np.array([0, 0, 0]))
    points, ids, ring_start, face_start, head, face, twin_face, repeated = out
    assert repeated
    assert face.tolist() == [0, 0, 0, 1, 1, 1, 2, 2, 2]
    # the half-edge (0,0) -> (1,0) of faces 0 and 1 has its twin in face 2 ...
    first = int(np.flatnonzero((ids == ids[0]) & (head == head[0]))[0])
    assert twin_face[first] == 2
    # ... and the twin's twin is the later of the two faces
    assert twin_face[6] == 1
    assert ring_start.tolist() == [0, 3, 6, 9] and face_start.tolist() == [0, 1, 2, 3]
