"""Sets of one letter in many typefaces: real shapes for spaces of shapes, made on the spot.

matplotlib ships DejaVu (Sans, Serif, Mono, with bold and oblique faces), STIX
and the Computer Modern fonts; a letter drawn in each of them is a family of
similar shapes, like the thesis's fish contours (5.5.3). No download is needed.
"""

from pathlib import Path

import shapely
import shapely.affinity
from shapely.geometry import Polygon

from ..errors import GrowmorphError, InvalidShapeError
from ..shapes import as_polygons, to_geometry

__all__ = ["font_files", "letter", "letter_set"]


def font_files() -> list:
    """The TrueType files matplotlib ships, sorted by name."""
    import matplotlib

    folder = Path(matplotlib.get_data_path()) / "fonts" / "ttf"
    return sorted(folder.glob("*.ttf"))


def _has_glyph(path, char) -> bool:
    from matplotlib.ft2font import FT2Font

    return FT2Font(str(path)).get_char_index(ord(char)) != 0


def letter(char: str, font, size: float = 100.0):
    """One glyph as a shapely geometry, holes and pieces included (even-odd fill).

    Parameters
    ----------
    char : str
        One character.
    font : path-like
        A font file (see :func:`font_files`).
    size : float
        Font size in the result's units; y up, the baseline at y = 0.

    Returns
    -------
    shapely.geometry.Polygon or MultiPolygon, normalised by
    :func:`growmorph.shapes.as_polygons` (curves flattened by matplotlib).
    """
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextPath

    if not isinstance(char, str) or len(char) != 1:
        raise InvalidShapeError(f"letter: expected one character, got {char!r}")
    path = TextPath((0, 0), char, size=size, prop=FontProperties(fname=str(font)))
    contours = [Polygon(c) for c in path.to_polygons(closed_only=True) if len(c) >= 4]
    contours = [shapely.make_valid(c) if not c.is_valid else c for c in contours]
    if not contours:
        raise InvalidShapeError(f"letter: {char!r} has no outline in {Path(font).name}")
    filled = contours[0]
    for c in contours[1:]:  # even-odd: a contour inside another is a hole
        filled = filled.symmetric_difference(c)
    return to_geometry(as_polygons(filled, f"{char!r} of {Path(font).name}"))


def letter_set(char: str = "A", size: float = 100.0, centre: bool = True):
    """The letter in every font shipped with matplotlib that draws it, with its commonest shape.

    Fonts without the character (or drawing it with another structure of
    pieces and holes than most) are left out, so the shapes can share one
    resampling.

    Parameters
    ----------
    char : str
    size : float
    centre : bool
        Move each glyph's centroid to the origin (the morph distance sees
        positions, so glyphs of different widths would differ mostly by where
        they sit).

    Returns
    -------
    names : list of str
        The font file names, in order.
    shapes : list of shapely.geometry.Polygon or MultiPolygon
    """
    from collections import Counter

    from .correspondence import ring_structure

    found = []
    for path in font_files():
        if not _has_glyph(path, char):
            continue
        try:
            g = letter(char, path, size)
        except GrowmorphError:
            continue
        if centre:
            c = g.centroid
            g = shapely.affinity.translate(g, -c.x, -c.y)
        found.append((path.stem, g, ring_structure(g)))
    if not found:
        raise InvalidShapeError(f"letter_set: no font shipped with matplotlib draws {char!r}")
    common = Counter(s for _, _, s in found).most_common(1)[0][0]
    kept = [(n, g) for n, g, s in found if s == common]
    return [n for n, _ in kept], [g for _, g in kept]
