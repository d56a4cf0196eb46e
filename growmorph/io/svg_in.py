"""Reading shapes from SVG files, safely.

SVG files come from anywhere, so the document is parsed with ``defusedxml``
(no entity expansion, no external entities or DTD fetching, no network or
file access), after a size check; path data is parsed by svgpathtools.

Every shape element (``path``, ``polygon``, closed ``polyline``, ``rect``,
``circle``, ``ellipse``) is read with the transforms of its groups and its
own applied; curves and arcs are flattened adaptively so that no chord is
further than ``tolerance * size`` from the curve (``size``: the diagonal of
the shape's bounding box); y is flipped to growmorph's y-up convention.
Elements inside ``defs``, ``clipPath``, ``mask``, ``symbol``, ``marker`` and
``pattern`` are not drawn and are skipped; ``use`` is not resolved.
"""

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import Polygon

from ..errors import InvalidShapeError, SvgError, UnsupportedShapeError
from ..geometry import as_ring, signed_area

__all__ = ["MAX_BYTES", "SvgShape", "list_shapes", "parse_source", "read_shape"]

#: Largest SVG accepted, in bytes.
MAX_BYTES = 20 * 1024 * 1024
#: Default chord tolerance, relative to the shape's size.
TOLERANCE = 1e-3

_SVG_NS = "{http://www.w3.org/2000/svg}"
_SHAPES = ("path", "polygon", "polyline", "rect", "circle", "ellipse")
_HIDDEN = ("defs", "clipPath", "mask", "symbol", "marker", "pattern", "title", "desc",
           "metadata", "style", "script")
_NUMBER = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(px)?\s*$")
_POINTS = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
#: The path commands of SVG 1.1.
_COMMANDS = "MmZzLlHhVvCcSsQqTtAa"
_NOT_DATA = re.compile(rf"[^{_COMMANDS}\s,]")
_WHERE = re.compile(r"\[\s*([-+0-9.eE]+)\s+([-+0-9.eE]+)")


@dataclass(frozen=True)
class SvgShape:
    """One shape element of an SVG file.

    Attributes
    ----------
    id : str or None
        The element's ``id``.
    tag : str
    index : int
        Position among the file's shape elements (0-based).
    subpaths : tuple of (K, 2) float64
        The flattened subpaths, y-up, in file order.
    closed : tuple of bool
        Per subpath: whether it is closed.
    """

    id: str | None
    tag: str
    index: int
    subpaths: tuple = field(repr=False)
    closed: tuple

    @property
    def name(self) -> str:
        return self.id if self.id else f"{self.tag}[{self.index}]"

    @property
    def n_vertices(self) -> int:
        return int(sum(len(s) for s in self.subpaths))

    @property
    def area(self) -> float:
        """Area of the largest closed subpath (0 if none)."""
        areas = [abs(signed_area(s)) for s, c in zip(self.subpaths, self.closed)
                 if c and len(s) >= 3]
        return max(areas, default=0.0)

    @property
    def valid(self) -> bool:
        """One closed subpath forming a simple polygon."""
        if len(self.subpaths) != 1 or not self.closed[0] or len(self.subpaths[0]) < 3:
            return False
        return bool(Polygon(self.subpaths[0]).is_valid)

    def ring(self, subpath: int | None = None) -> np.ndarray:
        """The shape as a normalised ring (see :func:`growmorph.as_ring`).

        Raises
        ------
        UnsupportedShapeError
            Several subpaths (holes or separate pieces) and no ``subpath`` chosen.
        SvgError
            The chosen subpath is not closed or does not exist.
        """
        closed = [i for i, c in enumerate(self.closed) if c]
        if subpath is None:
            if len(self.subpaths) > 1:
                listing = ", ".join(
                    f"{i}: {len(s)} vertices{'' if c else ', open'}"
                    for i, (s, c) in enumerate(zip(self.subpaths, self.closed)))
                raise UnsupportedShapeError(
                    f"{self.name} has {len(self.subpaths)} subpaths ({listing}); holes and "
                    "several pieces are not supported yet: pick one with subpath=K "
                    "(--source-subpath K / --target-subpath K on the command line)"
                )
            subpath = 0
        if not 0 <= subpath < len(self.subpaths):
            raise SvgError(f"{self.name} has no subpath {subpath} "
                           f"(it has {len(self.subpaths)})")
        if subpath not in closed:
            raise SvgError(f"{self.name}: subpath {subpath} is not closed; "
                           "only closed outlines can be morphed: end its path data with Z")
        ring = self.subpaths[subpath]
        crossing = _crossing_point(ring)
        if crossing is not None:
            x, y = crossing
            raise InvalidShapeError(
                f"{self.name} crosses itself at ({x:.6g}, {-y + 0.0:.6g}) (SVG coordinates, "
                "y down); redraw the outline there so that it does not cross, or pick "
                "another shape with #id")
        try:
            return as_ring(ring, self.name)
        except InvalidShapeError as err:
            raise InvalidShapeError(f"{err}; fix the outline in the SVG file") from err


