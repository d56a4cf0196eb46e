"""Making polygons isomorphic: one vertex count and one correspondence for all (thesis 5.1).

The thesis works with isomorphic meshes and leaves their computation to
remeshing. For polygons we offer two ways:

- **Common resampling** (:func:`common_resampling`): every ring is resampled
  to the same number of vertices, equally spaced in arc length, and each
  ring's start vertex is the cyclic shift that brings it closest (morph
  distance of the rings centred at their vertex means) to the others. Shapes
  with holes or several pieces work when they have the same structure: the
  same number of pieces, each with the same number of holes.
- **The frames of one morph** (:meth:`growmorph.multimorph.ShapeSpace.from_morph`):
  every frame of a morph has the same vertices in the same order, so any
  morph (a baseline's pairing, core-increment's vertex paths) gives
  isomorphic shapes.
"""

from typing import NamedTuple

import numpy as np
from shapely.geometry import Polygon

from ..errors import InvalidOptionError, InvalidShapeError
from ..shapes import as_polygons

__all__ = ["RingLayout", "best_shifts", "common_resampling", "conform", "ring_structure",
           "resample_ring"]


class RingLayout(NamedTuple):
    """Where the rings of isomorphic 2D shapes are among their ``N`` vertices.

    Attributes
    ----------
    rings : tuple of (start, stop)
        Consecutive slices of the vertices, one per ring (as
        :attr:`growmorph.Morph.rings`).
    kinds : tuple of {'exterior', 'hole'}
        Exteriors run counter-clockwise, holes clockwise.
    structure : tuple of int
        Holes per piece, pieces in order.
    """

    rings: tuple
    kinds: tuple
    structure: tuple


def _ordered_rings(shape, name):
    """The rings of a shape, pieces and each piece's holes ordered left to right."""
    polys = sorted(as_polygons(shape, name), key=lambda p: _key(p.exterior))
    rings, structure = [], []
    for p in polys:
        holes = sorted(p.holes, key=_key)
        rings.append(("exterior", p.exterior))
        rings.extend(("hole", h) for h in holes)
        structure.append(len(holes))
    return rings, tuple(structure)


def _key(ring):
    c = Polygon(ring).centroid
    return (round(c.x, 9), round(c.y, 9))


def ring_structure(shape, name: str = "shape") -> tuple:
    """Holes per piece of a shape, pieces ordered left to right by centroid."""
    return _ordered_rings(shape, name)[1]


