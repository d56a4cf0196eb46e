"""As-rigid-as-possible shape interpolation (Alexa, Cohen-Or, Levin 2000), compatibly triangulated.

On a compatible triangulation of the two shapes
(:func:`growmorph.baselines.compatible_triangulation`), every triangle has
an affine map ``A`` from its source to its target shape. ``A = R(theta) S``
by the polar decomposition (``R`` a rotation, ``S`` symmetric positive
definite; ``det A > 0`` as both triangles are counter-clockwise). At time
``t`` the triangle's ideal map is ``R(t theta) ((1 - t) I + t S)``: the
angle and the stretch interpolated linearly. The vertex positions at
``t`` are the least-squares fit of all ideal maps (Alexa et al.'s energy):

    minimise  sum_f w_f || J_f(V) - A_f(t) ||_F^2,

``J_f(V)`` the map that takes triangle ``f``'s source shape to its shape in
``V``. The normal equations have one matrix for every ``t`` and for x and
y, ``L = G^T W G``; it is factorised once (``scipy.sparse.linalg.splu``)
and each frame is a back substitution (several frames at once are one
solve with a right-hand side of two columns per frame).

Choices where the paper leaves one:

- **Angles.** ``theta`` comes from the polar decomposition in
  ``(-pi, pi]`` and is made consistent over the mesh: a breadth-first walk
  over the triangles' edge adjacency moves each angle by a multiple of
  ``2 pi`` to within ``pi`` of its parent's, so neighbouring triangles never
  turn opposite ways round; then all angles move by one multiple of
  ``2 pi`` so that their area-weighted mean is in ``(-pi, pi]`` (a rotated
  copy turns the short way, as a rigid motion would).
- **Weights** ``w_f``: all equal, the paper's energy. Weighting by the
  triangles' areas (the energy as an integral over the shape) was
  measured on the 80 dev pairs and did worse: 14 pairs with a flipped
  triangle in some frame and 7 with a crossing outline, against 12 and 5
  with equal weights (small triangles overruled by big neighbours flip).
- **Translation** (the energy does not see it): the mean of all the mesh's
  vertices moves on the straight line between its two end positions. One
  vertex is held at the origin during the solve (the matrix is then
  definite), and the frame is translated afterwards.
- **Endpoints.** ``t = 0`` and ``t = 1`` return the outline of the
  compatible triangulation itself, so they are the inputs exactly (the
  solve would reproduce them only to rounding).

The morph's vertices are the outline of the compatible triangulation (the
corresponded outline points, counter-clockwise), so every export works on
it; ``meta["faces"]`` and :meth:`ArapMorph.mesh_frames` give the whole
triangulation.

Shapes with holes or several pieces are refused (``UnsupportedShapeError``):
the compatible triangulation maps discs to the disc, and pairing rings
would leave the region between a piece and its holes untriangulated.
"""

from collections import deque

import numpy as np

from ..errors import UnsupportedShapeError, check_choice
from ..geometry import as_ring
from ..morphs import Morph
from ..shapes import is_simple
from ._compatible import (
    CORRESPONDENCES,
    CompatibleTriangulationError,
    compatible_triangulation,
    triangle_areas,
)

__all__ = ["ArapMorph", "arap", "consistent_angles", "polar_angles"]


def _edge_vectors(points, faces):
    """(F, 2, 2) matrices whose columns are the edges p1 - p0 and p2 - p0 of each triangle."""
    p0 = points[faces[:, 0]]
    return np.stack([points[faces[:, 1]] - p0, points[faces[:, 2]] - p0], axis=2)


def polar_angles(maps):
    """Rotation angle and symmetric stretch of each 2 x 2 map with a positive determinant.

    Parameters
    ----------
    maps : (F, 2, 2) float64

    Returns
    -------
    theta : (F,) float64
        In (-pi, pi]: ``R(theta)`` is the nearest rotation to the map.
    stretch : (F, 2, 2) float64
        ``R(theta)^T A``, symmetric positive definite (symmetrised against rounding).
    """
    a, b = maps[:, 0, 0], maps[:, 0, 1]
    c, d = maps[:, 1, 0], maps[:, 1, 1]
    theta = np.arctan2(c - b, a + d)
    cos, sin = np.cos(theta), np.sin(theta)
    # R^T A with R = [[cos, -sin], [sin, cos]]
    s00 = cos * a + sin * c
    s01 = cos * b + sin * d
    s10 = -sin * a + cos * c
    s11 = -sin * b + cos * d
    off = 0.5 * (s01 + s10)
    stretch = np.stack([np.stack([s00, off], axis=1), np.stack([off, s11], axis=1)], axis=1)
    return theta, stretch


