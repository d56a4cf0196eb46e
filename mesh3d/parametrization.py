"""Planar parametrisation of disc meshes (thesis 3.7.1, used by chapter 4).

The boundary loop goes onto the unit circle, spaced by arc length, starting at
angle 0 at the loop's first vertex and running counter-clockwise; each
interior vertex is a weighted average of its neighbours, one sparse linear
solve (``scipy.sparse``) for u and v together:

- ``'tutte'``: uniform weights (Tutte's barycentric embedding);
- ``'mean-value'``: Floater's mean-value weights
  ``(tan(a/2) + tan(b/2)) / |v_i - v_j|``, positive, so (like Tutte) the
  result is a bijection onto the boundary polygon (Floater 2003); it also
  keeps the shapes of the triangles much better. The default.
- ``'harmonic'``: cotangent weights; they can be negative on obtuse
  triangles and then fold the mesh, so the result is checked.

Every result is checked with exact orientation tests: a flipped or flat
triangle raises :class:`~mesh3d.errors.ParametrizationError` naming it.
"""

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.linalg import spsolve

from growmorph.errors import InvalidOptionError, check_choice

from .errors import ParametrizationError
from .mesh import _few, check_disc, unique_edges
from .predicates import orient2d

__all__ = ["WEIGHTS", "align_boundaries", "boundary_fractions", "flipped_faces", "parametrize"]

WEIGHTS = ("mean-value", "tutte", "harmonic")


def boundary_fractions(vertices, loop) -> np.ndarray:
    """Arc-length position of each boundary vertex as a fraction of the loop, in [0, 1).

    Parameters
    ----------
    vertices : (N, 3) float64
    loop : (B,) int64

    Returns
    -------
    (B,) float64
        0 for ``loop[0]``, increasing.

    Examples
    --------
    >>> V = np.array([[0, 0, 0], [2, 0, 0], [2, 1, 0], [0, 1, 0.]])
    >>> boundary_fractions(V, np.arange(4)).tolist()
    [0.0, 0.3333333333333333, 0.5, 0.8333333333333334]
    """
    p = np.asarray(vertices, dtype=np.float64)[loop]
    seg = np.linalg.norm(np.roll(p, -1, axis=0) - p, axis=1)
    total = seg.sum()
    return np.concatenate([[0.0], np.cumsum(seg[:-1]) / total])


def _weights(V, F, weights):
    """Sparse (N, N) weight matrix W (row i: the weights of i's neighbours)."""
    n = len(V)
    if weights == "tutte":
        e, _ = unique_edges(F)
        rows = np.concatenate([e[:, 0], e[:, 1]])
        cols = np.concatenate([e[:, 1], e[:, 0]])
        return coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n)).tocsr()
    rows, cols, vals = [], [], []
    for k in range(3):
        i, j, m = F[:, k], F[:, (k + 1) % 3], F[:, (k + 2) % 3]
        a = V[j] - V[i]
        b = V[m] - V[i]
        cross = np.linalg.norm(np.cross(a, b), axis=1)
        dot = np.einsum("ij,ij->i", a, b)
        if weights == "mean-value":
            la, lb = np.linalg.norm(a, axis=1), np.linalg.norm(b, axis=1)
            half_tan = cross / (la * lb + dot)  # tan(angle at i / 2), stable form
            rows += [i, i]
            cols += [j, m]
            vals += [half_tan / la, half_tan / lb]
        else:  # harmonic: the angle at i is opposite edge (j, m)
            cot = dot / cross
            rows += [j, m]
            cols += [m, j]
            vals += [0.5 * cot, 0.5 * cot]
    return coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(n, n)).tocsr()


def signed_areas(uv, faces) -> np.ndarray:
    """(F,) float64: each face's signed area in the plane (positive: counter-clockwise).

    Floating point; :func:`flipped_faces` is the exact test of the sign.
    """
    p = uv[faces]
    a = p[:, 1] - p[:, 0]
    b = p[:, 2] - p[:, 0]
    return 0.5 * (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])


