"""Errors of mesh3d: growmorph's hierarchy, so one ``except GrowmorphError`` catches all."""

from growmorph.errors import GrowmorphError

__all__ = ["InvalidMeshError", "MeshError"]


class MeshError(GrowmorphError):
    """Base class of the errors mesh3d raises on purpose."""


class InvalidMeshError(MeshError, ValueError):
    """A mesh is not what the operation takes: wrong arrays, non-finite values,
    degenerate or duplicate faces, non-manifold, non-orientable, or (where a disc
    is needed) not a topological disc. The message says what and where."""