def _crossing_point(ring):
    """Where a closed outline (y-up) first crosses itself, or None if it is simple."""
    ring = np.asarray(ring, dtype=np.float64)
    if len(ring) < 3 or not np.isfinite(ring).all():
        return None
    reason = shapely.is_valid_reason(Polygon(ring))
    if not reason.startswith(("Self-intersection", "Ring Self-intersection")):
        return None
    m = _WHERE.search(reason)
    return (float(m.group(1)), float(m.group(2))) if m else None


def _label(source):
    """The file name to put in front of messages, or None for SVG text."""
    if isinstance(source, bytes) or (isinstance(source, str) and source.lstrip().startswith("<")):
        return None
    return str(source)


def _named(err, label):
    """``err`` again, with the file named first (unless its message names it already)."""
    if label is None or label in str(err):
        return err
    return type(err)(f"{label}: {err}")


def parse_source(spec: str):
    """Split ``file.svg#id`` into ``(path, id or None)``."""
    path, sep, ident = str(spec).partition("#")
    return path, (ident if sep and ident else None)


def _read_text(source) -> bytes:
    if isinstance(source, bytes):
        data = source
    elif isinstance(source, str) and source.lstrip().startswith("<"):
        data = source.encode()
    else:
        path = Path(source)
        try:
            size = path.stat().st_size
        except OSError as err:
            raise SvgError(f"cannot read {path}: {err.strerror}; check the file name") from err
        if size > MAX_BYTES:
            raise SvgError(f"{path} is {size} bytes; the limit is {MAX_BYTES} bytes")
        data = path.read_bytes()
    if len(data) > MAX_BYTES:
        raise SvgError(f"the SVG is {len(data)} bytes; the limit is {MAX_BYTES} bytes")
    return data


def _parse_xml(data: bytes):
    import defusedxml
    from defusedxml import ElementTree as SafeET

    try:
        return SafeET.fromstring(data, forbid_dtd=False, forbid_entities=True,
                                 forbid_external=True)
    except defusedxml.DefusedXmlException as err:
        raise SvgError(f"refused an unsafe SVG ({type(err).__name__}: entities, external "
                       "references and DTD fetching are not allowed); remove the "
                       "<!DOCTYPE> and its entities") from err
    except SafeET.ParseError as err:
        raise SvgError(f"malformed SVG/XML: {err}; save the file again from a drawing "
                       "program") from err


def _local(tag) -> str:
    return tag.rsplit("}", 1)[-1] if isinstance(tag, str) else ""


def _number(value, what: str, default=None) -> float:
    if value is None:
        if default is None:
            raise SvgError(f"missing {what}")
        return default
    m = _NUMBER.match(str(value))
    if not m:
        raise SvgError(f"{what}: expected a number (user units or px), got {value!r}")
    return float(m.group(1))


def _matrix(transform, name):
    from svgpathtools import parse_transform

    if not transform:
        return np.eye(3)
    try:
        mat = np.asarray(parse_transform(transform, strict=True), dtype=np.float64)
    except Exception as err:  # svgpathtools raises several types on bad input
        raise SvgError(f"{name}: bad transform {transform!r} ({err})") from err
    if not np.isfinite(mat).all():
        raise SvgError(f"{name}: bad transform {transform!r}")
    return mat


