"""The mesh morph: a supermesh whose vertices move from the source to the target.

:func:`morph` merges the two disc meshes' topologies (:func:`mesh3d.overlay.supermesh`)
and moves every supermesh vertex on a straight line from its place on the
source surface (t = 0) to its place on the target surface (t = 1): a
:class:`growmorph.morphs.PathMorph` with two-knot paths, whose topology is the
supermesh's face array. Attributes are carried by the face maps (thesis 4.3):
per-face values of a source face go to the supermesh faces in it, per-corner
(or per-vertex) values by barycentric coordinates of the corners in it.
"""

import numpy as np

from growmorph.errors import InvalidOptionError
from growmorph.morphs import PathMorph
from growmorph.paths import VertexPaths

from .overlay import Supermesh, supermesh
from .vertex_snapping import DEFAULT_FRACTION

__all__ = ["MeshMorph", "morph"]


class MeshMorph(PathMorph):
    """A morph of triangle meshes sharing one supermesh topology.

    Parameters
    ----------
    sm : Supermesh
    source, target : (N, 3) float64
        The input vertices (``source_faces``/``target_faces`` their faces).
    source_faces, target_faces : (F, 3) int64
    face_attributes, corner_attributes : dict, optional
        ``{name: (at_source, at_target)}`` already on the supermesh:
        ``(M, ...)`` per face, ``(M, 3, ...)`` per corner.

    Attributes
    ----------
    faces : (M, 3) int64
        The supermesh's faces (also :attr:`topology`).
    supermesh : Supermesh
    meta : dict
        ``source_face``, ``target_face`` (M,) int64: the face maps;
        ``uv`` (N, 2): the vertices in the parametric domain; ``offset``,
        ``n_crossings``, ``n_snapped``, ``source_vertex``, ``target_vertex``.
    """

    def __init__(self, sm: Supermesh, source, target, source_faces, target_faces,
                 face_attributes=None, corner_attributes=None):
        n = len(sm.uv)
        paths = VertexPaths(np.tile([0.0, 1.0], (n, 1)),
                            np.stack([sm.source_points, sm.target_points], axis=1))
        meta = {"source_face": sm.source_face, "target_face": sm.target_face, "uv": sm.uv,
                "offset": sm.offset, "n_crossings": sm.n_crossings, "n_snapped": sm.n_snapped,
                "source_vertex": sm.source_vertex, "target_vertex": sm.target_vertex}
        super().__init__(source, target, paths, "topology-merging", "linear", meta)
        self.supermesh = sm
        self.faces = sm.faces
        self.source_faces = source_faces
        self.target_faces = target_faces
        self.face_attributes = dict(face_attributes or {})
        self.corner_attributes = dict(corner_attributes or {})
        self._normals = None  # t-variant normals, made on first use

    @property
    def topology(self) -> np.ndarray:
        return self.faces

    def first_contact(self):
        """The first time the deforming mesh touches itself, or None.

        Continuous collision detection of the linearly moving triangles
        (:func:`mesh3d.ccd.first_contact`; faces sharing a vertex are not
        tested against each other). Returns ``Contact(time, faces)``.
        """
        from .ccd import first_contact

        # source/target are the input meshes; the supermesh's own ends move linearly
        return first_contact(self.at(0.0), self.at(1.0), self.faces)

    def normals(self, t, *, return_mask: bool = False):
        """Unit area-weighted vertex normals at ``t``, exact for the linear motion.

        t-variant normals (thesis 6.2-6.4, :class:`mesh3d.normals.TVariantNormals`):
        the coefficients are computed once, each frame is a polynomial
        evaluation. ``(N, 3)`` for a scalar ``t``, ``(T, N, 3)`` for several;
        zero rows where every face of a vertex has zero area at ``t`` (with
        ``return_mask``, ``(normals, degenerate)``).
        """
        if self._normals is None:
            from .normals import TVariantNormals

            self._normals = TVariantNormals(self.at(0.0), self.at(1.0), self.faces)
        return self._normals.vertex(self._times(t), return_mask=return_mask)  # clamped as at(t)

    def attributes(self, t) -> dict:
        """Attributes of the supermesh at time ``t`` (thesis eq. 3.5).

        Float attributes are interpolated linearly, ``(1 - t) D0 + t D1``.
        Integer, boolean and other attributes (material ids) cannot be
        averaged: they switch from the source's value to the target's at
        ``t = 0.5``.

        Parameters
        ----------
        t : float
            Clamped to [0, 1].

        Returns
        -------
        dict
            ``{name: (M, ...) per face or (M, 3, ...) per corner}``.
        """
        t = float(np.clip(self._times(t), 0.0, 1.0))
        out = {}
        for table in (self.face_attributes, self.corner_attributes):
            for name, (a, b) in table.items():
                if np.issubdtype(a.dtype, np.floating) and np.issubdtype(b.dtype, np.floating):
                    out[name] = (1.0 - t) * a + t * b
                else:
                    out[name] = (a if t < 0.5 else b).copy()
        return out

    def _repr_svg_(self):  # the 2D filmstrip does not apply; Jupyter falls back to the PNG
        return None

    def _repr_png_(self):
        from .io import render_filmstrip

        return render_filmstrip(self, None, n=4)


