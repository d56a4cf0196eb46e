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
several frames at once go a few frames per solve, :meth:`ArapMorph.mesh_frames`),
refined once (*Solve* below).

Choices where the paper leaves one:

- **Angles.** ``theta`` comes from the polar decomposition in
  ``(-pi, pi]`` and is made consistent over the mesh: a breadth-first walk
  over the triangles' edge adjacency moves each angle by a multiple of
  ``2 pi`` to within ``pi`` of the angle of the triangle it was reached
  from, so each triangle turns the same way round as that one (two
  neighbours the walk did not join may still differ by more than ``pi``,
  around a vertex where the angles wind); then all angles move by one
  multiple of ``2 pi`` so that their area-weighted mean is in
  ``(-pi, pi]`` (a rotated copy turns the short way, as a rigid motion
  would).
- **Weights** ``w_f``: all equal, the paper's energy, to start with.
  Weighting by the triangles' areas (the energy as an integral over the
  shape) was measured on the 80 dev pairs and did worse: 14 pairs with a
  flipped triangle in some frame and 7 with a crossing outline, against 12
  and 5 with equal weights (small triangles overruled by big neighbours
  flip).
- **Solve.** ``L`` squares the conditioning of ``G`` (``cond(L)`` up to
  7e12 on the dev pairs, median 4e6: thin triangles of the overlay), and
  a plain back substitution missed the inputs at ``t = 0`` and ``1``, where
  the fit is exact, by up to 2e-7 of the shape's size. Each solve is
  therefore refined once with the residual of the fit (the corrected
  semi-normal equations: ``x += L^-1 G^T W (A - G x)``, one more back
  substitution with the same factors): the worst miss on the dev pairs is
  then 1.5e-13, the median 6e-16. The augmented system ``[[W^-1, G], [G^T, 0]]``, which does not
  square the conditioning, was measured too: 1.2e-10 at worst; per frame
  it cost about as much as the refinement (less on meshes of 2000 vertices,
  more on small ones), which doubles the plain solve's cost.
  **End check**: at setup, and after each reweighting of the flip guard,
  the solve at ``t = 0`` and ``1`` (the inputs not put in) must be within
  :data:`END_TOLERANCE` of the inputs, relative to each shape's size;
  weights that miss are dropped for the last ones that passed, and when
  equal weights miss (triangles too thin for the solve: a sliver of height
  1e-6 misses by more than half its size) the morph is refused
  (``CompatibleTriangulationError``, also when the matrix is singular in
  floating point).
- **Flip guard.** The least-squares fit promises no injectivity: where the
  triangles' rotations differ much (dissimilar shapes, rotations differing
  by up to 2 pi over the mesh) a triangle overruled by its neighbours turns
  over in some frames (12 of the 80 dev pairs with equal weights). At setup,
  :data:`GUARD_FRAMES` evenly spaced frames (the ends left out) are solved;
  every triangle whose ``det J_f`` falls below :data:`GUARD_MARGIN` times
  its ideal map's ``det A_f(t)`` (always positive) in any of them has its
  weight multiplied by :data:`GUARD_FACTOR` (no weight past
  :data:`GUARD_RATIO` times the smallest: the conditioning), the matrix is
  factorised again, and the sampled frames are solved again, for at most
  :data:`GUARD_ROUNDS` rounds, until no sampled frame is that close to a
  flip. It stops early when a round would change no weight (every
  triangle low, or the low ones at the cap) or fails the end check. The
  weights then hold for every ``t``, so the frames are one continuous
  function of ``t`` (a per-frame fallback to another formula would jump;
  the ends, put in exactly, are within :data:`END_TOLERANCE` of it). The
  margin is meant to cover the frames between the samples; nothing
  guarantees it, so it was measured (below, and 4001 frames of the pair
  that needs the most rounds). When a sampled frame still has a flat or
  flipped triangle with the final weights, a ``RuntimeWarning`` says so and
  ``meta["guard_flipped_frames"]`` counts those frames;
  ``meta["guard_exhausted"]`` says the guard stopped with a triangle below
  the margin. A morph without a near-flip (a rigid motion, a similarity)
  keeps equal weights, so it is untouched. Measured on the 80 dev pairs,
  201 frames each: 0 pairs with a flipped triangle (12 without the guard),
  3 with a crossing outline (5). The guard reweights 17 of the 80 (the
  other 63 keep equal weights), in 2 rounds on the median one; one pair
  (activity -> phone-forwarded) reaches the weight cap after 9 rounds and
  still comes within the margin in a sampled frame (exhausted), but flips
  in none of 4001 frames (smallest ratio to the ideal determinant 0.216).
  With ``correspondence_method='merging'`` 6 of the 80 keep a flipped
  triangle (7 before the cap and the stopping rules; 8 when the guard also
  stops as soon as the set of low triangles repeats, which is why it does
  not). The setup costs at most ``GUARD_ROUNDS + 1`` factorisations, each
  with an end check (two frames), and as many solves of the 39 sampled
  frames. Tried and dropped: unwrapping the angles along a minimum
  spanning tree of the angle differences instead of breadth first (the
  same 12 pairs flip: their angles were already consistent; the flips come
  from the fit, not the unwrapping).
