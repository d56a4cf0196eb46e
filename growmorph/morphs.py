"""The morph abstraction shared by every method, 2D and 3D.

A :class:`Morph` is a function of time: ``at(t)`` gives the ``(M, D)``
vertices at ``t`` and ``frames(n)`` a ``(n, M, D)`` stack. ``M`` is the same
for every ``t``, so frames can be exported as one SMIL animation or as
morph targets. Methods made of vertex paths are :class:`PathMorph`; others
(Sederberg's edge-angle method) subclass :class:`Morph` and implement
``_evaluate``.
"""

import weakref

import numpy as np

from .errors import InvalidOptionError, check_choice
from .paths import INTERPOLATIONS, VertexPaths

__all__ = ["Morph", "PathMorph", "even_odd_geometry", "nesting", "open_ring"]

#: Draws frames for Jupyter: ``(frames, rings=...) -> SVG text``. Set by
#: :mod:`growmorph.io.svg_out` when it loads (``import growmorph`` does), so
#: that the core never imports the io layer.
svg_filmstrip = None


class Morph:
    """A shape transformation from ``source`` (t = 0) to ``target`` (t = 1).

    Attributes
    ----------
    source, target : (N, 2) float64
        The input shapes, normalised (counter-clockwise rings).
    method : str
        Name of the method that made the morph.
    meta : dict
        Diagnostics of the method (for core-increment: the decomposition).
    topology : (M,) int64
        For 2D the vertex order of the one ring, ``arange(M)``; for meshes a
        face array.
    clamp : bool
        Whether ``t`` outside [0, 1] is clamped (every method here does).
    """

    clamp = True

    def __init__(self, source, target, method: str, meta: dict | None = None):
        self.source = source
        self.target = target
        self.method = method
        self.meta = {} if meta is None else meta

    # -- the interface every method implements ---------------------------------
    @property
    def n_vertices(self) -> int:
        raise NotImplementedError

    def _evaluate(self, ts: np.ndarray) -> np.ndarray:
        """(T, M, D) positions at the (already checked) times ``ts``."""
        raise NotImplementedError

    # -- shared front ---------------------------------------------------------
    @property
    def topology(self) -> np.ndarray:
        return np.arange(self.n_vertices)

    def _times(self, ts) -> np.ndarray:
        ts = np.asarray(ts, dtype=np.float64)
        if not np.isfinite(ts).all():
            raise InvalidOptionError(f"t: expected finite times, got {ts.ravel()[:5].tolist()}")
        return np.clip(ts, 0.0, 1.0) if self.clamp else ts

    def at(self, t) -> np.ndarray:
        """Vertices at time ``t``.

        Parameters
        ----------
        t : float or (T,) array-like
            Times in [0, 1] (clamped to it for growth methods).

        Returns
        -------
        (M, D) float64 for a scalar ``t``, (T, M, D) for an array.
        """
        ts = self._times(t)
        out = self._evaluate(np.atleast_1d(ts).ravel())
        return out[0] if ts.ndim == 0 else out.reshape(ts.shape + out.shape[1:])

    def frames(self, n_or_ts=21) -> np.ndarray:
        """``(n, M, D)`` frames at ``linspace(0, 1, n)``, or at the times given.

        Parameters
        ----------
        n_or_ts : int or (T,) array-like
            A number of frames (>= 1; one frame is ``t = 0``) or the times. A
            scalar is always a count, and a float must then be integral
            (``21.0`` is 21 frames, as a count read from a file or computed
            comes as a float): one time is asked for as ``at(t)`` or as a
            sequence ``[t]``, so a scalar ``0.5`` is refused rather than read
            as a time.
        """
        if np.ndim(n_or_ts) == 0:
            n = _frame_count(n_or_ts)
            return self._evaluate(np.linspace(0.0, 1.0, n))
        return self._evaluate(np.atleast_1d(self._times(n_or_ts)).ravel())

    @property
    def rings(self) -> tuple:
        """``(start, stop)`` slices of the M vertices, one per ring, constant over time.

        Exterior rings run counter-clockwise, holes clockwise. Every method
        here makes one ring today: ``((0, M),)``.
        """
        return ((0, self.n_vertices),)

    def geometry(self, t):
        """The frame at ``t`` as a shapely geometry (Polygon or MultiPolygon), even-odd.

        Rings are split by :attr:`rings`; repeated consecutive vertices are
        dropped and a ring collapsed to a point or a segment is absent
        (:func:`open_ring`). What remains is the *even-odd* region of the
        rings, the region an SVG path with ``fill-rule="evenodd"`` fills: a
        ring inside an even number of others is an exterior, inside an odd
        number a hole of the innermost ring around it, whatever its
        orientation (:func:`even_odd_geometry`). Rings that cross or touch
        have no such faithful form, and the result is then invalid for
        GEOS; check ``shapely.is_valid`` for the quality standard.
        """
        pts = np.asarray(self.at(float(t)))[:, :2]
        rings = [open_ring(pts[lo:hi]) for lo, hi in self.rings]
        return even_odd_geometry([r for r in rings if r is not None])

    def _repr_svg_(self):
        """A filmstrip for Jupyter, drawn by the io layer (None before it is loaded)."""
        if svg_filmstrip is None:
            return None
        return svg_filmstrip(self.frames(5), rings=self.rings)

    def __repr__(self) -> str:
        return (f"<{type(self).__name__} method={self.method!r} vertices={self.n_vertices} "
                f"source={len(self.source)} target={len(self.target)}>")


