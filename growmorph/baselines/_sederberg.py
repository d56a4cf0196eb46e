"""Physically based vertex correspondence (Sederberg & Greenwood 1992)."""

from functools import partial

import numpy as np

from ..errors import InvalidOptionError, UnsupportedShapeError
from ..geometry import as_ring
from ..shapes import as_polygons, is_simple
from ._common import straight_morph
from .rings import correspond_rings, straight_rings_morph

__all__ = ["MAX_TABLE_BYTES", "correspondence", "least_work_rings", "sederberg",
           "turning_angles"]

_DIAG, _DOWN, _RIGHT = 0, 1, 2

#: Memory the least-work tables may take: every start of the target at once is
#: O(m n^2) cells, so big rings are refused rather than left to exhaust memory.
MAX_TABLE_BYTES = 2e9
_TABLE_BYTES = 3 * 8 + 1  # per cell: work of a diagonal step, bend, cost; the step taken


def turning_angles(ring) -> np.ndarray:
    """(N,) signed turning angle at each vertex, in (-pi, pi]; sums to 2 pi for a ccw ring."""
    p = np.asarray(ring, dtype=np.float64)
    d = np.roll(p, -1, axis=0) - p
    ang = np.arctan2(d[:, 1], d[:, 0])
    return (ang - np.roll(ang, 1) + np.pi) % (2 * np.pi) - np.pi


def _stretch(l0, l1, ks, cs):
    """Work to stretch an edge from ``l0`` to ``l1`` (the paper's form with exponent 2)."""
    den = (1 - cs) * np.minimum(l0, l1) + cs * np.maximum(l0, l1)
    with np.errstate(divide="ignore", invalid="ignore"):
        w = ks * (l1 - l0) ** 2 / den
    return np.where(den > 0, w, 0.0)


def _bend(t0, t1, kb, mb, scale):
    """Work to bend a vertex from angle ``t0`` to ``t1``, more when it flips convexity."""
    flip = (np.sign(t0) * np.sign(t1)) < 0
    return kb * scale * ((t1 - t0) ** 2 + mb * flip)


def correspondence(a, b, ks: float = 1.0, cs: float = 0.5, kb: float = 1.0, mb: float = 1.0):
    """Least-work vertex correspondence of two rings by dynamic programming.

    The source's edges are wires that stretch and bend into the target's.
    A correspondence is a monotone path through the table of vertex pairs
    ``(i, j)`` from ``(0, 0)`` to ``(m, n)``: a diagonal step maps edge to
    edge, a vertical or horizontal one shrinks an edge to a vertex (the
    vertex is inserted as often as needed). Every start vertex of the target
    is tried; the tables of all starts are filled at once, one anti-diagonal
    at a time, so the cost is O(m n^2) arithmetic in O(m + n) numpy steps.

    Work terms (after the paper, simplified where it gives a choice): with
    edge lengths normalised by the mean perimeter,
    stretching ``ks (L1 - L0)^2 / ((1 - cs) min + cs max)``; bending at each
    matched vertex pair ``kb * l * ((dtheta)^2 + mb [convexity flips])`` with
    ``l`` the mean normalised edge length, so both sums are of one order.
    Starts that tie for the least work (a symmetric ring) are told apart by
    the distances between matched vertices: the closest wins.

    Returns
    -------
    i, j : (K,) int64
        Matched source and target vertex indices, in ring order.
    work : float

    Raises
    ------
    UnsupportedShapeError
        The tables would take more than :data:`MAX_TABLE_BYTES`.
    """
    m, n = len(a), len(b)
    need = _TABLE_BYTES * n * (m + 1) * (n + 1)
    if need > MAX_TABLE_BYTES:
        raise UnsupportedShapeError(
            f"rings of {m} and {n} vertices need {need / 1e9:.1f} GB for the least-work tables "
            f"(at most {MAX_TABLE_BYTES / 1e9:g} GB): simplify the shapes (fewer vertices, "
            "the target's count weighs most) or use method='merging' or 'linear'")
    scale = 0.5 * (np.sum(np.hypot(*np.diff(np.vstack([a, a[:1]]), axis=0).T))
                   + np.sum(np.hypot(*np.diff(np.vstack([b, b[:1]]), axis=0).T)))
    la = np.hypot(*(np.roll(a, -1, axis=0) - a).T) / scale
    lb = np.hypot(*(np.roll(b, -1, axis=0) - b).T) / scale
    ta, tb = turning_angles(a), turning_angles(b)
    mean_edge = 2.0 / (m + n)
    # Offsets k: target vertex (j + k) % n is the j-th. Arrays are (k, i, j).
    shift = (np.arange(n)[:, None] + np.arange(n + 1)[None, :]) % n  # (k, j)
    lbk, tbk = lb[shift], tb[shift]
    diag = _stretch(la[None, :, None], lbk[:, None, :n], ks, cs)  # (k, m, n)
    down = _stretch(la[None, :, None], 0.0, ks, cs)  # (1, m, 1): edge i onto a vertex
    right = _stretch(0.0, lbk[:, None, :n], ks, cs)  # (k, 1, n): a vertex onto edge j
    bend = _bend(np.append(ta, ta[0])[None, :, None], tbk[:, None, :], kb, mb, mean_edge)
    inf = np.inf
    cost = np.full((n, m + 1, n + 1), inf)
    step = np.zeros((n, m + 1, n + 1), np.int8)
    cost[:, 0, 0] = bend[:, 0, 0]
    bend[:, m, n] = 0.0  # (m, n) is (0, 0) again: its bend is already counted
    for s in range(1, m + n + 1):
        i = np.arange(max(0, s - n), min(m, s) + 1)
        j = s - i
        cand = np.full((3, n, len(i)), inf)
        ok = (i > 0) & (j > 0)
        if ok.any():
            cand[_DIAG][:, ok] = cost[:, i[ok] - 1, j[ok] - 1] + diag[:, i[ok] - 1, j[ok] - 1]
        ok = i > 0
        if ok.any():
            cand[_DOWN][:, ok] = cost[:, i[ok] - 1, j[ok]] + down[:, i[ok] - 1, 0]
        ok = j > 0
        if ok.any():
            cand[_RIGHT][:, ok] = cost[:, i[ok], j[ok] - 1] + right[:, 0, j[ok] - 1]
        best = np.argmin(cand, axis=0)
        cost[:, i, j] = np.take_along_axis(cand, best[None], axis=0)[0] + bend[:, i, j]
        step[:, i, j] = best
    final = cost[:, m, n]
    best = float(final.min())
    # The work does not see where the rings are, so a symmetric ring ties for
    # several starts (a square to itself: four turns, all of work 0). Of the
    # starts within rounding of the least work, take the one whose matched
    # vertices are closest (least squares), as the linear baseline would.
    tied = np.flatnonzero(final <= best + 1e-9 * max(best, 1.0))
    paths = [_backtrack(step[k], m, n) for k in tied]
    gaps = [float(((a[ii % m] - b[(jj + k) % n]) ** 2).sum())
            for k, (ii, jj) in zip(tied.tolist(), paths)]
    pick = int(np.argmin(gaps))
    k, (ii, jj) = int(tied[pick]), paths[pick]
    return ii % m, (jj + k) % n, float(final[k])