- **Translation** (the energy does not see it): the mean of all the mesh's
  vertices moves on the straight line between its two end positions. One
  vertex is held at the origin during the solve (the matrix is then
  definite), and the frame is translated afterwards.
- **Endpoints.** ``t = 0`` and ``t = 1`` return the outline of the
  compatible triangulation itself, so they are the inputs exactly (the
  solve reproduces them to :data:`END_TOLERANCE`, the end check).

The morph's vertices are the outline of the compatible triangulation (the
corresponded outline points, counter-clockwise), so every export works on
it; ``meta["faces"]`` and :meth:`ArapMorph.mesh_frames` give the whole
triangulation.

Shapes with holes or several pieces are refused (``UnsupportedShapeError``):
the compatible triangulation maps discs to the disc, and pairing rings
would leave the region between a piece and its holes untriangulated.
"""

import warnings
from collections import deque

import numpy as np

from ..errors import InvalidOptionError, UnsupportedShapeError, check_choice
from ..geometry import as_ring
from ..morphs import Morph
from ..shapes import is_simple
from ._compatible import (
    CORRESPONDENCES,
    CompatibleTriangulationError,
    compatible_triangulation,
    triangle_areas,
)

__all__ = ["END_TOLERANCE", "GUARD_FACTOR", "GUARD_FRAMES", "GUARD_MARGIN", "GUARD_RATIO",
           "GUARD_ROUNDS", "SOLVE_BYTES", "SOLVE_FRAMES", "ArapMorph", "arap", "consistent_angles",
           "polar_angles"]

#: Flip guard (see the module notes): frames sampled at setup, ends included in the count.
GUARD_FRAMES = 41
#: A triangle whose area in a sampled frame is below this share of its ideal map's gets more weight.
GUARD_MARGIN = 0.25
#: Its weight is multiplied by this, per round.
GUARD_FACTOR = 4.0
#: At most this many rounds of reweighting and refactorising.
GUARD_ROUNDS = 12
#: No weight grows past this multiple of the smallest one (the matrix's conditioning).
GUARD_RATIO = 1e3
#: The solve at t = 0 and t = 1 (without the endpoint replacement) must be this close to the
#: inputs, relative to each shape's size; weights that miss are dropped, equal ones refused.
END_TOLERANCE = 1e-9
#: Right-hand sides of one back substitution in :meth:`ArapMorph.mesh_frames`: at most
#: this many bytes (two columns per frame, at most :data:`SOLVE_FRAMES` frames).
SOLVE_BYTES = 2 ** 16
#: At most this many frames per back substitution.
SOLVE_FRAMES = 8
#: What to try when a compatible triangulation cannot carry the solve.
ADVICE = ("try the other correspondence_method ('sederberg' or 'merging'), "
          "triangulation='delaunay', or a method without a triangulation "
          "('sederberg', 'edge-angle')")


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
    """Angles moved by multiples of 2 pi so that each triangle agrees with a neighbour.

    A breadth-first walk from triangle 0 (and from the first unseen
    triangle of each further piece) over shared edges moves each angle to
    within pi of the angle of the triangle it was reached from; neighbours
    the walk did not join are not compared. Then all move by one multiple
    of 2 pi so that their ``weights``-weighted mean is in (-pi, pi].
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


def _check_guard(guard):
    if isinstance(guard, bool) or not isinstance(guard, int | np.integer) or guard < 0:
        raise InvalidOptionError(f"guard: expected a whole number of rounds >= 0, got {guard!r}")


