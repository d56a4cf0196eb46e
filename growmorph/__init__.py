"""growmorph: core-increment morphing of 2D shapes (Parus 2009, chapter 8).

Coordinates are y-up; a ring is an ``(N, 2) float64`` array, counter-clockwise,
without a closing vertex. Every function taking a shape also takes a shapely
``Polygon``.
"""

from . import core_increment
from .api import METHODS, morph
from .certificate import Validity, invalid_frames, validity
from .core_increment import Decomposition, Part, decompose
from .errors import (
    ContainmentError,
    GrowmorphError,
    InvalidOptionError,
    InvalidShapeError,
    NoOverlapError,
    SvgError,
    UnsupportedShapeError,
    WriteError,
)
from .geometry import as_ring, crossing_frames, proper_crossings, resample
from .io import svg_out as _svg_out  # noqa: F401, E402  (draws morphs in Jupyter)
from .morphs import Morph, PathMorph
from .paths import VertexPaths

__version__ = "0.1.0"

__all__ = [
    "ContainmentError",
    "Decomposition",
    "GrowmorphError",
    "InvalidOptionError",
    "InvalidShapeError",
    "METHODS",
    "Morph",
    "NoOverlapError",
    "Part",
    "PathMorph",
    "SvgError",
    "UnsupportedShapeError",
    "Validity",
    "VertexPaths",
    "WriteError",
    "__version__",
    "as_ring",
    "core_increment",
    "crossing_frames",
    "decompose",
    "invalid_frames",
    "morph",
    "proper_crossings",
    "resample",
    "validity",
]