def _backtrack(step, m: int, n: int):
    """The matched index pairs of one table of steps, from ``(0, 0)`` (without ``(m, n)``)."""
    ii, jj = [m], [n]
    while ii[-1] or jj[-1]:
        move = step[ii[-1], jj[-1]]
        ii.append(ii[-1] - (move != _RIGHT))
        jj.append(jj[-1] - (move != _DOWN))
    return np.array(ii[:0:-1]), np.array(jj[:0:-1])


def sederberg(source, target, method: str = "sederberg", ks: float = 1.0, cs: float = 0.5,
              kb: float = 1.0, mb: float = 1.0):
    """Sederberg & Greenwood's physically based morph: least-work correspondence, straight paths.

    Shapes with holes or several pieces: the rings are paired as for
    :func:`growmorph.baselines.linear` (:mod:`growmorph.baselines.rings`;
    an unpaired ring shrinks to, or grows from, a point) and each pair gets
    its own least-work correspondence; a hole is matched counter-clockwise
    (reversed, so convex and reflex mean the same as for an exterior) and
    reversed back.

    Parameters
    ----------
    source, target : (N, 2) array-like, shapely.geometry.Polygon or MultiPolygon
    ks, cs : float
        Stretching stiffness and its length-ratio weight (0 < cs <= 1).
    kb, mb : float
        Bending stiffness and the extra work when a vertex flips between
        convex and reflex.

    Returns
    -------
    PathMorph
        ``meta["work"]`` is the work of the chosen correspondence,
        ``meta["pairs"]`` the matched vertex indices ``(i, j)``; for several
        rings ``meta["work"]`` is the total and ``meta["ring_pairs"]`` has the
        work of each pair (as for :func:`growmorph.baselines.linear`).

    See :func:`correspondence` for the work terms.
    """
    if not 0 < cs <= 1:
        raise InvalidOptionError(f"cs: expected 0 < cs <= 1, got {cs!r}")
    if min(ks, kb, mb) < 0:
        raise InvalidOptionError("ks, kb, mb: expected values >= 0")
    if not (is_simple(source) and is_simple(target)):
        rings = correspond_rings(as_polygons(source, "source"), as_polygons(target, "target"),
                                 partial(least_work_rings, ks=ks, cs=cs, kb=kb, mb=mb))
        work = sum(r.get("work", 0.0) for r in rings.about)
        return straight_rings_morph(rings, method, {"work": work})
    a = as_ring(source, "source")
    b = as_ring(target, "target")
    i, j, work = correspondence(a, b, ks, cs, kb, mb)
    return straight_morph(a, b, a[i], b[j], method, {"work": work, "pairs": (i, j)})


def least_work_rings(a, b, ks: float = 1.0, cs: float = 0.5, kb: float = 1.0, mb: float = 1.0):
    """:func:`correspondence` of two rings as ``(p, q, {"work": work})``."""
    i, j, work = correspondence(a, b, ks, cs, kb, mb)
    return a[i], b[j], {"work": work}
