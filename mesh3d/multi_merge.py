"""Topology merging of several disc meshes (thesis 4.5).

:func:`merge` merges ``n`` meshes by pairwise stages: the first stage
merges inputs 0 and 1, 2 and 3, ... (:func:`mesh3d.overlay.supermesh`), a
left-over input is carried to the next stage as it is (parametrised on its
own); every later stage overlays the supermeshes of two groups in their
common parametric domains, so the result is one supermesh on which every
input is a frame: ``frame(k)`` puts each vertex at its place on input ``k``
and ``meta["input_faces"][k]`` names the face of input ``k`` each supermesh
face lies in. ``log2(n)`` stages, rounded up.

Where the thesis is silent:

- *Alignment of two groups.* Each group's domain has its first input's
  first boundary vertex at angle 0 (arc-length spacing); the second group's
  domain is rotated by the offset that best matches the boundaries of the
  two groups' first inputs (:func:`mesh3d.parametrization.align_boundaries`).
- *Boundaries.* Each group's boundary is split at the other's boundary
  points, which take the other group's exact coordinates, so both cover one
  polygon (boundary points of the two within 1e-9 of a turn are one
  point). A split edge's new point sits on the edge in every frame, at the
  fraction of the edge given by the angles.
- *Coincidences up to rounding.* A group's crossing vertices lie on its
  inputs' edges only up to rounding, yet the same segment can be in both
  groups (an input that comes again, or two inputs with one boundary):
  before the overlay, such contacts are made exact
  (:mod:`mesh3d.exact_contacts`).
"""

import numpy as np

from growmorph.errors import InvalidOptionError, check_choice

from .errors import OverlayError
from .exact_contacts import made_exact
from .mesh import as_arrays, boundary_loop
from .overlay import (
    _checked,
    _match_fractions,
    _on_input,
    _split_boundary,
    overlay_triangulations,
    supermesh,
)
from .parametrization import WEIGHTS, align_boundaries, flipped_faces, parametrize

__all__ = ["MergedMesh", "merge"]


class MergedMesh:
    """One supermesh on which each of several input meshes is a frame.

    Attributes
    ----------
    faces : (M, 3) int64
        Counter-clockwise in the domain and on every input.
    uv : (N, 2) float64
        The vertices in the common parametric domain (the unit disc's polygon).
    frames : (K, N, 3) float64
        ``frames[k]``: each vertex at its place on input ``k``.
    inputs : list of (V, F)
        The input arrays.
    meta : dict
        ``input_faces``: list of K (M,) int64, the face of input ``k`` each
        supermesh face lies in; ``stages``: how many merging stages ran;
        ``offsets``: the rotations used to align groups, fractions of a turn.
    """

    def __init__(self, uv, faces, frames, input_faces, inputs, stages, offsets):
        self.uv = uv
        self.faces = faces
        self.frames = np.stack(frames)
        self.inputs = inputs
        self.meta = {"input_faces": list(input_faces), "stages": stages, "offsets": offsets}

    @property
    def n_inputs(self) -> int:
        return len(self.inputs)

    @property
    def n_vertices(self) -> int:
        return len(self.uv)

    def frame(self, k: int) -> np.ndarray:
        """The supermesh's vertex positions on input ``k`` ((N, 3) float64, a copy)."""
        if not -self.n_inputs <= k < self.n_inputs:
            raise InvalidOptionError(f"frame: input {k} out of range 0..{self.n_inputs - 1}")
        return self.frames[k].copy()

    def __repr__(self):
        return (f"MergedMesh({self.n_inputs} inputs, {len(self.uv)} vertices, "
                f"{len(self.faces)} faces)")


class _Group:
    """A merging stage's output: one triangulation of the disc, a frame per input."""

    def __init__(self, uv, faces, frames, input_faces, members):
        self.uv, self.faces = uv, faces
        self.frames, self.input_faces, self.members = frames, input_faces, members


def _single(k, mesh, weights):
    V, F = as_arrays(mesh)
    uv = parametrize(V, F, weights)
    return _Group(uv, F, [V], [np.arange(len(F))], [k])


def _pair(i, j, a, b, weights):
    sm = supermesh(a, b, weights=weights)
    return _Group(sm.uv, sm.faces, [sm.source_points, sm.target_points],
                  [sm.source_face, sm.target_face], [i, j])


def _rotated(uv, turn):
    c, s = np.cos(2 * np.pi * turn), np.sin(2 * np.pi * turn)
    return np.column_stack([c * uv[:, 0] - s * uv[:, 1], s * uv[:, 0] + c * uv[:, 1]])


def _loop_and_fractions(uv, faces):
    """The boundary loop from its smallest angle on, and each vertex's angle / 2 pi."""
    loop = boundary_loop(faces)
    p = uv[loop]
    frac = (np.arctan2(p[:, 1], p[:, 0]) / (2 * np.pi)) % 1.0
    start = int(np.argmin(frac))
    loop = np.roll(loop, -start)
    frac = np.roll(frac, -start)
    if (np.diff(frac) <= 0).any():
        raise OverlayError("merge: a boundary is not counter-clockwise around the centre "
                           "(internal error)")
    return loop, frac


def _split(group, uv, loop, frac, inserts, other_uv):
    """Split a group's boundary at ``inserts`` (own fraction, index into ``other_uv``)."""
    base = frac[0]
    own = frac - base
    ins = [((f - base) % 1.0, float(j)) for f, j in inserts]
    cols = np.column_stack([uv] + group.frames)
    V2, F2, origin, ci, cw, loop2, payload = _split_boundary(cols, group.faces, loop, own, ins)
    uv2 = V2[:, :2].copy()
    new = ~np.isnan(payload)
    uv2[loop2[new]] = other_uv[payload[new].astype(np.int64)]  # the other side's exact place
    if len(flipped_faces(uv2, F2)):
        raise OverlayError("merge: splitting a boundary flipped a face (internal error)")
    return V2, uv2, F2, origin, ci, cw


