"""Vertex paths: for each of M vertices a polyline of positions with knot times.

This is the thesis's vertex path, the list of tuples ``(t_j, P_j)`` (8.2.1),
stored padded so that evaluation is vectorised over vertices and times:

- ``times``  : (M, K) float64, strictly increasing per path up to its count,
  then padded with the last time;
- ``points`` : (M, K, D) float64, padded with the last point;
- ``counts`` : (M,) int64, knots per path, >= 2 (a fixed vertex is a path
  of two equal knots).

Before its first knot a vertex rests at its first point, after its last knot
at its last point. Between knots it moves linearly, or along a
shape-preserving (monotone, Fritsch-Carlson / PCHIP) cubic in each
coordinate, which never overshoots the two knots it joins.
"""

import numpy as np

from .errors import InvalidOptionError

__all__ = ["INTERPOLATIONS", "VertexPaths"]

INTERPOLATIONS = ("linear", "cubic")


class VertexPaths:
    """Many polyline paths in time, evaluated together.

    Parameters
    ----------
    times : (M, K) array-like
    points : (M, K, D) array-like
    counts : (M,) array-like of int, optional
        Knots used per path (default: all K).

    Examples
    --------
    >>> vp = VertexPaths.from_lists([[0, 1], [0, 0.5, 1]],
    ...                             [[[0, 0], [2, 0]], [[0, 0], [1, 1], [2, 0]]])
    >>> vp.evaluate([0.25]).tolist()
    [[[0.5, 0.0], [0.5, 0.5]]]
    """

    def __init__(self, times, points, counts=None):
        times = np.asarray(times, dtype=np.float64)
        points = np.asarray(points, dtype=np.float64)
        if times.ndim != 2 or points.ndim != 3 or points.shape[:2] != times.shape:
            raise ValueError(
                f"expected times (M, K) and points (M, K, D), got {times.shape} and {points.shape}"
            )
        m, k = times.shape
        counts = np.full(m, k, np.int64) if counts is None else np.asarray(counts, np.int64)
        if counts.shape != (m,) or (m and (counts.min() < 2 or counts.max() > k)):
            raise ValueError("counts must be (M,) with 2 <= count <= K")
        self.times = times
        self.points = points
        self.counts = counts
        self._slopes = None  # PCHIP slopes, computed on first cubic evaluation
        # Row offsets keep every row in its own interval of one sorted array,
        # so one searchsorted finds the segment of every (vertex, time).
        self._offset = 2.0 * np.arange(m, dtype=np.float64)
        self._flat = (times + self._offset[:, None]).ravel()

    @classmethod
    def from_lists(cls, times, points):
        """Build from per-vertex sequences (ragged); one-knot paths become fixed."""
        ts = [np.atleast_1d(np.asarray(t, np.float64)) for t in times]
        ps = [np.asarray(p, np.float64).reshape(len(t), -1) for t, p in zip(ts, points)]
        dim = ps[0].shape[1] if ps else 2
        k = max([2] + [len(t) for t in ts])
        tt = np.empty((len(ts), k))
        pp = np.empty((len(ts), k, dim))
        counts = np.empty(len(ts), np.int64)
        for i, (t, p) in enumerate(zip(ts, ps)):
            if len(t) == 1:
                t, p = np.array([0.0, 1.0]), np.repeat(p, 2, axis=0)
            n = len(t)
            tt[i, :n], tt[i, n:] = t, t[-1]
            pp[i, :n], pp[i, n:] = p, p[-1]
            counts[i] = n
        return cls(tt, pp, counts)

    @classmethod
    def concatenate(cls, blocks):
        """Stack several VertexPaths (same D) into one, padding to the largest K."""
        k = max(b.times.shape[1] for b in blocks)
        times = [np.pad(b.times, ((0, 0), (0, k - b.times.shape[1])), mode="edge") for b in blocks]
        points = [
            np.pad(b.points, ((0, 0), (0, k - b.points.shape[1]), (0, 0)), mode="edge")
            for b in blocks
        ]
        return cls(np.concatenate(times), np.concatenate(points),
                   np.concatenate([b.counts for b in blocks]))

    def __len__(self):
        return len(self.counts)

    @property
    def dim(self) -> int:
        return self.points.shape[2]

    def start(self) -> np.ndarray:
        """(M, D) first points."""
        return self.points[:, 0].copy()

    def end(self) -> np.ndarray:
        """(M, D) last points."""
        return self.points[np.arange(len(self)), self.counts - 1].copy()

    def travel(self) -> np.ndarray:
        """(M,) length of every path."""
        seg = np.diff(self.points, axis=1)
        return np.linalg.norm(seg, axis=2).sum(axis=1)  # padding adds zero-length steps

    def evaluate(self, ts, interpolation: str = "linear") -> np.ndarray:
        """Positions at times ``ts``: ``(T, M, D)`` float64.

        Parameters
        ----------
        ts : (T,) array-like of float
        interpolation : {'linear', 'cubic'}
        """
        if interpolation not in INTERPOLATIONS:
            raise InvalidOptionError(
                f"interpolation: expected one of {INTERPOLATIONS}, got {interpolation!r}"
            )
        ts = np.asarray(ts, dtype=np.float64).ravel()
        m, k = self.times.shape
        nt = len(ts)
        if m == 0:
            return np.empty((nt, 0, self.dim))
        keys = (self._offset[:, None] + ts[None, :]).ravel()  # (M*T,), sorted row by row
        base = np.repeat(np.arange(m) * k, nt)
        j = np.searchsorted(self._flat, keys, side="right") - 1 - base
        np.clip(j, 0, np.repeat(self.counts - 2, nt), out=j)
        i0 = base + j
        tflat = self.times.ravel()
        t0 = tflat[i0]
        h = tflat[i0 + 1] - t0
        tq = np.tile(ts, m)
        with np.errstate(divide="ignore", invalid="ignore"):
            u = np.where(h > 0, (tq - t0) / h, 1.0)
        np.clip(u, 0.0, 1.0, out=u)
        pflat = self.points.reshape(m * k, -1)
        p0 = pflat[i0]
        p1 = pflat[i0 + 1]
        if interpolation == "linear":
            out = p0 + u[:, None] * (p1 - p0)
        else:
            sflat = self._pchip_slopes().reshape(m * k, -1)
            u2 = u * u
            u3 = u2 * u
            h00 = 2 * u3 - 3 * u2 + 1
            h10 = u3 - 2 * u2 + u
            h01 = -2 * u3 + 3 * u2
            h11 = u3 - u2
            out = (h00[:, None] * p0 + h01[:, None] * p1
                   + (h * h10)[:, None] * sflat[i0] + (h * h11)[:, None] * sflat[i0 + 1])
        return out.reshape(m, nt, -1).transpose(1, 0, 2).copy()

    def _pchip_slopes(self) -> np.ndarray:
        """Fritsch-Carlson monotone slopes per knot, (M, K, D); padding gets 0."""
        if self._slopes is not None:
            return self._slopes
        t, p, counts = self.times, self.points, self.counts
        m, k, d = p.shape
        h = np.diff(t, axis=1)[:, :, None]  # (M, K-1, 1)
        valid = (np.arange(k - 1)[None, :] < (counts - 1)[:, None])[:, :, None]
        with np.errstate(divide="ignore", invalid="ignore"):
            delta = np.where(valid & (h > 0), np.diff(p, axis=1) / h, 0.0)
        hh = np.where(valid, h, 0.0)
        slopes = np.zeros((m, k, d))
        if k > 2:
            d0, d1 = delta[:, :-1], delta[:, 1:]
            h0, h1 = hh[:, :-1], hh[:, 1:]
            w1 = 2 * h1 + h0
            w2 = h1 + 2 * h0
            same = (d0 * d1) > 0
            with np.errstate(divide="ignore", invalid="ignore"):
                harm = (w1 + w2) / (w1 / d0 + w2 / d1)
            slopes[:, 1:-1] = np.where(same, harm, 0.0)
        rows = np.arange(m)
        slopes[rows, 0] = self._end_slope(delta[:, 0], hh[:, 0], delta, hh, counts, first=True)
        last = counts - 1
        slopes[rows, last] = self._end_slope(
            delta[rows, last - 1], hh[rows, last - 1], delta, hh, counts, first=False
        )
        inner = np.arange(k)[None, :] >= counts[:, None]
        slopes[inner] = 0.0
        self._slopes = slopes
        return slopes

    @staticmethod
    def _end_slope(d_end, h_end, delta, hh, counts, first):
        """scipy's shape-preserving three-point end condition; linear for 2 knots."""
        m = len(counts)
        rows = np.arange(m)
        nxt = np.clip(1 if first else counts - 3, 0, delta.shape[1] - 1)
        nxt = np.full(m, nxt) if np.ndim(nxt) == 0 else nxt
        d_in, h_in = delta[rows, nxt], hh[rows, nxt]
        with np.errstate(divide="ignore", invalid="ignore"):
            s = ((2 * h_end + h_in) * d_end - h_end * d_in) / (h_end + h_in)
        s = np.where(np.isfinite(s), s, 0.0)
        s = np.where(np.sign(s) != np.sign(d_end), 0.0, s)
        big = (np.sign(d_end) != np.sign(d_in)) & (np.abs(s) > 3 * np.abs(d_end))
        s = np.where(big, 3 * d_end, s)
        return np.where((counts == 2)[:, None], d_end, s)
