"""Classical correspondence-based baselines (thesis 3.6, 8.3), behind the same Morph API.

- :func:`linear`: equal vertex counts, best cyclic shift, straight paths (flubber, KUTE.js);
- :func:`merging`: 2D merging of unit-circle parametrisations (Gomes et al.);
- :func:`sederberg`: physically based correspondence (Sederberg & Greenwood 1992);
- :func:`edge_angle`: intrinsic interpolation of edge lengths and angles (Sederberg et al. 1993);
- :func:`arap`: as-rigid-as-possible interpolation (Alexa et al. 2000) on a compatible
  triangulation of the two shapes (:func:`compatible_triangulation`, thesis 4.2.4).

Each but ``arap`` takes shapes with holes and several pieces too: the rings are paired
first (exteriors with exteriors, holes with holes, by an assignment on
position and size), each pair is morphed by the method, and a ring without
a partner shrinks to, or grows from, a point (:mod:`growmorph.baselines.rings`).
"""

from ._arap import ArapMorph, arap
from ._compatible import (
                          CompatibleTriangulation,
                          CompatibleTriangulationError,
                          compatible_triangulation,
)
from ._edge_angle import EdgeAngleMorph, edge_angle
from ._linear import linear
from ._merging import merging
from ._sederberg import sederberg

__all__ = ["ArapMorph", "CompatibleTriangulation", "CompatibleTriangulationError",
           "EdgeAngleMorph", "arap", "compatible_triangulation", "edge_angle", "linear",
           "merging", "sederberg"]