def face_neighbours(faces):
    """For each triangle, the triangles that share an edge with it (a list of arrays)."""
    n = len(faces)
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    owner = np.tile(np.arange(n), 3)
    key = np.sort(e, axis=1)
    order = np.lexsort((key[:, 1], key[:, 0]))
    ks, os_ = key[order], owner[order]
    same = np.all(ks[1:] == ks[:-1], axis=1)
    left, right = os_[:-1][same], os_[1:][same]
    nbrs = [[] for _ in range(n)]
    for f, g in zip(left.tolist(), right.tolist()):
        nbrs[f].append(g)
        nbrs[g].append(f)
    return nbrs


def consistent_angles(theta, faces, weights=None):
    """Angles moved by multiples of 2 pi so that neighbouring triangles agree.

    A breadth-first walk from triangle 0 over shared edges moves each angle
    to within pi of the angle of the triangle it was reached from; then all
    move by one multiple of 2 pi so that their ``weights``-weighted mean is
    in (-pi, pi].
    """
    theta = np.asarray(theta, dtype=np.float64).copy()
    nbrs = face_neighbours(faces)
    seen = np.zeros(len(theta), bool)
    for root in range(len(theta)):
        if seen[root]:
            continue
        seen[root] = True
        queue = deque([root])
        while queue:
            f = queue.popleft()
            for g in nbrs[f]:
                if not seen[g]:
                    seen[g] = True
                    theta[g] -= 2 * np.pi * np.round((theta[g] - theta[f]) / (2 * np.pi))
                    queue.append(g)
    w = np.ones(len(theta)) if weights is None else np.asarray(weights, dtype=np.float64)
    mean = float((w * theta).sum() / w.sum())
    return theta - 2 * np.pi * np.ceil((mean - np.pi) / (2 * np.pi))


