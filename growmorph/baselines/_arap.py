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
and each frame is a back substitution (two right-hand sides, x and y;
several frames at once go a few frames per solve, :meth:`ArapMorph.mesh_frames`).

Choices where the paper leaves one:

- **Angles.** ``theta`` comes from the polar decomposition in
  ``(-pi, pi]`` and is made consistent over the mesh: a breadth-first walk
  over the triangles' edge adjacency moves each angle by a multiple of
  ``2 pi`` to within ``pi`` of its parent's, so neighbouring triangles never
  turn opposite ways round; then all angles move by one multiple of
  ``2 pi`` so that their area-weighted mean is in ``(-pi, pi]`` (a rotated
  copy turns the short way, as a rigid motion would).
- **Weights** ``w_f``: all equal, the paper's energy, to start with.
  Weighting by the triangles' areas (the energy as an integral over the
  shape) was measured on the 80 dev pairs and did worse: 14 pairs with a
  flipped triangle in some frame and 7 with a crossing outline, against 12
  and 5 with equal weights (small triangles overruled by big neighbours
  flip).
- **Flip guard.** The least-squares fit promises no injectivity: where the
  triangles' rotations differ much (dissimilar shapes, rotations differing
  by up to 2 pi over the mesh) a triangle overruled by its neighbours turns
  over in some frames (12 of the 80 dev pairs with equal weights). At setup,
  :data:`GUARD_FRAMES` evenly spaced frames (the ends left out) are solved;
  every triangle whose ``det J_f`` falls below :data:`GUARD_MARGIN` times
  its ideal map's ``det A_f(t)`` (always positive) in any of them has its
  weight multiplied by :data:`GUARD_FACTOR`, the matrix is factorised
  again, and so on for at most :data:`GUARD_ROUNDS` rounds, until no
  sampled frame is that close to a flip. The weights then hold for every
  ``t``, so frames stay continuous in ``t`` (a per-frame fallback to another
  formula would jump), and the margin covers the frames between the
  samples. A morph without a near-flip (a rigid motion, a similarity) keeps
  equal weights, so it is untouched. Measured on the 80 dev pairs, 201
  frames each: 0 pairs with a flipped triangle (12 without the guard), 3
  with a crossing outline (5). The guard reweights 17 of the 80 (the other
  63 keep equal weights), in 2 rounds on the median one; one pair
  (activity -> phone-forwarded) takes all 12 rounds and still comes within
  the margin in a sampled frame, but flips in none of its 201 frames. The
  setup then costs up to 13 factorisations and 13 times 39 frames. Tried
  and dropped: unwrapping the angles along a minimum spanning
  tree of the angle differences instead of breadth first (the same 12
  pairs flip: their angles were already consistent; the flips come from the
  fit, not the unwrapping).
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

__all__ = ["GUARD_FACTOR", "GUARD_FRAMES", "GUARD_MARGIN", "GUARD_ROUNDS", "SOLVE_BYTES",
           "SOLVE_FRAMES", "ArapMorph", "arap", "consistent_angles", "polar_angles"]

