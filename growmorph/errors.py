"""The growmorph error hierarchy.

Every error a user can cause (a bad shape, shapes that do not overlap, an
unknown option) is a :class:`GrowmorphError`, so front ends (the CLI, the
editor) can catch one class and show its message instead of a traceback.
Messages say what was expected, what arrived and what to do.
"""

__all__ = [
    "ContainmentError",
    "GrowmorphError",
    "InvalidOptionError",
    "InvalidShapeError",
    "NoOverlapError",
    "SvgError",
    "UnsupportedShapeError",
    "WriteError",
]


class GrowmorphError(Exception):
    """Base class of every error growmorph raises on purpose."""


class InvalidShapeError(GrowmorphError, ValueError):
    """A shape is not a simple polygon: wrong array shape, NaN, too few
    vertices, zero area or a self-intersecting outline."""


class NoOverlapError(GrowmorphError):
    """Core-increment needs the two shapes to overlap: their intersection
    (the core) is empty or has no area."""


class ContainmentError(GrowmorphError):
    """One shape lies inside the other in a way the method cannot handle."""


class SvgError(GrowmorphError):
    """An SVG file could not be read safely or holds no usable shape."""


class UnsupportedShapeError(GrowmorphError):
    """A valid shape the method cannot take yet (holes, several parts)."""


class InvalidOptionError(GrowmorphError, ValueError):
    """An option has an unknown name or a value out of its range."""


class WriteError(GrowmorphError, OSError):
    """An output file cannot be written: it is an input, a folder, in a
    missing folder, or the system refused (permissions, a full disk)."""


def check_choice(name: str, value, choices):
    """Raise :class:`InvalidOptionError` unless ``value`` is one of ``choices``."""
    try:
        ok = value in choices
    except TypeError:  # an unhashable value for a dict or set of choices
        ok = False
    if not ok:
        raise InvalidOptionError(f"{name}: expected one of {tuple(choices)}, got {value!r}")
    return value