def flipped_faces(uv, faces) -> np.ndarray:
    """Faces that are not strictly counter-clockwise in the plane (exact test).

    Parameters
    ----------
    uv : (N, 2) float64
    faces : (F, 3) int64

    Returns
    -------
    (K,) int64
        Indices of clockwise or flat faces.

    Examples
    --------
    >>> flipped_faces(np.array([[0, 0], [1, 0], [0, 1], [1, 1.]]), np.array([[0, 1, 2], [1, 2, 3]]))
    array([1])
    """
    uv = np.asarray(uv, dtype=np.float64)
    s = orient2d(uv[faces[:, 0]], uv[faces[:, 1]], uv[faces[:, 2]])
    return np.nonzero(s <= 0)[0]


def _solve(V, F, loop, boundary_uv, weights):
    """Interior positions by one sparse solve; the boundary is given."""
    n = len(V)
    W = _weights(V, F, weights)
    uv = np.zeros((n, 2))
    uv[loop] = boundary_uv
    inner = np.ones(n, dtype=bool)
    inner[loop] = False
    if inner.any():
        idx = np.nonzero(inner)[0]
        Wi = W[idx]
        deg = np.asarray(Wi.sum(axis=1)).ravel()
        A = (coo_matrix((deg, (np.arange(len(idx)), idx)), shape=(len(idx), n)).tocsr() - Wi)
        A_ii = A[:, idx].tocsc()
        rhs = -(A[:, loop] @ boundary_uv)
        sol = spsolve(A_ii, rhs)
        uv[idx] = np.asarray(sol).reshape(len(idx), 2)
    if not np.isfinite(uv).all():
        raise ParametrizationError(f"parametrize: the {weights} system is singular")
    flips = flipped_faces(uv, F)
    if len(flips):
        hint = (" harmonic weights fold meshes with obtuse triangles; use weights='mean-value'"
                if weights == "harmonic" else " (rounding on nearly flat triangles)")
        raise ParametrizationError(
            f"parametrize: not a bijection with {weights} weights: face {_few(flips)} "
            f"{'is' if len(flips) == 1 else 'are'} flipped or flat in the plane;{hint}")
    return uv


def parametrize(vertices, faces=None, weights="mean-value", *, boundary_uv=None):
    """Map a disc mesh one-to-one onto the unit disc.

    Parameters
    ----------
    vertices : (N, 3) array-like or trimesh.Trimesh or (V, F) pair
    faces : (F, 3) array-like of int, optional
    weights : {'mean-value', 'tutte', 'harmonic'}
    boundary_uv : (B, 2) array-like, optional
        Positions of the boundary loop (:func:`mesh3d.mesh.boundary_loop` order),
        a strictly convex counter-clockwise polygon. Default: the unit circle
        by arc length, the loop's first vertex at angle 0.

    Returns
    -------
    (N, 2) float64
        Every face counter-clockwise and non-flat (checked exactly).

    Raises
    ------
    ParametrizationError
        If a face is flipped or flat (harmonic weights on obtuse triangles).

    Examples
    --------
    >>> V = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.4, 0.5, 0.3]]
    >>> F = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]]
    >>> uv = parametrize(V, F)
    >>> np.round(np.hypot(*uv[:4].T), 12).tolist(), bool(np.hypot(*uv[4]) < 1)
    ([1.0, 1.0, 1.0, 1.0], True)
    """
    check_choice("weights", weights, WEIGHTS)
    d = check_disc(vertices, faces)
    if boundary_uv is None:
        ang = 2 * np.pi * boundary_fractions(d.vertices, d.boundary)
        buv = np.column_stack([np.cos(ang), np.sin(ang)])
    else:
        buv = np.array(boundary_uv, dtype=np.float64)
        if buv.shape != (len(d.boundary), 2) or not np.isfinite(buv).all():
            raise InvalidOptionError(f"boundary_uv: expected finite ({len(d.boundary)}, 2), "
                                     f"got {buv.shape}")
        turn = orient2d(buv, np.roll(buv, -1, axis=0), np.roll(buv, -2, axis=0))
        if (turn <= 0).any():
            raise InvalidOptionError("boundary_uv: expected a strictly convex counter-clockwise "
                                     f"polygon; it turns clockwise or goes straight at "
                                     f"{_few(np.nonzero(turn <= 0)[0] + 1)}")
    return _solve(d.vertices, d.faces, d.boundary, buv, weights)