def _merge_groups(a, b, meshes):
    """Overlay two groups in one domain; b's domain is rotated onto a's."""
    offset = align_boundaries(_checked("input", meshes[a.members[0]]),
                              _checked("input", meshes[b.members[0]]))
    uv_b = _rotated(b.uv, offset)
    loop_a, fa = _loop_and_fractions(a.uv, a.faces)
    loop_b, fb = _loop_and_fractions(uv_b, b.faces)
    match_b = _match_fractions(fa, fb)
    matched_a = np.zeros(len(fa), bool)
    matched_a[match_b[match_b >= 0]] = True
    hit = match_b >= 0
    uv_b[loop_b[hit]] = a.uv[loop_a[match_b[hit]]]  # within 1e-9 of a turn: one point
    if len(flipped_faces(uv_b, b.faces)):
        raise OverlayError("merge: matching the boundaries flipped a face (internal error)")
    # the points each side gets: the other's unmatched boundary points, exactly
    ins_a = [(fb[j], loop_b[j]) for j in np.nonzero(~hit)[0]]
    ins_b = [(fa[k], loop_a[k]) for k in np.nonzero(~matched_a)[0]]
    Va, uva, Fa2, orig_a, ci_a, cw_a = _split(a, a.uv, loop_a, fa, ins_a, uv_b)
    Vb, uvb, Fb2, orig_b, ci_b, cw_b = _split(b, uv_b, loop_b, fb, ins_b, a.uv)
    # a group's crossing vertices sit on its inputs' edges only up to rounding, and an edge
    # between two boundary points can be in both groups (an input repeated, or two inputs
    # sharing a chord): rounding-close vertices and vertices on edges are made exact
    (Va, uva, Fa2, orig_a, ci_a, cw_a), (Vb, uvb, Fb2, orig_b, ci_b, cw_b) = made_exact(
        (Va, uva, Fa2, orig_a, ci_a, cw_a, a.faces), (Vb, uvb, Fb2, orig_b, ci_b, cw_b, b.faces))
    ov = overlay_triangulations(uva, Fa2, uvb, Fb2)
    if len(flipped_faces(ov.uv, ov.faces)):
        raise OverlayError("merge: the overlay of two groups has flipped or flat faces "
                           "(internal error)")
    frames, input_faces = [], []
    for g, V2, F2, orig, ci, cw, ids, w, fmap in (
            (a, Va, Fa2, orig_a, ci_a, cw_a, ov.a_ids, ov.a_weights, ov.face_a),
            (b, Vb, Fb2, orig_b, ci_b, cw_b, ov.b_ids, ov.b_weights, ov.face_b)):
        pts, face, _, _, _ = _on_input(ov.faces, ids, w, ci, cw, V2, F2, fmap, orig, g.faces)
        for k in range(len(g.members)):
            frames.append(pts[:, 2 + 3 * k:5 + 3 * k])
            input_faces.append(g.input_faces[k][face])
    return _Group(ov.uv, ov.faces, frames, input_faces, a.members + b.members), offset


def merge(meshes, *, weights="mean-value") -> MergedMesh:
    """Merge the topologies of several disc meshes into one supermesh (thesis 4.5).

    Parameters
    ----------
    meshes : sequence of trimesh.Trimesh or (V, F) pairs
        At least two disc meshes (see :func:`mesh3d.mesh.check_disc`),
        roughly in place (their boundaries are aligned by the best rotation).
    weights : {'mean-value', 'tutte', 'harmonic'}
        Of the parametrisations.

    Returns
    -------
    MergedMesh
        ``faces``, ``frame(k)``, ``meta["input_faces"][k]``: input ``k``
        reproduced exactly: the faces of each input face tile it and every
        vertex lies on it.

    Examples
    --------
    >>> tri = ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> tent = ([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.3, 0.3, 0.5]],
    ...         [[0, 1, 3], [1, 2, 3], [2, 0, 3]])
    >>> mm = merge([tri, tent, tri])
    >>> mm.n_inputs, len(mm.faces), [int(f.max()) for f in mm.meta["input_faces"]]
    (3, 3, [0, 2, 0])
    """
    check_choice("weights", weights, WEIGHTS)
    meshes = list(meshes)
    if len(meshes) < 2:
        raise InvalidOptionError(f"merge: expected at least two meshes, got {len(meshes)}")
    for k, m in enumerate(meshes):
        _checked(f"input {k}:", m)
    arrays = [as_arrays(m) for m in meshes]
    groups = [_pair(i, i + 1, meshes[i], meshes[i + 1], weights)
              for i in range(0, len(meshes) - 1, 2)]
    if len(meshes) % 2:
        groups.append(_single(len(meshes) - 1, meshes[-1], weights))
    stages, offsets = 1, []
    while len(groups) > 1:
        nxt = []
        for i in range(0, len(groups) - 1, 2):
            g, off = _merge_groups(groups[i], groups[i + 1], meshes)
            nxt.append(g)
            offsets.append(off)
        if len(groups) % 2:
            nxt.append(groups[-1])
        groups = nxt
        stages += 1
    g = groups[0]
    order = np.argsort(g.members)
    return MergedMesh(g.uv, g.faces, [g.frames[k] for k in order],
                      [g.input_faces[k] for k in order], arrays, stages, offsets)
