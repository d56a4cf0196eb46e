"""Multimorphing (thesis chapter 5): spaces of isomorphic shapes, for rings and meshes.

A :class:`ShapeSpace` holds isomorphic basis shapes (the same vertex count
and order: rings resampled in common, the frames of one morph, meshes of one
connectivity). It combines them (affine, convex and linear combinations,
morphing vectors), measures them (the morph dot product, norm and distance),
projects shapes onto the span of basis shapes (the Gram system, with a
linear-dependence check), and offers the thesis's controls: barycentric
picks in a triangle, Meyer's coordinates in a polygon, Bezier curves by
Bernstein weights; :func:`de_casteljau` makes Bezier curves from any pairwise
morph; :func:`pca` finds the principal morphing vectors.

Examples
--------
>>> import numpy as np
>>> from growmorph.multimorph import ShapeSpace, de_casteljau, linear_morph, pca
>>> tri = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
>>> S = ShapeSpace([tri, 2 * tri, tri + [1.0, 0.0]])
>>> w = [0.2, 0.3, 0.5]
>>> np.allclose(S.project(S.combine(w)), w)
True
>>> np.allclose(de_casteljau(linear_morph, S.shapes, 0.3), S.bezier(0.3))
True
>>> pca(S).rank
2
"""

from . import analysis, controls, correspondence, curves, inner_product, space
from .analysis import ShapePCA, pca
from .controls import polygon_coordinates, regular_polygon, triangle_coordinates
from .correspondence import RingLayout, common_resampling
from .curves import (
    CurveMorph,
    bernstein,
    de_casteljau,
    linear_morph,
    morph_function,
    rational_bernstein,
    sampled_morph,
)
from .inner_product import gram_matrix, independent_indices, morph_distance, morph_dot, morph_norm
from .space import Projection, ShapeSpace

__all__ = [
    "CurveMorph",
    "Projection",
    "RingLayout",
    "ShapePCA",
    "ShapeSpace",
    "analysis",
    "bernstein",
    "common_resampling",
    "controls",
    "correspondence",
    "curves",
    "de_casteljau",
    "gram_matrix",
    "independent_indices",
    "inner_product",
    "linear_morph",
    "morph_distance",
    "morph_dot",
    "morph_function",
    "morph_norm",
    "pca",
    "polygon_coordinates",
    "rational_bernstein",
    "regular_polygon",
    "sampled_morph",
    "space",
    "triangle_coordinates",
]
