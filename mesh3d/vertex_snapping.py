"""Vertex snapping in the parametric domain: fewer crossings, the same surfaces.

Two parametrised meshes whose vertices nearly coincide in the domain (two
terrain grids of almost the same spacing) overlay badly: nearly parallel
edges leave a thin sliver between them and cross each other's neighbours,
and every crossing costs the supermesh two faces. By Euler's formula the
supermesh has exactly

    faces = Fa + Fb + 2 X + 2 C - 2 S_i - S_b + 2

faces (``X`` crossings, ``C`` centroids of split boundary faces, ``S_i``
(``S_b``) interior (boundary) vertices the two meshes share), so the only
exact ways to fewer faces are fewer crossings or more shared vertices.

:func:`snap_to_vertices` moves interior vertices of one parametrisation (the
"moving" mesh, the target in :func:`mesh3d.overlay.supermesh`) onto nearby
interior vertices of the other (the "fixed" mesh): a pair becomes one shared
vertex, and the nearly parallel edges around it no longer cross. Only the
correspondence between the surfaces moves, the surfaces do not: every
supermesh vertex still lies exactly on both inputs and each input face is
still tiled exactly by its supermesh faces. The moving mesh must stay a
one-to-one parametrisation, so a snap is refused when a triangle around the
vertex would flip or shrink below ``min_area_ratio`` of its area (checked in
floating point, then every touched triangle is confirmed counter-clockwise
by the exact orientation test; with a fixed boundary and every triangle
counter-clockwise the parametrisation is still a bijection).

Choices made where the thesis is silent:

- *Reach.* A moving vertex ``j`` may go to a fixed vertex ``i`` when their
  distance is below ``fraction`` times the shortest domain edge at ``j`` and
  at ``i``. At the default 0.5 a vertex moves at most half its shortest edge,
  so the correspondence changes less than one triangle's width.
- *One-to-one.* Each fixed vertex takes at most one moving vertex; of the
  candidates (each moving vertex's three nearest fixed vertices in reach),
  the relatively nearest pairs go first (a greedy matching).
- *Refusals.* Snaps are made all at once; for every triangle that fails, the
  snap of its corner that was ranked last is undone, until none fails.
- Boundary vertices never move and are never targets: the boundary loops are
  already shared vertex for vertex.
"""

from typing import NamedTuple

import numpy as np

from growmorph.errors import InvalidOptionError

from .mesh import _boundary_halfedges, unique_edges
from .parametrization import signed_areas
from .predicates import orient2d

__all__ = ["DEFAULT_FRACTION", "MIN_AREA_RATIO", "Snapping", "snap_to_vertices"]

#: Default reach of a snap, as a fraction of the shortest edge at either vertex.
DEFAULT_FRACTION = 0.5
#: A snap may shrink no triangle of the moving mesh below this fraction of its area.
MIN_AREA_RATIO = 0.25
#: Nearest fixed vertices each moving vertex considers.
_NEIGHBOURS = 3


class Snapping(NamedTuple):
    """What :func:`snap_to_vertices` did.

    Attributes
    ----------
    uv : (Nm, 2) float64
        The moving mesh's parametrisation after snapping (a new array).
    moved : (K,) int64
        The moving vertices that were snapped, ascending.
    onto : (K,) int64
        For each, the fixed vertex it now coincides with (bit for bit).
    refused : int
        Snaps in reach that were undone because a triangle would flip or
        get too small.
    """

    uv: np.ndarray
    moved: np.ndarray
    onto: np.ndarray
    refused: int


def _boundary_vertices(faces, n):
    """(n,) bool: vertices on an edge that only one face has."""
    out = np.zeros(n, bool)
    out[_boundary_halfedges(faces).ravel()] = True
    return out


def _shortest_edge(uv, faces):
    """(N,) float64: the length of each vertex's shortest edge (inf if it has none)."""
    edges, _ = unique_edges(faces)
    length = np.linalg.norm(uv[edges[:, 0]] - uv[edges[:, 1]], axis=1)
    out = np.full(len(uv), np.inf)
    np.minimum.at(out, edges[:, 0], length)
    np.minimum.at(out, edges[:, 1], length)
    return out


def _candidates(uv_fixed, faces_fixed, uv_moving, faces_moving, fraction, movable, targets):
    """Pairs (moving j, fixed i) in reach, ranked: a greedy one-to-one matching."""
    from scipy.spatial import cKDTree

    nf, nm = len(uv_fixed), len(uv_moving)
    fixed_ok = ~_boundary_vertices(faces_fixed, nf) & targets
    moving_ok = ~_boundary_vertices(faces_moving, nm) & movable
    ii = np.nonzero(fixed_ok)[0]
    jj = np.nonzero(moving_ok)[0]
    empty = np.empty(0, np.int64)
    if not len(ii) or not len(jj):
        return empty, empty
    k = min(_NEIGHBOURS, len(ii))
    dist, idx = cKDTree(uv_fixed[ii]).query(uv_moving[jj], k=k)
    dist, idx = dist.reshape(len(jj), k), idx.reshape(len(jj), k)
    i = ii[idx]
    j = np.repeat(jj[:, None], k, axis=1)
    reach = fraction * np.minimum(_shortest_edge(uv_fixed, faces_fixed)[i],
                                  _shortest_edge(uv_moving, faces_moving)[j])
    rel = dist / reach
    near = rel < 1.0
    j, i, rel = j[near], i[near], rel[near]
    order = np.lexsort((i, j, rel))  # nearest first; ties in index order, so reproducible
    pick_j, pick_i = [], []
    used_j, used_i = set(), set()
    for a, b in zip(j[order].tolist(), i[order].tolist()):
        if a not in used_j and b not in used_i:
            used_j.add(a)
            used_i.add(b)
            pick_j.append(a)
            pick_i.append(b)
    return np.array(pick_j, np.int64), np.array(pick_i, np.int64)


