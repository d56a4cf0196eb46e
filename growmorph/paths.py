"""Vertex paths: for each of M vertices a polyline of positions with knot times.

This is the thesis's vertex path, the list of tuples ``(t_j, P_j)`` (8.2.1),
stored padded so that evaluation works on whole arrays (linear: one compiled
pass over the frames, :mod:`growmorph._paths_kernel`; cubic: numpy over
vertices and times):

- ``times``  : (M, K) float64, increasing per path up to its count (two
  equal times: a segment of no duration, a jump), then padded with the last
  time;
- ``points`` : (M, K, D) float64, padded with the last point;
- ``counts`` : (M,) int64, knots per path, >= 2 (a fixed vertex is a path
  of two equal knots).

Before its first knot a vertex rests at its first point, after its last knot
at its last point. Between knots it moves linearly, or along a
shape-preserving (monotone, Fritsch-Carlson / PCHIP) cubic in each
coordinate, which never overshoots the two knots it joins.
"""

import numpy as np

from ._paths_kernel import planar_frames, spatial_frames
from .errors import check_choice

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

    def segment_index(self, ts) -> np.ndarray:
        """``(T, M)`` index of the segment each vertex is on at each sorted time.

        Segment ``j`` joins knots ``j`` and ``j + 1``; before the first knot a
        vertex is on segment 0, after the last on segment ``count - 2``. The
        index is the number of inner knots (1 .. count - 2) at or before t:
        knot times increase along a path, so the knots at or before t are its
        first :meth:`_passed` ones, and the inner ones among them follow.
        """
        return np.clip(self._passed(ts) - 1, 0, self.counts - 2)

    def evaluate(self, ts, interpolation: str = "linear") -> np.ndarray:
        """Positions at times ``ts``: ``(T, M, D)`` float64.

        Parameters
        ----------
        ts : (T,) array-like of float
        interpolation : {'linear', 'cubic'}
        """
        check_choice("interpolation", interpolation, INTERPOLATIONS)
        ts = np.asarray(ts, dtype=np.float64).ravel()
        m, k = self.times.shape
        if m == 0:
            return np.empty((len(ts), 0, self.dim))
        order = None
        if len(ts) > 1 and not (ts[1:] >= ts[:-1]).all():  # a NaN counts as unsorted: it goes last
            order = np.argsort(ts, kind="stable")
            ts = ts[order]
        if interpolation == "linear":
            out = self._linear(ts)
        else:
            i0 = self.segment_index(ts)
            i0 += (np.arange(m) * k)[None, :]  # (T, M) into flat knots
            start, length = self.times.ravel(), self._durations().ravel()
            t0 = np.take(start, i0)
            h = np.take(length, i0)
            dt = np.clip(ts[:, None] - t0, 0.0, h)  # rests before its first knot, after its last
            with np.errstate(divide="ignore", invalid="ignore"):
                # a segment of no duration is over once its time has come; before
                # it (segment 0 before the first knot) the vertex is at the first point
                u = np.where(h > 0, dt / h, ts[:, None] >= t0)
            s = self._pchip_slopes().reshape(m * k, -1)
            pflat = self.points.reshape(m * k, -1)
            u2 = u * u
            u3 = u2 * u
            # Hermite basis with h00 = 1 - h01, written so that a vertex at rest
            # (equal knots, zero slopes) stays exactly where it is.
            h01 = -2 * u3 + 3 * u2
            h10 = (u3 - 2 * u2 + u) * h
            h11 = (u3 - u2) * h
            i1 = i0 + 1
            p0 = np.take(pflat, i0, axis=0)
            p1 = np.take(pflat, i1, axis=0)
            out = (p0 + h01[:, :, None] * (p1 - p0)
                   + h10[:, :, None] * np.take(s, i0, axis=0)
                   + h11[:, :, None] * np.take(s, i1, axis=0))
            over = u == 1  # at a segment's end (the last, or a jump) exactly its later knot
            out[over] = p1[over]
        if order is not None:
            out = out[np.argsort(order)]
        return out

    def _durations(self) -> np.ndarray:
        """(M, K) duration of the segment starting at each knot; 0 for the last and the padding."""
        h = np.zeros(self.times.shape)
        h[:, :-1] = np.diff(self.times, axis=1)
        return h

    def _passed(self, ts) -> np.ndarray:
        """``(T, M)`` number of each path's knots at or before each sorted time (cubic evaluation).

        Each knot adds one from the first frame at or after it on: a
        histogram, then a running sum down the frames. For a few frames that
        is three times faster than comparing every knot with every time; for
        many, the sum goes row by row (``np.cumsum`` along the first axis is
        several times slower there).
        """
        m, k = self.times.shape
        nt = len(ts)
        first = np.searchsorted(ts, self.times, side="left")  # (M, K) frame each knot counts from
        hist = np.bincount((first * m + np.arange(m)[:, None]).ravel(),
                           minlength=(nt + 1) * m)[: nt * m].reshape(nt, m)
        if nt <= 64:
            return np.cumsum(hist, axis=0, out=hist)
        for i in range(1, nt):
            np.add(hist[i], hist[i - 1], out=hist[i])
        return hist

    def _linear(self, ts) -> np.ndarray:
        """Linear evaluation at sorted times, ``(T, M, D)``: one compiled pass over the frames.

        :mod:`growmorph._paths_kernel` states the arithmetic: each vertex
        keeps its current motion and recomputes it only when a knot passes,
        with no table of every knot to build first (one frame costs as
        little as the editor's preview needs).
        """
        m, _ = self.times.shape
        out = np.empty((len(ts), m, self.dim))
        frames = planar_frames if self.dim == 2 else spatial_frames
        return frames(np.ascontiguousarray(ts), np.ascontiguousarray(self.times),
                      np.ascontiguousarray(self.points), np.ascontiguousarray(self.counts), out)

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
