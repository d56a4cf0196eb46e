"""Morphing near the origin: shapes far from it are moved there and back, exactly.

Every tolerance is relative to the shapes' size (:mod:`growmorph.tolerance`),
but a coordinate ``x`` carries an absolute rounding of ``ulp(|x|)``, about
``2.2e-16 |x|``: a glyph of size 100 placed at 1e7 has coordinates known to
2e-9, past ``tol.length * size = 1e-10``, and every difference of two such
coordinates loses digits. :func:`growmorph.morph` therefore computes every
method on the shapes translated by a common offset ``c`` (per axis) and
translates the morph back.

Choice of the offset
--------------------
With ``size`` the diagonal of the pair's common bounding box, ``q`` the
smallest power of two ``>= size`` and ``centre`` the box's centre, per axis
``c = round(centre / q) * q``, and ``c = 0`` unless ``|centre| >= 4 q``.
Then ``|x - centre| <= size / 2 <= q / 2`` and ``|centre - c| <= q / 2`` for
every input coordinate ``x``, so ``|x - c| <= q`` while ``|c| >= 3.5 q``:
``x`` lies in ``[c / 2, 2 c]``, and by Sterbenz's lemma ``x - c`` is exact.
So is ``(x - c) + c == x``: the local shapes are the inputs exactly (every
comparison and every difference of input coordinates is the same), and the
input vertices that a morph keeps come back bit for bit. Any other point of
a morph gets one rounding to ``ulp(c)``, the inputs' own precision. ``c`` is
a multiple of a power of two and so a float itself.

Shapes near the origin (``|centre| < 4 q`` on both axes, every pair centred
on itself) get ``c = 0`` and are morphed untouched, bit for bit as before.

Back to world coordinates
-------------------------
:func:`to_world` translates the morph's state: the inputs (``source`` and
``target``), the vertex paths, the method's own coordinates (edge-angle's
rings and centres, arap's mesh and centres, the parts of a stacked morph)
and the ``meta`` that holds coordinates (the decomposition, the ring plans
and their morphs, the poles of unpaired rings, the compatible
triangulation), and gives back the caller's ``core`` point in
``meta["options"]``. What it knows is listed per morph class and per meta
key; a morph with anything else is not translated (None): the caller then
morphs where the shapes are, as before, rather than return coordinates
half translated.

The certificate: ``meta["certified"]`` of a local morph that ``auto``
certified stays (it speaks of the same morph, rounded to the inputs'
precision, and holds no coordinates); one not certified is dropped, so that
:func:`growmorph.validity` computes it on the world morph on first use, with
the reason in the caller's coordinates.
"""

import math
from dataclasses import replace

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon

from .baselines import ArapMorph, EdgeAngleMorph
from .baselines.rings import StackedMorph
from .core_increment import Decomposition, RingPlan
from .morphs import PathMorph
from .paths import VertexPaths
from .tolerance import bounding_box

__all__ = ["common_offset", "local_core", "plane_array", "to_local", "to_world"]

#: ``c = 0`` on an axis where the centre lies within ``FAR * q`` of the origin
#: (module notes): at 4 the inputs are within ``c / 2`` of ``c`` with margin.
FAR = 4.0

#: Per morph class, the attributes that hold coordinates; every other
#: attribute must be listed as translation-free, or the morph is not translated.
_COORDINATES = {
    PathMorph: ("source", "target"),  # and its paths, made anew
    EdgeAngleMorph: ("source", "target", "start", "end", "centre0", "centre1"),
    ArapMorph: ("source", "target", "start", "end", "_centre0", "_centre1"),
    StackedMorph: ("source", "target"),  # and its parts, translated one by one
}
_FREE = {
    PathMorph: ("method", "meta", "_rings", "paths", "interpolation"),
    EdgeAngleMorph: ("method", "meta", "l0", "l1", "turn0", "turn1", "first0", "first_turn",
                     "weights"),
    # arap's matrices are built from edge vectors, its solve holds vertex 0 at the
    # origin and adds the centres: only the centres and the meshes are positions
    ArapMorph: ("method", "meta", "triangulation", "faces", "outline", "stretch", "_column0",
                "_column1", "theta", "_G", "_G_free", "_det_source", "weights", "_rhs", "_lu",
                "end_gap", "guard_rounds", "guard_exhausted", "guard_flipped_frames"),
    StackedMorph: ("method", "meta", "parts", "_rings"),
}

