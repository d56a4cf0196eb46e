"""Curves in the space of shapes (thesis 5.4.2): Bezier morphing two ways, and a Morph of a curve.

- By **Bernstein weights** (:func:`bernstein`, :func:`rational_bernstein`):
  the weights of an affine combination of isomorphic control shapes.
- By **de Casteljau** (:func:`de_casteljau`): repeated pairwise morphs, so
  any morphing method makes a curve through shapes of different vertex counts
  (each step computes a whole morph, so it costs far more).
"""

from math import comb

import numpy as np

from ..errors import InvalidOptionError, InvalidShapeError
from ..morphs import Morph
from .correspondence import best_shifts, resample_ring

__all__ = ["CurveMorph", "bernstein", "de_casteljau", "linear_morph", "morph_function",
           "rational_bernstein", "sampled_morph"]


def _times(t):
    ts = np.asarray(t, dtype=np.float64)
    if ts.ndim > 1 or not np.isfinite(ts).all():
        raise InvalidOptionError(f"t: expected a finite number or (T,) numbers, got {t!r}")
    return ts


def bernstein(count: int, t) -> np.ndarray:
    """The Bernstein polynomials ``B_i^n(t) = C(n, i) t^i (1 - t)^(n - i)``, ``n = count - 1``.

    Parameters
    ----------
    count : int
        Number of control shapes (>= 1).
    t : float or (T,) array-like
        Curve parameter; outside [0, 1] the curve is extrapolated.

    Returns
    -------
    (count,) or (T, count) float64, summing to one.

    Examples
    --------
    >>> bernstein(3, 0.5).tolist()
    [0.25, 0.5, 0.25]
    """
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 1:
        raise InvalidOptionError(f"count: expected a whole number >= 1, got {count!r}")
    ts = _times(t)
    n = int(count) - 1
    i = np.arange(n + 1)
    c = np.array([comb(n, k) for k in i], dtype=np.float64)
    tt = ts[..., None]
    return c * tt ** i * (1.0 - tt) ** (n - i)


def _ratios(weights, count):
    r = np.asarray(weights, dtype=np.float64)
    if r.shape != (count,) or not np.isfinite(r).all() or (r <= 0).any():
        raise InvalidOptionError(
            f"weights: expected {count} positive numbers (one per control shape), got {weights!r}")
    return r


def rational_bernstein(weights, t) -> np.ndarray:
    """Weights of a rational Bezier curve: ``r_i B_i(t) / sum_j r_j B_j(t)``.

    Parameters
    ----------
    weights : (K,) array-like
        One positive weight per control shape; a larger one pulls the curve
        towards its shape (equal weights give :func:`bernstein`).
    t : float or (T,) array-like

    Returns
    -------
    (K,) or (T, K) float64, summing to one.
    """
    r = _ratios(weights, len(np.atleast_1d(weights)))
    b = bernstein(len(r), t) * r
    return b / b.sum(axis=-1, keepdims=True)


def linear_morph(a, b, t):
    """The classical linear morph ``(1 - t) a + t b`` of isomorphic shapes."""
    a = np.asarray(a, dtype=np.float64)
    return a + t * (np.asarray(b, dtype=np.float64) - a)


def morph_function(method: str, **options):
    """A pairwise morph function ``f(a, b, t) -> (M, 2)`` from a growmorph method.

    ``f(a, b, t)`` is ``growmorph.morph(a, b, method=method, **options).at(t)``;
    use it with :func:`de_casteljau`. The vertex count ``M`` depends on the
    pair (core-increment adds the vertices its parts need).
    """
    from ..api import morph  # the front of all methods: only when asked for

    def pairwise(a, b, t):
        return morph(a, b, method=method, **options).at(t)

    pairwise.__name__ = f"morph_{method}"
    return pairwise