class ArapMorph(Morph):
    """As-rigid-as-possible interpolation of a compatible triangulation.

    Parameters
    ----------
    source, target : (N, 2) float64
        The normalised input rings.
    triangulation : CompatibleTriangulation
    method : str
    meta : dict, optional

    Attributes
    ----------
    faces : (F, 3) int64
    start, end : (V, 2) float64
        All vertices of the triangulation at t = 0 and t = 1.
    theta : (F,) float64
        Each triangle's total rotation, made consistent (:func:`consistent_angles`).
    stretch : (F, 2, 2) float64
    """

    def __init__(self, source, target, triangulation, method="arap", meta=None):
        from scipy.sparse import coo_matrix
        from scipy.sparse.linalg import splu

        super().__init__(source, target, method, meta)
        ct = triangulation
        self.triangulation = ct
        self.faces = ct.faces
        self.start, self.end = ct.source_points, ct.target_points
        self.outline = np.asarray(ct.boundary, dtype=np.int64)
        f = self.faces
        p = _edge_vectors(self.start, f)
        q = _edge_vectors(self.end, f)
        det = np.linalg.det(p)
        if not (det > 0).all():  # positive exactly, yet flat in floating point: no affine map
            raise CompatibleTriangulationError(
                f"arap: {int((det <= 0).sum())} triangles of the compatible triangulation are "
                "too thin for floating point in the source")
        p_inv = np.linalg.inv(p)
        area = 0.5 * (triangle_areas(self.start, f) + triangle_areas(self.end, f))
        self.areas = area
        self.weights = np.full(len(f), 1.0 / len(f))
        theta, self.stretch = polar_angles(q @ p_inv)
        self.theta = consistent_angles(theta, f, area)
        # J_f(V) row r, column c = sum over the corners v of V[v, r] * grad[f, corner, c]
        grad = np.empty((len(f), 3, 2))
        grad[:, 1] = p_inv[:, 0, :]
        grad[:, 2] = p_inv[:, 1, :]
        grad[:, 0] = -(grad[:, 1] + grad[:, 2])
        n = len(self.start)
        rows = (2 * np.arange(len(f))[:, None, None] + np.arange(2)[None, None, :])
        rows = np.broadcast_to(rows, grad.shape)
        cols = np.broadcast_to(f[:, :, None], grad.shape)
        G = coo_matrix((grad.ravel(), (rows.ravel(), cols.ravel())),
                       shape=(2 * len(f), n)).tocsr()
        sw = np.repeat(np.sqrt(self.weights), 2)
        WG = G.multiply(sw[:, None]).tocsr()
        L = (WG.T @ WG).tocsc()
        # vertex 0 held at the origin: drop its row and column, the rest is definite
        self._rhs = (WG.T.multiply(sw[None, :])).tocsr()[1:]
        self._lu = splu(L[1:, 1:].tocsc())
        self._centre0 = self.start.mean(axis=0)
        self._centre1 = self.end.mean(axis=0)

    @property
    def n_vertices(self) -> int:
        return len(self.outline)

    def ideal_maps(self, ts):
        """(T, F, 2, 2) each triangle's interpolated map ``R(t theta) ((1 - t) I + t S)``."""
        t = np.asarray(ts, dtype=np.float64)[:, None]
        ang = t * self.theta[None, :]
        cos, sin = np.cos(ang), np.sin(ang)
        s = self.stretch
        m00 = (1 - t) + t * s[None, :, 0, 0]
        m01 = t * s[None, :, 0, 1]
        m11 = (1 - t) + t * s[None, :, 1, 1]
        return np.stack([np.stack([cos * m00 - sin * m01, cos * m01 - sin * m11], axis=-1),
                         np.stack([sin * m00 + cos * m01, sin * m01 + cos * m11], axis=-1)],
                        axis=-2)

    def mesh_frames(self, ts) -> np.ndarray:
        """(T, V, 2) positions of all vertices of the triangulation at times ``ts`` (in [0, 1])."""
        ts = np.atleast_1d(np.asarray(ts, dtype=np.float64))
        maps = self.ideal_maps(ts)  # (T, F, 2, 2): row r of face f is rhs entries 2f, 2f + 1
        n_t, n_f = maps.shape[:2]
        # columns: frame k's x then y, as [x_0, y_0, x_1, y_1, ...]
        b = maps.transpose(1, 3, 0, 2).reshape(2 * n_f, 2 * n_t)
        sol = self._lu.solve(np.asarray(self._rhs @ b))
        out = np.zeros((n_t, len(self.start), 2))
        out[:, 1:, :] = sol.reshape(-1, n_t, 2).transpose(1, 0, 2)
        t = ts[:, None]
        centre = (1 - t) * self._centre0 + t * self._centre1
        out += (centre - out.mean(axis=1))[:, None, :]
        out[ts == 0.0] = self.start
        out[ts == 1.0] = self.end
        return out

    def _evaluate(self, ts):
        return self.mesh_frames(ts)[:, self.outline]


def arap(source, target, method: str = "arap", correspondence_method: str = "sederberg",
         **options):
    """As-rigid-as-possible morph (Alexa, Cohen-Or, Levin 2000) on a compatible triangulation.

    Parameters
    ----------
    source, target : (N, 2) array-like or shapely.geometry.Polygon
        Simple polygons; shapes with holes or several pieces are refused.
    correspondence_method : {'sederberg', 'merging'}
        The outline correspondence the compatible triangulation starts from;
        ``options`` go to it (``ks``, ``kb`` ... or ``parametrisation``).

    Returns
    -------
    ArapMorph
        Its vertices are the triangulation's outline; ``meta`` has
        ``faces``, ``mesh_vertices``, ``crossings`` and ``correspondence``.

    Raises
    ------
    UnsupportedShapeError
        Holes or several pieces.
    CompatibleTriangulationError
        No compatible triangulation without flipped triangles was found.
    """
    if not (is_simple(source) and is_simple(target)):
        raise UnsupportedShapeError(
            "method 'arap' takes two simple polygons (no holes, one piece each): its compatible "
            "triangulation maps each shape onto a disc; for holes or several pieces use "
            "'sederberg', 'merging', 'edge-angle' or a core-increment method")
    check_choice("correspondence_method", correspondence_method, CORRESPONDENCES)
    a, b = as_ring(source, "source"), as_ring(target, "target")
    ct = compatible_triangulation(a, b, correspondence_method, **options)
    meta = {"faces": ct.faces, "mesh_vertices": len(ct.source_points),
            "crossings": ct.n_crossings, "correspondence": correspondence_method,
            "triangulation": ct}
    return ArapMorph(a, b, ct, method, meta)