class _CertifiedMeta(dict):
    """``meta`` of a vertex-path morph: the certificate is computed on first use.

    ``meta["certified"]``, ``meta["first_invalid_t"]`` and ``meta["validity"]``
    come from :func:`growmorph.validity` the first time any of them is read
    (``auto`` fills them in as it goes), so morphs nobody asks about cost
    nothing extra.
    """

    _KEYS = ("certified", "first_invalid_t", "validity")

    def __init__(self, data, morph):
        super().__init__(data)
        # weak: a strong reference would make every morph a reference cycle,
        # freed (with its frames) only when the cyclic garbage
        # collector runs; the editor piled up 30 MB of dead morphs in 1000 edits
        self._morph = weakref.ref(morph)

    def __missing__(self, key):
        if key not in self._KEYS:
            raise KeyError(key)
        morph = self._morph()
        if morph is None:
            raise KeyError(f"{key}: the morph of this meta is gone, and the certificate is "
                           "computed from it; keep the morph, or read meta while it lives")
        from .certificate import validity  # the certificate builds on morphs

        v = validity(morph)
        self.update(certified=v.certified, first_invalid_t=v.first_invalid_t, validity=v)
        return self[key]

    def __reduce__(self):
        # pickled and copied as a plain dict; the morph wraps it again (PathMorph.__setstate__)
        return dict, (dict(self),)

    def get(self, key, default=None):
        try:
            return self[key]
        except KeyError:
            return default


class PathMorph(Morph):
    """A morph made of vertex paths: rings of ``M`` vertices in all, each on a path.

    Parameters
    ----------
    source, target : (N, 2) float64
        For several rings, their vertices one ring after the other.
    paths : VertexPaths
        One path per vertex, in ring order.
    method : str
    interpolation : {'linear', 'cubic'}
    meta : dict, optional
    rings : sequence of (start, stop), optional
        Where each ring is among the ``M`` vertices: consecutive slices from
        0 to ``M`` (see :attr:`Morph.rings`). By default one ring.

    Notes
    -----
    ``meta["certified"]``, ``meta["first_invalid_t"]`` and ``meta["validity"]``
    come from :func:`growmorph.validity` on first use, for one ring or
    several.
    """

    def __init__(self, source, target, paths: VertexPaths, method: str,
                 interpolation: str = "linear", meta: dict | None = None, rings=None):
        check_choice("interpolation", interpolation, INTERPOLATIONS)
        meta = dict(meta or {})
        self._rings = None
        if rings is not None:
            self._rings = _checked_rings(rings, len(paths))
        # the certificate is about 2D outlines; a mesh morph keeps a plain dict
        super().__init__(source, target, method,
                         _CertifiedMeta(meta, self) if paths.dim == 2 else meta)
        self.paths = paths
        self.interpolation = interpolation

    def __setstate__(self, state):
        """Unpickled or copied: the lazy certificate of the meta is bound to this morph."""
        self.__dict__.update(state)
        if type(self.meta) is dict and self.paths.dim == 2:
            self.meta = _CertifiedMeta(self.meta, self)

    @property
    def n_vertices(self) -> int:
        return len(self.paths)

    @property
    def rings(self) -> tuple:
        """``(start, stop)`` slices of the M vertices, one per ring (see :attr:`Morph.rings`)."""
        return ((0, self.n_vertices),) if self._rings is None else self._rings

    def _evaluate(self, ts):
        return self.paths.evaluate(ts, self.interpolation)