def resample_ring(ring, n: int) -> np.ndarray:
    """``n`` vertices equally spaced in arc length along a closed ring, starting at vertex 0.

    Corners between the samples are cut; with a few hundred vertices per
    glyph that is well under a pixel at usual sizes.
    """
    p = np.asarray(ring, dtype=np.float64)
    closed = np.vstack([p, p[:1]])
    seg = np.hypot(*np.diff(closed, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    u = np.arange(n) * (s[-1] / n)
    return np.column_stack([np.interp(u, s, closed[:, 0]), np.interp(u, s, closed[:, 1])])


def best_shifts(rings, reference) -> np.ndarray:
    """For each ring, the cyclic shift ``s`` minimising ``|roll(ring, -s) - reference|``.

    Rings and reference are compared centred at their vertex means, so the
    choice follows the outline's shape, not where it sits. All shifts of all
    rings at once: the cross term is a circular correlation, done by FFT.

    Parameters
    ----------
    rings : (K, n, 2) array-like
    reference : (n, 2) array-like

    Returns
    -------
    (K,) int64
    """
    r = np.asarray(rings, dtype=np.float64)
    q = np.asarray(reference, dtype=np.float64)
    r = r - r.mean(axis=1, keepdims=True)
    q = q - q.mean(axis=0)
    rc = r[..., 0] + 1j * r[..., 1]
    qc = q[:, 0] + 1j * q[:, 1]
    # corr[k, s] = sum_i conj(q_i) r[k, i + s]
    corr = np.fft.ifft(np.conj(np.fft.fft(qc))[None, :] * np.fft.fft(rc, axis=1), axis=1)
    return np.argmax(corr.real, axis=1).astype(np.int64)


def _counts(perimeters, total):
    """Split ``total`` vertices over ring slots in proportion to their perimeters (>= 3 each)."""
    m = len(perimeters)
    if total < 3 * m:
        raise InvalidOptionError(
            f"vertices: the shapes have {m} rings, so at least {3 * m} vertices are needed, "
            f"got {total}")
    share = np.asarray(perimeters, dtype=np.float64) / np.sum(perimeters)
    spare = total - 3 * m
    exact = share * spare
    counts = np.floor(exact).astype(np.int64)
    left = spare - int(counts.sum())
    counts[np.argsort(counts - exact, kind="stable")[:left]] += 1  # largest remainders
    return counts + 3


def _perimeter(ring):
    return float(np.hypot(*np.diff(np.vstack([ring, ring[:1]]), axis=0).T).sum())


def common_resampling(shapes, vertices: int):
    """Resample 2D shapes of one structure to ``vertices`` corresponding vertices in all.

    Parameters
    ----------
    shapes : sequence of (N_k, 2) array-like, shapely Polygon or MultiPolygon
        Normalised on entry (counter-clockwise exteriors, clockwise holes).
    vertices : int
        Total vertex count of every result, split over the rings in
        proportion to their mean perimeter (at least 3 per ring).

    Returns
    -------
    stack : (K, vertices, 2) float64
    layout : RingLayout

    Raises
    ------
    InvalidShapeError
        A shape is not a valid polygon, or the shapes differ in structure.

    Notes
    -----
    The start of each ring is chosen first against the first shape's ring,
    then, until no ring moves (at most 10 passes), against the mean of the
    rings so aligned, so that no single shape decides alone: every ring ends
    at its best cyclic shift against the mean.
    """
    vertices = _whole(vertices, "vertices")
    if len(shapes) == 0:
        raise InvalidShapeError("shapes: expected at least one shape, got none")
    sets = [_ordered_rings(s, f"shape {k}") for k, s in enumerate(shapes)]
    structure = sets[0][1]
    for k, (_, st) in enumerate(sets):
        if st != structure:
            raise InvalidShapeError(
                f"shape {k}: expected the structure of shape 0 ({_describe(structure)}), got "
                f"{_describe(st)}; give shapes of one structure, or morph them first and take "
                "the frames (ShapeSpace.from_morph)")
    kinds = tuple(kind for kind, _ in sets[0][0])
    perimeters = [np.mean([_perimeter(rings[j][1]) for rings, _ in sets])
                  for j in range(len(kinds))]
    counts = _counts(perimeters, vertices)
    slots = []
    for j, n in enumerate(counts):
        rings = np.stack([resample_ring(rings[j][1], int(n)) for rings, _ in sets])
        slots.append(_aligned(rings))
    stops = np.cumsum(counts).tolist()
    layout = RingLayout(tuple(zip([0] + stops[:-1], stops)), kinds, structure)
    return np.concatenate(slots, axis=1), layout


def _aligned(rings, passes: int = 10):
    rings = _rolled(rings, best_shifts(rings, rings[0]))
    for _ in range(passes):  # each pass lowers the spread about the mean; stop when none moves
        shifts = best_shifts(rings, rings.mean(axis=0))
        if not shifts.any():
            break
        rings = _rolled(rings, shifts)
    return rings


def _rolled(rings, shifts):
    n = rings.shape[1]
    idx = (np.arange(n)[None, :] + shifts[:, None]) % n
    return np.take_along_axis(rings, idx[..., None], axis=1)


def conform(shape, layout: RingLayout, reference) -> np.ndarray:
    """One more shape resampled into an existing layout, its rings aligned with ``reference``.

    Parameters
    ----------
    shape : (N, 2) array-like, shapely Polygon or MultiPolygon
        Of the layout's structure.
    layout : RingLayout
    reference : (N, 2) array-like
        A shape of the layout (the space's mean, say) that sets the starts.

    Returns
    -------
    (N, 2) float64
    """
    rings, structure = _ordered_rings(shape, "shape")
    if structure != layout.structure:
        raise InvalidShapeError(
            f"shape: expected {_describe(layout.structure)} like the space's shapes, "
            f"got {_describe(structure)}")
    ref = np.asarray(reference, dtype=np.float64)
    out = []
    for (lo, hi), (_, ring) in zip(layout.rings, rings):
        r = resample_ring(ring, hi - lo)[None]
        out.append(_rolled(r, best_shifts(r, ref[lo:hi]))[0])
    return np.concatenate(out)


def _describe(structure):
    holes = sum(structure)
    return f"{len(structure)} piece(s) with {holes} hole(s) {list(structure)}"


def _whole(value, name, lowest=1):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < lowest:
        raise InvalidOptionError(f"{name}: expected a whole number >= {lowest}, got {value!r}")
    return int(value)