def _as_face(values, n_faces, name):
    v = np.asarray(values)
    if v.shape[:1] != (n_faces,):
        raise InvalidOptionError(f"face attribute {name!r}: expected ({n_faces}, ...) values, "
                                 f"got shape {v.shape}")
    return v


def _as_corner(values, faces, n_vertices, name):
    """(F, 3, ...) per corner from per-vertex (N, ...) or per-corner (F, 3, ...) values."""
    v = np.asarray(values, dtype=np.float64)
    per_corner = v.ndim >= 2 and v.shape[:2] == (len(faces), 3)
    if v.shape[:1] == (n_vertices,) and not (per_corner and v.ndim >= 3):
        return v[faces]  # per vertex; an (N, 3) array with N == F counts as per vertex
    if per_corner:
        return v
    raise InvalidOptionError(f"corner attribute {name!r}: expected ({n_vertices}, ...) per vertex "
                             f"or ({len(faces)}, 3, ...) per corner, got shape {v.shape}")


def _trimesh_colors(mesh):
    """Per-corner RGBA in [0, 1] of a trimesh with face or vertex colours, or None."""
    visual = getattr(mesh, "visual", None)
    kind = getattr(visual, "kind", None)
    if kind == "vertex":
        return np.asarray(visual.vertex_colors, np.float64)[np.asarray(mesh.faces)] / 255.0
    if kind == "face":
        fc = np.asarray(visual.face_colors, np.float64) / 255.0
        return np.repeat(fc[:, None, :], 3, axis=1)
    return None


