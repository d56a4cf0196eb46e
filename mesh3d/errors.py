"""Errors of mesh3d: growmorph's hierarchy, so one ``except GrowmorphError`` catches all."""

from growmorph.errors import GrowmorphError

__all__ = ["InvalidMeshError", "MeshError", "OverlayError", "ParametrizationError"]


class MeshError(GrowmorphError):
    """Base class of the errors mesh3d raises on purpose."""


class InvalidMeshError(MeshError, ValueError):
    """A mesh is not what the operation takes: wrong arrays, non-finite values,
    degenerate or duplicate faces, non-manifold, non-orientable, or (where a disc
    is needed) not a topological disc. The message says what and where."""


class ParametrizationError(MeshError):
    """A planar parametrisation is not a bijection: some triangles are flipped
    or flat in the plane (harmonic weights can do that; mean-value and Tutte
    weights cannot, up to rounding). The message names the faces."""


class OverlayError(MeshError):
    """The overlay of two parametrised meshes failed a consistency check
    (an internal error: please report it with the two meshes)."""
