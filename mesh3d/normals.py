"""Normals of linearly deforming triangle meshes (thesis chapter 6).

When every vertex moves on a straight line, ``P(t) = P + t (P' - P)``, the
normal of a face is a quadratic polynomial in ``t`` (the *t-variant cross
product*, Eq. 6.4) and the area-weighted normal of a vertex, the sum of the
normals of its faces (Eq. 6.2), is one too (Eq. 6.27). :class:`TVariantNormals`
computes the coefficients of these polynomials once; a frame is then a Horner
evaluation and a normalisation, with no cross products and no scatter over
faces. The result is the exact area-weighted normal of the mesh at ``t``, the
same as :func:`reference_vertex_normals` of the positions at ``t`` up to
rounding.

Conventions: vertices are ``(N, 3) float64`` arrays, faces ``(F, 3)`` integer
arrays of counter-clockwise vertex indices (the normal follows the right-hand
rule). A vertex whose normal has zero length (all its faces have zero area at
``t``, its face normals cancel, or it belongs to no face) gets a **zero row**,
never NaN, so a vertex buffer stays finite; ``return_mask=True`` gives a
``degenerate`` mask with it, so a renderer can substitute its own normal there.

The interpolation methods of 6.3, the error measures and the quaternion
correction of 6.5 are in :mod:`mesh3d.normal_interpolation`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.sparse

from growmorph.errors import InvalidOptionError, check_choice
from growmorph.tolerance import TINY, tol

from .errors import InvalidMeshError

__all__ = [
    "DTYPES",
    "WEIGHTINGS",
    "TVariantNormals",
    "VertexNormals",
    "face_normal_coefficients",
    "reference_face_normals",
    "reference_vertex_normals",
]

#: Floating-point types :class:`TVariantNormals` evaluates in.
DTYPES = ("float64", "float32")

#: Weighting schemes of table 6.1 that :func:`reference_vertex_normals` knows.
WEIGHTINGS = ("area", "angle", "equal", "inverse-area")

#: A vertex normal shorter than ``_ROUNDING * eps * |coefficients|`` is rounding noise.
_ROUNDING = 64.0


class VertexNormals(NamedTuple):
    """Unit vertex normals and where they are undefined.

    Attributes
    ----------
    normals : (..., N, 3) float
        Unit normals; zero rows where ``degenerate``.
    degenerate : (..., N) bool
        True where the vertex normal has zero length (all faces of the vertex
        have zero area, or the vertex has no face).
    """

    normals: np.ndarray
    degenerate: np.ndarray


# -- input checks ---------------------------------------------------------------
def _vertices(v, name: str, copy: bool = True) -> np.ndarray:
    """Checked (N, 3) float64 vertices; a copy unless ``copy`` is False (then read only)."""
    try:
        arr = np.array(v, dtype=np.float64) if copy else np.asarray(v, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise InvalidMeshError(f"{name}: expected an (N, 3) array of numbers, got "
                               f"{type(v).__name__}") from err
    if arr.ndim != 2:
        raise InvalidMeshError(f"{name}: expected an (N, 3) array, got {arr.ndim} dimension(s) "
                               f"with shape {arr.shape}")
    if arr.shape[1] != 3:
        raise InvalidMeshError(f"{name}: expected an (N, 3) array, got shape {arr.shape}")
    bad = ~np.isfinite(arr).all(axis=1)
    if bad.any():
        rows = np.flatnonzero(bad)
        raise InvalidMeshError(f"{name}: expected finite coordinates, got NaN or inf in "
                               f"{len(rows)} row(s), first {rows[:5].tolist()}")
    return arr


def _faces(f, n_vertices: int, copy: bool = True) -> np.ndarray:
    """Checked (F, 3) int64 faces; a copy unless ``copy`` is False (then read only)."""
    try:
        arr = np.asarray(f)
    except (TypeError, ValueError) as err:
        raise InvalidMeshError(f"faces: expected an (F, 3) array of vertex indices, got "
                               f"{type(f).__name__}") from err
    kind = arr.dtype.kind
    if kind not in "iuf":  # bool, complex, strings, objects
        raise InvalidMeshError(f"faces: expected an (F, 3) array of vertex indices, got "
                               f"dtype {arr.dtype}")
    if arr.ndim != 2:
        raise InvalidMeshError(f"faces: expected an (F, 3) array, got {arr.ndim} dimension(s) "
                               f"with shape {arr.shape}")
    if arr.shape[1] != 3:
        raise InvalidMeshError(f"faces: expected an (F, 3) array of triangles, got shape "
                               f"{arr.shape}")
    if kind == "f" and not (np.isfinite(arr).all() and (arr == np.round(arr)).all()):
        raise InvalidMeshError("faces: expected integer vertex indices, got fractions or NaN")
    arr = arr.astype(np.int64, copy=copy)
    if arr.size:
        lo, hi = int(arr.min()), int(arr.max())
        if lo < 0 or hi >= n_vertices:
            raise InvalidMeshError(f"faces: expected vertex indices in [0, {n_vertices - 1}], got "
                                   f"indices from {lo} to {hi}")
        rep = ((arr[:, 0] == arr[:, 1]) | (arr[:, 1] == arr[:, 2]) | (arr[:, 0] == arr[:, 2]))
        if rep.any():
            rows = np.flatnonzero(rep)
            raise InvalidMeshError(f"faces: expected three distinct vertices per face, got a "
                                   f"repeated vertex in {len(rows)} face(s), first "
                                   f"{rows[:5].tolist()}")
    return arr


def _times(t) -> np.ndarray:
    try:
        ts = np.asarray(t, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise InvalidOptionError(f"t: expected a number or an array of numbers, got "
                                 f"{type(t).__name__}") from err
    if ts.ndim > 1:
        raise InvalidOptionError(f"t: expected a scalar or a 1-D array of times, got shape "
                                 f"{ts.shape}")
    if not np.isfinite(ts).all():
        raise InvalidOptionError(f"t: expected finite times, got {ts.ravel()[:5].tolist()}")
    return ts


def _size(*components) -> float:
    """Diagonal of the common bounding box (>= tiny) of (3, N) component arrays."""
    parts = [c for c in components if c.shape[1]]
    if not parts:
        return TINY
    lo = np.min([c.min(axis=1) for c in parts], axis=0)
    hi = np.max([c.max(axis=1) for c in parts], axis=0)
    return max(float(np.linalg.norm(hi - lo)), TINY)


# -- array kernels (component-major: (3, M) arrays, one contiguous row per axis) --------
#: Vertices per block in the per-frame kernels: a block's temporaries stay in cache.
_BLOCK = 32768


def _cross_rows(ax, ay, az, bx, by, bz, out):
    """Cross product of vectors given by components; ``out`` is (3, M)."""
    np.multiply(ay, bz, out=out[0])
    out[0] -= az * by
    np.multiply(az, bx, out=out[1])
    out[1] -= ax * bz
    np.multiply(ax, by, out=out[2])
    out[2] -= ay * bx
    return out


def _edges(pt, faces):
    """Edge vectors ``P1 - P0`` and ``P2 - P0`` of every face, as (3, F) arrays."""
    i, j, k = np.ascontiguousarray(faces.T)
    e1 = np.empty((3, len(faces)))
    e2 = np.empty((3, len(faces)))
    for c in range(3):
        pc = pt[c]
        p0 = np.take(pc, i)
        np.subtract(np.take(pc, j), p0, out=e1[c])
        np.subtract(np.take(pc, k), p0, out=e2[c])
    return e1, e2


def _face_coefficients(v0, v1, faces) -> np.ndarray:
    """(3 powers, 3 components, F) coefficients of the t-variant cross product."""
    a1, a2 = _edges(np.ascontiguousarray(v0.T), faces)
    b1, b2 = _edges(np.ascontiguousarray((v1 - v0).T), faces)
    coef = np.empty((3, 3, len(faces)))
    _cross_rows(*a1, *a2, out=coef[0])
    _cross_rows(*a1, *b2, out=coef[1])
    coef[1] += _cross_rows(*b1, *a2, out=np.empty((3, len(faces))))
    _cross_rows(*b1, *b2, out=coef[2])
    return coef


def _incidence(faces, n_vertices: int) -> scipy.sparse.csc_matrix:
    """(N, F) vertex-face incidence: 1 where the vertex is a corner of the face.

    Built column by column (three corners per face), so no sort is needed.
    """
    n_faces = len(faces)
    return scipy.sparse.csc_matrix(
        (np.ones(3 * n_faces), faces.ravel(), np.arange(0, 3 * n_faces + 1, 3)),
        shape=(n_vertices, n_faces))


def _to_vertices(rows, faces, n_vertices: int) -> np.ndarray:
    """Sum per-face rows into the faces' corners: (K, F) -> (K, N).

    A product with the sparse incidence; on a 200k-face mesh it is several
    times faster than ``np.bincount`` per row and than ``np.add.reduceat`` on
    corners sorted by vertex (the benchmark prints both).
    """
    a = _incidence(faces, n_vertices)
    out = np.empty((rows.shape[0], n_vertices))
    for r in range(rows.shape[0]):
        out[r] = a @ rows[r]
    return out


def _unit_block(o, thresh2, r, bad, q, w):
    """Normalise the (3, m) block ``o`` into the rows of (m, 3) ``r``.

    Rows with ``|o|**2 <= thresh2`` become zero and are marked in ``bad``.
    """
    x, y, z = o
    np.multiply(x, x, out=q)
    np.multiply(y, y, out=w)
    q += w
    np.multiply(z, z, out=w)
    q += w
    np.less_equal(q, thresh2, out=bad)
    anybad = bad.any()
    if anybad:
        q[bad] = 1.0
    np.sqrt(q, out=q)
    np.divide(1.0, q, out=q)
    if anybad:
        q[bad] = 0.0
    for c in range(3):
        np.multiply(o[c], q, out=r[:, c])


def _unit(xyz, thresh2: float):
    """Unit rows of the (3, M) float64 components: ((M, 3) array, (M,) degenerate mask)."""
    m = xyz.shape[1]
    out = np.empty((m, 3))
    bad = np.empty(m, dtype=bool)
    b = max(min(_BLOCK, m), 1)
    q = np.empty(b)
    w = np.empty(b)
    for s in range(0, m, b):
        e = min(s + b, m)
        _unit_block(xyz[:, s:e], thresh2, out[s:e], bad[s:e], q[:e - s], w[:e - s])
    return out, bad


# -- reference: recomputation from positions --------------------------------------------
def face_normal_coefficients(v0, v1, faces) -> np.ndarray:
    """Coefficients of the t-variant cross product of every face (Eq. 6.4).

    The normal of face ``f`` at time ``t`` is ``c[0, f] + t c[1, f] + t**2 c[2, f]``,
    ``(P1(t) - P0(t)) x (P2(t) - P0(t))``: its length is twice the face's area.
    The coefficients are computed from edges, ``e(t) = e + t (e' - e)``, which is
    Eq. 6.4 rearranged so that it does not depend on where the origin is (the
    form with absolute positions loses digits far from the origin).

    Parameters
    ----------
    v0, v1 : (N, 3) array-like of float
        Vertices at t = 0 and t = 1.
    faces : (F, 3) array-like of int
        Counter-clockwise vertex indices.

    Returns
    -------
    (3, F, 3) float64
        Constant, linear and quadratic coefficients.

    Raises
    ------
    InvalidMeshError
        For arrays of the wrong shape, non-finite coordinates or bad indices.

    Examples
    --------
    >>> v0 = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
    >>> v1 = [[0, 0, 0], [2, 0, 0], [0, -1, 0]]   # flips through zero area at t = 0.5
    >>> face_normal_coefficients(v0, v1, [[0, 1, 2]])[:, 0]   # 1 - t - 2 t**2 along z
    array([[ 0.,  0.,  1.],
           [ 0.,  0., -1.],
           [ 0.,  0., -2.]])
    """
    v0 = _vertices(v0, "v0", copy=False)
    v1 = _vertices(v1, "v1", copy=False)
    if v1.shape != v0.shape:
        raise InvalidMeshError(f"v1: expected the shape of v0, {v0.shape}, got {v1.shape}")
    coef = _face_coefficients(v0, v1, _faces(faces, len(v0), copy=False))
    return np.ascontiguousarray(coef.transpose(0, 2, 1))


def reference_face_normals(v, faces) -> np.ndarray:
    """Face normals recomputed from positions: ``(P1 - P0) x (P2 - P0)``.

    Parameters
    ----------
    v : (N, 3) array-like of float
    faces : (F, 3) array-like of int

    Returns
    -------
    (F, 3) float64
        Not normalised: the length is twice the face's area.

    Examples
    --------
    >>> reference_face_normals([[0, 0, 0], [2, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    array([[0., 0., 2.]])
    """
    v = _vertices(v, "v", copy=False)
    f = _faces(faces, len(v), copy=False)
    e1, e2 = _edges(np.ascontiguousarray(v.T), f)
    return np.ascontiguousarray(_cross_rows(*e1, *e2, out=np.empty((3, len(f)))).T)


def _angle_weights(e1, e2):
    """(3, F) interior angles of every face at its corners 0, 1, 2."""
    e3 = e2 - e1  # P2 - P1
    out = np.empty((3, e1.shape[1]))
    tmp = np.empty_like(e1)
    for c, (a, b) in enumerate(((e1, e2), (-e1, e3), (-e2, -e3))):
        _cross_rows(*a, *b, out=tmp)
        out[c] = np.arctan2(np.sqrt((tmp * tmp).sum(axis=0)), (a * b).sum(axis=0))
    return out


def reference_vertex_normals(v, faces, weighting: str = "area", *, return_mask: bool = False):
    """Unit vertex normals recomputed from positions (Eq. 6.1, table 6.1).

    The comparison baseline of :class:`TVariantNormals`: with ``weighting='area'``
    a vertex normal is the normalised sum of the unnormalised normals of its
    faces (Eq. 6.2), the same quantity the t-variant normals give exactly.

    Parameters
    ----------
    v : (N, 3) array-like of float
        Vertex positions.
    faces : (F, 3) array-like of int
        Counter-clockwise vertex indices.
    weighting : {'area', 'angle', 'equal', 'inverse-area'}
        How the unit face normals are weighted: by area, by the face's interior
        angle at the vertex, equally, or by the inverse area. Faces of zero
        area count zero in every scheme.
    return_mask : bool
        Also return where the normal is undefined.

    Returns
    -------
    normals : (N, 3) float64
        Unit normals; zero rows where the sum has zero length (all faces of the
        vertex have zero area, or the vertex is in no face): for area weights,
        not longer than ``tol.area * size**2`` with ``size`` the diagonal of the
        bounding box of ``v``; otherwise, the weighted mean of the unit face
        normals not longer than ``tol.length``.
    VertexNormals
        ``(normals, degenerate)`` instead, if ``return_mask``.

    Examples
    --------
    >>> v = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    >>> n = reference_vertex_normals(v, [[0, 2, 1], [0, 1, 3]])
    >>> n[0].round(4)
    array([ 0.    , -0.7071, -0.7071])
    """
    check_choice("weighting", weighting, WEIGHTINGS)
    v = _vertices(v, "v", copy=False)
    f = _faces(faces, len(v), copy=False)
    n_v = len(v)
    vt = np.ascontiguousarray(v.T)
    e1, e2 = _edges(vt, f)
    fn = _cross_rows(*e1, *e2, out=np.empty((3, len(f))))
    size = _size(vt)
    if weighting == "area":
        nt = _to_vertices(fn, f, n_v)
        thresh = tol.area * size * size
    else:
        area2 = np.sqrt((fn * fn).sum(axis=0))  # twice the area
        live = area2 > tol.area * size * size
        unit = fn / np.where(live, area2, 1.0)
        unit[:, ~live] = 0.0
        if weighting == "angle":
            w = _angle_weights(e1, e2)  # (3 corners, F)
        elif weighting == "equal":
            w = np.ones((3, len(f)))
        else:
            w = np.broadcast_to(1.0 / np.where(live, area2, 1.0), (3, len(f)))
        idx = f.T.ravel()  # corner-major, matching w.ravel()
        nt = np.empty((3, n_v))
        for c in range(3):
            nt[c] = np.bincount(idx, weights=(w * unit[c]).ravel(), minlength=n_v)
        # divided by the vertex's total weight, the sum is a mean of unit vectors,
        # whatever the units of the weights, and zero length is judged on that
        total = np.bincount(idx, weights=(w * live).ravel(), minlength=n_v)
        nt /= np.where(total > 0, total, 1.0)
        thresh = tol.length
    n, bad = _unit(nt, thresh * thresh)
    return VertexNormals(n, bad) if return_mask else n


# -- t-variant normals -------------------------------------------------------------
class TVariantNormals:
    """Exact normals of a mesh whose vertices move linearly from ``v0`` to ``v1``.

    Face normals are the t-variant cross product (Eq. 6.4); vertex normals are
    their sum over the faces of each vertex (area weighting, Eq. 6.2), a
    quadratic polynomial per vertex (Eq. 6.27; for a closed fan it reduces to
    Eq. 6.30 and 6.32). Summing the face polynomials per vertex gives these
    same coefficients for open and closed fans alike, so no fan needs to be
    ordered. Coefficients are computed once; each frame costs a Horner
    evaluation ``c0 + t (c1 + t c2)`` and a normalisation per vertex, in
    cache-sized blocks.

    Parameters
    ----------
    v0, v1 : (N, 3) array-like of float
        Vertices at t = 0 and t = 1; vertex ``i`` is at ``v0[i] + t (v1[i] - v0[i])``.
    faces : (F, 3) array-like of int
        Counter-clockwise vertex indices (the same for every t).
    dtype : {'float64', 'float32'}
        Precision of the stored coefficients and of the results. Coefficients
        are always computed in float64; float32 halves memory and time at about
        1e-7 relative error (about 1e-5 degrees on well-shaped meshes).

    Attributes
    ----------
    v0, v1 : (N, 3) float64
        Copies of the inputs.
    faces : (F, 3) int64
    dtype : numpy.dtype
    vertex_coefficients : (3, N, 3) of ``dtype``
        Constant, linear and quadratic coefficients of the vertex normals (a
        view of the stored component-major array).
    nbytes : int
        Memory held by the coefficients and thresholds (face coefficients are
        computed on the first call of :meth:`face` and counted from then on).

    Notes
    -----
    Times are any real numbers (the motion continues linearly outside [0, 1]);
    clamping, if wanted, is the caller's. A vertex counts as degenerate at
    ``t`` when its normal is not longer than ``tol.area * size**2`` (``size``:
    the diagonal of the bounding box of ``v0`` and ``v1``) or than the rounding
    error of its polynomial for ``t`` in [0, 1]; it then gets a zero row.

    Examples
    --------
    A unit square (two triangles) folds along its diagonal:

    >>> v0 = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]
    >>> v1 = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 1]]
    >>> tv = TVariantNormals(v0, v1, [[0, 1, 2], [0, 2, 3]])
    >>> tv.vertex(0.0)[3]
    array([0., 0., 1.])
    >>> tv.vertex(1.0)[3].round(4)
    array([ 0.5774, -0.5774,  0.5774])
    >>> tv.vertex([0.0, 0.5, 1.0]).shape
    (3, 4, 3)
    """

    def __init__(self, v0, v1, faces, dtype: str = "float64"):
        check_choice("dtype", np.dtype(dtype).name if _is_dtype(dtype) else dtype, DTYPES)
        self.v0 = _vertices(v0, "v0")
        self.v1 = _vertices(v1, "v1")
        if self.v1.shape != self.v0.shape:
            raise InvalidMeshError(f"v1: expected the shape of v0, {self.v0.shape}, got "
                                   f"{self.v1.shape}: the two meshes must have the same "
                                   "vertices")
        self.faces = _faces(faces, len(self.v0))
        self.dtype = np.dtype(dtype)
        self._face_coef = None
        n = len(self.v0)
        fc = _face_coefficients(self.v0, self.v1, self.faces)  # (3, 3, F)
        vc = _to_vertices(fc.reshape(9, -1), self.faces, n).reshape(3, 3, n)
        self._coef = vc.astype(self.dtype)  # (3 powers, 3 components, N)
        size = _size(np.ascontiguousarray(self.v0.T), np.ascontiguousarray(self.v1.T))
        scale = np.sqrt((vc * vc).sum(axis=1)).sum(axis=0)  # |c0| + |c1| + |c2|
        eps = float(np.finfo(self.dtype).eps)
        thresh = np.maximum(tol.area * size * size, _ROUNDING * eps * scale)
        self._thresh2 = (thresh * thresh).astype(self.dtype)

    @classmethod
    def from_morph(cls, m, dtype: str = "float64") -> TVariantNormals:
        """The t-variant normals of a mesh morph.

        Uses only ``m.source`` and ``m.target``, which must be the ``(N, 3)``
        vertex arrays of the morph at t = 0 and t = 1 (one row per vertex that
        ``m.faces`` indexes), and ``m.faces``. The normals are exact for a morph
        whose vertices move linearly between them. A morph whose ``source`` and
        ``target`` are its *input* meshes (a supermesh morph has more vertices
        than either) is refused with that advice: there, use
        ``TVariantNormals(m.at(0.0), m.at(1.0), m.faces)``.

        Parameters
        ----------
        m : MeshMorph or any object with ``source``, ``target`` and ``faces``
        dtype : {'float64', 'float32'}

        Raises
        ------
        InvalidMeshError
            If ``m`` lacks one of the attributes, or they do not fit together.

        Examples
        --------
        >>> from types import SimpleNamespace
        >>> m = SimpleNamespace(source=[[0, 0, 0], [1, 0, 0], [0, 1, 0]],
        ...                     target=[[0, 0, 0], [0, 1, 0], [-1, 0, 0]], faces=[[0, 1, 2]])
        >>> TVariantNormals.from_morph(m).vertex(0.5)[0]
        array([0., 0., 1.])
        """
        for name in ("source", "target", "faces"):
            if not hasattr(m, name):
                raise InvalidMeshError(f"from_morph: expected a mesh morph with source, target "
                                       f"and faces, got {type(m).__name__} without {name!r}")
        try:
            return cls(m.source, m.target, m.faces, dtype=dtype)
        except InvalidMeshError as err:
            raise InvalidMeshError(
                f"from_morph: {err} (m.source and m.target must be the morph's vertices at "
                "t = 0 and t = 1, one row per vertex of m.faces; if they are its input "
                "meshes, use TVariantNormals(m.at(0.0), m.at(1.0), m.faces))") from err

    # -- sizes ------------------------------------------------------------------
    @property
    def n_vertices(self) -> int:
        return len(self.v0)

    @property
    def n_faces(self) -> int:
        return len(self.faces)

    @property
    def vertex_coefficients(self) -> np.ndarray:
        return self._coef.transpose(0, 2, 1)

    @property
    def nbytes(self) -> int:
        total = self._coef.nbytes + self._thresh2.nbytes
        return total + (0 if self._face_coef is None else self._face_coef.nbytes)

    def __repr__(self) -> str:
        return (f"<TVariantNormals vertices={self.n_vertices} faces={self.n_faces} "
                f"dtype={self.dtype.name} coefficients={self.nbytes / 1e6:.1f} MB>")

    # -- evaluation -------------------------------------------------------------
    def at(self, t) -> np.ndarray:
        """Positions ``v0 + t (v1 - v0)``: (N, 3) float64, or (T, N, 3) for (T,) times."""
        ts = _times(t)
        d = self.v1 - self.v0
        if ts.ndim == 0:
            return self.v0 + float(ts) * d
        return self.v0[None] + ts[:, None, None] * d[None]

    def face(self, t) -> np.ndarray:
        """Exact unnormalised face normals (length: twice the area).

        Parameters
        ----------
        t : float or (T,) array-like of float

        Returns
        -------
        (F, 3) or (T, F, 3) of ``dtype``
            Zero where a face has zero area at ``t`` (up to rounding).

        Examples
        --------
        >>> tv = TVariantNormals([[0, 0, 0], [1, 0, 0], [0, 1, 0]],
        ...                      [[0, 0, 0], [1, 0, 0], [0, -1, 0]], [[0, 1, 2]])
        >>> tv.face([0.0, 0.5, 1.0])[:, 0]
        array([[ 0.,  0.,  1.],
               [ 0.,  0.,  0.],
               [ 0.,  0., -1.]])
        """
        ts = _times(t)
        if self._face_coef is None:
            self._face_coef = _face_coefficients(self.v0, self.v1, self.faces).astype(self.dtype)
        return self._evaluate(self._face_coef, ts, None)[0]

    def vertex(self, t, *, return_mask: bool = False):
        """Exact unit area-weighted vertex normals.

        Parameters
        ----------
        t : float or (T,) array-like of float
        return_mask : bool
            Also return where the normal is undefined.

        Returns
        -------
        normals : (N, 3) or (T, N, 3) of ``dtype``
            Unit normals; zero rows for degenerate vertices (all faces of zero
            area at ``t``, or no face at all).
        VertexNormals
            ``(normals, degenerate)``, with ``degenerate`` of shape (N,) or
            (T, N), if ``return_mask``.

        Examples
        --------
        >>> tv = TVariantNormals([[0, 0, 0], [1, 0, 0], [0, 1, 0]],
        ...                      [[0, 0, 0], [1, 0, 0], [0, -1, 0]], [[0, 1, 2]])
        >>> n, bad = tv.vertex(0.5, return_mask=True)
        >>> n[0], bad
        (array([0., 0., 0.]), array([ True,  True,  True]))
        """
        ts = _times(t)
        n, bad = self._evaluate(self._coef, ts, self._thresh2)
        return VertexNormals(n, bad) if return_mask else n

    def degenerate(self, t) -> np.ndarray:
        """Where the vertex normal is undefined at ``t``: (N,) or (T, N) bool."""
        return self.vertex(t, return_mask=True).degenerate

    def corrected(self, exact0, exact1):
        """Vertex normals corrected towards given normals at t = 0 and 1 (6.5).

        Parameters
        ----------
        exact0, exact1 : (N, 3) array-like of float
            The wanted normals at t = 0 and t = 1 (e.g. from the face mapping of
            a supermesh, or another weighting scheme).

        Returns
        -------
        CorrectedNormals
            ``vertex(t)`` rotates these t-variant normals by the quaternion
            correction; it gives the directions of the wanted normals at t = 0
            and t = 1.

        Examples
        --------
        >>> v0 = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
        >>> tv = TVariantNormals(v0, v0, [[0, 1, 2]])
        >>> c = tv.corrected([[1, 0, 0]] * 3, [[0, 1, 0]] * 3)   # the face's normal is +z
        >>> c.vertex(0.0)[0].round(12), c.vertex(1.0)[0].round(12)
        (array([1., 0., 0.]), array([0., 1., 0.]))
        >>> c.vertex(0.5)[0].round(4)   # halfway between the two corrections
        array([0.6667, 0.6667, 0.3333])
        """
        from .normal_interpolation import CorrectedNormals

        return CorrectedNormals(self, exact0, exact1)

    def _evaluate(self, coef, ts, thresh2):
        """Horner ``c0 + t (c1 + t c2)`` on (3, 3, M) coefficients, block by block.

        Returns ``(values, degenerate)``: unit rows and the mask if ``thresh2``
        is given, otherwise the raw polynomial and None.
        """
        m = coef.shape[2]
        flat = ts.ravel()
        out = np.empty((len(flat), m, 3), dtype=self.dtype)
        bad = None if thresh2 is None else np.empty((len(flat), m), dtype=bool)
        b = max(min(_BLOCK, m), 1)
        tmp = np.empty((3, b), dtype=self.dtype)
        q = np.empty(b, dtype=self.dtype)
        w = np.empty(b, dtype=self.dtype)
        c0, c1, c2 = coef
        for k, tk in enumerate(flat):
            tk = self.dtype.type(tk)
            for s in range(0, m, b):
                e = min(s + b, m)
                o = tmp[:, :e - s]
                np.multiply(c2[:, s:e], tk, out=o)
                o += c1[:, s:e]
                o *= tk
                o += c0[:, s:e]
                if thresh2 is None:
                    np.copyto(out[k, s:e].T, o)
                else:
                    _unit_block(o, thresh2[s:e], out[k, s:e], bad[k, s:e], q[:e - s],
                                w[:e - s])
        if ts.ndim == 0:
            return out[0], (None if bad is None else bad[0])
        return out, bad


def _is_dtype(x) -> bool:
    try:
        np.dtype(x)
    except TypeError:
        return False
    return True