def _path_data(el, tag, name) -> str:
    from svgpathtools.svg_to_paths import ellipse2pathd, rect2pathd

    if tag == "path":
        d = el.get("d", "")
        bad = _NOT_DATA.search(_POINTS.sub(" ", d))
        if bad:
            raise SvgError(f"{name}: unknown path command {bad.group()!r} in d; SVG path data "
                           f"has only the commands {' '.join(_COMMANDS[::2])} (and lower case)")
        return d
    if tag in ("polygon", "polyline"):
        pts = _POINTS.findall(el.get("points", ""))
        if len(pts) % 2:
            raise SvgError(f"{name}: odd number of coordinates in points")
        xy = [f"{pts[i]} {pts[i + 1]}" for i in range(0, len(pts), 2)]
        if not xy:
            return ""
        return "M" + " L".join(xy) + (" Z" if tag == "polygon" else "")
    if tag == "rect":
        attrs = {k: str(_number(el.get(k), f"{name}: {k}", 0.0))
                 for k in ("x", "y", "width", "height")}
        for k in ("rx", "ry"):
            if el.get(k) is not None:
                attrs[k] = str(_number(el.get(k), f"{name}: {k}"))
        if float(attrs["width"]) <= 0 or float(attrs["height"]) <= 0:
            return ""
        return rect2pathd(attrs)
    attrs = {k: str(_number(el.get(k), f"{name}: {k}", 0.0)) for k in ("cx", "cy")}
    if tag == "circle":
        attrs["r"] = str(_number(el.get("r"), f"{name}: r", 0.0))
        if float(attrs["r"]) <= 0:
            return ""
    else:
        attrs["rx"] = str(_number(el.get("rx"), f"{name}: rx", 0.0))
        attrs["ry"] = str(_number(el.get("ry"), f"{name}: ry", 0.0))
        if float(attrs["rx"]) <= 0 or float(attrs["ry"]) <= 0:
            return ""
    return ellipse2pathd(attrs)


def _flatten_segment(seg, tol, out):
    """Append points of ``seg`` after its start, chords within ``tol`` of it."""
    from svgpathtools import Line

    if isinstance(seg, Line):
        out.append(seg.end)
        return
    # Curves and arcs: at least 4 pieces (an S-curve's midpoint lies on its
    # chord), then halve every piece whose middle is off its chord.
    stack = [(0.75, 1.0), (0.5, 0.75), (0.25, 0.5), (0.0, 0.25)]
    while stack:
        t0, t1 = stack.pop()
        a, b = seg.point(t0), seg.point(t1)
        tm = 0.5 * (t0 + t1)
        m = seg.point(tm)
        if abs(m - 0.5 * (a + b)) > tol and t1 - t0 > 1.0 / 65536:
            stack.append((tm, t1))
            stack.append((t0, tm))
        else:
            out.append(b)


def _flatten(path, tol):
    """Subpaths of an svgpathtools Path as lists of complex points, with closed flags."""
    subs = []
    for sub in path.continuous_subpaths():
        if len(sub) == 0:
            continue
        pts = [sub[0].start]
        for seg in sub:
            _flatten_segment(seg, tol, pts)
        closed = abs(pts[-1] - pts[0]) <= 1e-9 * max(1.0, abs(pts[0]))
        if closed:
            pts = pts[:-1]
        subs.append((pts, bool(closed)))
    return subs


def _shape_of(el, tag, index, mat, tolerance):
    from svgpathtools import parse_path

    ident = el.get("id")
    name = ident or f"{tag}[{index}]"
    d = _path_data(el, tag, name)
    if not d.strip():
        return SvgShape(ident, tag, index, (), ())
    try:
        path = parse_path(d)
    except Exception as err:  # svgpathtools raises ValueError, IndexError, ...
        raise SvgError(f"{name}: bad path data ({type(err).__name__}: {err})") from err
    if len(path) == 0:
        return SvgShape(ident, tag, index, (), ())
    ends = np.array([[seg.start, seg.end] for seg in path])
    if not np.isfinite(ends).all():
        raise SvgError(f"{name}: path data has a non-finite number")
    try:
        xmin, xmax, ymin, ymax = path.bbox()
    except Exception as err:
        raise SvgError(f"{name}: bad path data ({err})") from err
    # Flattened in the element's own units; a transform scales the error with the shape.
    tol = tolerance * (float(np.hypot(xmax - xmin, ymax - ymin)) or 1.0)
    subpaths, closed = [], []
    for pts, is_closed in _flatten(path, tol):
        z = np.asarray(pts, dtype=complex)
        xy = np.column_stack([z.real, z.imag, np.ones(len(z))]) @ mat.T
        ring = np.column_stack([xy[:, 0], -xy[:, 1]])  # y-down file -> y-up
        if not np.isfinite(ring).all():
            raise SvgError(f"{name}: path data has a non-finite number")
        closed.append(is_closed)
        subpaths.append(ring)
    return SvgShape(ident, tag, index, tuple(subpaths), tuple(closed))