def _check_option(name, value, lo, hi, lo_open):
    # growmorph.options.number is the front ends' check; the core reaches this module
    # through the compatible triangulation, and the core never imports the front ends
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InvalidOptionError(f"{name}: expected a number, got {value!r}") from None
    low_ok = x > lo if lo_open else x >= lo
    if not (np.isfinite(x) and low_ok and x <= hi):
        span = f"{'(' if lo_open else '['}{lo}, {hi}]"
        raise InvalidOptionError(f"{name}: expected a number in {span}, got {value!r}")
    return x


def snap_to_vertices(uv_fixed, faces_fixed, uv_moving, faces_moving, fraction=DEFAULT_FRACTION,
                     *, min_area_ratio=MIN_AREA_RATIO, movable=None, targets=None) -> Snapping:
    """Move interior vertices of one parametrisation onto nearby vertices of another.

    Parameters
    ----------
    uv_fixed : (Nf, 2) float64
        The parametrisation that stays (the source's).
    faces_fixed : (Ff, 3) int64
    uv_moving : (Nm, 2) float64
        The parametrisation whose vertices may move (the target's); not changed.
    faces_moving : (Fm, 3) int64
        Counter-clockwise in ``uv_moving``.
    fraction : float
        Reach, in [0, 1]: a vertex moves only onto a fixed vertex closer than
        ``fraction`` times the shortest edge at either of the two. 0: no
        snapping (the result is a copy).
    min_area_ratio : float
        In (0, 1]: no triangle of the moving mesh may shrink below this
        fraction of its area.
    movable : (Nm,) bool, optional
        Moving vertices allowed to move (default: all interior ones).
    targets : (Nf,) bool, optional
        Fixed vertices allowed as targets (default: all interior ones).

    Returns
    -------
    Snapping

    Examples
    --------
    A square fan whose centre sits a little off the other fan's centre:

    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]])
    >>> fan = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
    >>> off = sq + [[0, 0], [0, 0], [0, 0], [0, 0], [0.1, 0.05]]
    >>> s = snap_to_vertices(sq, fan, off, fan)
    >>> s.uv[4].tolist(), s.moved.tolist(), s.onto.tolist(), s.refused
    ([0.5, 0.5], [4], [4], 0)
    """
    fraction = _check_option("fraction", fraction, 0.0, 1.0, lo_open=False)
    ratio = _check_option("min_area_ratio", min_area_ratio, 0.0, 1.0, lo_open=True)
    uv_f = np.asarray(uv_fixed, dtype=np.float64)
    uv_m = np.asarray(uv_moving, dtype=np.float64)
    ff = np.asarray(faces_fixed, dtype=np.int64)
    fm = np.asarray(faces_moving, dtype=np.int64)
    nm = len(uv_m)
    movable = np.ones(nm, bool) if movable is None else np.asarray(movable, bool)
    targets = np.ones(len(uv_f), bool) if targets is None else np.asarray(targets, bool)
    if movable.shape != (nm,) or targets.shape != (len(uv_f),):
        raise InvalidOptionError(f"movable, targets: expected ({nm},) and ({len(uv_f)},) "
                                 f"bools, got {movable.shape} and {targets.shape}")
    out = uv_m.copy()
    j, i = _candidates(uv_f, ff, uv_m, fm, fraction, movable, targets) if fraction > 0 \
        else (np.empty(0, np.int64),) * 2
    if not len(j):
        empty = np.empty(0, np.int64)
        return Snapping(out, empty, empty, 0)
    rank = np.full(nm, -1, np.int64)  # the matching's order: a larger rank is undone first
    rank[j] = np.arange(len(j))
    onto = np.full(nm, -1, np.int64)
    onto[j] = i
    out[j] = uv_f[i]
    touched = np.nonzero((rank[fm] >= 0).any(axis=1))[0]
    floor = ratio * signed_areas(uv_m, fm[touched])
    while len(touched):
        corners = fm[touched]
        bad = signed_areas(out, corners) < floor
        if not bad.any():
            # the float test passed: confirm every touched triangle exactly
            bad = orient2d(out[corners[:, 0]], out[corners[:, 1]], out[corners[:, 2]]) <= 0
            if not bad.any():
                break
        # of each failing triangle, undo the snapped corner ranked last
        worst = np.unique(corners[bad][np.arange(bad.sum()),
                                       np.argmax(rank[corners[bad]], axis=1)])
        out[worst] = uv_m[worst]
        rank[worst] = -1
        keep = (rank[corners] >= 0).any(axis=1)
        touched, floor = touched[keep], floor[keep]
    moved = np.nonzero(rank >= 0)[0]
    return Snapping(out, moved, onto[moved], int(len(j) - len(moved)))