def morph(source, target, anchor=None, *, weights="mean-value", snap=DEFAULT_FRACTION,
          face_attributes=None, corner_attributes=None, pn_triangles=False, flip_edges=False,
          feature_angle=None, approximate="target") -> MeshMorph:
    """Morph one disc mesh into another by topology merging (thesis chapter 4).

    Parameters
    ----------
    source, target : trimesh.Trimesh or (V, F) pair
        Disc meshes. Face or vertex colours of two ``trimesh.Trimesh``
        inputs become the corner attribute ``'color'`` (RGBA in [0, 1]).
    anchor : (int, int), optional
        A source and a target boundary vertex that must meet.
    weights : {'mean-value', 'tutte', 'harmonic'}
        Of the parametrisations.
    snap : float
        On by default (0.5): interior target vertices closer in the
        parametric domain than ``snap`` times the shortest edge at either
        vertex are moved onto the source vertex, so the two become one
        shared vertex and the nearly parallel edges around it stop crossing
        (:mod:`mesh3d.vertex_snapping`). Only the correspondence moves, not
        the surfaces: the tiling stays exact and no parametric triangle
        flips (a snap that would flip one, or shrink it below a quarter of
        its area, is refused). It lowers the face count (4.93x -> 3.10x the
        inputs' faces on the benchmark's 13k-face terrain pair). 0: off, the
        overlay of the two parametrisations as they are.
    face_attributes : dict, optional
        ``{name: (source_values (Fa, ...), target_values (Fb, ...))}``:
        discrete per-face attributes (material ids, face colours).
    corner_attributes : dict, optional
        ``{name: (source_values, target_values)}`` per vertex ``(N, ...)`` or
        per corner ``(F, 3, ...)``: colours, texture coordinates, normals.
    pn_triangles : bool
        Place the supermesh vertices on the PN triangles (curved cubic
        patches) of their input faces, built from the inputs' vertex normals,
        instead of on the flat faces (thesis 4.4.1,
        :mod:`mesh3d.pn_triangles`). Input vertices stay where they are.
    flip_edges : bool
        Flip auxiliary edges (never an input edge) to raise the smallest
        angles at t = 0 and t = 1 together (thesis 4.4.2,
        :mod:`mesh3d.edge_flips`); the tiling stays exact.
    feature_angle : float, optional
        Degrees. Insert exactly only the input edges whose dihedral angle is
        larger (thesis 4.4.3, :mod:`mesh3d.feature_edges`): a smaller
        supermesh that approximates the ``approximate`` input(s).
    approximate : {'target', 'both'}
        With ``feature_angle``: whose auxiliary edges are left out: the
        target's (the thesis; t = 0 stays exact) or both inputs'.

    Returns
    -------
    MeshMorph
        ``at(0)`` lies on the source surface, ``at(1)`` on the target.
        ``meta["exact"]`` names the ends whose faces tile the input exactly
        (both by default; not the approximated end of ``feature_angle``, nor
        either end on PN triangles); ``meta["adaptive"]``
        (:class:`~mesh3d.feature_edges.AdaptiveReport`) and ``meta["flips"]``
        (:class:`~mesh3d.edge_flips.FlipReport`) report the options.

    Examples
    --------
    >>> tri = ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> tent = ([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.3, 0.3, 0.5]],
    ...         [[0, 1, 3], [1, 2, 3], [2, 0, 3]])
    >>> m = morph(tri, tent, anchor=(0, 0))
    >>> m.faces.shape, m.frames(3).shape, float(m.at(0)[:, 2].max()), float(m.at(1)[:, 2].max())
    ((3, 3), (3, 4, 3), 0.0, 0.5)
    """
    sm = supermesh(source, target, anchor=anchor, weights=weights, snap=snap)
    from .mesh import as_arrays

    Va, Fa = as_arrays(source)
    Vb, Fb = as_arrays(target)
    sm, quality = _improve(sm, source, target, (Va, Fa), (Vb, Fb), pn_triangles, flip_edges,
                           feature_angle, approximate)
    fattr, cattr = {}, {}
    ca, cb = _trimesh_colors(source), _trimesh_colors(target)
    if ca is not None and cb is not None:
        cattr["color"] = (_corner_on(sm, ca, source=True), _corner_on(sm, cb, source=False))
    for name, (a, b) in (face_attributes or {}).items():
        a = _as_face(a, len(Fa), name)
        b = _as_face(b, len(Fb), name)
        fattr[name] = (a[sm.source_face], b[sm.target_face])
    for name, (a, b) in (corner_attributes or {}).items():
        cattr[name] = (_corner_on(sm, _as_corner(a, Fa, len(Va), name), source=True),
                       _corner_on(sm, _as_corner(b, Fb, len(Vb), name), source=False))
    m = MeshMorph(sm, Va, Vb, Fa, Fb, fattr, cattr)
    m.meta.update(quality)
    return m


def _improve(sm, source, target, A, B, pn, flips, feature_angle, approximate):
    """The quality options of :func:`morph`, in this order: feature edges (fewer
    vertices), PN placement (new positions), flips (judged on the final positions).
    Returns the supermesh and the ``meta`` entries that report them."""
    from growmorph.errors import check_choice

    from .feature_edges import APPROXIMATE

    check_choice("approximate", approximate, APPROXIMATE)
    meta = {"exact": ("source", "target"), "pn_triangles": bool(pn)}
    fixed = None
    if feature_angle is not None:
        from .feature_edges import keep_feature_edges

        sm, report = keep_feature_edges(sm, A, B, feature_angle, approximate)
        meta["adaptive"] = report._replace(fixed=None, vertices=None)
        meta["exact"] = ("source",) if approximate == "target" else ()
        fixed = report.fixed
    if pn:
        from .pn_triangles import input_vertex_normals, pn_points

        moved = {}
        for name, mesh, (V, F), vf, vb in (
                ("source", source, A, sm.vertex_source_face, sm.vertex_source_bary),
                ("target", target, B, sm.vertex_target_face, sm.vertex_target_bary)):
            N = input_vertex_normals(mesh, V, F)
            moved[name] = pn_points(V[F[vf]], N[F[vf]], vb)
        sm = sm._replace(source_points=moved["source"], target_points=moved["target"])
        meta["exact"] = ()  # on the PN surfaces, not on the flat inputs
    if flips:
        from .edge_flips import flip_auxiliary_edges

        sm, report = flip_auxiliary_edges(sm, fixed=fixed)
        meta["flips"] = report
    return sm, meta


def _corner_on(sm, values, source):
    """Per-corner values of an input mesh carried to the supermesh's corners."""
    face = sm.source_face if source else sm.target_face
    bary = sm.corner_source_bary if source else sm.corner_target_bary
    vals = values[face]  # (M, 3, ...)
    return np.einsum("mjk,mk...->mj...", bary, vals)
