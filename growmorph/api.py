"""``growmorph.morph``: one entry point for every morphing method."""

import functools
import inspect

from ._local_origin import common_offset, local_core, plane_array, to_local, to_world
from .baselines import arap, edge_angle, linear, merging, sederberg
from .core_increment import core_increment
from .errors import GrowmorphError, InvalidOptionError
from .morphs import Morph

__all__ = ["DEFAULT_METHOD", "METHODS", "morph"]

#: The method of :func:`morph` when none is named: the first certified
#: core-increment morph (see :mod:`growmorph.core_increment.auto`). The
#: thesis's methods are one word away: ``method="perimeter"`` etc.
DEFAULT_METHOD = "auto"

#: Method names accepted by :func:`morph`, each with the function behind it.
METHODS = {
    "perimeter": core_increment,
    "half-line": core_increment,
    "projection": core_increment,
    "geodesic": core_increment,
    "auto": core_increment,
    "linear": linear,
    "merging": merging,
    "sederberg": sederberg,
    "edge-angle": edge_angle,
    "arap": arap,
}


@functools.cache
def _keywords(fn):
    """The option names ``fn`` takes after source and target (None: any, it has ``**``).

    Kept per method: checking names against a set costs a microsecond, where
    ``inspect.Signature.bind`` cost a quarter of a simple morph.
    """
    params = list(inspect.signature(fn).parameters.values())[2:]
    if any(p.kind is p.VAR_KEYWORD for p in params):
        return None
    return frozenset(p.name for p in params if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY))


def morph(source, target, method: str = DEFAULT_METHOD, **options) -> Morph:
    """Morph ``source`` into ``target`` with the named method.

    Parameters
    ----------
    source, target : (N, 2) array-like, shapely Polygon (holes allowed) or MultiPolygon
        Shapes with holes or several pieces give a morph of several rings
        (``m.rings``, ``m.geometry(t)``).
    method : str
        One of :data:`METHODS`: the core-increment growing methods
        ``'perimeter'``, ``'half-line'``, ``'projection'``, ``'geodesic'``
        and ``'auto'`` (the default, :data:`DEFAULT_METHOD`: the first
        certified morph; :func:`growmorph.core_increment`), or the baselines ``'linear'``,
        ``'merging'``, ``'sederberg'``, ``'edge-angle'`` and ``'arap'``
        (:mod:`growmorph.baselines`). ``'arap'`` is as-rigid-as-possible
        interpolation (Alexa et al. 2000) on a compatible triangulation of
        the two shapes (thesis 4.2.4): rigid parts stay rigid, a rotated
        copy stays congruent; it takes simple polygons only (no holes, one
        piece) and keeps the triangles in ``m.meta["faces"]``
        (``m.mesh_frames(ts)`` gives all their vertices).
    **options
        Passed to the method; an option the method does not take is an
        :class:`InvalidOptionError`.

    Returns
    -------
    Morph
        ``m.at(t)`` is ``(M, 2)``, ``m.frames(21)`` is ``(21, M, 2)``.

    Notes
    -----
    Shapes far from the origin compared with their size are morphed near
    it and the morph is translated back (:mod:`growmorph._local_origin`):
    by a multiple of a power of two, so that both translations are exact on
    the inputs, and the first and last frames are the input vertices bit
    for bit. Shapes near the origin are morphed as they are.

    Examples
    --------
    >>> import growmorph
    >>> m = growmorph.morph([[0, 0], [2, 0], [2, 2], [0, 2]],
    ...                     [[1, 1], [3, 1], [3, 3], [1, 3]], method="projection")
    >>> m.frames(21).shape[0]
    21
    """
    try:
        fn = METHODS[method]
    except (KeyError, TypeError):
        raise InvalidOptionError(
            f"method: expected one of {sorted(METHODS)}, got {method!r}"
        ) from None
    # check the option names first, so that a TypeError inside is a bug, not a user error
    known = _keywords(fn)
    unknown = [] if known is None else sorted(set(options) - known)
    if unknown:
        takes = sorted(known - {"method"})
        raise InvalidOptionError(
            f"method {method!r}: unknown option {unknown[0]!r}; it takes "
            + (", ".join(takes) if takes else "no options"))
    source, target = plane_array(source), plane_array(target)
    offset = common_offset(source, target)
    if offset is None:
        return fn(source, target, method=method, **options)
    local_options = options
    if "core" in options:
        local_options = {**options, "core": local_core(options["core"], offset)}
    try:
        local = fn(to_local(source, offset), to_local(target, offset), method=method,
                   **local_options)
    except GrowmorphError:
        # done again where the shapes are, so that the error names the caller's coordinates
        local = None
    world = None if local is None else to_world(local, offset, options)
    # None: a morph holding what the translation back does not know; computed as before
    return fn(source, target, method=method, **options) if world is None else world
