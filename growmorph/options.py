"""One home for option names, their choices and their checks.

The command line (``growmorph.cli``), the editor (``gui.model``) and the
writers (``growmorph.io``) read the choices and check values here, so a
new method or a new schedule appears everywhere at once, and a bad value
gets the same message wherever it is given. Every check raises
:class:`~growmorph.errors.InvalidOptionError` saying what was expected,
what arrived and, where it helps, an example of a good value.
"""

import math

import numpy as np

from .core_increment import GROWING_METHODS, SCHEDULES, TIMINGS
from .errors import InvalidOptionError
from .paths import INTERPOLATIONS

__all__ = [
    "ALIGNS",
    "INTERPOLATIONS",
    "PROJECTION_STEPS",
    "SCHEDULES",
    "TIMINGS",
    "colour",
    "default_method",
    "growth_methods",
    "methods",
    "number",
    "part_methods",
    "resample",
    "whole",
]

#: How the command line places the target on the source.
ALIGNS = ("none", "centre", "bbox")
#: One-step or two-step projection growing.
PROJECTION_STEPS = (1, 2)


def methods() -> tuple:
    """Every method name :func:`growmorph.morph` takes, in its order."""
    from .api import METHODS

    return tuple(METHODS)


def default_method() -> str:
    """The method used when none is named (``growmorph.api.DEFAULT_METHOD``)."""
    from . import api

    return getattr(api, "DEFAULT_METHOD", "perimeter")


def growth_methods() -> tuple:
    """The core-increment methods (the ones that take growth options), ``auto`` included."""
    return tuple(m for m in methods() if m in GROWING_METHODS or m == "auto")


def part_methods() -> tuple:
    """The growing methods one part can be given (``projection-2`` included)."""
    return tuple(GROWING_METHODS)


def whole(value, name: str, lo: int | None = None, hi: int | None = None) -> int:
    """``value`` as an int in ``[lo, hi]`` (a bool or a fraction is refused)."""
    if isinstance(value, str):
        try:
            value = int(value.strip())
        except ValueError as err:
            raise InvalidOptionError(f"{name}: expected a whole number, got {value!r}") from err
    if isinstance(value, bool) or not isinstance(value, int):
        if isinstance(value, (bool, np.bool_)):
            raise InvalidOptionError(f"{name}: expected a whole number, got {value!r}")
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        elif hasattr(value, "__index__"):  # numpy integers
            value = int(value.__index__())
        else:
            raise InvalidOptionError(f"{name}: expected a whole number, got {value!r}")
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        raise InvalidOptionError(f"{name}: expected a whole number {_range(lo, hi)}, "
                                 f"got {value}")
    return value


def number(value, name: str, lo: float | None = None, hi: float | None = None,
           above: bool = False) -> float:
    """``value`` as a finite float, ``>= lo`` (``> lo`` with ``above``) and ``<= hi``."""
    try:
        if isinstance(value, bool):
            raise TypeError
        x = float(value.strip() if isinstance(value, str) else value)
    except (TypeError, ValueError) as err:
        raise InvalidOptionError(f"{name}: expected a number, got {value!r}") from err
    bad = (not math.isfinite(x) or (lo is not None and (x <= lo if above else x < lo))
           or (hi is not None and x > hi))
    if bad:
        want = f"> {lo:g}" if above and hi is None else _range(lo, hi)
        if above and hi is not None:
            want = f"in ({lo:g}, {hi:g}]"
        raise InvalidOptionError(f"{name}: expected a number {want}, got {value!r}")
    return x


def _range(lo, hi) -> str:
    if lo is not None and hi is not None:
        return f"from {lo:g} to {hi:g}"
    if lo is not None:
        return f">= {lo:g}"
    return f"<= {hi:g}"


def resample(value, name: str = "resample"):
    """``None``, ``'auto'`` or an edge length > 0."""
    if value is None or value == "auto":
        return value
    try:
        return number(value, name, 0.0, above=True)
    except InvalidOptionError as err:
        raise InvalidOptionError(f"{name}: expected 'auto' or an edge length > 0, "
                                 f"got {value!r}") from err


def colour(value, name: str = "colour", allow_none: bool = False):
    """A colour as ``'#rrggbb'``; ``None`` for ``'none'`` (or ``None``) when allowed.

    Takes what SVG takes: names (``'red'``, ``'steelblue'``), ``#rgb``,
    ``#rrggbb``, ``rgb(r, g, b)`` and ``hsl(h, s%, l%)``, and ``(r, g, b)``
    tuples of 0..255. The SVG and raster writers both check colours here,
    so a colour either works for every output or is refused for all.
    """
    if value is None or (isinstance(value, str) and value.strip().lower() == "none"):
        if allow_none:
            return None
        raise InvalidOptionError(f"{name}: a colour is needed here, not {value!r}; "
                                 "give a name such as 'red' or a value such as '#3a7bd5'")
    rgb = None
    if isinstance(value, str):
        from PIL import ImageColor

        try:
            rgb = ImageColor.getrgb(value.strip())
        except ValueError:
            rgb = None
        if rgb is not None and len(rgb) == 4 and rgb[3] != 255:
            raise InvalidOptionError(f"{name}: {value!r} is translucent; give an opaque colour "
                                     "such as '#3a7bd5'")
    elif isinstance(value, (tuple, list)) and len(value) == 3:
        try:
            rgb = tuple(whole(c, name, 0, 255) for c in value)
        except InvalidOptionError:
            rgb = None
    if rgb is None:
        hint = "; 'none' for no colour" if allow_none else ""
        raise InvalidOptionError(f"{name}: {value!r} is not a colour; give a name such as "
                                 f"'red', '#3a7bd5' or 'rgb(58, 123, 213)'{hint}")
    r, g, b = rgb[:3]
    return f"#{r:02x}{g:02x}{b:02x}"
