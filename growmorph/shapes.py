"""Shapes of several rings: polygons with holes and several pieces.

A *shape* here is a list of polygons, each an exterior ring and its holes
(:class:`PolygonRings`). Every ring follows the convention of
:mod:`growmorph.geometry` (``(N, 2) float64``, no closing duplicate), and
the orientation says the kind: exteriors run counter-clockwise, holes
clockwise. :func:`as_polygons` converts any input to it once, on entry;
:func:`to_geometry` gives shapely back.

Inputs are an ``(N, 2)`` ring (array-like), a shapely ``Polygon`` (holes
too) or a ``MultiPolygon``. They are checked in the order of the design:
type, then each ring (ndim, shape, finite values, at least 3 distinct
vertices, non-zero area, a simple outline), then how the rings sit together
(holes inside their exterior and apart, pieces apart), each message naming
the ring at fault and where.

Examples
--------
>>> from shapely.geometry import Polygon
>>> square = [(0, 0), (4, 0), (4, 4), (0, 4)]
>>> (p,) = as_polygons(Polygon(square, [[(1, 1), (2, 1), (2, 2)]]))
>>> signed_area(p.exterior) > 0, signed_area(p.holes[0]) < 0
(True, True)
>>> to_geometry([p]).area
15.5
"""

import re
from typing import NamedTuple

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon

from .errors import InvalidShapeError
from .geometry import as_ring, signed_area

__all__ = ["PolygonRings", "as_polygons", "as_rings", "describe", "is_simple", "ring_kinds",
           "stack_rings", "to_geometry"]

_WHERE = re.compile(r"\[\s*([-+0-9.eE]+)\s+([-+0-9.eE]+)")


class PolygonRings(NamedTuple):
    """One polygon: its exterior (counter-clockwise) and holes (clockwise).

    Attributes
    ----------
    exterior : (N, 2) float64
    holes : tuple of (K, 2) float64
    """

    exterior: np.ndarray
    holes: tuple = ()

    def polygon(self) -> Polygon:
        """The shapely polygon of these rings."""
        return Polygon(self.exterior, list(self.holes))


def _where(reason: str) -> str:
    m = _WHERE.search(reason)
    return f" at ({float(m.group(1)):.6g}, {float(m.group(2)):.6g})" if m else ""


def _checked_ring(coords, name: str, hole: bool) -> np.ndarray:
    """One ring through :func:`as_ring` (its checks, its messages), oriented for its kind."""
    ring = as_ring(coords, name)
    return ring[::-1].copy() if hole else ring


def _polygon(poly: Polygon, name: str) -> PolygonRings:
    if poly.is_empty:
        raise InvalidShapeError(f"{name}: the polygon is empty")
    exterior = _checked_ring(np.asarray(poly.exterior.coords), f"{name}: exterior", False)
    holes = tuple(_checked_ring(np.asarray(h.coords), f"{name}: hole {k}", True)
                  for k, h in enumerate(poly.interiors))
    shell = Polygon(exterior)
    for k, h in enumerate(holes):
        hp = Polygon(h)
        if not shell.covers(hp):
            raise InvalidShapeError(
                f"{name}: hole {k} is not inside the exterior; a hole must lie within its "
                "polygon's outline (give a piece outside it as its own polygon)")
    for j in range(len(holes)):
        for k in range(j + 1, len(holes)):
            both = Polygon(holes[j]).intersection(Polygon(holes[k]))
            if both.area > 0 or Polygon(holes[j]).covers(Polygon(holes[k])):
                raise InvalidShapeError(
                    f"{name}: holes {j} and {k} overlap; unite them into one hole")
    full = Polygon(exterior, list(holes))
    if not full.is_valid:
        reason = shapely.is_valid_reason(full)
        raise InvalidShapeError(
            f"{name}: the rings touch or cross{_where(reason)} ({reason}); keep holes apart "
            "from each other and from the exterior")
    return PolygonRings(exterior, holes)


