import numpy as np
import pytest
from shapely.geometry import Polygon

import growmorph
from growmorph import InvalidOptionError, InvalidShapeError, UnsupportedShapeError
from growmorph.baselines._merging import star_point
from growmorph.baselines._sederberg import correspondence, turning_angles

from ...conftest import circle, region_error, square, star

BASELINES = ["linear", "merging", "sederberg", "edge-angle"]
DIAMOND = np.array([[1, -0.5], [2.5, 1], [1, 2.5], [-0.5, 1]], float)


def rotate(p, angle, about=(0.0, 0.0)):
    c, s = np.cos(angle), np.sin(angle)
    return (np.asarray(p) - about) @ np.array([[c, s], [-s, c]]) + about


def edge_lengths(ring):
    return np.hypot(*(np.roll(ring, -1, axis=0) - ring).T)


@pytest.mark.parametrize("method", BASELINES)
@pytest.mark.parametrize("pair", ["square-diamond", "star-circle", "far-apart"])
def test_contract(method, pair):
    a, b = {"square-diamond": (square(), DIAMOND),
            "star-circle": (star(7, 0.5, 1.2), circle(25, 0.9, 0.1)),
            "far-apart": (square(), star(5, 0.4, 1.0, 10, 3))}[pair]  # no overlap needed
    m = growmorph.morph(a, b, method=method)
    f = m.frames(21)
    assert f.shape == (21, m.n_vertices, 2)
    assert region_error(f[0], a) < 1e-9 and region_error(f[-1], b) < 1e-9


@pytest.mark.parametrize("method", BASELINES)
def test_identical_shapes_do_not_move(method):
    a = star(6, 0.5, 1.0)
    f = growmorph.morph(a, a.copy(), method=method).frames(7)
    np.testing.assert_allclose(f, np.broadcast_to(f[0], f.shape), atol=1e-12)


def test_square_to_diamond_known_answers():
    lin = growmorph.morph(square(), DIAMOND, method="linear")
    np.testing.assert_allclose(lin.at(0.5), [[0.5, -0.25], [2.25, 0.5], [1.5, 2.25],
                                             [-0.25, 1.5]])
    # edge-angle: a square all the way, turning by 45/2 degrees, side from 2 to 1.5 * sqrt(2)
    ea = growmorph.morph(square(), DIAMOND, method="edge-angle")
    mid = ea.at(0.5)
    side = 0.5 * (2 + 1.5 * np.sqrt(2))
    np.testing.assert_allclose(edge_lengths(mid), side, rtol=1e-12)
    np.testing.assert_allclose(np.abs(turning_angles(mid)), np.pi / 2, atol=1e-12)
    np.testing.assert_allclose(mid.mean(axis=0), [1, 1], atol=1e-12)


@pytest.mark.parametrize("correspondence_method, angle", [("sederberg", 2.0), ("merging", 0.25)])
def test_edge_angle_keeps_a_rotated_copy_congruent(correspondence_method, angle):
    # merging pairs by position along the outline, so it finds the rotation only
    # when it is less than half a star point
    a = growmorph.as_ring(star(5, 0.45, 1.0, 0.3, 0.2, phase=0.1))
    b = rotate(a, angle, about=(1.0, -0.5))
    m = growmorph.morph(a, b, method="edge-angle",
                        correspondence_method=correspondence_method)
    for t in np.linspace(0, 1, 11):
        f = m.at(t)
        real = edge_lengths(f) > 1e-12
        np.testing.assert_allclose(np.sort(edge_lengths(f)[real]), np.sort(edge_lengths(a)),
                                   rtol=1e-9)
        assert Polygon(f).area == pytest.approx(Polygon(a).area, rel=1e-9)


def test_edge_angle_closes_at_every_t():
    m = growmorph.morph(star(9, 0.3, 1.4), circle(17, 1.0, 0.2, 0.1), method="edge-angle")
    ts = np.linspace(0, 1, 101)
    lengths, angles = m.lengths_and_directions(ts)
    gap = np.stack([(lengths * np.cos(angles)).sum(axis=1),
                    (lengths * np.sin(angles)).sum(axis=1)], axis=1)
    assert np.abs(gap).max() < 1e-12 * lengths.sum(axis=1).max()


def test_sederberg_correspondence_is_monotone_and_complete():
    a, b = growmorph.as_ring(star(6, 0.5, 1.0)), growmorph.as_ring(circle(15))
    i, j, work = correspondence(a, b)
    assert set(i.tolist()) == set(range(len(a))) and set(j.tolist()) == set(range(len(b)))
    di = np.diff(i) % len(a)
    dj = np.diff(j) % len(b)
    assert set(di.tolist()) <= {0, 1} and set(dj.tolist()) <= {0, 1}
    assert ((di + dj) > 0).all() and work > 0
    # the same ring, rotated in index: the correspondence is the identity, shifted
    i, j, work = correspondence(a, np.roll(a, 3, axis=0))
    assert work == pytest.approx(0.0, abs=1e-12) and len(i) == len(a)


def test_merging_star_parametrisation():
    a, b = star(5, 0.5, 1.0), circle(20)
    m = growmorph.morph(a, b, method="merging", parametrisation="angle")
    assert region_error(m.at(1.0), b) < 1e-9
    u_shape = [[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3]]
    assert star_point(u_shape) is None
    with pytest.raises(UnsupportedShapeError, match="not star-shaped"):
        growmorph.morph(u_shape, b, method="merging", parametrisation="angle")
    np.testing.assert_allclose(star_point(square()), [1, 1])


@pytest.mark.parametrize("method", BASELINES)
def test_bad_input(method):
    with pytest.raises(InvalidShapeError):
        growmorph.morph([[0, 0], [1, np.nan], [0, 1]], square(), method=method)
    with pytest.raises(InvalidOptionError):
        growmorph.morph(square(), DIAMOND, method=method, nonsense=1)


def test_dev_corpus_endpoints(dev_pairs):
    for method in BASELINES:
        for p in dev_pairs[::3]:
            m = growmorph.morph(p["source"], p["target"], method=method)
            f = m.frames(5)
            assert region_error(f[0], p["source"]) < 1e-9, (method, p["name"])
            assert region_error(f[-1], p["target"]) < 1e-9, (method, p["name"])