#: ``meta`` keys without coordinates (counts, names, indices, lengths, parameters).
_FREE_META = frozenset({
    "part_methods", "schedule", "shift", "vertices", "parametrisation", "offset", "work",
    "pairs", "correspondence", "faces", "mesh_vertices", "crossings", "guard_rounds",
    "guard_exhausted", "guard_flipped_frames", "end_gap", "source_rings", "target_rings",
})

#: ``meta`` keys that hold an input ring's index or kind (the parts of a stacked
#: morph carry their ring's ``ring_pairs`` entry), translation-free when they are
#: ints, strings or None.
_INDEX_META = frozenset({"kind", "source", "target"})

#: The certificate's keys (:class:`growmorph.morphs.PathMorph` computes them on first use).
_CERTIFICATE = ("certified", "first_invalid_t", "validity")


def _coordinates(shape):
    """All coordinates of a shape as ``(K, 2)`` float64, or None when they cannot be read
    as a plane shape (the method then reports the problem as before)."""
    if isinstance(shape, Polygon | MultiPolygon):
        if shape.is_empty or shapely.has_z(shape):
            return None
        return shapely.get_coordinates(shape)
    if isinstance(shape, shapely.Geometry):
        return None
    pts = _points(shape)
    return pts if pts is not None and len(pts) else None


def _points(shape):
    """``shape`` read as an ``(N, 2)`` float64 array, or None when it is none."""
    try:
        pts = np.asarray(shape, dtype=np.float64)
    except (TypeError, ValueError):
        return None
    return pts if pts.ndim == 2 and pts.shape[1] == 2 else None


def _power_of_two_at_least(size: float) -> float:
    """The smallest power of two ``>= size`` (``size > 0``, finite), exactly."""
    mantissa, exponent = math.frexp(size)  # size = mantissa * 2**exponent, 0.5 <= mantissa < 1
    return math.ldexp(1.0, exponent - 1 if mantissa == 0.5 else exponent)


def common_offset(source, target):
    """The offset ``c`` that brings both shapes near the origin (module notes), or None.

    Parameters
    ----------
    source, target : (N, 2) array-like, shapely Polygon or MultiPolygon

    Returns
    -------
    (2,) float64 or None
        None when both axes need no offset (the shapes are near the origin),
        or when the coordinates cannot be read or are not finite: the method
        then sees the inputs untouched.

    Examples
    --------
    >>> common_offset([[0, 0], [2, 0], [0, 2]], [[1, 1], [3, 1], [1, 3]]) is None
    True
    >>> common_offset([[1e6, 0], [1e6 + 2, 0], [1e6, 2]], [[1e6, 0], [1e6 + 1, 1], [1e6, 1]])
    array([1000000.,       0.])
    """
    a, b = _coordinates(source), _coordinates(target)
    if a is None or b is None:
        return None
    # Python floats from here: a handful of numpy scalar calls would cost more than the box
    (x0, y0), (x1, y1) = (v.tolist() for v in bounding_box(np.concatenate([a, b])))
    if not all(map(math.isfinite, (x0, y0, x1, y1))):  # NaN and inf reach the box
        return None
    size = math.hypot(x1 - x0, y1 - y0)
    if not (math.isfinite(size) and size > 0):
        return None
    q = _power_of_two_at_least(size)
    # halves first: no overflow near the largest floats
    centre = (x0 / 2 + x1 / 2, y0 / 2 + y1 / 2)
    if not all(math.isfinite(m / q) for m in centre):
        # a shape some 2^1000 times smaller than its distance from the origin: far
        # below the rounding of its own coordinates, nothing to keep; left as it is
        return None
    # round() ties to even, as np.round
    c = [round(m / q) * q if abs(m) >= FAR * q else 0.0 for m in centre]
    return None if c == [0.0, 0.0] else np.array(c, dtype=np.float64)


def plane_array(shape):
    """``shape`` as an ``(N, 2)`` float64 array when it is a sequence of points (it is
    read once, here, and the method takes the array as it would the sequence); a shapely
    geometry, an array already, or what cannot be read as points goes on as it is (the
    method says what is wrong with it)."""
    if isinstance(shape, shapely.Geometry | np.ndarray):
        return shape
    pts = _points(shape)
    return shape if pts is None else pts


