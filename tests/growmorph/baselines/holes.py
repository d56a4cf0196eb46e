"""Shapes with holes and several pieces for the tests: fresh objects every call."""

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Point, Polygon, box

GLYPHS = "Bo8%iAe"


def glyph(char, size=10.0, x=0.0, y=0.0):
    """A DejaVu Sans glyph (shipped with matplotlib) as a valid shapely geometry."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextPath

    path = TextPath((x, y), char, size=size, prop=FontProperties(family="DejaVu Sans"))
    region = Polygon()
    for ring in path.to_polygons(closed_only=True):
        region = region.symmetric_difference(Polygon(ring))  # glyphs fill even-odd
    polys = [g for g in shapely.get_parts(region) if g.area > 0]
    return polys[0] if len(polys) == 1 else MultiPolygon(polys)


def ring(x=0.0, y=0.0, r_out=2.0, r_in=1.0, n=32):
    """An annulus: a disc with a round hole."""
    return Point(x, y).buffer(r_out, quad_segs=n // 4).difference(
        Point(x, y).buffer(r_in, quad_segs=n // 4))


def window(x=0.0, y=0.0):
    """A 10 x 10 square with four square holes."""
    outer = box(x, y, x + 10, y + 10)
    holes = [box(x + i, y + j, x + i + 3, y + j + 3) for i in (1, 6) for j in (1, 6)]
    return outer.difference(shapely.union_all(holes))


def region_error(geom, reference) -> float:
    """Area of the symmetric difference, relative to the reference's area."""
    return geom.symmetric_difference(reference).area / reference.area


def even_odd(m, t):
    """The even-odd region of the frame at t: the union of the rings' parities."""
    frame = m.at(t)
    region = Polygon()
    for lo, hi in m.rings:
        r = frame[lo:hi]
        if len(np.unique(r, axis=0)) >= 3 and Polygon(r).area > 0:
            region = region.symmetric_difference(shapely.make_valid(Polygon(r)))
    return region
