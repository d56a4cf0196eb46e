"""mesh3d: the thesis's tools for triangle meshes.

Topology merging of two or more disc meshes into a supermesh (chapter 4),
with the quality options of 4.4 (PN point insertion, auxiliary edge flips,
adaptive feature edges), normals of linearly deforming meshes (chapter 6)
and continuous collision detection of linearly moving triangles (chapter 7).
Vertices are ``(N, 3) float64`` arrays and faces ``(F, 3) int64`` arrays of
counter-clockwise vertex indices; the morph and error abstractions are
growmorph's.

>>> import mesh3d
>>> sorted(mesh3d.__all__)[:3]
['Contact', 'DiscMesh', 'InvalidMeshError']
"""

from .ccd import Contact, edge_edge, first_contact, point_triangle, triangle_triangle
from .errors import InvalidMeshError, MeshError, OverlayError, ParametrizationError
from .mesh import DiscMesh, check_disc, check_mesh
from .mesh_morph import MeshMorph, morph
from .multi_merge import MergedMesh, merge
from .normals import TVariantNormals, reference_vertex_normals
from .overlay import PlanarOverlay, Supermesh, overlay_triangulations, supermesh
from .parametrization import align_boundaries, parametrize
from .predicates import orient2d

__all__ = [
    "Contact",
    "DiscMesh",
    "InvalidMeshError",
    "MeshError",
    "MergedMesh",
    "MeshMorph",
    "OverlayError",
    "ParametrizationError",
    "PlanarOverlay",
    "Supermesh",
    "TVariantNormals",
    "align_boundaries",
    "check_disc",
    "check_mesh",
    "edge_edge",
    "first_contact",
    "merge",
    "morph",
    "orient2d",
    "overlay_triangulations",
    "parametrize",
    "point_triangle",
    "reference_vertex_normals",
    "supermesh",
    "triangle_triangle",
]