def de_casteljau(morph, shapes, t, weights=None, vertices=None):
    """A point of the Bezier curve through control shapes by de Casteljau's algorithm.

    Each level replaces the ``k`` shapes by ``k - 1`` shapes ``morph(s_i, s_i+1, t)``
    (thesis 5.4.2, Figure 5.3a). With :func:`linear_morph` this is the Bernstein
    form exactly; with any other pairwise morph it is the thesis's
    generalisation. With ``weights`` the curve is rational: each step morphs at
    ``t r_i+1 / ((1 - t) r_i + t r_i+1)`` and carries ``(1 - t) r_i + t r_i+1``.

    Parameters
    ----------
    morph : callable
        ``morph(a, b, t)`` -> the shape at ``t`` of the morph from ``a`` to ``b``
        (:func:`linear_morph`, or :func:`morph_function` of any method). Its
        outputs must be valid inputs for it (frames of a method that can end
        in an invalid outline break the next level).
    shapes : sequence of shapes
        The control shapes, any vertex counts the morph function takes.
    t : float or (T,) array-like
    weights : (K,) array-like, optional
        Positive weights of a rational curve.
    vertices : int, optional
        The frames of pairwise morphs of different shapes have different
        vertex counts. Without ``vertices`` the results are returned as they
        come (a list when their counts differ). With it, each result (a 2D
        ring) is resampled to ``vertices`` points equally spaced in arc length,
        and in a sequence each frame starts at the cyclic shift closest to the
        previous frame, so that the frames form one animation with a constant
        vertex count (:func:`sampled_morph` turns them into a Morph).

    Returns
    -------
    (M, D) array for a scalar ``t``; for ``T`` times an ``(T, M, D)`` array
    when the counts agree (always with ``vertices``), else a list.

    Examples
    --------
    >>> import numpy as np
    >>> ctrl = [np.zeros((1, 2)), np.ones((1, 2)), np.array([[2.0, 0.0]])]
    >>> de_casteljau(linear_morph, ctrl, 0.5).tolist()
    [[1.0, 0.5]]
    """
    if not callable(morph):
        raise InvalidOptionError(f"morph: expected a function morph(a, b, t), got {morph!r}")
    shapes = list(shapes)
    if not shapes:
        raise InvalidShapeError("shapes: expected at least one control shape, got none")
    ts = _times(t)
    r0 = None if weights is None else _ratios(weights, len(shapes))
    if vertices is not None and (isinstance(vertices, bool) or not isinstance(
            vertices, (int, np.integer)) or vertices < 3):
        raise InvalidOptionError(f"vertices: expected a whole number >= 3, got {vertices!r}")
    out = []
    for tk in np.atleast_1d(ts):
        level = shapes
        r = r0
        while len(level) > 1:
            if r is None:
                level = [morph(a, b, float(tk)) for a, b in zip(level[:-1], level[1:])]
            else:
                mixed = (1 - tk) * r[:-1] + tk * r[1:]
                local = tk * r[1:] / mixed
                level = [morph(a, b, float(u)) for a, b, u in zip(level[:-1], level[1:], local)]
                r = mixed
        frame = np.array(level[0], dtype=np.float64)
        if vertices is not None:
            frame = _resampled(frame, int(vertices), out[-1] if out else None)
        out.append(frame)
    if ts.ndim == 0:
        return out[0]
    if len({f.shape for f in out}) == 1:
        return np.stack(out)
    return out


def _resampled(frame, n, previous):
    if frame.ndim != 2 or frame.shape[1] != 2:
        raise InvalidOptionError(f"vertices: resampling takes 2D rings, got shape {frame.shape}")
    keep = np.any(frame != np.roll(frame, 1, axis=0), axis=1)  # stacked vertices add no length
    ring = resample_ring(frame[keep] if keep.any() else frame[:1], n)
    if previous is not None:
        ring = np.roll(ring, -int(best_shifts(ring[None], previous)[0]), axis=0)
    return ring


class CurveMorph(Morph):
    """A path through a space of shapes as a :class:`growmorph.Morph`: frames for export.

    ``at(t)`` is ``space.combine(weights_of(t))``, so the io layer (animated
    SVG, GIF) and the editor take it like any morph. ``t`` is clamped to [0, 1].

    Parameters
    ----------
    space : ShapeSpace
    weights_of : callable
        ``(T,) times -> (T, K)`` weights.
    method : str
        A name for the curve ('bezier', 'rational-bezier', ...).
    """

    def __init__(self, space, weights_of, method: str):
        self.space = space
        self.weights_of = weights_of
        super().__init__(None, None, method, {"shapes": len(space.shapes)})
        self.source = self.at(0.0)
        self.target = self.at(1.0)

    @property
    def n_vertices(self) -> int:
        return self.space.shapes.shape[1]

    @property
    def topology(self) -> np.ndarray:
        faces = self.space.faces
        return np.arange(self.n_vertices) if faces is None else faces

    @property
    def rings(self) -> tuple:
        layout = self.space.layout
        return ((0, self.n_vertices),) if layout is None else layout.rings

    def _evaluate(self, ts):
        return self.space.combine(self.weights_of(np.asarray(ts, dtype=np.float64)))


def sampled_morph(frames, times=None, method: str = "sampled"):
    """A :class:`growmorph.PathMorph` through sampled frames, linear between them.

    Parameters
    ----------
    frames : (T, M, D) array-like
        Isomorphic frames (``de_casteljau(..., vertices=M)`` gives them), T >= 2.
    times : (T,) array-like, optional
        Strictly increasing, from 0 to 1; by default equally spaced.
    """
    from ..morphs import PathMorph
    from ..paths import VertexPaths

    f = np.asarray(frames, dtype=np.float64)
    if f.ndim != 3 or len(f) < 2:
        raise InvalidOptionError(f"frames: expected (T, M, D) with T >= 2, got shape {f.shape}")
    ts = np.linspace(0.0, 1.0, len(f)) if times is None else _times(times)
    if ts.shape != (len(f),) or ts[0] != 0 or ts[-1] != 1 or (np.diff(ts) <= 0).any():
        raise InvalidOptionError("times: expected one increasing time per frame, from 0 to 1")
    paths = VertexPaths(np.tile(ts, (f.shape[1], 1)), np.swapaxes(f, 0, 1))
    return PathMorph(f[0], f[-1], paths, method, "linear", {"frames": len(f)})
