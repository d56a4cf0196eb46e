"""mesh3d: the thesis's tools for triangle meshes.

Topology merging of disc meshes into a supermesh (chapter 4), normals of
linearly deforming meshes (chapter 6) and continuous collision detection of
linearly moving triangles (chapter 7). Vertices are ``(N, 3) float64`` arrays
and faces ``(F, 3) int64`` arrays of counter-clockwise vertex indices; the
morph and error abstractions are growmorph's.
"""
