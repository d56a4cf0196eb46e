"""Interpolated normals of deforming meshes and how far they are off (thesis 6.3, 6.5).

The comparison of section 6.3: exact normals are known at a few key times and
the normals in between are interpolated, as points (linear, quadratic and
cubic Lagrange interpolation), on the unit sphere (vector SLERP, spherical de
Casteljau) or as orientations of the face (quaternion SLERP of a frame, Eq.
6.8-6.10). :func:`interpolation_error` is the error of Eq. 6.11, a sum of
angles against the exact normals of :class:`~mesh3d.normals.TVariantNormals`;
:func:`aae` and :func:`adh` compare two fields of vertex normals (6.5).

The quaternion correction of 6.5 (:class:`QuaternionCorrection`) rotates fast
"fake" normals (the t-variant ones) so that they match wanted normals at
t = 0 and t = 1 (normals from the face mapping of a supermesh, or another
weighting scheme), by a correction quaternion interpolated with SLERP.

All functions take normals as ``(..., 3)`` arrays and times ``t`` as a scalar
or a ``(T,)`` array; an array of times adds a leading axis of length ``T``.
Results are unit vectors, with zero rows where a direction is undefined (a
zero key normal). Quaternions are ``(..., 4)`` arrays ``(w, x, y, z)``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from growmorph.errors import InvalidOptionError, check_choice

from .errors import InvalidMeshError
from .normals import TVariantNormals, _times

__all__ = [
    "FACE_METHODS",
    "VERTEX_METHODS",
    "AngularHistogram",
    "CorrectedNormals",
    "QuaternionCorrection",
    "aae",
    "adh",
    "angles",
    "correction_quaternions",
    "frame_quaternions",
    "interpolate_face_normals",
    "interpolate_vertex_normals",
    "interpolation_error",
    "lagrange",
    "lerp",
    "matrix_to_quaternion",
    "qslerp",
    "quaternion_normal",
    "quaternion_slerp",
    "rotate",
    "slerp",
    "spherical_de_casteljau",
]

#: The methods of table 6.2, in its order.
FACE_METHODS = ("linear", "quadratic", "cubic", "t-variant", "vector-slerp", "de-casteljau",
                "quaternion-slerp")
#: Methods that interpolate vertex normals (quaternion SLERP needs a face's frame).
VERTEX_METHODS = tuple(m for m in FACE_METHODS if m != "quaternion-slerp")

#: Key times of each method (quaternion SLERP and SLERP use the two ends).
_KEY_TIMES = {
    "linear": (0.0, 1.0),
    "quadratic": (0.0, 0.5, 1.0),
    "cubic": (0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0),
    "vector-slerp": (0.0, 1.0),
    "de-casteljau": (0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0),
}

#: Below this sine two unit vectors count as parallel (or antiparallel).
_PARALLEL = 1e-12


# -- small vector helpers ---------------------------------------------------------------
def _dot(a, b):
    return np.einsum("...i,...i->...", a, b)


def _cross(a, b):
    return np.cross(a, b)


def _unit(n):
    """Unit vectors along the last axis; zero where the length is zero (or not finite)."""
    n = np.asarray(n, dtype=np.float64)
    length = np.sqrt(_dot(n, n))
    ok = length > 0
    return np.where(ok[..., None], n / np.where(ok, length, 1.0)[..., None], 0.0)


def _outer_t(t, shape_like):
    """(ts, tt): the checked times and a view broadcastable against ``shape_like[..., 0]``."""
    ts = _times(t)
    return ts, ts.reshape(ts.shape + (1,) * (np.ndim(shape_like) - 1))


def _normals(n, name):
    arr = np.asarray(n, dtype=np.float64)
    if arr.ndim < 1 or arr.shape[-1] != 3:
        raise InvalidMeshError(f"{name}: expected an (..., 3) array of vectors, got shape "
                               f"{arr.shape}")
    if not np.isfinite(arr).all():
        raise InvalidMeshError(f"{name}: expected finite vectors, got NaN or inf")
    return arr


def _any_perpendicular(n):
    """A unit vector perpendicular to each (unit) row of ``n``."""
    # cross with the coordinate axis the vector is least aligned with
    axis = np.zeros_like(n)
    k = np.argmin(np.abs(n), axis=-1)
    np.put_along_axis(axis, k[..., None], 1.0, axis=-1)
    return _unit(_cross(n, axis))


# -- Lagrange interpolation (6.3.2) ---------------------------------------------------------
def lerp(n0, n1, t):
    """Linear interpolation of normals (Eq. 6.6), normalised.

    Parameters
    ----------
    n0, n1 : (..., 3) array-like of float
    t : float or (T,) array-like of float

    Returns
    -------
    (..., 3) or (T, ..., 3) float64

    Examples
    --------
    >>> lerp([0, 0, 1], [1, 0, 0], 0.5).round(4)
    array([0.7071, 0.    , 0.7071])
    """
    return lagrange([n0, n1], [0.0, 1.0], t)


def lagrange(keys, key_times, t, normalize: bool = True):
    """Lagrange interpolation of key normals, component by component (6.3.2).

    Parameters
    ----------
    keys : (K, ..., 3) array-like of float
        Normals at the ``K`` key times.
    key_times : (K,) array-like of float
        Distinct key times.
    t : float or (T,) array-like of float
    normalize : bool
        Return unit vectors (the default); otherwise the raw polynomial. Note
        that the raw quadratic through three *unnormalised* face normals is
        the t-variant cross product itself, so it is exact.

    Returns
    -------
    (..., 3) or (T, ..., 3) float64

    Examples
    --------
    >>> keys = [[0, 0, 1], [0, 1, 1], [0, 0, 1]]
    >>> lagrange(keys, [0, 0.5, 1], 0.25, normalize=False)
    array([0.  , 0.75, 1.  ])
    """
    keys = _normals(keys, "keys")
    kt = np.asarray(key_times, dtype=np.float64)
    if kt.ndim != 1 or len(kt) != len(keys) or len(kt) < 1:
        raise InvalidOptionError(f"key_times: expected {len(keys)} times, one per key, got "
                                 f"shape {kt.shape}")
    if len(np.unique(kt)) != len(kt):
        raise InvalidOptionError(f"key_times: expected distinct times, got {kt.tolist()}")
    ts, tt = _outer_t(t, keys[0])
    out = np.zeros(ts.shape + keys.shape[1:])
    for k in range(len(kt)):
        basis = np.ones(ts.shape)
        for j in range(len(kt)):
            if j != k:
                basis = basis * (ts - kt[j]) / (kt[k] - kt[j])
        out += basis.reshape(tt.shape)[..., None] * keys[k]
    return _unit(out) if normalize else out


# -- on the sphere (6.3.3, 6.3.4) -------------------------------------------------------------
def _slerp(n0, n1, tt):
    """SLERP of unit vectors with ``tt`` broadcast elementwise against ``n0[..., 0]``."""
    c = np.clip(_dot(n0, n1), -1.0, 1.0)
    u = n1 - c[..., None] * n0  # the direction of travel, of length sin(f)
    s = np.sqrt(_dot(u, u))
    f = np.arctan2(s, c)
    flat = s <= _PARALLEL
    # parallel: any t gives n0; antiparallel: any great circle through both will do
    u = np.where(flat[..., None], np.where((c < 0)[..., None], _any_perpendicular(n0), 0.0),
                 u / np.where(flat, 1.0, s)[..., None])
    f = np.where(flat & (c >= 0), 0.0, f)
    a = tt * f
    out = np.cos(a)[..., None] * n0 + np.sin(a)[..., None] * u
    zero = (_dot(n0, n0) == 0) | (_dot(n1, n1) == 0)
    return np.where(zero[..., None], 0.0, out)


def slerp(n0, n1, t):
    """Spherical linear interpolation of normals (Eq. 6.7).

    The inputs are normalised first. Antiparallel normals take an arbitrary
    great circle; a zero normal gives zero.

    Parameters
    ----------
    n0, n1 : (..., 3) array-like of float
    t : float or (T,) array-like of float

    Returns
    -------
    (..., 3) or (T, ..., 3) float64

    Examples
    --------
    >>> slerp([0, 0, 1], [1, 0, 0], 1 / 3).round(4)
    array([0.5  , 0.   , 0.866])
    """
    n0 = _unit(_normals(n0, "n0"))
    n1 = _unit(_normals(n1, "n1"))
    n0, n1 = np.broadcast_arrays(n0, n1)
    ts, tt = _outer_t(t, n0)
    return _slerp(n0, n1, tt)


def spherical_de_casteljau(controls, t):
    """De Casteljau's algorithm on the unit sphere (6.3.4, figure 6.3a).

    Each level replaces consecutive control normals by their SLERP at ``t``
    until one normal is left. The curve passes through the first and the last
    control normal, not through the middle ones.

    Parameters
    ----------
    controls : (K, ..., 3) array-like of float
        Control normals, K >= 2 (the thesis uses the normals at t = 0, 1/3,
        2/3 and 1).
    t : float or (T,) array-like of float

    Returns
    -------
    (..., 3) or (T, ..., 3) float64

    Examples
    --------
    >>> spherical_de_casteljau([[0, 0, 1], [0, 1, 1], [0, 1, 0]], 0.5).round(4)
    array([0.    , 0.7071, 0.7071])
    """
    controls = _unit(_normals(controls, "controls"))
    if len(controls) < 2:
        raise InvalidOptionError(f"controls: expected at least 2 control normals, got "
                                 f"{len(controls)}")
    ts, tt = _outer_t(t, controls[0])
    level = [np.broadcast_to(c, ts.shape + c.shape) for c in controls]
    while len(level) > 1:
        level = [_slerp(a, b, tt) for a, b in zip(level[:-1], level[1:])]
    return level[0]


# -- quaternions (6.3.5, appendix B) -------------------------------------------------------------
def matrix_to_quaternion(r) -> np.ndarray:
    """Unit quaternions ``(w, x, y, z)`` of rotation matrices (Shepperd's method).

    Parameters
    ----------
    r : (..., 3, 3) array-like of float
        Rotation matrices (columns are the rotated axes).

    Returns
    -------
    (..., 4) float64, with ``w >= 0``.

    Examples
    --------
    >>> matrix_to_quaternion([[0, -1, 0], [1, 0, 0], [0, 0, 1]]).round(4)  # 90 deg about z
    array([0.7071, 0.    , 0.    , 0.7071])
    """
    r = np.asarray(r, dtype=np.float64)
    r00, r01, r02 = r[..., 0, 0], r[..., 0, 1], r[..., 0, 2]
    r10, r11, r12 = r[..., 1, 0], r[..., 1, 1], r[..., 1, 2]
    r20, r21, r22 = r[..., 2, 0], r[..., 2, 1], r[..., 2, 2]
    diag = np.stack([r00 + r11 + r22, r00, r11, r22], axis=-1)
    case = np.argmax(diag, axis=-1)
    q = np.empty(r.shape[:-2] + (4,))
    # four candidate formulas; each is stable where its pivot is the largest
    pivots = (1.0 + r00 + r11 + r22, 1.0 + r00 - r11 - r22, 1.0 - r00 + r11 - r22,
              1.0 - r00 - r11 + r22)
    cands = []
    for k, p in enumerate(pivots):
        s = 0.5 * np.sqrt(np.maximum(p, 0.0))
        d = np.where(s > 0, 0.25 / np.where(s > 0, s, 1.0), 0.0)
        if k == 0:
            c = (s, (r21 - r12) * d, (r02 - r20) * d, (r10 - r01) * d)
        elif k == 1:
            c = ((r21 - r12) * d, s, (r01 + r10) * d, (r02 + r20) * d)
        elif k == 2:
            c = ((r02 - r20) * d, (r01 + r10) * d, s, (r12 + r21) * d)
        else:
            c = ((r10 - r01) * d, (r02 + r20) * d, (r12 + r21) * d, s)
        cands.append(np.stack(c, axis=-1))
    q = np.choose(case[..., None], cands)
    q = q / np.sqrt(_dot(q, q))[..., None]
    return np.where((q[..., :1] < 0), -q, q)


def quaternion_normal(q) -> np.ndarray:
    """The third column of the rotation matrix of unit quaternions: the frame's normal.

    Parameters
    ----------
    q : (..., 4) array-like of float, ``(w, x, y, z)``

    Returns
    -------
    (..., 3) float64

    Examples
    --------
    >>> quaternion_normal([np.cos(np.pi / 4), np.sin(np.pi / 4), 0, 0]).round(4)  # about x
    array([ 0., -1.,  0.])
    """
    q = np.asarray(q, dtype=np.float64)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)], axis=-1)


def _qslerp(q0, q1, tt):
    c = _dot(q0, q1)
    q1 = np.where((c < 0)[..., None], -q1, q1)  # the shorter arc: q and -q are one rotation
    c = np.clip(np.abs(c), -1.0, 1.0)
    theta = np.arccos(c)
    s = np.sin(theta)
    near = s < 1e-9
    w0 = np.where(near, 1.0 - tt, np.sin((1.0 - tt) * theta) / np.where(near, 1.0, s))
    w1 = np.where(near, tt, np.sin(tt * theta) / np.where(near, 1.0, s))
    q = w0[..., None] * q0 + w1[..., None] * q1
    return q / np.sqrt(_dot(q, q))[..., None]


def qslerp(q0, q1, t):
    """Quaternion SLERP (Eq. B.4) along the shorter arc, with ``alpha = arccos(q0 . q1)``.

    Parameters
    ----------
    q0, q1 : (..., 4) array-like of float
        Unit quaternions ``(w, x, y, z)``.
    t : float or (T,) array-like of float

    Returns
    -------
    (..., 4) or (T, ..., 4) float64, unit.

    Examples
    --------
    >>> qslerp([1, 0, 0, 0], [0, 0, 0, 1], 0.5).round(4)  # half of 180 deg about z
    array([0.7071, 0.    , 0.    , 0.7071])
    """
    q0, q1 = np.broadcast_arrays(np.asarray(q0, dtype=np.float64),
                                 np.asarray(q1, dtype=np.float64))
    ts, tt = _outer_t(t, q0)
    return _qslerp(q0, q1, tt)


def rotate(q, v) -> np.ndarray:
    """Rotate vectors by unit quaternions: ``q v q*`` (Eq. B.3).

    Parameters
    ----------
    q : (..., 4) array-like of float, ``(w, x, y, z)``
    v : (..., 3) array-like of float

    Returns
    -------
    (..., 3) float64, of the length of ``v``.

    Examples
    --------
    >>> rotate([np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)], [1, 0, 0]).round(4)
    array([0., 1., 0.])
    """
    q = np.asarray(q, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    w = q[..., :1]
    u = q[..., 1:]
    uv = _cross(u, v)
    return v + 2.0 * (w * uv + _cross(u, uv))


def _frames(tri0, tri1):
    """Rotation matrices of the frames of Eq. 6.8-6.10 and where they exist.

    ``F0 = (t0, b0, n0)`` with ``t0`` along the first edge; ``b1 = M b0`` with
    ``M`` the linear map taking the first triangle's edges to the second's and
    ``n0`` to ``n1`` (Eq. 6.9); ``t1 = b1 x n1``. (Eq. 6.10 prints
    ``n1 x b1``, which makes a left-handed frame: no rotation; the order here
    keeps ``F1`` a rotation with ``t1 x b1 = n1``, as ``F0`` is.)
    """
    e1 = tri0[..., 1, :] - tri0[..., 0, :]
    e2 = tri0[..., 2, :] - tri0[..., 0, :]
    f1 = tri1[..., 1, :] - tri1[..., 0, :]
    f2 = tri1[..., 2, :] - tri1[..., 0, :]
    a0 = _cross(e1, e2)
    a1 = _cross(f1, f2)
    n0 = _unit(a0)
    n1 = _unit(a1)
    t0 = _unit(e1)
    b0 = _cross(n0, t0)
    det = np.sqrt(_dot(a0, a0))  # e1 . (e2 x n0) = |e1 x e2|
    ok = (det > 0) & (_dot(a1, a1) > 0)
    inv = 1.0 / np.where(ok, det, 1.0)
    # M b0 = f1 (r1 . b0) + f2 (r2 . b0) + n1 (r3 . b0), r3 . b0 = 0 (rows of the inverse)
    b1 = (f1 * (_dot(_cross(e2, n0), b0) * inv)[..., None]
          + f2 * (_dot(_cross(n0, e1), b0) * inv)[..., None])
    b1 = _unit(b1 - _dot(b1, n1)[..., None] * n1)
    ok &= _dot(b1, b1) > 0
    t1 = _cross(b1, n1)
    r0 = np.stack([t0, b0, n0], axis=-1)
    r1 = np.stack([t1, b1, n1], axis=-1)
    return r0, r1, ok


def frame_quaternions(tri0, tri1):
    """Quaternions of the initial and final frames of faces (Eq. 6.8-6.10).

    Parameters
    ----------
    tri0, tri1 : (..., 3, 3) array-like of float
        The corners (rows) of each triangle at t = 0 and t = 1.

    Returns
    -------
    q0, q1 : (..., 4) float64
        Unit quaternions of the frames; the normal of each frame is its face's
        unit normal.
    ok : (...) bool
        False where a triangle has zero area at an end (no frame).

    Examples
    --------
    >>> tri = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> q0, q1, ok = frame_quaternions(tri, tri)
    >>> q0.round(4), bool(ok)
    (array([1., 0., 0., 0.]), True)
    """
    tri0 = np.asarray(tri0, dtype=np.float64)
    tri1 = np.asarray(tri1, dtype=np.float64)
    r0, r1, ok = _frames(tri0, tri1)
    return matrix_to_quaternion(r0), matrix_to_quaternion(r1), ok


def quaternion_slerp(tri0, tri1, t):
    """Face normals by quaternion SLERP of the faces' frames (6.3.5).

    Where a face has zero area at t = 0 or t = 1 it has no frame, and its
    normal falls back to vector SLERP of the end normals (zero if both are
    zero).

    Parameters
    ----------
    tri0, tri1 : (..., 3, 3) array-like of float
        Triangle corners at t = 0 and t = 1.
    t : float or (T,) array-like of float

    Returns
    -------
    (..., 3) or (T, ..., 3) float64, unit.

    Examples
    --------
    >>> tri0 = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> tri1 = [[0, 0, 0], [1, 0, 0], [0, 0, 1]]   # turns 90 degrees about x
    >>> quaternion_slerp(tri0, tri1, 0.5).round(4)
    array([ 0.    , -0.7071,  0.7071])
    """
    tri0 = np.asarray(tri0, dtype=np.float64)
    tri1 = np.asarray(tri1, dtype=np.float64)
    r0, r1, ok = _frames(tri0, tri1)
    q0 = matrix_to_quaternion(r0)
    q1 = matrix_to_quaternion(r1)
    ts, tt = _outer_t(t, q0)
    n = quaternion_normal(_qslerp(q0, q1, tt))
    if not ok.all():
        n = np.where(ok[..., None], n, _slerp(r0[..., 2], r1[..., 2], tt))
    return n


# -- the comparison of table 6.2 --------------------------------------------------------------
def _interpolate(keys_at, ts, method):
    if method in ("linear", "quadratic", "cubic"):
        kt = _KEY_TIMES[method]
        return lagrange(keys_at(kt), kt, ts)
    if method == "vector-slerp":
        k = keys_at(_KEY_TIMES[method])
        return slerp(k[0], k[1], ts)
    # de Casteljau
    return spherical_de_casteljau(keys_at(_KEY_TIMES[method]), ts)


def interpolate_face_normals(tv: TVariantNormals, t, method: str) -> np.ndarray:
    """Unit face normals of a linear deformation by one method of table 6.2.

    Key normals are the exact normals at the method's key times: t = 0 and 1
    (linear, vector SLERP), 0, 1/2, 1 (quadratic), 0, 1/3, 2/3, 1 (cubic,
    spherical de Casteljau); quaternion SLERP uses the faces at t = 0 and 1;
    ``'t-variant'`` is the exact normal itself.

    Parameters
    ----------
    tv : TVariantNormals
    t : float or (T,) array-like of float
    method : {'linear', 'quadratic', 'cubic', 't-variant', 'vector-slerp', \
'de-casteljau', 'quaternion-slerp'}

    Returns
    -------
    (F, 3) or (T, F, 3) float64
        Unit normals; zero rows where undefined (a face of zero area).

    Examples
    --------
    >>> tv = TVariantNormals([[0, 0, 0], [1, 0, 0], [0, 1, 0]],
    ...                      [[0, 0, 0], [1, 0, 0], [0, 0, 1]], [[0, 1, 2]])
    >>> interpolate_face_normals(tv, 0.5, "linear").round(4)
    array([[ 0.    , -0.7071,  0.7071]])
    """
    check_choice("method", method, FACE_METHODS)
    ts = _times(t)
    if method == "t-variant":
        return _unit(tv.face(ts))
    if method == "quaternion-slerp":
        f = tv.faces
        return quaternion_slerp(tv.v0[f], tv.v1[f], ts)
    return _interpolate(lambda kt: _unit(tv.face(np.asarray(kt))), ts, method)


def interpolate_vertex_normals(tv: TVariantNormals, t, method: str) -> np.ndarray:
    """Unit vertex normals interpolated from exact key vertex normals.

    As :func:`interpolate_face_normals`, with the area-weighted vertex normals
    as keys (quaternion SLERP needs a face's frame and is not offered).

    Parameters
    ----------
    tv : TVariantNormals
    t : float or (T,) array-like of float
    method : {'linear', 'quadratic', 'cubic', 't-variant', 'vector-slerp', 'de-casteljau'}

    Returns
    -------
    (N, 3) or (T, N, 3) float64

    Examples
    --------
    >>> tv = TVariantNormals([[0, 0, 0], [1, 0, 0], [0, 1, 0]],
    ...                      [[0, 0, 0], [1, 0, 0], [0, 0, 1]], [[0, 1, 2]])
    >>> interpolate_vertex_normals(tv, 0.5, "vector-slerp")[0].round(4)
    array([ 0.    , -0.7071,  0.7071])
    """
    check_choice("method", method, VERTEX_METHODS)
    ts = _times(t)
    if method == "t-variant":
        return np.asarray(tv.vertex(ts), dtype=np.float64)
    return _interpolate(lambda kt: np.asarray(tv.vertex(np.asarray(kt)), dtype=np.float64),
                        ts, method)


# -- error measures --------------------------------------------------------------------------
def angles(a, b, degrees: bool = True) -> np.ndarray:
    """Angles between corresponding vectors, robust near 0 and 180 degrees.

    Parameters
    ----------
    a, b : (..., 3) array-like of float
        Need not be unit.
    degrees : bool
        Degrees (the default) or radians.

    Returns
    -------
    (...) float64
        NaN where either vector has zero length (no direction to compare).

    Examples
    --------
    >>> angles([[1, 0, 0], [0, 0, 1]], [[0, 2, 0], [0, 0, 0]])
    array([90., nan])
    """
    a = _normals(a, "a")
    b = _normals(b, "b")
    x = _cross(a, b)
    ang = np.arctan2(np.sqrt(_dot(x, x)), _dot(a, b))
    zero = (_dot(a, a) == 0) | (_dot(b, b) == 0)
    ang = np.where(zero, np.nan, ang)
    return np.degrees(ang) if degrees else ang


def interpolation_error(exact, approx, degrees: bool = True) -> float:
    """The error of Eq. 6.11 summed over a mesh: the sum of all angles.

    Parameters
    ----------
    exact, approx : (..., 3) array-like of float
        Normals at the same samples (e.g. (T, F, 3): times by faces).
    degrees : bool

    Returns
    -------
    float
        ``E = sum_j sum_i |a_ij|``; pairs where a vector has zero length are
        left out.

    Examples
    --------
    >>> interpolation_error([[0, 0, 1], [0, 0, 1]], [[0, 1, 1], [0, 0, 1]])
    45.0
    """
    return float(np.nansum(angles(exact, approx, degrees)))


def aae(a, b, degrees: bool = True):
    """Accumulated angle error of two fields of normals (6.5, [Jin05]).

    Parameters
    ----------
    a, b : (N, 3) or (T, N, 3) array-like of float
    degrees : bool

    Returns
    -------
    float, or (T,) float64 per frame
        Sum over vertices of the angle between corresponding normals; vertices
        where a normal has zero length are left out.

    Examples
    --------
    >>> aae([[0, 0, 1], [1, 0, 0]], [[0, 1, 0], [1, 0, 0]])
    90.0
    """
    s = np.nansum(angles(a, b, degrees), axis=-1)
    return float(s) if np.ndim(s) == 0 else s


class AngularHistogram(NamedTuple):
    """An angular discrepancy histogram.

    Attributes
    ----------
    edges : (K + 1,) float64
        Bin edges in degrees, from 0 to 180.
    fractions : (K,) or (T, K) float64
        Fraction of the compared normals in each bin (sums to 1).
    """

    edges: np.ndarray
    fractions: np.ndarray


def adh(a, b, bin_width: float = 3.0) -> AngularHistogram:
    """Angular discrepancy histogram of two fields of normals (6.5, figure 6.11).

    Parameters
    ----------
    a, b : (N, 3) or (T, N, 3) array-like of float
    bin_width : float
        Width of a bin in degrees (3 in figure 6.11).

    Returns
    -------
    AngularHistogram
        Bins from 0 to 180 degrees; vertices where a normal has zero length
        are left out.

    Examples
    --------
    >>> h = adh([[0, 0, 1], [0, 0, 1]], [[0, 0, 1], [0, 1, 1]], bin_width=30)
    >>> h.fractions
    array([0.5, 0.5, 0. , 0. , 0. , 0. ])
    """
    bw = float(bin_width)
    if not (np.isfinite(bw) and 0 < bw <= 180):
        raise InvalidOptionError(f"bin_width: expected degrees in (0, 180], got {bin_width!r}")
    edges = np.arange(0.0, 180.0 + bw / 2, bw)
    if edges[-1] < 180.0:
        edges = np.append(edges, 180.0)
    edges[-1] = 180.0
    ang = angles(a, b, degrees=True)
    flat = ang.reshape(-1, ang.shape[-1]) if ang.ndim > 1 else ang[None]
    frac = np.zeros((len(flat), len(edges) - 1))
    for k, row in enumerate(flat):
        row = row[~np.isnan(row)]
        if len(row):
            frac[k] = np.histogram(np.clip(row, 0.0, 180.0), bins=edges)[0] / len(row)
    return AngularHistogram(edges, frac[0] if ang.ndim <= 1 else frac.reshape(
        ang.shape[:-1] + (len(edges) - 1,)))


# -- quaternion correction (6.5) ----------------------------------------------------------------
def correction_quaternions(fake, exact) -> np.ndarray:
    """Quaternions rotating each ``fake`` vector onto the direction of ``exact``.

    The axis is ``fake x exact`` and the angle the one between them (6.5.1);
    antiparallel vectors turn about any perpendicular axis, and a zero vector
    gives the identity.

    Parameters
    ----------
    fake, exact : (..., 3) array-like of float

    Returns
    -------
    (..., 4) float64, unit, ``(w, x, y, z)``.

    Examples
    --------
    >>> correction_quaternions([1, 0, 0], [0, 1, 0]).round(4)
    array([0.7071, 0.    , 0.    , 0.7071])
    """
    f = _unit(_normals(fake, "fake"))
    e = _unit(_normals(exact, "exact"))
    f, e = np.broadcast_arrays(f, e)
    axis = _cross(f, e)
    s = np.sqrt(_dot(axis, axis))
    c = _dot(f, e)
    alpha = np.arctan2(s, c)
    flat = s <= _PARALLEL
    axis = np.where(flat[..., None], np.where((c < 0)[..., None], _any_perpendicular(f), 0.0),
                    axis / np.where(flat, 1.0, s)[..., None])
    alpha = np.where(flat & (c >= 0), 0.0, alpha)
    zero = (_dot(f, f) == 0) | (_dot(e, e) == 0)
    alpha = np.where(zero, 0.0, alpha)
    return np.concatenate([np.cos(alpha / 2)[..., None], axis * np.sin(alpha / 2)[..., None]],
                          axis=-1)


class QuaternionCorrection:
    """Correct fake vectors towards exact ones at both ends (Eq. 6.33-6.34).

    ``v_c(t) = q(t) f(t) q*(t)`` with ``q(t) = QSLERP(q0, q1, t)``, where ``q0``
    rotates ``fake0`` onto ``exact0`` and ``q1`` rotates ``fake1`` onto
    ``exact1``. So ``v_c(0)`` and ``v_c(1)`` point along the exact vectors, and
    in between the correction fades from one end's to the other's.

    Parameters
    ----------
    fake0, exact0, fake1, exact1 : (N, 3) array-like of float
        The fast method's vectors and the wanted ones at t = 0 and t = 1.

    Examples
    --------
    >>> qc = QuaternionCorrection([[0, 0, 1]], [[1, 0, 1]], [[0, 0, 1]], [[0, 0, 1]])
    >>> qc([[0, 0, 1]], 0.0).round(4), qc([[0, 0, 1]], 1.0)
    (array([[0.7071, 0.    , 0.7071]]), array([[0., 0., 1.]]))
    """

    def __init__(self, fake0, exact0, fake1, exact1):
        arrays = [_normals(a, name) for a, name in ((fake0, "fake0"), (exact0, "exact0"),
                                                    (fake1, "fake1"), (exact1, "exact1"))]
        if len({a.shape for a in arrays}) != 1:
            raise InvalidMeshError("QuaternionCorrection: expected fake0, exact0, fake1 and "
                                   f"exact1 of one shape, got {[a.shape for a in arrays]}")
        self.q0 = correction_quaternions(arrays[0], arrays[1])
        self.q1 = correction_quaternions(arrays[2], arrays[3])

    def quaternions(self, t) -> np.ndarray:
        """Correction quaternions at ``t``: (N, 4) or (T, N, 4)."""
        return qslerp(self.q0, self.q1, t)

    def __call__(self, fake, t) -> np.ndarray:
        """Corrected vectors: ``fake`` (N, 3) at a scalar ``t``, or (T, N, 3) at (T,) times."""
        q = self.quaternions(t)
        fake = _normals(fake, "fake")
        if fake.shape[:-1] != q.shape[:-1]:
            raise InvalidMeshError(f"fake: expected shape {q.shape[:-1] + (3,)} for these "
                                   f"times, got {fake.shape}")
        return rotate(q, fake)


class CorrectedNormals:
    """T-variant vertex normals with the quaternion correction of 6.5.

    Made by :meth:`TVariantNormals.corrected`; :meth:`vertex` is the
    t-variant unit normal rotated so that it points along ``exact0`` at t = 0
    and along ``exact1`` at t = 1.

    Parameters
    ----------
    tv : TVariantNormals
    exact0, exact1 : (N, 3) array-like of float
        The wanted normals at t = 0 and t = 1.
    """

    def __init__(self, tv: TVariantNormals, exact0, exact1):
        exact0 = _normals(exact0, "exact0")
        exact1 = _normals(exact1, "exact1")
        shape = (tv.n_vertices, 3)
        for a, name in ((exact0, "exact0"), (exact1, "exact1")):
            if a.shape != shape:
                raise InvalidMeshError(f"{name}: expected one normal per vertex, shape {shape}, "
                                       f"got {a.shape}")
        self.tv = tv
        self.correction = QuaternionCorrection(tv.vertex(0.0), exact0, tv.vertex(1.0), exact1)

    def vertex(self, t) -> np.ndarray:
        """Corrected unit vertex normals: (N, 3) or (T, N, 3) of the t-variant dtype."""
        ts = _times(t)
        out = self.correction(self.tv.vertex(ts), ts)
        return out.astype(self.tv.dtype, copy=False)