def align_boundaries(source, target, anchor=None, samples=1024) -> float:
    """Rotation of the target's boundary that matches the source's, as a fraction of a turn.

    The target's boundary vertex at arc-length fraction ``s`` goes to angle
    ``2 pi (s + offset)`` on the unit circle.

    Parameters
    ----------
    source, target : DiscMesh
        As returned by :func:`mesh3d.mesh.check_disc`.
    anchor : (int, int), optional
        A feature vertex pair ``(i_source, i_target)``, both on their
        boundaries: they get the same angle. Default: the rotation whose
        arc-length correspondence of the two boundary curves (each centred
        on its centroid and scaled to unit RMS radius) has the least sum of
        squared distances, over ``samples`` evenly spaced rotations (two
        identical meshes get offset 0). The curves are compared point by point
        in space, so the meshes should be roughly in place; give an anchor
        otherwise.
    samples : int

    Returns
    -------
    float
        ``offset`` in [0, 1).

    Examples
    --------
    >>> from mesh3d.mesh import check_disc
    >>> sq = check_disc([[0, 0], [1, 0], [1, 1], [0, 1]], [[0, 1, 2], [0, 2, 3]])
    >>> turned = check_disc([[1, 0], [1, 1], [0, 1], [0, 0]], [[0, 1, 2], [0, 2, 3]])
    >>> align_boundaries(sq, turned), align_boundaries(sq, turned, anchor=(0, 3))
    (0.25, 0.25)
    """
    fa = boundary_fractions(source.vertices, source.boundary)
    fb = boundary_fractions(target.vertices, target.boundary)
    if anchor is not None:
        try:
            i_s, i_t = (int(x) for x in anchor)
        except (TypeError, ValueError) as err:
            raise InvalidOptionError(f"anchor: expected (i_source, i_target), got {anchor!r}") \
                from err
        ps = np.nonzero(source.boundary == i_s)[0]
        pt = np.nonzero(target.boundary == i_t)[0]
        if not len(ps) or not len(pt):
            which = "source" if not len(ps) else "target"
            raise InvalidOptionError(f"anchor: vertex {i_s if which == 'source' else i_t} is not "
                                     f"on the {which}'s boundary; pick boundary vertices")
        return float((fa[ps[0]] - fb[pt[0]]) % 1.0)
    ca = _resample(source.vertices[source.boundary], fa, samples)
    cb = _resample(target.vertices[target.boundary], fb, samples)
    # cost(k) = sum_i |A_i - B_(i-k)|^2 = const - 2 corr(k): one FFT per coordinate
    corr = np.zeros(samples)
    for c in range(3):
        corr += np.fft.irfft(np.fft.rfft(ca[:, c]) * np.conj(np.fft.rfft(cb[:, c])), samples)
    cost = (ca * ca).sum() + (cb * cb).sum() - 2 * corr
    return float(np.argmin(cost) / samples)


def _resample(points, fractions, samples):
    """``samples`` points at equal arc length along a closed curve, centred, unit RMS radius."""
    t = np.arange(samples) / samples
    f = np.concatenate([fractions, [1.0]])
    p = np.concatenate([points, points[:1]])
    out = np.column_stack([np.interp(t, f, p[:, c]) for c in range(3)])
    out -= out.mean(axis=0)
    rms = np.sqrt((out * out).sum(axis=1).mean())
    return out / rms if rms > 0 else out
