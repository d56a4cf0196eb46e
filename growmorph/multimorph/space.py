"""``ShapeSpace``: the affine morphing space of isomorphic shapes (thesis 5.3).

The space holds ``K`` basis shapes of ``N`` vertices in ``D`` dimensions
(rings ``D = 2``, meshes ``D = 3`` with one face array). It combines them
(affine, convex or linear combinations, morphing vectors from a zero-element
shape), measures them (morph dot product, norm, distance), projects shapes
onto the span of basis shapes (the Gram system) and offers the thesis's
controls: barycentric picks, Meyer's polygon coordinates and Bezier curves.
"""

from typing import NamedTuple

import numpy as np
import shapely
from scipy.linalg import qr, solve_triangular

from ..errors import InvalidOptionError, InvalidShapeError
from . import controls
from .analysis import pca
from .correspondence import RingLayout, _whole, common_resampling, conform
from .curves import CurveMorph, bernstein, rational_bernstein
from .inner_product import (
    DEPENDENCE,
    independent_indices,
    morph_distance,
    morph_dot,
    morph_norm,
)

__all__ = ["Projection", "ShapeSpace"]


class Projection(NamedTuple):
    """The orthogonal projection of a shape onto the span of basis shapes.

    Attributes
    ----------
    weights : (K,) or (n, K) float64
        Affine weights over all the space's shapes (zero off the basis), summing to one.
    shape : (N, D) or (n, N, D) float64
        The projected shape ``S'`` (thesis 5.3.4, step 7).
    error : float64 or (n,) float64
        The distance ``|S - S'|``: zero when the shape lies in the span.
    basis : (m,) int64
        The shapes spanning the subspace, after dropping dependent ones.
    """

    weights: np.ndarray
    shape: np.ndarray
    error: np.ndarray
    basis: np.ndarray


def _is_mesh(item) -> bool:
    if hasattr(item, "vertices") and hasattr(item, "faces"):
        return True
    return isinstance(item, tuple) and len(item) == 2 and np.ndim(item[0]) == 2


def _mesh_arrays(item, k):
    v, f = (item.vertices, item.faces) if hasattr(item, "faces") else item
    try:
        v = np.array(v, dtype=np.float64)
        f = np.array(f, dtype=np.int64)
    except (TypeError, ValueError) as err:
        raise InvalidShapeError(f"mesh {k}: expected (V, 3) vertices and (F, 3) faces") from err
    if v.ndim != 2 or v.shape[1] != 3 or f.ndim != 2 or f.shape[1] != 3:
        raise InvalidShapeError(
            f"mesh {k}: expected (V, 3) vertices and (F, 3) faces, got {v.shape} and {f.shape}")
    return v, f


