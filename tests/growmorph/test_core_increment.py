"""The shared contract of every core-increment morph, on hand-made and real shapes."""

import itertools

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

import growmorph
from growmorph import (
    GrowmorphError,
    InvalidOptionError,
    InvalidShapeError,
    NoOverlapError,
    PathMorph,
    crossing_frames,
)
from growmorph.core_increment.auto import AUTO_CANDIDATES

from ..conftest import circle, overlapping_polygons, region_error, spiral_arm, square, star

METHODS = ["perimeter", "half-line", "projection", "geodesic", "auto"]
OPTIONS = [dict(method=m, schedule=s) for m, s in
           itertools.product(METHODS, ["simultaneous", "sequential"])]
OPTIONS += [dict(method="projection", projection_steps=2), dict(timing="arc"),
            dict(interpolation="cubic"), dict(resample="auto"), dict(resample=0.3)]
PAIRS = {
    "squares": (square(), square(1, 1)),
    "star-circle": (star(9, 0.6, 1.4), circle(40, 1.0, 0.2, 0.1)),
    "spiral": spiral_arm(),
    "contained": (circle(30, 2.0), star(5, 0.3, 0.8, 0.2)),
    "shared-edge": (square(), [[1, 0], [3, 0], [3, 1], [1, 1]]),
    # Degenerate contacts, as glyphs produce them:
    "shared-baseline": ([[0, 0], [4, 0], [4, 1], [0, 1]], [[1, 0], [3, 0], [3, 3], [1, 3]]),
    "edge-through-corner": (square(), [[1, 1], [3, 3], [3, -1]]),
    "apex-on-reflex-vertex": ([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]],
                              [[1, 1], [3, 3], [-1, 3]]),
    "inside-touching": (square(s=4), [[0, 0], [2, 1], [1, 2]]),
    "one-bump": (square(s=4), [[0, 0], [4, 0], [4, 4], [2.5, 4], [2, 6], [1.5, 4], [0, 4]]),
    "sliver": (square(), [[0, 1e-7], [2, 0], [2, 2], [0, 2]]),
}


def assert_contract(m, source, target):
    f = m.frames(21)
    assert f.shape == (21, m.n_vertices, 2)
    assert region_error(f[0], source) < 1e-9
    assert region_error(f[-1], target) < 1e-9
    np.testing.assert_allclose(m.at(0.0), f[0])
    np.testing.assert_allclose(m.at(-1.0), f[0])  # clamped
    np.testing.assert_allclose(m.at(2.0), f[-1])
    # The core never moves: vertices whose path is a single place stay there.
    fixed = (m.paths.points == m.paths.points[:, :1]).all(axis=(1, 2))
    np.testing.assert_array_equal(f[:, fixed], np.broadcast_to(f[0, fixed], f[:, fixed].shape))
    # Every core vertex outside the parts' contact chains is such a fixed vertex.
    dec = m.meta["decomposition"]
    inner = set()
    for p in dec.parts:
        inner.update(map(tuple, p.c0[1:-1]))
        if p.contact == "cut" and m.meta["part_methods"][p.id] == "geodesic":
            inner.update(map(tuple, p.c0))  # it inflates from the whole core outline
    for v in map(tuple, dec.core):
        if v not in inner:
            assert (f[0, fixed] == v).all(axis=1).any(), v


@pytest.mark.parametrize("opts", OPTIONS, ids=lambda o: ",".join(f"{k}={v}" for k, v in o.items()))
@pytest.mark.parametrize("name", PAIRS)
def test_contract_on_hand_made_pairs(name, opts):
    a, b = PAIRS[name]
    m = growmorph.morph(a, b, **opts)
    assert isinstance(m, PathMorph)
    assert_contract(m, a, b)


@pytest.mark.parametrize("method", ["perimeter", "half-line", "projection"])
def test_reversed_morph_plays_backwards(method):
    a, b = star(7, 0.7, 1.3), circle(30, 1.0, 0.3)
    fwd = growmorph.morph(a, b, method=method)
    back = growmorph.morph(b, a, method=method)
    ts = np.linspace(0, 1, 11)
    np.testing.assert_allclose(fwd.frames(ts), back.frames(1 - ts), atol=1e-12)


def test_spiral_part_grows_without_crossings_by_perimeter():
    # The thesis (8.3.1): perimeter growing suits spiral parts, projection does not.
    a, b = spiral_arm()
    per = growmorph.morph(a, b, method="perimeter")
    assert not crossing_frames(per.frames(41)).any()
    proj = growmorph.morph(a, b, method="projection")
    assert crossing_frames(proj.frames(41)).any()
    auto = growmorph.morph(a, b, method="auto")
    assert not crossing_frames(auto.frames(21)).any()


