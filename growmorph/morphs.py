"""The morph abstraction shared by every method, 2D and 3D.

A :class:`Morph` is a function of time: ``at(t)`` gives the ``(M, D)``
vertices at ``t`` and ``frames(n)`` a ``(n, M, D)`` stack. ``M`` is the same
for every ``t``, so frames can be exported as one SMIL animation or as
morph targets. Methods made of vertex paths are :class:`PathMorph`; others
(Sederberg's edge-angle method) subclass :class:`Morph` and implement
``_evaluate``.
"""

import numpy as np

from .errors import InvalidOptionError, check_choice
from .paths import INTERPOLATIONS, VertexPaths

__all__ = ["Morph", "PathMorph"]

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
            A number of frames (>= 1; one frame is ``t = 0``) or the times.
        """
        if np.ndim(n_or_ts) == 0 and isinstance(n_or_ts, (int, np.integer)):
            if n_or_ts < 1:
                raise InvalidOptionError(f"frames: expected at least 1 frame, got {n_or_ts}")
            ts = np.linspace(0.0, 1.0, int(n_or_ts))
            return self._evaluate(ts)
        return self._evaluate(np.atleast_1d(self._times(n_or_ts)).ravel())

    @property
    def rings(self) -> tuple:
        """``(start, stop)`` slices of the M vertices, one per ring, constant over time.

        Exterior rings run counter-clockwise, holes clockwise. Every method
        here makes one ring today: ``((0, M),)``.
        """
        return ((0, self.n_vertices),)

    def geometry(self, t):
        """The frame at ``t`` as a shapely geometry (Polygon or MultiPolygon).

        Rings are split by :attr:`rings`; repeated consecutive vertices are
        dropped; counter-clockwise rings are exteriors, clockwise ones holes
        of the exterior that contains them. The result is what the frame
        fills; check ``shapely.is_valid`` for the quality standard.
        """
        from shapely.geometry import MultiPolygon, Polygon

        from .geometry import signed_area

        pts = np.asarray(self.at(float(t)))[:, :2]
        shells, holes = [], []
        for lo, hi in self.rings:
            ring = pts[lo:hi]
            ring = ring[np.any(ring != np.roll(ring, 1, axis=0), axis=1)]
            if len(ring) < 3:
                continue  # a collapsed ring is absent
            (shells if signed_area(ring) > 0 else holes).append(ring)
        polys = []
        for shell in shells:
            outer = Polygon(shell)
            inner = [h for h in holes if outer.contains(Polygon(h).representative_point())]
            polys.append(Polygon(shell, inner))
        if len(polys) == 1:
            return polys[0]
        return MultiPolygon(polys) if polys else Polygon()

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
        self._morph = morph

    def __missing__(self, key):
        if key not in self._KEYS:
            raise KeyError(key)
        from .certificate import validity  # the certificate builds on morphs

        v = validity(self._morph)
        self.update(certified=v.certified, first_invalid_t=v.first_invalid_t, validity=v)
        return self[key]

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
    :func:`growmorph.validity` treats the vertices as one ring, so a morph of
    several rings does not claim a certificate: ``meta["certified"]``,
    ``meta["first_invalid_t"]`` and ``meta["validity"]`` are ``None`` and
    ``meta["certified_note"]`` says why.
    """

    def __init__(self, source, target, paths: VertexPaths, method: str,
                 interpolation: str = "linear", meta: dict | None = None, rings=None):
        check_choice("interpolation", interpolation, INTERPOLATIONS)
        meta = dict(meta or {})
        self._rings = None
        if rings is not None:
            self._rings = _checked_rings(rings, len(paths))
            if len(self._rings) > 1:
                meta.update(certified=None, first_invalid_t=None, validity=None,
                            certified_note="not certified: the certificate takes one ring, "
                                           f"this morph has {len(self._rings)}")
        # the certificate is about 2D outlines; a mesh morph keeps a plain dict
        super().__init__(source, target, method,
                         _CertifiedMeta(meta, self) if paths.dim == 2 else meta)
        self.paths = paths
        self.interpolation = interpolation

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
