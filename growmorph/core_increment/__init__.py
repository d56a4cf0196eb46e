"""Core-increment morphing (thesis chapter 8): decompose, grow each part, merge.

The intersection of the two shapes (the core) stays fixed; the parts of the
source wither into it and the parts of the target grow out of it. No
correspondence is computed.

The front is :func:`core_increment` (``growmorph.morph`` calls it for the
growing methods); the steps are modules: :mod:`.decomposition`, :mod:`.growing`,
:mod:`.geodesic`, :mod:`.auto`, :mod:`.merger`.
"""

import numpy as np  # noqa: F401 (the examples use it)

from ..errors import InvalidOptionError, check_choice
from ..geometry import as_ring
from ..geometry import resample as resample_ring
from ..morphs import PathMorph
from ..shapes import is_simple
from .auto import choose
from .compound import RingPlan, core_increment_rings, resample_length
from .decomposition import GROW, VANISH, Decomposition, Part, decompose, decompose_rings
from .growing import GROWING_METHODS, GrowthPaths, grow
from .merger import SCHEDULES, TIMINGS, merge

__all__ = [
    "GROW",
    "GROWING_METHODS",
    "SCHEDULES",
    "TIMINGS",
    "VANISH",
    "Decomposition",
    "GrowthPaths",
    "Part",
    "RingPlan",
    "core_increment",
    "core_increment_rings",
    "decompose",
    "grow",
    "merge",
]

def _method_name(method, projection_steps):
    if method == "projection" and projection_steps == 2:
        return "projection-2"
    return method


def default_schedule(method: str) -> str:
    """The schedule used when none is asked for.

    The thesis's methods run all parts at once (``'simultaneous'``, as in
    8.2); geodesic growth and ``auto`` run the vanishing parts first
    (``'sequential'``): a piece of the intersection that is not the core
    belongs to a vanishing and a growing part, which would otherwise sweep
    through each other.
    """
    return "sequential" if method in ("geodesic", "auto") else "simultaneous"