#: Flip guard (see the module notes): frames sampled at setup, ends included in the count.
GUARD_FRAMES = 41
#: A triangle whose area in a sampled frame is below this share of its ideal map's gets more weight.
GUARD_MARGIN = 0.25
#: Its weight is multiplied by this, per round.
GUARD_FACTOR = 4.0
#: At most this many rounds of reweighting and refactorising.
GUARD_ROUNDS = 12
#: Right-hand sides of one back substitution in :meth:`ArapMorph.mesh_frames`: at most
#: this many bytes (two columns per frame, at most :data:`SOLVE_FRAMES` frames).
SOLVE_BYTES = 2 ** 16
#: At most this many frames per back substitution.
SOLVE_FRAMES = 8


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
    guard : int
        At most this many rounds of the flip guard (module notes); 0 keeps
        the paper's equal weights.

    Attributes
    ----------
    faces : (F, 3) int64
    start, end : (V, 2) float64
        All vertices of the triangulation at t = 0 and t = 1.
    theta : (F,) float64
        Each triangle's total rotation, made consistent (:func:`consistent_angles`).
    stretch : (F, 2, 2) float64
    weights : (F,) float64
        The energy's weights after the flip guard (equal if it changed nothing).
    guard_rounds : int
        Rounds the flip guard took (0: no sampled frame came near a flip);
        also ``meta["guard_rounds"]``.
    """

    def __init__(self, source, target, triangulation, method="arap", meta=None,
                 guard: int = GUARD_ROUNDS):
        from scipy.sparse import coo_matrix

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
        s = self.stretch  # the columns of S - I as complex numbers, for _map_columns
        self._column0 = (s[:, 0, 0] - 1) + 1j * s[:, 1, 0]
        self._column1 = s[:, 0, 1] + 1j * (s[:, 1, 1] - 1)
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
        self._G = coo_matrix((grad.ravel(), (rows.ravel(), cols.ravel())),
                             shape=(2 * len(f), n)).tocsr()
        self._factorise(self.weights)
        self._centre0 = self.start.mean(axis=0)
        self._centre1 = self.end.mean(axis=0)
        self._det_source = det
        self.guard_rounds = self._guard_flips(guard) if guard else 0
        self.meta["guard_rounds"] = self.guard_rounds

    def ideal_determinants(self, ts):
        """(T, F) ``det A_f(t) = det((1 - t) I + t S_f)``, positive: the ideal maps never flip."""
        t = np.asarray(ts, dtype=np.float64)[:, None]
        s = self.stretch
        trace = s[:, 0, 0] + s[:, 1, 1]
        det = s[:, 0, 0] * s[:, 1, 1] - s[:, 0, 1] * s[:, 1, 0]
        return (1 - t) ** 2 + (1 - t) * t * trace + t * t * det

    def frame_determinants(self, ts):
        """(T, F) ``det J_f`` of the solved frames at ``ts``: negative where a triangle flipped."""
        x = self.mesh_frames(ts)
        f = self.faces
        e1 = x[:, f[:, 1]] - x[:, f[:, 0]]
        e2 = x[:, f[:, 2]] - x[:, f[:, 0]]
        return (e1[..., 0] * e2[..., 1] - e1[..., 1] * e2[..., 0]) / self._det_source

    def _guard_flips(self, rounds):
        """Reweight the triangles that (nearly) flip in sampled frames; returns the rounds taken."""
        ts = np.linspace(0.0, 1.0, GUARD_FRAMES)[1:-1]
        floor = GUARD_MARGIN * self.ideal_determinants(ts)
        weights = self.weights.copy()
        for k in range(rounds):
            low = (self.frame_determinants(ts) < floor).any(axis=0)
            if not low.any():
                return k
            weights[low] *= GUARD_FACTOR
            self._factorise(weights / weights.sum())
        return rounds

    def _factorise(self, weights):
        """Normal equations of the weighted energy, vertex 0 held at the origin, factorised."""
        from scipy.sparse.linalg import splu

        self.weights = weights
        sw = np.repeat(np.sqrt(weights), 2)
        WG = self._G.multiply(sw[:, None]).tocsr()
        L = (WG.T @ WG).tocsc()
        # vertex 0 held at the origin: drop its row and column, the rest is definite
        self._rhs = (WG.T.multiply(sw[None, :])).tocsr()[1:]
        self._lu = splu(L[1:, 1:].tocsc())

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

    def _map_columns(self, ts):
        """(2F, 2T) the ideal maps as right-hand sides: entry ``(2f + c, 2k + r)`` is
        ``A_f(t_k)[r, c]`` (frame k's x column, then its y column).

        Column ``c`` of ``A_f(t)`` as a complex number is ``exp(i t theta)``
        times column ``c`` of ``(1 - t) I + t S``, which is ``1 + t (S_00 - 1 +
        i S_10)`` or ``i + t (S_01 + i (S_11 - 1))``: five array operations
        instead of a dozen.
        """
        t = np.asarray(ts, dtype=np.float64)[None, :]
        turn = np.exp(1j * (self.theta[:, None] * t))  # (F, T)
        out = np.empty((len(self.theta), 2, t.shape[1]), dtype=np.complex128)
        np.multiply(turn, 1.0 + t * self._column0[:, None], out=out[:, 0])
        np.multiply(turn, 1j + t * self._column1[:, None], out=out[:, 1])
        return out.view(np.float64).reshape(2 * len(self.theta), -1)

    def mesh_frames(self, ts) -> np.ndarray:
        """(T, V, 2) positions of all vertices of the triangulation at times ``ts`` (in [0, 1]).

        Frames go a few at a time, maps to back substitution: SuperLU's solve
        per right-hand side is cheapest for a few columns, while they stay in
        the processor's cache (measured on a mesh of 2000 vertices, per frame:
        0.44 ms with one frame's two columns, 0.28 with 8, 1.3 with 16 and
        more); so a solve takes up to :data:`SOLVE_FRAMES` frames, fewer on
        big meshes (:data:`SOLVE_BYTES`), and the maps of a few frames stay
        in cache too.
        """
        ts = np.atleast_1d(np.asarray(ts, dtype=np.float64))
        n_t = len(ts)
        out = np.zeros((n_t, len(self.start), 2))
        per = int(np.clip(SOLVE_BYTES // (16 * len(self.start)), 1, SOLVE_FRAMES))
        for k in range(0, n_t, per):
            chunk = ts[k:k + per]
            rhs = self._rhs @ self._map_columns(chunk)  # (V - 1, 2 len(chunk))
            sol = self._lu.solve(np.asfortranarray(rhs))
            out[k:k + len(chunk), 1:, :] = sol.reshape(-1, len(chunk), 2).transpose(1, 0, 2)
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
