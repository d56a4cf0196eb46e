"""Pieces the baselines share: straight vertex paths between corresponding rings."""

import numpy as np

from ..morphs import PathMorph
from ..paths import VertexPaths


def straight_morph(source, target, start, end, method: str, meta: dict) -> PathMorph:
    """A morph in which vertex i moves straight from ``start[i]`` to ``end[i]``."""
    start = np.asarray(start, dtype=np.float64)
    end = np.asarray(end, dtype=np.float64)
    paths = VertexPaths(np.tile([0.0, 1.0], (len(start), 1)), np.stack([start, end], axis=1))
    return PathMorph(source, target, paths, method, "linear", meta)


def best_shift(p, q) -> int:
    """The cyclic shift s minimising sum |p[i] - q[(i + s) % n]|^2 (same length n).

    The cross term for every shift at once is a circular correlation, done by FFT.
    """
    n = len(p)
    pc = p[:, 0] + 1j * p[:, 1]
    qc = q[:, 0] + 1j * q[:, 1]
    corr = np.fft.ifft(np.conj(np.fft.fft(pc)) * np.fft.fft(qc))  # corr[s] = sum conj(p_i) q_{i+s}
    return int(np.argmax(corr.real)) if n else 0