def _checked_rings(rings, m: int) -> tuple:
    """``rings`` as a tuple of int pairs, checked to cut ``0..m`` into consecutive slices."""
    try:
        out = tuple((int(lo), int(hi)) for lo, hi in rings)
    except (TypeError, ValueError) as err:
        raise InvalidOptionError(f"rings: expected (start, stop) pairs, got {rings!r}") from err
    starts = [lo for lo, _ in out]
    stops = [hi for _, hi in out]
    if (not out or starts[0] != 0 or stops[-1] != m or starts[1:] != stops[:-1]
            or any(hi - lo < 1 for lo, hi in out)):
        raise InvalidOptionError(
            f"rings: expected consecutive non-empty (start, stop) slices from 0 to {m}, "
            f"got {list(out)}")
    return out


def _frame_count(n) -> int:
    """A scalar count of frames as an int: integral and >= 1 (see :meth:`Morph.frames`)."""
    try:
        count = float(n)
    except (TypeError, ValueError) as err:
        raise InvalidOptionError(f"frames: expected a number of frames, got {n!r}") from err
    if not (np.isfinite(count) and count == int(count)):
        raise InvalidOptionError(
            f"frames: expected a whole number of frames (one time: at(t) or [t]), got {n!r}")
    if count < 1:
        raise InvalidOptionError(f"frames: expected at least 1 frame, got {n!r}")
    return int(count)


def open_ring(ring):
    """The ring without repeated consecutive vertices, or None when it is collapsed.

    Collapsed means fewer than three distinct vertices, or all of them on
    one line to ``tol.length`` of the ring's own size (the smallest singular
    value of its centred vertices): a ring being born or closing is a point
    or a segment, and counts as absent from the frame. The size is the
    ring's own, so a small ring of real shape is open.
    """
    from .geometry import without_repeats
    from .tolerance import scale_of, tol

    r = without_repeats(ring)
    if len(r) < 3:
        return None
    size = scale_of(r)
    flat = np.linalg.svd(r - r.mean(axis=0), compute_uv=False)[-1]
    return None if flat <= tol.length * size * np.sqrt(len(r)) else r


def even_odd_geometry(rings):
    """The even-odd region of open rings as a Polygon or MultiPolygon.

    Nesting is read from each ring's first vertex (rings that neither cross
    nor touch are nested one way only): a ring with an even number of rings
    around it is an exterior, one with an odd number a hole of the
    innermost ring around it. Rings that cross give an invalid geometry.
    """
    from shapely.geometry import MultiPolygon, Polygon

    if not rings:
        return Polygon()
    depth, parent = nesting(rings)
    holes = {i: [] for i in range(len(rings)) if depth[i] % 2 == 0}
    odd_parent = False
    for i in np.flatnonzero(depth % 2 == 1):
        odd_parent |= int(parent[i]) not in holes
        holes.setdefault(int(parent[i]), []).append(rings[i])
    pieces = [Polygon(rings[i], holes[i]) for i in sorted(holes)]
    if odd_parent:  # only crossing rings nest like that: keep them all, GEOS says invalid
        return MultiPolygon(pieces)
    return pieces[0] if len(pieces) == 1 else MultiPolygon(pieces)


def nesting(rings):
    """Depth of every ring (how many rings lie around it) and its parent (-1: none).

    Read from each ring's first vertex: rings that neither cross nor touch
    nest one way only. The parent is the innermost ring around it.
    """
    import shapely

    n = len(rings)
    depth = np.zeros(n, np.int64)
    parent = np.full(n, -1, np.int64)
    if n < 2:
        return depth, parent
    coords = np.concatenate([np.asarray(r, dtype=np.float64) for r in rings])
    polys = shapely.polygons(shapely.linearrings(
        coords, indices=np.repeat(np.arange(n), [len(r) for r in rings])))
    firsts = np.array([r[0] for r in rings], dtype=np.float64)
    inside = np.zeros((n, n), bool)  # inside[i, j]: ring i lies in ring j
    for j in range(n):
        inside[:, j] = shapely.contains_xy(polys[j], firsts[:, 0], firsts[:, 1])
    np.fill_diagonal(inside, False)
    depth = inside.sum(axis=1)
    for i in np.flatnonzero(depth):
        around = np.flatnonzero(inside[i])
        parent[i] = around[np.argmax(depth[around])]
    return depth, parent