def core_increment(source, target, method: str = "perimeter", *, core=None,
                   part_methods=None, projection_steps: int = 1, resample=None,
                   timing: str = "steps", interpolation: str = "linear",
                   schedule: str | None = None) -> PathMorph:
    """Core-increment morph of two overlapping simple polygons.

    Shapes with holes or several pieces go to :func:`core_increment_rings`
    (:mod:`.compound`): every pair of rings by this function, unpaired
    rings collapsing into a point.

    Parameters
    ----------
    source, target : (N, 2) array-like or shapely.geometry.Polygon
        Simple polygons that overlap. Their mutual position is the main
        control: the overlap is the core that stays fixed.
    method : {'perimeter', 'half-line', 'projection', 'geodesic', 'auto'}
        Growing method for every part: the thesis's (8.2.2-8.2.4), geodesic
        growth (:mod:`.geodesic`: every vertex on its shortest path inside
        the part, the frame a sampling of the distance's sublevel set), or
        ``'auto'``: the first *certified* morph (:func:`growmorph.validity`)
        of a fixed list of tries (:mod:`.auto`); then ``meta["certified"]``
        and ``meta["first_invalid_t"]`` are filled in.
    core : None, int or (x, y), optional
        Which piece of the intersection is the core (default: the largest).
    part_methods : dict, optional
        ``{part id: method}`` overrides per part (8.2.6); ids are those of
        ``decompose(source, target).parts``. Also takes ``'projection-2'``.
    projection_steps : {1, 2}
        One-step or two-step projection growing.
    resample : None, 'auto' or float
        Subdivide both outlines first so that no edge is longer than this
        (``'auto'``: the mean edge length of both). Changes the look a lot
        (8.2.6); the outlines themselves are kept exactly.
    timing : {'steps', 'arc'}
        Equal time per topological step, or equal speed (see :mod:`.merger`).
    interpolation : {'linear', 'cubic'}
        Between knots: straight, or shape-preserving cubic (PCHIP).
    schedule : {None, 'simultaneous', 'sequential'}
        All parts at once (the thesis) or vanishing first, then growing;
        None: the method's default (:func:`default_schedule`).

    Returns
    -------
    PathMorph
        ``meta["decomposition"]`` is the :class:`Decomposition`,
        ``meta["part_methods"]`` the method used for each part id.

    Raises
    ------
    InvalidShapeError
        A shape is not a valid polygon.
    NoOverlapError
        Two simple polygons that do not overlap (shapes with holes or
        several pieces never raise it: unpaired rings collapse).
    InvalidOptionError
        An unknown option value.

    Examples
    --------
    >>> square = [[0, 0], [2, 0], [2, 2], [0, 2]]
    >>> m = core_increment(square, [[1, 1], [3, 1], [3, 3], [1, 3]])
    >>> m.frames(5).shape[0], bool(np.allclose(m.at(0.0)[0], m.at(1.0)[0]))
    (5, True)
    """
    check_choice("method", method, (*GROWING_METHODS[:3], "geodesic", "auto"))
    check_choice("projection_steps", projection_steps, (1, 2))
    check_choice("timing", timing, TIMINGS)
    if schedule is not None:
        check_choice("schedule", schedule, SCHEDULES)
    if not (is_simple(source) and is_simple(target)):
        if core is not None or part_methods:
            raise InvalidOptionError(
                "core and part_methods apply to two simple polygons; shapes with holes or "
                "several pieces pair their rings themselves (core_increment_rings)")
        return core_increment_rings(source, target, method, projection_steps=projection_steps,
                                    resample=resample, timing=timing,
                                    interpolation=interpolation, schedule=schedule)
    a = as_ring(source, "source")
    b = as_ring(target, "target")
    length = resample_length(resample, (a, b))
    ra, rb = (a, b) if length is None else (resample_ring(a, length), resample_ring(b, length))
    dec = decompose_rings(ra, rb, core)
    overrides = dict(part_methods or {})
    unknown = set(overrides) - {p.id for p in dec.parts}
    if unknown:
        raise InvalidOptionError(
            f"part_methods: no part with id {sorted(unknown)}; "
            f"the parts are {[p.id for p in dec.parts]}"
        )
    growth, chosen, auto_ids, geodesic = {}, {}, [], []
    for part in dec.parts:
        name = _method_name(overrides.get(part.id, method), projection_steps)
        if name == "auto":
            auto_ids.append(part.id)
        elif name == "geodesic":
            geodesic.append(part)
            chosen[part.id] = name
        else:
            growth[part.id] = grow(name, part.c1, part.c0, part.contact == "cut")
            chosen[part.id] = name
    if geodesic:  # in one batch: grow's geodesic growth, part by part, to the bit
        from .geodesic import geodesic_parts  # on first use, as grow imports it

        batch = geodesic_parts([(p.c1, p.c0, p.contact == "cut") for p in geodesic])
        growth.update((p.id, g) for p, g in zip(geodesic, batch))
    certificate = None
    if auto_ids:
        paths, chosen, schedule_used, certificate = choose(
            dec, auto_ids, growth, chosen, source=a, target=b, timing=timing,
            schedule=schedule, interpolation=interpolation)
    else:
        schedule_used = schedule or default_schedule(method)
        paths = merge(dec, growth, timing, schedule_used)
    meta = {
        "decomposition": dec,
        "part_methods": chosen,
        "schedule": schedule_used,
        "options": {"method": method, "core": core, "projection_steps": projection_steps,
                    "resample": resample, "timing": timing, "interpolation": interpolation,
                    "schedule": schedule},
    }
    m = PathMorph(a, b, paths, method, interpolation, meta)
    if certificate is not None:
        m.meta.update(certified=certificate.certified,
                      first_invalid_t=certificate.first_invalid_t, validity=certificate)
    return m