def to_local(shape, c):
    """``shape`` translated by ``-c``, exactly (module notes); a new object.

    Parameters
    ----------
    shape : (N, 2) array-like, shapely Polygon or MultiPolygon
        One that :func:`common_offset` could read.
    c : (2,) float64
    """
    if isinstance(shape, shapely.Geometry):
        return shapely.transform(shape, lambda xy: xy - c)
    return np.asarray(shape, dtype=np.float64) - c


def local_core(core, c):
    """The ``core`` option in local coordinates: a point ``(x, y)`` is translated, an
    index or None is no position; what is neither goes on as it is (the method says
    what it expected)."""
    if core is None or isinstance(core, int | np.integer):
        return core
    try:
        x, y = (float(v) for v in core)
    except (TypeError, ValueError):
        return core
    return (x - float(c[0]), y - float(c[1]))


def to_world(morph, c, options: dict | None = None):
    """The morph computed in local coordinates, translated by ``+c``; None if it holds
    something :mod:`growmorph._local_origin` does not know (module notes).

    Parameters
    ----------
    morph : Morph
        As the method returned it; not changed.
    c : (2,) float64
    options : dict, optional
        The caller's options: ``meta["options"]["core"]`` gets the caller's
        ``core`` back.
    """
    kind = type(morph)
    if kind not in _COORDINATES or not set(vars(morph)) <= {*_COORDINATES[kind], *_FREE[kind]}:
        return None
    meta = _world_meta(morph.meta, c, options or {})
    if meta is None:
        return None
    if kind is PathMorph:
        p = morph.paths
        rings = None if len(morph.rings) == 1 else morph.rings
        return PathMorph(morph.source + c, morph.target + c,
                         VertexPaths(p.times, p.points + c, p.counts), morph.method,
                         morph.interpolation, meta, rings=rings)
    world = object.__new__(kind)  # the method's own state, copied: nothing is recomputed
    world.__dict__.update(vars(morph))
    for name in _COORDINATES[kind]:
        setattr(world, name, getattr(morph, name) + c)
    world.meta = meta
    if kind is StackedMorph:
        parts = [to_world(part, c) for part in morph.parts]
        if any(part is None for part in parts):
            return None
        world.parts = tuple(parts)
    if kind is ArapMorph:
        world.triangulation = meta["triangulation"]
    return world


def _world_meta(meta, c, options: dict):
    """``meta`` with its coordinates translated by ``+c``; None for an unknown key."""
    out = {}
    data = dict(meta)  # the certificate's keys only when computed (no lazy computation here)
    if data.get("certified") is False:
        data = {k: v for k, v in data.items() if k not in _CERTIFICATE}
    for key, value in data.items():
        if key in _FREE_META or key in _CERTIFICATE:
            out[key] = value
        elif key in _INDEX_META and (value is None or isinstance(value, int | str)):
            out[key] = value
        elif key == "point":  # the pole of an unpaired ring (a part of a stacked morph)
            out[key] = None if value is None else (np.asarray(value) + c).tolist()
        elif key == "options":
            out[key] = {**value, **({"core": options["core"]} if "core" in value
                                    and "core" in options else {})}
        elif key == "decomposition" and isinstance(value, Decomposition):
            out[key] = _world_decomposition(value, c)
        elif key == "ring_plan":
            plans = [_world_plan(plan, c) for plan in value]
            if any(plan is None for plan in plans):
                return None
            out[key] = plans
        elif key == "ring_pairs":
            out[key] = [{**about, "point": (np.asarray(about["point"]) + c).tolist()}
                        if about.get("point") is not None else dict(about) for about in value]
        elif key == "triangulation":
            out[key] = value._replace(source_points=value.source_points + c,
                                      target_points=value.target_points + c)
        else:
            return None
    return out


def _world_decomposition(dec, c):
    parts = tuple(replace(p, c0=p.c0 + c, c1=p.c1 + c) for p in dec.parts)
    return replace(dec, source=dec.source + c, target=dec.target + c, core=dec.core + c,
                   parts=parts)


def _world_plan(plan, c):
    if not isinstance(plan, RingPlan):
        return None
    morph = None if plan.morph is None else to_world(plan.morph, c)
    if plan.morph is not None and morph is None:
        return None
    point = None if plan.point is None else tuple((np.asarray(plan.point) + c).tolist())
    return replace(plan, point=point, morph=morph)