class ShapeSpace:
    """An affine space spanned by isomorphic basis shapes.

    Parameters
    ----------
    shapes : sequence of shapes, or (K, N, D) array-like
        Rings (``(N_k, 2)`` array-like, shapely ``Polygon``/``MultiPolygon``,
        holes and pieces too), meshes (``(V, F)`` tuples or objects with
        ``vertices`` and ``faces``, such as ``trimesh.Trimesh``), or an
        already isomorphic stack (any ``D``), or an object holding one as
        ``frames`` (K, N, 3) with ``faces`` (a supermesh of several meshes,
        on which every input is a frame).
    vertices : int, optional
        For 2D shapes: resample every shape to this many corresponding
        vertices (:func:`~growmorph.multimorph.correspondence.common_resampling`).
        Without it, shapes with equal vertex counts are taken as they are
        (vertex ``i`` of one corresponds to vertex ``i`` of all, in the
        caller's order), and 2D shapes of different counts are resampled to
        the largest count.
    faces : (F, 3) array-like, optional
        The common faces of a ``(K, N, 3)`` stack of mesh vertices.
    tolerance : float
        Linear dependence threshold (:func:`independent_indices`).

    Attributes
    ----------
    shapes : (K, N, D) float64
        The isomorphic basis shapes (read-only).
    faces : (F, 3) int64 or None
    layout : RingLayout or None
        Where the rings are, for 2D shapes.
    basis : (m,) int64
        Indices of affinely independent shapes chosen in order from the set
        (shape 0 is the zero element and always kept): the default subspace of
        :meth:`project`.

    Examples
    --------
    >>> S = ShapeSpace([[[0, 0], [1, 0], [0, 1]], [[0, 0], [2, 0], [0, 2]]])
    >>> S.combine([0.5, 0.5]).tolist()
    [[0.0, 0.0], [1.5, 0.0], [0.0, 1.5]]
    >>> S.project([[0, 0], [1.25, 0], [0, 1.25]]).round(12).tolist()
    [0.75, 0.25]
    """

    def __init__(self, shapes, vertices: int | None = None, faces=None,
                 tolerance: float = DEPENDENCE):
        self.faces = None
        self.layout = None
        if hasattr(shapes, "faces") and isinstance(getattr(shapes, "frames", None), np.ndarray):
            shapes, faces = shapes.frames, shapes.faces  # a multi-mesh supermesh's frames
        if isinstance(shapes, ShapeSpace):
            source = shapes
            stack = np.array(source.shapes)
            self.faces, self.layout = source.faces, source.layout
        else:
            stack = self._stack(shapes, vertices, faces)
        if not np.isfinite(stack).all():
            raise InvalidShapeError("shapes: expected finite coordinates")
        stack.flags.writeable = False
        self.shapes = stack
        self.tolerance = tolerance
        vectors = stack[1:] - stack[0]
        self.basis = np.concatenate([[0], 1 + independent_indices(vectors, tolerance)])
        self._projectors = {}

    # -- construction -------------------------------------------------------------------
    def _stack(self, shapes, vertices, faces):
        items = list(shapes) if not isinstance(shapes, np.ndarray) else shapes
        if len(items) == 0:
            raise InvalidShapeError("shapes: expected at least one shape, got none")
        if not isinstance(items, np.ndarray) and any(_is_mesh(s) for s in items):
            if vertices is not None:
                raise InvalidOptionError("vertices: meshes are not resampled; make them "
                                         "isomorphic first (ShapeSpace.from_morph)")
            return self._meshes(items)
        if isinstance(items, np.ndarray) or not any(isinstance(s, shapely.Geometry)
                                                    for s in items):
            try:
                arrays = [np.array(s, dtype=np.float64) for s in items]
            except (TypeError, ValueError) as err:
                raise InvalidShapeError("shapes: expected arrays of (N, D) coordinates") from err
            for k, a in enumerate(arrays):
                if a.ndim != 2 or a.shape[0] < 1:
                    raise InvalidShapeError(
                        f"shape {k}: expected an (N, D) array of vertices, got shape {a.shape}")
            same = len({a.shape for a in arrays}) == 1
            dim = arrays[0].shape[1]
            if same and vertices is None:
                stack = np.stack(arrays)
                if faces is not None:
                    self.faces = self._faces(faces, stack.shape[1])
                elif dim == 2:
                    n = stack.shape[1]
                    self.layout = RingLayout(((0, n),), ("exterior",), (0,))
                return stack
            if any(a.shape[1] != 2 for a in arrays):
                raise InvalidShapeError(
                    "shapes: only 2D rings can be resampled to a common vertex count; got "
                    f"shapes {sorted({a.shape for a in arrays})}")
            items = arrays
        if faces is not None:
            raise InvalidOptionError("faces: only for a (K, N, 3) stack of mesh vertices")
        if vertices is None:
            # the largest count; a polygon's rings are closed, so each repeats one vertex
            vertices = max(shapely.get_num_coordinates(s) - _ring_count(s)
                           if isinstance(s, shapely.Geometry) else len(s) for s in items)
            vertices = max(_whole(vertices, "vertices"), 3)
        stack, self.layout = common_resampling(items, vertices)
        return stack

    def _faces(self, faces, n):
        f = np.array(faces, dtype=np.int64)
        if f.ndim != 2 or f.shape[1] != 3 or (f.size and (f.min() < 0 or f.max() >= n)):
            raise InvalidShapeError(
                f"faces: expected (F, 3) indices of the {n} vertices, got shape {f.shape}")
        return f

    def _meshes(self, items):
        arrays = [_mesh_arrays(s, k) for k, s in enumerate(items)]
        v0, f0 = arrays[0]
        for k, (v, f) in enumerate(arrays[1:], 1):
            if v.shape != v0.shape or not np.array_equal(f, f0):
                raise InvalidShapeError(
                    f"mesh {k}: its vertices {v.shape} or faces differ from mesh 0's "
                    f"({v0.shape}); the shapes must share one connectivity: make two meshes "
                    "isomorphic with mesh3d.morph(a, b) and take ShapeSpace.from_morph")
        self.faces = self._faces(f0, len(v0))
        return np.stack([v for v, _ in arrays])

    @classmethod
    def from_morph(cls, morph, times=5, tolerance: float = DEPENDENCE) -> "ShapeSpace":
        """The frames of one morph as basis shapes: they are isomorphic by construction.

        Parameters
        ----------
        morph : growmorph.Morph
            Any method (a baseline's pairing, core-increment's vertex paths, a
            mesh morph: its faces are kept).
        times : int or (T,) array-like
            Passed to ``morph.frames``.
        """
        frames = np.asarray(morph.frames(times), dtype=np.float64)
        space = cls(frames, faces=getattr(morph, "faces", None), tolerance=tolerance)
        if frames.shape[2] == 2:
            kinds = tuple("exterior" if _ring_area(frames[0, lo:hi]) >= 0 else "hole"
                          for lo, hi in morph.rings)
            space.layout = RingLayout(tuple(morph.rings), kinds, ())
        return space

    def subspace(self, indices) -> "ShapeSpace":
        """A space of some of the shapes (by index, in that order), with the same layout."""
        idx = self._indices(indices, "indices")
        sub = ShapeSpace(self.shapes[idx], faces=self.faces, tolerance=self.tolerance)
        sub.layout = self.layout
        return sub

    # -- basic facts --------------------------------------------------------------------
    def __len__(self) -> int:
        return len(self.shapes)

    def __repr__(self) -> str:
        k, n, d = self.shapes.shape
        kind = "meshes" if self.faces is not None else "rings" if d == 2 else "shapes"
        return f"<ShapeSpace of {k} {kind}, {n} vertices in {d}D, dimension {self.dimension}>"

    @property
    def dimension(self) -> int:
        """The dimension of the affine hull (independent shapes minus one)."""
        return len(self.basis) - 1

    @property
    def is_independent(self) -> bool:
        """Whether no shape is an affine combination of the others (a regular Gram matrix)."""
        return len(self.basis) == len(self.shapes)

    @property
    def rings(self) -> tuple | None:
        """``(start, stop)`` slices of the rings of 2D shapes (as :attr:`growmorph.Morph.rings`)."""
        return None if self.layout is None else self.layout.rings

    @property
    def mean(self) -> np.ndarray:
        """The centroid of the basis shapes (equal weights)."""
        return self.shapes.mean(axis=0)

    def _shape(self, shape, name="shape"):
        """A shape of this space as an ``(N, D)`` or ``(n, N, D)`` array (2D ones conformed)."""
        if isinstance(shape, shapely.Geometry):
            return self.conform(shape)
        s = np.asarray(shape, dtype=np.float64)
        if s.shape[-2:] == self.shapes.shape[1:]:
            return s
        if s.ndim == 2 and s.shape[1] == 2 and self.layout is not None:
            return self.conform(s)
        raise InvalidShapeError(
            f"{name}: expected an (N, D) = {self.shapes.shape[1:]} shape of this space, got "
            f"shape {s.shape}")

    def conform(self, shape) -> np.ndarray:
        """A new 2D shape resampled into this space, its rings' starts aligned with the mean."""
        if self.layout is None:
            raise InvalidShapeError("conform: only 2D shapes of a space of rings can be resampled")
        return conform(shape, self.layout, self.mean)

    # -- combinations (5.3.1-5.3.2) ------------------------------------------------------
    def _weights(self, w, count=None, name="w"):
        count = len(self.shapes) if count is None else count
        a = np.asarray(w, dtype=np.float64)
        if a.ndim not in (1, 2) or a.shape[-1] != count or not np.isfinite(a).all():
            raise InvalidOptionError(
                f"{name}: expected ({count},) or (n, {count}) finite weights, got shape {a.shape}")
        return a

    def combine(self, w, out=None) -> np.ndarray:
        """The combination ``sum_i w_i S_i`` of the basis shapes (Eq. 5.1).

        Affine when the weights sum to one (convex when also non-negative);
        otherwise linear: the affine shape of the normalised weights scaled by
        ``sum(w)`` about the origin (thesis 5.5.1, Eq. 5.8).

        Parameters
        ----------
        w : (K,) or (n, K) array-like
        out : (n, N, D) float64 array, optional
            Written in place (one matrix product, no temporaries).

        Returns
        -------
        (N, D) or (n, N, D) float64
        """
        a = self._weights(w)
        k, n, d = self.shapes.shape
        flat = self.shapes.reshape(k, n * d)
        if out is not None:
            np.matmul(a, flat, out=out.reshape(a.shape[:-1] + (n * d,)))
            return out
        return (a @ flat).reshape(a.shape[:-1] + (n, d))

    def vectors(self, zero: int = 0) -> np.ndarray:
        """The basis morphing vectors ``v_j = S_j - S_zero``, ``j != zero`` in order (Eq. 5.3)."""
        z = self._index(zero, "zero")
        return np.delete(self.shapes, z, axis=0) - self.shapes[z]

    def add_vectors(self, w, zero: int = 0) -> np.ndarray:
        """``S_zero + sum_j w_j v_j``: a linear combination of morphing vectors (Eq. 5.4).

        Parameters
        ----------
        w : (K - 1,) or (n, K - 1) array-like
            One weight per shape other than ``zero``, in order; any sum (all
            zero gives the neutral shape; weights in [0, 1] stay inside the
            classical morphs' range).
        zero : int
            The zero-element (neutral) shape.
        """
        z = self._index(zero, "zero")
        a = self._weights(w, len(self.shapes) - 1)
        full = np.insert(a, z, 1.0 - a.sum(axis=-1), axis=-1)  # the same affine combination
        return self.combine(full)

    def _index(self, i, name):
        if isinstance(i, bool) or not isinstance(i, (int, np.integer)) or not (
                -len(self.shapes) <= i < len(self.shapes)):
            raise InvalidOptionError(
                f"{name}: expected a shape index in 0..{len(self.shapes) - 1}, got {i!r}")
        return int(i) % len(self.shapes)

    def _indices(self, idx, name):
        out = [self._index(i, name) for i in idx]
        if not out:
            raise InvalidOptionError(f"{name}: expected at least one shape index")
        return np.asarray(out, dtype=np.int64)

    # -- measures (5.3.3) ----------------------------------------------------------------
    @staticmethod
    def dot(u, v) -> np.ndarray:
        """The morph dot product of morphing vectors (:func:`morph_dot`)."""
        return morph_dot(u, v)

    @staticmethod
    def norm(v) -> np.ndarray:
        """The norm of a morphing vector (:func:`morph_norm`)."""
        return morph_norm(v)

    def distance(self, a, b) -> np.ndarray:
        """The distance ``|b - a|`` of two shapes of the space (:func:`morph_distance`)."""
        return morph_distance(self._shape(a, "a"), self._shape(b, "b"))

    # -- projection (5.3.4, 5.5.3) --------------------------------------------------------
    def independent(self, indices=None) -> np.ndarray:
        """A linearly independent subset of ``indices`` (default all), chosen in order.

        The first index is the zero element; a later shape is dropped when its
        morphing vector lies in the span of those kept (the thesis's step 5,
        with the dropped shape chosen as the later one).
        """
        idx = np.arange(len(self.shapes)) if indices is None else self._indices(indices, "basis")
        idx = np.asarray(list(dict.fromkeys(idx.tolist())), dtype=np.int64)
        vectors = self.shapes[idx[1:]] - self.shapes[idx[0]]
        return np.concatenate([idx[:1], idx[1:][independent_indices(vectors, self.tolerance)]])

    def _projector(self, basis):
        key = tuple(basis.tolist())
        if key not in self._projectors:
            k, n, d = self.shapes.shape
            g = (self.shapes[basis[1:]] - self.shapes[basis[0]]).reshape(len(basis) - 1, n * d)
            if len(g):
                # The Gram system G lambda = (g_i, v) solved through g^T = Q R: the same
                # solution, as accurate as the vectors (G's condition number is the square)
                q, r = qr(g.T, mode="economic")
                p = solve_triangular(r, q.T)
            else:
                p = np.zeros((0, n * d))
            self._projectors[key] = p
        return self._projectors[key]

    def projection(self, shape, basis=None) -> Projection:
        """The orthogonal projection of a shape onto the span of basis shapes (thesis 5.3.4).

        Parameters
        ----------
        shape : (N, D) or (n, N, D) array-like
            A shape of this space; a 2D ring of another count (or a shapely
            polygon) is first resampled into it (:meth:`conform`).
        basis : sequence of int, optional
            The shapes spanning the subspace, the first as the zero element
            (default :attr:`basis`: all, less the dependent ones). Dependent
            shapes among them are dropped (they get weight 0).

        Returns
        -------
        Projection
        """
        b = self.basis if basis is None else self.independent(basis)
        s = self._shape(shape)
        k, n, d = self.shapes.shape
        zero = self.shapes[b[0]]
        v = (s - zero).reshape(s.shape[:-2] + (n * d,))
        lam = v @ self._projector(b).T
        w = np.zeros(s.shape[:-2] + (k,))
        w[..., b[1:]] = lam
        w[..., b[0]] = 1.0 - lam.sum(axis=-1)
        projected = self.combine(w)
        return Projection(w, projected, morph_distance(s, projected), b)

    def project(self, shape, basis=None) -> np.ndarray:
        """Affine weights ``(K,)`` or ``(n, K)`` of the orthogonal projection (see projection)."""
        return self.projection(shape, basis).weights

    def error(self, shape, basis=None) -> np.ndarray:
        """The projection error ``|S - S'|``: how far a shape is from the subspace."""
        return self.projection(shape, basis).error

    # -- controls (5.4) ------------------------------------------------------------------
    def _spread(self, local, corners):
        """Weights of the listed shapes spread over all K (a repeated shape adds up)."""
        w = np.zeros(local.shape[:-1] + (len(self.shapes),))
        for j, c in enumerate(corners):
            w[..., c] += local[..., j]
        return w

    def triangle_weights(self, point, corners=(0, 1, 2), triangle=controls.UNIT_TRIANGLE,
                         extrapolate: bool = True) -> np.ndarray:
        """Weights ``(K,)`` of a point picked in a triangle whose corners carry three shapes.

        Parameters
        ----------
        point : (2,) or (n, 2) array-like
        corners : (int, int, int)
            The shapes at the triangle's corners, in its order.
        triangle : (3, 2) array-like
        extrapolate : bool
            Outside the triangle, extrapolate (negative weights, thesis 5.5.1)
            or use the nearest point of the triangle.
        """
        c = self._indices(corners, "corners")
        if len(c) != 3:
            raise InvalidOptionError(f"corners: expected three shape indices, got {corners!r}")
        local = controls.triangle_coordinates(point, triangle)
        if not extrapolate:
            local = _clamped(point, triangle, local)
        return self._spread(local, c)

    def barycentric(self, point, corners=(0, 1, 2), triangle=controls.UNIT_TRIANGLE,
                    extrapolate: bool = True) -> np.ndarray:
        """The shape at a point of a triangle of three basis shapes (thesis 5.4.1).

        A corner gives its shape exactly, an edge the morph of its two
        shapes, the inside a mixture of all three (:meth:`triangle_weights`).
        """
        return self.combine(self.triangle_weights(point, corners, triangle, extrapolate))

    def meyer_weights(self, point, corners=None, polygon=None) -> np.ndarray:
        """Weights ``(K,)`` of a point in a convex polygon whose corners carry shapes.

        ``corners`` default to all shapes in order, ``polygon`` to a regular
        polygon (:func:`~growmorph.multimorph.controls.regular_polygon`). See
        :func:`~growmorph.multimorph.controls.polygon_coordinates` for the
        limitation: inside, every corner's shape takes part.
        """
        c = np.arange(len(self.shapes)) if corners is None else self._indices(corners, "corners")
        poly = controls.regular_polygon(len(c)) if polygon is None else polygon
        if len(np.asarray(poly)) != len(c):
            raise InvalidOptionError(
                f"polygon: expected {len(c)} corners (one per shape), got {len(np.asarray(poly))}")
        return self._spread(controls.polygon_coordinates(point, poly), c)

    def meyer(self, point, corners=None, polygon=None) -> np.ndarray:
        """The shape at a point of a convex polygon of basis shapes (:meth:`meyer_weights`)."""
        return self.combine(self.meyer_weights(point, corners, polygon))

    def bezier_weights(self, t, order=None, weights=None) -> np.ndarray:
        """Bernstein (or rational) weights ``(K,)`` / ``(T, K)`` of control shapes ``order``.

        ``order`` lists control shapes by index (default all in order); a repeated
        index raises that shape's multiplicity, so the curve comes closer to it
        (thesis Figure 5.3c). ``weights`` (one per control) make the curve rational.
        """
        c = np.arange(len(self.shapes)) if order is None else self._indices(order, "order")
        local = bernstein(len(c), t) if weights is None else rational_bernstein(weights, t)
        if local.shape[-1] != len(c):
            raise InvalidOptionError(
                f"weights: expected {len(c)} weights (one per control shape), "
                f"got {local.shape[-1]}")
        return self._spread(local, c)

    def bezier(self, t, order=None, weights=None) -> np.ndarray:
        """The Bezier curve through the control shapes at ``t`` (Bernstein form, thesis 5.4.2).

        It interpolates the first and the last control shape and is pulled
        towards the others. Returns ``(N, D)`` or ``(T, N, D)``.
        """
        return self.combine(self.bezier_weights(t, order, weights))

    def bezier_morph(self, order=None, weights=None) -> CurveMorph:
        """The Bezier curve as a :class:`growmorph.Morph` (for SVG and GIF export)."""
        if order is not None:
            self._indices(order, "order")
        self.bezier_weights(0.0, order, weights)  # checks the options once, now
        method = "bezier" if weights is None else "rational-bezier"
        return CurveMorph(self, lambda ts: self.bezier_weights(ts, order, weights), method)

    def curve(self, weights_of, method: str = "curve") -> CurveMorph:
        """Any path ``t -> weights (K,)`` through the space as a Morph (vectorised over t)."""
        return CurveMorph(self, weights_of, method)

    # -- analysis --------------------------------------------------------------------------
    def pca(self):
        """Principal components of the basis shapes (:func:`growmorph.multimorph.pca`)."""
        return pca(self.shapes, self.tolerance)


def _ring_count(geometry) -> int:
    polys = getattr(geometry, "geoms", [geometry])
    return sum(1 + len(p.interiors) for p in polys)


def _ring_area(ring):
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def _clamped(point, triangle, local):
    """Coordinates of the nearest point of the triangle, for points outside it."""
    p = np.atleast_2d(np.asarray(point, dtype=np.float64))
    lam = np.atleast_2d(local).copy()
    tri = np.asarray(triangle, dtype=np.float64)
    for i in np.flatnonzero((lam < 0).any(axis=1)):
        best = None
        for a, b in ((0, 1), (1, 2), (2, 0)):
            e = tri[b] - tri[a]
            s = float(np.clip((p[i] - tri[a]) @ e / (e @ e), 0.0, 1.0))
            q = tri[a] + s * e
            dist = float(np.hypot(*(p[i] - q)))
            if best is None or dist < best[0]:
                row = np.zeros(3)
                row[a], row[b] = 1.0 - s, s
                best = (dist, row)
        lam[i] = best[1]
    return lam.reshape(np.shape(local))