def test_convex_parts_grow_without_crossings_by_projection():
    a = square(0, 0, 2)
    b = [[0.5, 0.5], [3.0, 0.2], [3.3, 1.0], [2.8, 1.8], [0.5, 1.5]]  # a convex lobe out right
    m = growmorph.morph(a, b, method="projection")
    assert not crossing_frames(m.frames(41)).any()
    assert_contract(m, a, b)


def test_part_methods_override_one_part():
    a, b = PAIRS["star-circle"]
    base = growmorph.morph(a, b, method="perimeter")
    pid = base.meta["decomposition"].parts[0].id
    m = growmorph.morph(a, b, method="perimeter", part_methods={pid: "projection-2"})
    assert m.meta["part_methods"][pid] == "projection-2"
    assert all(v == "perimeter" for k, v in m.meta["part_methods"].items() if k != pid)
    assert not np.allclose(m.frames(5)[2], base.frames(5)[2])
    with pytest.raises(InvalidOptionError, match="no part with id"):
        growmorph.morph(a, b, part_methods={999: "perimeter"})


def test_sequential_schedule_separates_vanishing_and_growing():
    a, b = square(), square(1, 1)
    m = growmorph.morph(a, b, schedule="sequential")
    f = m.frames([0.0, 0.5, 1.0])
    core = Polygon(m.meta["decomposition"].core)
    # At t = 1/2 every part has vanished and none has grown yet: only the core is left.
    assert Polygon(f[1]).buffer(0).symmetric_difference(core).area < 1e-12


def test_does_not_change_the_callers_arrays_and_takes_polygons():
    a, b = square(), square(1, 1)
    a0, b0 = a.copy(), b.copy()
    m = growmorph.morph(Polygon(a), b)
    np.testing.assert_array_equal(a, a0)
    np.testing.assert_array_equal(b, b0)
    assert_contract(m, a, b)


@pytest.mark.parametrize("opts, match", [
    (dict(method="spline"), "method"),
    (dict(timing="fast"), "timing"),
    (dict(schedule="later"), "schedule"),
    (dict(interpolation="quadratic"), "interpolation"),
    (dict(projection_steps=3), "projection_steps"),
    (dict(resample=-1.0), "resample"),
    (dict(resample="dense"), "resample"),
])
def test_bad_options(opts, match):
    with pytest.raises(InvalidOptionError, match=match):
        growmorph.morph(square(), square(1, 1), **opts)


@pytest.mark.parametrize("a, b, err", [
    ([[0, 0], [1, np.nan], [0, 1]], square(), InvalidShapeError),
    ([[0, 0], [1, 1]], square(), InvalidShapeError),
    ([[0, 0], [4, 0], [4, 4], [0, 4], [2, -1]], square(), InvalidShapeError),
    ([[0, 0], [1, 0], [2, 0]], square(), InvalidShapeError),
    (square(), square(10, 10), NoOverlapError),
])
def test_bad_shapes(a, b, err):
    with pytest.raises(err):
        growmorph.morph(a, b)


def test_one_inside_the_other_both_ways():
    big, small = circle(40, 2.0), star(6, 0.4, 0.9, 0.3, -0.2)
    for a, b in ((big, small), (small, big)):
        for method in ["perimeter", "projection"]:
            assert_contract(growmorph.morph(a, b, method=method), a, b)


def test_identical_shapes_do_not_move():
    a = star(8)
    m = growmorph.morph(a, a.copy())
    f = m.frames(5)
    np.testing.assert_array_equal(f, np.broadcast_to(f[0], f.shape))


def test_dev_corpus_exact_endpoints(dev_pairs):
    for opts in [dict(), dict(method="projection", schedule="sequential"),
                 dict(method="half-line", timing="arc")]:
        for p in dev_pairs:
            try:
                m = growmorph.morph(p["source"], p["target"], **opts)
            except GrowmorphError as err:  # documented errors only
                assert isinstance(err, (NoOverlapError, growmorph.ContainmentError))
                continue
            f = m.frames(21)
            assert region_error(f[0], p["source"]) < 1e-9, p["name"]
            assert region_error(f[-1], p["target"]) < 1e-9, p["name"]
            assert f.shape[1] == m.n_vertices


def test_dev_corpus_auto_sample(dev_pairs):
    for p in dev_pairs[::8]:
        m = growmorph.morph(p["source"], p["target"], method="auto")
        assert set(m.meta["part_methods"].values()) <= set(AUTO_CANDIDATES)
        assert_contract(m, p["source"], p["target"])


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(overlapping_polygons(min_overlap=1e-6),
       st.sampled_from(["perimeter", "half-line", "projection"]),
       st.sampled_from(["simultaneous", "sequential"]))
def test_property_random_overlapping_polygons(pair, method, schedule):
    a, b = pair
    m = growmorph.morph(a, b, method=method, schedule=schedule)
    assert_contract(m, a, b)