def list_shapes(source, tolerance: float = TOLERANCE) -> list:
    """Every shape element of an SVG document, flattened.

    Parameters
    ----------
    source : str, path-like or bytes
        A file name, or the SVG text itself (str starting with ``<`` or bytes).
    tolerance : float
        Largest chord distance when flattening, relative to each shape's size.

    Returns
    -------
    list of SvgShape
    """
    try:
        return _list_shapes(source, tolerance)
    except SvgError as err:
        raise _named(err, _label(source)) from err


def _list_shapes(source, tolerance):
    try:
        ok = math.isfinite(float(tolerance)) and float(tolerance) > 0
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise SvgError(f"tolerance: expected a number > 0, got {tolerance!r}")
    root = _parse_xml(_read_text(source))
    if _local(root.tag) != "svg":
        raise SvgError(f"not an SVG document (the root element is <{_local(root.tag)}>)")
    shapes = []
    stack = [(root, np.eye(3))]
    while stack:
        el, parent = stack.pop()
        tag = _local(el.tag)
        if tag in _HIDDEN:
            continue
        name = el.get("id") or f"<{tag}>"
        mat = parent @ _matrix(el.get("transform"), name)
        if tag in _SHAPES:
            shapes.append(_shape_of(el, tag, len(shapes), mat, tolerance))
        stack.extend((child, mat) for child in reversed(list(el)))
    return shapes


def read_shape(source, shape_id: str | None = None, subpath: int | None = None,
               tolerance: float = TOLERANCE) -> np.ndarray:
    """Read one closed shape from an SVG file as a ring (y-up, counter-clockwise).

    Parameters
    ----------
    source : str or path-like
        ``file.svg`` or ``file.svg#id``; or the SVG text.
    shape_id : str, optional
        The element's id (overrides a ``#id`` in ``source``). Without one,
        the file's only closed shape, or else its largest.
    subpath : int, optional
        Which subpath of a shape with several (holes, pieces) to take.
    tolerance : float
        Chord tolerance for curves and arcs, relative to the shape's size.

    Raises
    ------
    SvgError
        Unreadable, unsafe or malformed file, bad path data, no closed shape,
        unknown id.
    UnsupportedShapeError
        Several subpaths and no ``subpath`` given.
    InvalidShapeError
        The outline is not a simple polygon.
    """
    if isinstance(source, (str, Path)) and not str(source).lstrip().startswith("<"):
        source, hash_id = parse_source(source)
        shape_id = shape_id or hash_id
    shapes = list_shapes(source, tolerance)
    try:
        if shape_id is not None:
            hit = [s for s in shapes if s.id == shape_id]
            if not hit:
                known = ", ".join(s.id for s in shapes if s.id)
                known = f"ids in the file: {known}" if known else "the file has no ids"
                raise SvgError(f"no shape with id {shape_id!r} ({known}); "
                               "`growmorph inspect FILE` lists the shapes")
            return hit[0].ring(subpath)
        usable = [s for s in shapes if any(s.closed)]
        if not usable:
            raise SvgError("the SVG holds no closed shape (path, polygon, rect, circle, "
                           "ellipse); draw one, or close an open path with Z")
        return max(usable, key=lambda s: s.area).ring(subpath)
    except (SvgError, InvalidShapeError, UnsupportedShapeError) as err:
        raise _named(err, _label(source)) from err