def as_polygons(shape, name: str = "shape") -> tuple:
    """Convert and check a shape; return its polygons as normalised rings.

    Parameters
    ----------
    shape : (N, 2) array-like, shapely.geometry.Polygon or MultiPolygon
        An array is one ring (converted by :func:`growmorph.as_ring`); a
        polygon may have holes; a multipolygon's pieces must not overlap.
    name : str
        How the shape is called in messages ("source", "target").

    Returns
    -------
    tuple of PolygonRings
        New arrays, in the input's order; ``shape`` is never modified.

    Raises
    ------
    InvalidShapeError
        Naming the ring and what is wrong with it: not finite, too few
        vertices, zero area, crossing itself, a hole outside its exterior,
        overlapping holes or pieces.

    Examples
    --------
    >>> [len(p.holes) for p in as_polygons([[0, 0], [1, 0], [0, 1]])]
    [0]
    """
    if isinstance(shape, MultiPolygon):
        if shape.is_empty:
            raise InvalidShapeError(f"{name}: the multipolygon is empty")
        parts = list(shape.geoms)
        polys = tuple(_polygon(p, f"{name}: piece {k}") for k, p in enumerate(parts))
        whole = [p.polygon() for p in polys]
        for j in range(len(whole)):
            for k in range(j + 1, len(whole)):
                if whole[j].intersection(whole[k]).area > 0:
                    raise InvalidShapeError(
                        f"{name}: pieces {j} and {k} overlap; unite them first "
                        "(shapely.union_all)")
        multi = MultiPolygon(whole)
        if not multi.is_valid:
            reason = shapely.is_valid_reason(multi)
            raise InvalidShapeError(
                f"{name}: the pieces touch along a line{_where(reason)} ({reason}); "
                "unite them first (shapely.union_all)")
        return polys
    if isinstance(shape, Polygon):
        if not len(shape.interiors):
            return (PolygonRings(as_ring(shape, name)),)
        return (_polygon(shape, name),)
    if isinstance(shape, shapely.Geometry):
        raise InvalidShapeError(
            f"{name}: expected a Polygon, a MultiPolygon or an (N, 2) array, "
            f"got a {shape.geom_type}")
    return (PolygonRings(as_ring(shape, name)),)


def stack_rings(rings):
    """All rings one after the other, ``(N, 2)``, and the ``(start, stop)`` of each."""
    rings = [np.asarray(r, dtype=np.float64) for r in rings]
    stops = np.cumsum([len(r) for r in rings]).tolist()
    return np.concatenate(rings), tuple(zip([0] + stops[:-1], stops))


def as_rings(shape, name: str = "shape") -> list:
    """Every ring of ``shape``: per polygon its exterior, then its holes.

    Exteriors are counter-clockwise, holes clockwise (see :func:`ring_kinds`).
    """
    return [r for p in as_polygons(shape, name) for r in (p.exterior, *p.holes)]


def ring_kinds(rings) -> list:
    """``'exterior'`` (counter-clockwise) or ``'hole'`` (clockwise) for each ring."""
    return ["exterior" if signed_area(r) > 0 else "hole" for r in rings]


def is_simple(shape) -> bool:
    """Whether ``shape`` is one ring: an array, or a polygon without holes."""
    if isinstance(shape, MultiPolygon):
        return len(shape.geoms) == 1 and not len(shape.geoms[0].interiors)
    if isinstance(shape, Polygon):
        return not len(shape.interiors)
    return not isinstance(shape, shapely.Geometry)


def describe(shape) -> str:
    """In words: ``'1 piece with 2 holes'``, ``'3 pieces'``, ``'nothing'``.

    ``shape`` is a shapely geometry, :class:`PolygonRings` or anything
    :func:`as_polygons` takes.
    """
    if isinstance(shape, shapely.Geometry):
        polys = [] if shape.is_empty else list(getattr(shape, "geoms", [shape]))
        counts = [len(p.interiors) for p in polys]
    else:
        polys = list(shape) if len(shape) and isinstance(shape[0], PolygonRings) else \
            as_polygons(shape)
        counts = [len(p.holes) for p in polys]
    if not counts:
        return "nothing"
    holes = sum(counts)
    text = f"{len(counts)} piece{'s' if len(counts) > 1 else ''}"
    return text + (f" with {holes} hole{'s' if holes > 1 else ''}" if holes else "")


def to_geometry(polygons):
    """The shapely geometry of :class:`PolygonRings` (or of a list of rings).

    A list of plain rings is sorted by orientation: counter-clockwise rings
    are exteriors, clockwise ones holes of the exterior that contains them.

    Returns
    -------
    shapely.geometry.Polygon or MultiPolygon
    """
    polygons = list(polygons)
    if polygons and not isinstance(polygons[0], PolygonRings):
        rings = [np.asarray(r, dtype=np.float64) for r in polygons]
        shells = [r for r in rings if signed_area(r) > 0]
        holes = [r for r in rings if signed_area(r) < 0]
        polygons = []
        for s in shells:
            outer = Polygon(s)
            polygons.append(PolygonRings(s, tuple(
                h for h in holes if outer.contains(Polygon(h).representative_point()))))
    out = [p.polygon() for p in polygons]
    if len(out) == 1:
        return out[0]
    return MultiPolygon(out) if out else Polygon()