class ArapMorph(Morph):
    """As-rigid-as-possible interpolation of a compatible triangulation.

    Parameters
    ----------
    source, target : (N, 2) float64
        The normalised input rings.
    triangulation : CompatibleTriangulation
    method : str
    meta : dict, optional
        Gets the flip guard's and the end check's keys (below).
    guard : int
        At most this many rounds of the flip guard (module notes); 0 keeps
        the paper's equal weights (the sampled frames are still checked).

    Attributes
    ----------
    faces : (F, 3) int64
    start, end : (V, 2) float64
        All vertices of the triangulation at t = 0 and t = 1.
    theta : (F,) float64
        Each triangle's total rotation, made consistent (:func:`consistent_angles`).
    stretch : (F, 2, 2) float64
    weights : (F,) float64
        The energy's weights after the flip guard, summing to 1 (equal if it
        changed nothing; largest over smallest at most :data:`GUARD_RATIO`).
    guard_rounds : int
        Reweightings the flip guard kept (0: no sampled frame came near a
        flip, or none could help); also ``meta["guard_rounds"]``.
    guard_exhausted : bool
        The guard stopped with a triangle still below the margin in a
        sampled frame: out of rounds, no reweighting left to make (every
        triangle low, or the low ones at the weight cap), or the next
        weights failed the end check; also ``meta["guard_exhausted"]``.
    guard_flipped_frames : int
        Sampled frames (of ``GUARD_FRAMES - 2``) in which a triangle is flat
        or flipped with the final weights; a :class:`RuntimeWarning` says so
        when there are any. Also ``meta["guard_flipped_frames"]``.
    end_gap : float
        How far the solve, without the endpoint replacement, is from the
        inputs at t = 0 and t = 1, relative to each shape's size (at most
        :data:`END_TOLERANCE`); also ``meta["end_gap"]``.

    Raises
    ------
    CompatibleTriangulationError
        A triangle flat or clockwise in floating point in either shape, a
        singular matrix, or a solve that misses the ends by more than
        :data:`END_TOLERANCE` even with equal weights.
    InvalidOptionError
        ``guard`` is not a whole number >= 0.
    """

    def __init__(self, source, target, triangulation, method="arap", meta=None,
                 guard: int = GUARD_ROUNDS):
        from scipy.sparse import coo_matrix

        _check_guard(guard)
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
        for name, d in (("source", det), ("target", np.linalg.det(q))):
            if not (d > 0).all():  # positive exactly, yet flat in floating point: no affine map
                raise CompatibleTriangulationError(
                    f"arap: {int((~(d > 0)).sum())} triangles of the compatible triangulation "
                    f"are too thin for floating point in the {name}; {ADVICE}")
        p_inv = np.linalg.inv(p)
        area = 0.5 * (triangle_areas(self.start, f) + triangle_areas(self.end, f))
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
        self._G_free = self._G[:, 1:]  # vertex 0 held at the origin
        self._centre0 = self.start.mean(axis=0)
        self._centre1 = self.end.mean(axis=0)
        self._det_source = det
        self._factorise(np.full(len(f), 1.0 / len(f)))  # equal weights must pass the end check
        self._guard_flips(guard)
        self.meta.update(guard_rounds=self.guard_rounds, guard_exhausted=self.guard_exhausted,
                         guard_flipped_frames=self.guard_flipped_frames, end_gap=self.end_gap)
        if self.guard_flipped_frames:
            done = f"{self.guard_rounds} of {guard} rounds" if guard else "off"
            warnings.warn(
                f"arap: a triangle of the compatible triangulation is flat or flipped in "
                f"{self.guard_flipped_frames} of {GUARD_FRAMES - 2} sampled frames (flip guard "
                f"{done}); the outline may cross itself: try the other correspondence_method "
                "or another method", RuntimeWarning, stacklevel=3)

    def ideal_determinants(self, ts):
        """(T, F) ``det A_f(t) = det((1 - t) I + t S_f)``, positive: the ideal maps never flip."""
        t = np.atleast_1d(self._times(ts)).ravel()[:, None]
        s = self.stretch
        trace = s[:, 0, 0] + s[:, 1, 1]
        det = s[:, 0, 0] * s[:, 1, 1] - s[:, 0, 1] * s[:, 1, 0]
        return (1 - t) ** 2 + (1 - t) * t * trace + t * t * det

    def frame_determinants(self, ts):
        """(T, F) ``det J_f`` of the solved frames at ``ts``: negative where a triangle flipped."""
        return self._determinants(self.mesh_frames(ts))

    def _determinants(self, x):
        f = self.faces
        e1 = x[:, f[:, 1]] - x[:, f[:, 0]]
        e2 = x[:, f[:, 2]] - x[:, f[:, 0]]
        return (e1[..., 0] * e2[..., 1] - e1[..., 1] * e2[..., 0]) / self._det_source

    def _guard_flips(self, rounds):
        """Reweight the triangles that (nearly) flip in sampled frames (module notes).

        Sets ``guard_rounds``, ``guard_exhausted`` and ``guard_flipped_frames``.
        """
        ts = np.linspace(0.0, 1.0, GUARD_FRAMES)[1:-1]
        floor = GUARD_MARGIN * self.ideal_determinants(ts)
        det = self._determinants(self._solve(ts))
        relative = np.ones(len(self.faces))  # the weights over the smallest one
        self.guard_rounds = 0
        exhausted = False
        while (det < floor).any():
            if self.guard_rounds == rounds:
                exhausted = rounds > 0
                break
            low = (det < floor).any(axis=0)
            raised = relative.copy()
            raised[low] *= GUARD_FACTOR
            raised = np.minimum(raised / raised.min(), GUARD_RATIO)
            if np.array_equal(raised, relative):  # every triangle low, or the low ones capped
                exhausted = True
                break
            kept = self.weights, self._rhs, self._lu, self.end_gap
            try:
                self._factorise(raised / raised.sum())
            except CompatibleTriangulationError:  # these weights lose the ends: keep the last
                self.weights, self._rhs, self._lu, self.end_gap = kept
                exhausted = True
                break
            relative = raised
            self.guard_rounds += 1
            det = self._determinants(self._solve(ts))
        self.guard_exhausted = exhausted
        self.guard_flipped_frames = int((det <= 0).any(axis=1).sum())

    def _factorise(self, weights):
        """Normal equations of the weighted energy, vertex 0 held at the origin, factorised;
        then the end check (:data:`END_TOLERANCE`)."""
        from scipy.sparse.linalg import splu

        sw = np.repeat(np.sqrt(weights), 2)
        WG = self._G_free.multiply(sw[:, None]).tocsr()
        try:
            lu = splu((WG.T @ WG).tocsc())
        except RuntimeError as err:  # SuperLU: "Factor is exactly singular"
            raise CompatibleTriangulationError(
                f"arap: the energy's matrix is singular in floating point ({err}): the "
                f"compatible triangulation has triangles too thin to solve on; {ADVICE}") from err
        self.weights = weights
        self._rhs = (WG.T.multiply(sw[None, :])).tocsr()
        self._lu = lu
        ends = self._solve(np.array([0.0, 1.0]))
        gaps = [np.abs(x - want).max() / np.ptp(want, axis=0).max()
                for x, want in zip(ends, (self.start, self.end))]
        self.end_gap = float(max(gaps))
        if not self.end_gap <= END_TOLERANCE:  # NaN fails too
            which = "source" if not gaps[0] <= END_TOLERANCE else "target"
            raise CompatibleTriangulationError(
                f"arap: the solve misses the {which} by {self.end_gap:.1e} of its size (at most "
                f"{END_TOLERANCE:.0e}): the compatible triangulation's triangles are too thin "
                f"to solve on accurately; {ADVICE}")

    @property
    def n_vertices(self) -> int:
        return len(self.outline)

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

    def _solve(self, ts) -> np.ndarray:
        """(T, V, 2) the least-squares frames at the (checked) times ``ts``, translated by the
        module's rule; the ends not replaced by the inputs.

        Frames go a few at a time, maps to back substitution: SuperLU's solve
        per right-hand side is cheapest for a few columns, while they stay in
        the processor's cache (measured on a mesh of 2000 vertices, per frame:
        0.44 ms with one frame's two columns, 0.28 with 8, 1.3 with 16 and
        more); so a solve takes up to :data:`SOLVE_FRAMES` frames, fewer on
        big meshes (:data:`SOLVE_BYTES`), and the maps of a few frames stay
        in cache too. Each solve is refined once (module notes, *Solve*).
        """
        n_t = len(ts)
        out = np.zeros((n_t, len(self.start), 2))
        per = int(np.clip(SOLVE_BYTES // (16 * len(self.start)), 1, SOLVE_FRAMES))
        for k in range(0, n_t, per):
            chunk = ts[k:k + per]
            maps = self._map_columns(chunk)
            sol = self._lu.solve(np.asfortranarray(self._rhs @ maps))  # (V - 1, 2 len(chunk))
            residual = maps - self._G_free @ sol
            sol += self._lu.solve(np.asfortranarray(self._rhs @ residual))
            out[k:k + len(chunk), 1:, :] = sol.reshape(-1, len(chunk), 2).transpose(1, 0, 2)
        t = ts[:, None]
        centre = (1 - t) * self._centre0 + t * self._centre1
        out += (centre - out.mean(axis=1))[:, None, :]
        return out

    def mesh_frames(self, ts) -> np.ndarray:
        """(T, V, 2) positions of all vertices of the triangulation at times ``ts``.

        ``ts`` are checked as :meth:`at` checks them: NaN or infinite times
        are an :class:`~growmorph.errors.InvalidOptionError`, times outside
        [0, 1] are clamped to it. ``t = 0`` and ``t = 1`` give
        :attr:`start` and :attr:`end` exactly (the solve is within
        :attr:`end_gap` of them).
        """
        ts = np.atleast_1d(self._times(ts)).ravel()
        out = self._solve(ts)
        out[ts == 0.0] = self.start
        out[ts == 1.0] = self.end
        return out

    def _evaluate(self, ts):
        return self.mesh_frames(ts)[:, self.outline]


def arap(source, target, method: str = "arap", correspondence_method: str = "sederberg",
         guard: int = GUARD_ROUNDS, **options):
    """As-rigid-as-possible morph (Alexa, Cohen-Or, Levin 2000) on a compatible triangulation.

    Parameters
    ----------
    source, target : (N, 2) array-like or shapely.geometry.Polygon
        Simple polygons; shapes with holes or several pieces are refused.
    correspondence_method : {'sederberg', 'merging'}
        The outline correspondence the compatible triangulation starts from.
    guard : int
        At most this many rounds of the flip guard (module notes); 0 keeps
        the paper's equal weights.
    **options
        To :func:`~growmorph.baselines.compatible_triangulation`:
        ``triangulation`` (``'joint'`` or ``'delaunay'``) and ``improve``;
        the rest to the correspondence: ``ks``, ``cs``, ``kb``, ``mb`` for
        ``'sederberg'``, ``parametrisation``, ``align`` for ``'merging'``.

    Returns
    -------
    ArapMorph
        Its vertices are the triangulation's outline; ``meta`` has
        ``faces``, ``mesh_vertices``, ``crossings``, ``correspondence``,
        ``triangulation`` (the :class:`CompatibleTriangulation`),
        ``guard_rounds``, ``guard_exhausted``, ``guard_flipped_frames`` and
        ``end_gap`` (:class:`ArapMorph`'s attributes of those names).

    Raises
    ------
    UnsupportedShapeError
        Holes or several pieces.
    CompatibleTriangulationError
        No compatible triangulation without flipped triangles was found, or
        its triangles are too thin to solve on (:class:`ArapMorph`).
    InvalidOptionError
        An unknown option or a value out of range.

    Warns
    -----
    RuntimeWarning
        A triangle is flat or flipped in a sampled frame even after the
        flip guard (``meta["guard_flipped_frames"]``).
    """
    if not (is_simple(source) and is_simple(target)):
        raise UnsupportedShapeError(
            "method 'arap' takes two simple polygons (no holes, one piece each): its compatible "
            "triangulation maps each shape onto a disc; for holes or several pieces use "
            "'sederberg', 'merging', 'edge-angle' or a core-increment method")
    check_choice("correspondence_method", correspondence_method, CORRESPONDENCES)
    _check_guard(guard)
    a, b = as_ring(source, "source"), as_ring(target, "target")
    ct = compatible_triangulation(a, b, correspondence_method, **options)
    meta = {"faces": ct.faces, "mesh_vertices": len(ct.source_points),
            "crossings": ct.n_crossings, "correspondence": correspondence_method,
            "triangulation": ct}
    return ArapMorph(a, b, ct, method, meta, guard=guard)
