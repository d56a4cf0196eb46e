"""Shared test helpers: shape factories (fresh arrays every call), region checks and a
forked child."""

import multiprocessing
import time
from pathlib import Path
from queue import Empty

import numpy as np
import pytest
import shapely
from hypothesis import assume
from hypothesis import strategies as st
from shapely.geometry import Polygon

from growmorph.examples import spiral_arm  # noqa: F401  (a shape factory for the tests)

REPO = Path(__file__).resolve().parents[1]


def imports_qt(module: str) -> bool:
    """Whether importing ``module`` in a fresh interpreter loads a Qt binding."""
    import subprocess
    import sys

    code = (f"import sys, {module}; "
            "print(any(m.startswith(('PySide6', 'PyQt')) for m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return out.stdout.strip() == "True"


def in_forked_child(job, timeout=120.0):
    """``(what job(queue) put in its queue, the exit code)`` of a child process forked
    from this one: threads and pools the parent started must not hang or kill it. A
    child that dies gives ``(None, its exit code)`` at once; one still alive at the end
    is killed (its exit code then says so), so that no test waits on it."""
    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue()
    child = ctx.Process(target=job, args=(queue,), daemon=True)
    child.start()
    got = None
    try:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                got = queue.get(timeout=0.5)
                break
            except Empty:
                if not child.is_alive():
                    break
        child.join(10)
    finally:
        if child.is_alive():
            child.kill()
            child.join()
    return got, child.exitcode


def region(ring):
    """The filled region of a (possibly weakly simple) ring; spikes of zero width drop out."""
    poly = Polygon(ring)
    if poly.is_valid:
        return poly
    fixed = shapely.make_valid(poly)
    return shapely.union_all([g for g in shapely.get_parts(fixed)
                              if g.geom_type in ("Polygon", "MultiPolygon")])


def region_error(ring, reference) -> float:
    """Area of the symmetric difference, relative to the reference's area."""
    ref = Polygon(reference)
    return region(ring).symmetric_difference(ref).area / ref.area


def square(x=0.0, y=0.0, s=2.0):
    return np.array([[x, y], [x + s, y], [x + s, y + s], [x, y + s]], dtype=np.float64)


def star(n=12, r_in=0.5, r_out=1.0, x=0.0, y=0.0, phase=0.0):
    a = phase + np.linspace(0, 2 * np.pi, 2 * n, endpoint=False)
    r = np.where(np.arange(2 * n) % 2 == 0, r_out, r_in)
    return np.column_stack([x + r * np.cos(a), y + r * np.sin(a)])


def circle(n=32, r=1.0, x=0.0, y=0.0):
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([x + r * np.cos(a), y + r * np.sin(a)])


@pytest.fixture(scope="session")
def glyph_pair_list():
    """40 real shape pairs made here: glyphs of matplotlib's bundled fonts, superimposed
    at their centroids (partial overlaps), so the tests need no data from outside."""
    from growmorph.study.datasets import glyph_pairs

    return glyph_pairs(n=40, seed=2)


@pytest.fixture
def dev_pairs(glyph_pair_list):
    """Real glyph pairs, fresh copies every time (the tests' corpus)."""
    return [{"name": p["name"], "source": np.array(p["source"], float).tolist(),
             "target": np.array(p["target"], float).tolist()} for p in glyph_pair_list]


def _default_heights(p, seed, height):
    return height * np.sin(3 * p[:, 0] + seed) * np.cos(2 * p[:, 1])


def delaunay_disc(seed, n_boundary=12, n_inner=40, height=0.5, jitter=0.2,
                  heights=_default_heights):
    """A random Delaunay disc mesh: boundary points on a circle (radii jittered by
    ``jitter``), inner points inside, lifted to ``heights(p, seed, height)``.

    Returns ``(V (N, 3), F (F, 3))`` with counter-clockwise faces, fresh every call.
    """
    from scipy.spatial import Delaunay

    rng = np.random.default_rng(seed)
    a = np.sort(rng.uniform(0, 2 * np.pi, n_boundary))
    b = np.column_stack([np.cos(a), np.sin(a)])
    if jitter:
        b = b * rng.uniform(1 - jitter, 1 + jitter, (n_boundary, 1))
    r = np.sqrt(rng.uniform(0, 0.6, n_inner))
    t = rng.uniform(0, 2 * np.pi, n_inner)
    p = np.vstack([b, np.column_stack([r * np.cos(t), r * np.sin(t)])])
    F = Delaunay(p).simplices
    q = p[F]
    ccw = ((q[:, 1, 0] - q[:, 0, 0]) * (q[:, 2, 1] - q[:, 0, 1])
           - (q[:, 1, 1] - q[:, 0, 1]) * (q[:, 2, 0] - q[:, 0, 0]))
    F = np.where((ccw < 0)[:, None], F[:, ::-1], F)
    return np.column_stack([p, heights(p, seed, height)]), F


@st.composite
def overlapping_polygons(draw, wobble=False, min_overlap=1e-3):
    """Hypothesis: two valid polygons overlapping by more than ``min_overlap``, star-shaped
    (jittered angles and radii) or, with ``wobble``, also circles with jittered vertices
    that need not be star-shaped."""
    def one(prefix):
        n = draw(st.integers(3, 16 if wobble else 14), label=f"{prefix}n")
        radii = draw(st.lists(st.floats(0.3, 1.5), min_size=n, max_size=n), label=f"{prefix}r")
        jitter = draw(st.lists(st.floats(0.0, 0.8), min_size=n, max_size=n))
        a = (np.arange(n) + np.array(jitter)) * 2 * np.pi / n
        ring = np.column_stack([np.cos(a), np.sin(a)]) * np.array(radii)[:, None]
        if wobble and draw(st.booleans(), label=f"{prefix}wobble"):
            wob = draw(st.lists(st.floats(-0.6, 0.6), min_size=2 * n, max_size=2 * n))
            ring = ring + np.array(wob).reshape(n, 2)
        return ring
    a = one("a")
    b = one("b") + [draw(st.floats(-1.2, 1.2)), draw(st.floats(-1.2, 1.2))]
    pa, pb = Polygon(a), Polygon(b)
    assume(pa.is_valid and pb.is_valid and pa.intersection(pb).area > min_overlap)
    return a, b


def grid_mesh(n=4, m=None):
    """A flat (n x m)-cell grid of the unit rectangle, counter-clockwise triangles seen from +z."""
    m = n if m is None else m
    xs, ys = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, m + 1))
    V = np.column_stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)])
    j, i = np.divmod(np.arange(n * m), n)
    a = j * (n + 1) + i
    F = np.stack([np.column_stack([a, a + 1, a + n + 2]),
                  np.column_stack([a, a + n + 2, a + n + 1])], axis=1).reshape(-1, 3)
    return V, F.astype(np.int64)
