"""Reading shapes from SVG files, safely.

SVG files come from anywhere, so the document is parsed with ``defusedxml``
(no entity expansion, no external entities or DTD fetching, no network or
file access), after a size check; path data is parsed by svgpathtools.

Every shape element (``path``, ``polygon``, ``polyline``, ``line``,
``rect``, ``circle``, ``ellipse``) is read with the transforms of its groups and its
own applied; curves and arcs are flattened adaptively so that no chord is
further than ``tolerance * size`` from the curve (``size``: the diagonal of
the shape's bounding box); y is flipped to growmorph's y-up convention.
Elements inside ``defs``, ``clipPath``, ``mask``, ``symbol``, ``marker`` and
``pattern`` are not drawn and are skipped; ``use`` is not resolved.

What a shape *draws* is what a browser fills (:attr:`SvgShape.region`):

- **Fill.** Its subpaths filled by its ``fill-rule`` (``nonzero``, the
  default, or ``evenodd``), an open subpath as if closed. Several subpaths
  make holes and pieces. A filled shape is its fill: its stroke, a line
  along that outline, is left out.
- **Stroke only** (``fill: none`` and a stroke): the outline of the visible
  stroke, by shapely's ``buffer`` with half the ``stroke-width`` and the
  ``stroke-linecap``, ``stroke-linejoin`` and ``stroke-miterlimit``, in the
  element's own units (then transformed, as browsers do). Dashes are not
  applied.
- **Not drawn:** ``display: none`` (on it or a group above it),
  ``visibility: hidden`` or ``collapse``, a zero ``opacity`` (the product
  down the groups), no fill (``none``, ``transparent`` or a zero
  ``fill-opacity``) and no stroke.

Properties come, weakest first, from presentation attributes, ``<style>``
rules and the ``style`` attribute; inherited ones (all but ``display`` and
``opacity``) from the groups above. Of CSS, rules with simple selectors are
applied (``*``, ``tag``, ``.class``, ``#id`` and their combinations, in
comma lists) by specificity, then order; rules with other selectors
(descendants, attributes, pseudo-classes) are ignored.

:func:`read_geometry` gives a shape (or, without a selector, the union of
everything the file draws) as a shapely ``Polygon`` or ``MultiPolygon``;
:func:`read_shape` gives a simple shape as one ring, as before.
"""

import math
import re
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon

from ..errors import InvalidShapeError, SvgError, UnsupportedShapeError
from ..geometry import as_ring, signed_area
from ..shapes import describe
from ..tolerance import TINY
from ..tolerance import tol as TOL  # `tol` is a local name here

__all__ = ["MAX_BYTES", "Paint", "SvgShape", "list_shapes", "parse_source", "read_geometry",
           "read_input", "read_shape"]

#: Largest SVG accepted, in bytes.
MAX_BYTES = 20 * 1024 * 1024
#: Default chord tolerance, relative to the shape's size.
TOLERANCE = TOL.chord

_SVG_NS = "{http://www.w3.org/2000/svg}"
_SHAPES = ("path", "polygon", "polyline", "line", "rect", "circle", "ellipse")
_HIDDEN = ("defs", "clipPath", "mask", "symbol", "marker", "pattern", "title", "desc",
           "metadata", "style", "script")
_NUMBER = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(px)?\s*$")
_POINTS = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
#: The path commands of SVG 1.1.
_COMMANDS = "MmZzLlHhVvCcSsQqTtAa"
_NOT_DATA = re.compile(rf"[^{_COMMANDS}\s,]")
_WHERE = re.compile(r"\[\s*([-+0-9.eE]+)\s+([-+0-9.eE]+)")


@dataclass(frozen=True)
class Paint:
    """How a shape element is drawn, after its style is resolved.

    Attributes
    ----------
    kind : {'fill', 'stroke'} or None
        What the shape draws: its fill, only its stroke, or nothing.
    why : str
        For a shape that is not drawn, why (``'display: none'``, ...).
    fill_rule : {'nonzero', 'evenodd'}
    stroke_width : float
        In the element's own units.
    linecap : {'butt', 'round', 'square'}
    linejoin : {'miter', 'round', 'bevel'}
    miterlimit : float
    stroked : bool
        Whether it has a visible stroke (drawn when there is no fill, or
        the fill has no area, as for a ``line``).
    """

    kind: str | None = "fill"
    why: str = ""
    fill_rule: str = "nonzero"
    stroke_width: float = 1.0
    linecap: str = "butt"
    linejoin: str = "miter"
    miterlimit: float = 4.0
    stroked: bool = False


@dataclass(frozen=True)
class SvgShape:
    """One shape element of an SVG file.

    Attributes
    ----------
    id : str or None
        The element's ``id``.
    tag : str
    index : int
        Position among the file's shape elements (0-based), drawn or not:
        ``file.svg#index`` selects it.
    subpaths : tuple of (K, 2) float64
        The flattened subpaths, y-up, in file order.
    closed : tuple of bool
        Per subpath: whether it is closed.
    paint : Paint
        How it is drawn (its fill, its stroke, or not at all).
    """

    id: str | None
    tag: str
    index: int
    subpaths: tuple = field(repr=False)
    closed: tuple
    paint: Paint = field(default_factory=Paint)
    local: tuple = field(default=(), repr=False, compare=False)
    matrix: np.ndarray = field(default_factory=lambda: np.eye(3), repr=False, compare=False)
    tolerance: float = field(default=0.0, repr=False, compare=False)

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

    @property
    def drawn(self) -> bool:
        """Whether the shape draws anything (see :class:`Paint`)."""
        return self.paint.kind is not None and not self.region.is_empty

    @cached_property
    def region(self):
        """What the shape draws, y-up: a valid ``Polygon`` or ``MultiPolygon`` (maybe empty).

        Its fill by its fill rule, or for a stroke-only shape the outline of
        its stroke; empty for a shape that is not drawn. One simple closed
        subpath is its own polygon, vertex for vertex.
        """
        if self.paint.kind is None:
            return Polygon()
        if self.paint.kind == "stroke":
            return _stroke_region(self)
        fill = _fill_region(self.subpaths, self.paint.fill_rule)
        if fill.is_empty and self.paint.stroked:  # a line, or a flat outline: its stroke
            return _stroke_region(self)
        return fill

    @property
    def draws(self) -> str | None:
        """``'fill'``, ``'stroke'`` (the outline of its stroke) or ``None`` (not drawn)."""
        if self.paint.kind is None or self.region.is_empty:
            return None
        if self.paint.kind == "fill" and self.paint.stroked and _fill_region(
                self.subpaths, self.paint.fill_rule).is_empty:
            return "stroke"
        return self.paint.kind

    @property
    def rings(self) -> list:
        """``(kind, ring)`` of the drawn region: ``'exterior'`` (ccw) or ``'hole'`` (cw)."""
        out = []
        for poly in _polygons(self.region):
            out.append(("exterior", _oriented(poly.exterior.coords, True)))
            out.extend(("hole", _oriented(h.coords, False)) for h in poly.interiors)
        return out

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
                    f"{self.name} has {len(self.subpaths)} subpaths ({listing}) and draws "
                    f"{describe(self.region)}; one ring is wanted here: pick a subpath with "
                    "subpath=K (--source-subpath K / --target-subpath K on the command line), "
                    "or read the whole shape with read_geometry (every method morphs "
                    "shapes with holes)"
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


def _polygons(geom) -> list:
    """The polygons of a Polygon or MultiPolygon (none if empty)."""
    if geom.is_empty:
        return []
    return list(geom.geoms) if isinstance(geom, MultiPolygon) else [geom]


def _oriented(coords, ccw: bool) -> np.ndarray:
    ring = np.asarray(coords, dtype=np.float64)[:-1]
    return ring if (signed_area(ring) > 0) == ccw else ring[::-1].copy()


def _winding(points, rings) -> np.ndarray:
    """Winding numbers of ``points`` (P, 2) about the closed ``rings`` (summed)."""
    total = np.zeros(len(points), np.int64)
    x, y = points[:, 0:1], points[:, 1:2]
    for ring in rings:
        p = ring
        q = np.roll(ring, -1, axis=0)
        px, py, qx, qy = p[:, 0], p[:, 1], q[:, 0], q[:, 1]
        side = (qx - px) * (y - py) - (x - px) * (qy - py)  # > 0: point left of p->q
        up = (py <= y) & (qy > y) & (side > 0)
        down = (qy <= y) & (py > y) & (side < 0)
        total += up.sum(axis=1) - down.sum(axis=1)
    return total


def _fill_region(subpaths, rule: str):
    """What ``subpaths`` (y-up, open ones closed) fill by ``rule``, as a valid geometry."""
    rings = [np.asarray(r, dtype=np.float64) for r in subpaths if len(r) >= 3]
    rings = [r for r in rings if len(np.unique(r, axis=0)) >= 3]
    if not rings:
        return Polygon()
    if len(rings) == 1:
        poly = Polygon(rings[0])
        if poly.is_valid:
            return poly if poly.area > 0 else Polygon()
    lines = shapely.MultiLineString([np.vstack([r, r[:1]]) for r in rings])
    faces = [f for f in shapely.get_parts(shapely.polygonize(
        shapely.get_parts(shapely.node(lines)))) if f.area > 0]
    if not faces:
        return Polygon()
    inside = np.array([[f.representative_point().x, f.representative_point().y]
                       for f in faces])
    w = _winding(inside, rings)
    keep = (w % 2 == 1) if rule == "evenodd" else (w != 0)
    kept = [f for f, k in zip(faces, keep) if k]
    if not kept:
        return Polygon()
    region = shapely.union_all(kept)
    if not region.is_valid:  # rounding in the noding: let GEOS repair it
        region = shapely.make_valid(region)
    polys = [g for g in shapely.get_parts(region) if g.geom_type == "Polygon" and g.area > 0]
    if not polys:
        return Polygon()
    return polys[0] if len(polys) == 1 else MultiPolygon(polys)


_CAPS = {"butt": "flat", "round": "round", "square": "square"}
_JOINS = {"miter": "mitre", "miter-clip": "mitre", "arcs": "round", "round": "round",
          "bevel": "bevel"}


def _stroke_region(shape):
    """The outline of a shape's visible stroke, y-up (see the module notes)."""
    from shapely import affinity
    from shapely.geometry import LinearRing, LineString, Point

    paint = shape.paint
    half = 0.5 * paint.stroke_width
    # round joins and caps within the flattening tolerance: r (1 - cos(step / 2)) <= tol
    tol = max(shape.tolerance, TOL.length * half)
    step = 2.0 * math.acos(max(-1.0, 1.0 - min(tol / half, 2.0)))
    quad_segs = int(min(64, max(2, math.ceil((math.pi / 2) / max(step, TINY)))))
    style = {"quad_segs": quad_segs, "join_style": _JOINS[paint.linejoin],
             "mitre_limit": max(paint.miterlimit, 1.0)}
    pieces = []
    for pts, is_closed in shape.local:
        xy = np.column_stack([np.real(pts), np.imag(pts)])
        if len(np.unique(xy, axis=0)) == 1:
            if paint.linecap == "round":  # a zero-length subpath draws a dot
                pieces.append(Point(xy[0]).buffer(half, quad_segs=quad_segs))
            continue
        if is_closed and len(xy) >= 3:
            line = LinearRing(xy)
        else:
            line = LineString(xy)
        pieces.append(line.buffer(half, cap_style=_CAPS[paint.linecap], **style))
    if not pieces:
        return Polygon()
    m = shape.matrix
    region = affinity.affine_transform(shapely.union_all(pieces),
                                       [m[0, 0], m[0, 1], -m[1, 0], -m[1, 1], m[0, 2], -m[1, 2]])
    polys = [g for g in shapely.get_parts(shapely.make_valid(region))
             if g.geom_type == "Polygon" and g.area > 0]
    if not polys:
        return Polygon()
    return polys[0] if len(polys) == 1 else MultiPolygon(polys)


def _crossing_point(ring):
    """Where a closed outline (y-up) first crosses itself, or None if it is simple."""
    ring = np.asarray(ring, dtype=np.float64)
    if len(ring) < 3 or not np.isfinite(ring).all():
        return None
    centred = ring - ring.mean(axis=0)
    span = np.ptp(ring, axis=0)
    if np.linalg.svd(centred, compute_uv=False)[-1] <= TOL.length * np.sqrt(
            float(span @ span) * len(ring)):  # all on a line: as_ring says "zero area"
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
    if tag == "line":  # fills nothing; its stroke draws
        ends = [_number(el.get(k), f"{name}: {k}", 0.0) for k in ("x1", "y1", "x2", "y2")]
        return "M{:.17g} {:.17g} L{:.17g} {:.17g}".format(*ends)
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
        if abs(m - 0.5 * (a + b)) > tol and t1 - t0 > TOL.curve_piece:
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
        closed = abs(pts[-1] - pts[0]) <= TOL.closing * max(1.0, abs(pts[0]))
        if closed:
            pts = pts[:-1]
        subs.append((pts, bool(closed)))
    return subs


#: Properties read from attributes, CSS and style; the inherited ones pass down groups.
_INHERITED = ("fill", "fill-rule", "fill-opacity", "stroke", "stroke-width", "stroke-linecap",
              "stroke-linejoin", "stroke-miterlimit", "stroke-opacity", "visibility")
_PROPERTIES = _INHERITED + ("display", "opacity")
_INITIAL = {"fill": "black", "fill-rule": "nonzero", "fill-opacity": "1", "stroke": "none",
            "stroke-width": "1", "stroke-linecap": "butt", "stroke-linejoin": "miter",
            "stroke-miterlimit": "4", "stroke-opacity": "1", "visibility": "visible"}
_SIMPLE_SELECTOR = re.compile(r"^(\*|[A-Za-z][\w-]*)?((?:[.#][\w-]+)*)$")
_NO_PAINT = ("none", "transparent")


def _declarations(text: str) -> dict:
    """``{'fill': 'red', ...}`` from CSS declarations ``fill: red; ...`` (known properties)."""
    out = {}
    for decl in (text or "").split(";"):
        key, sep, value = decl.partition(":")
        key = key.strip().lower()
        value = value.replace("!important", "").strip()
        if sep and key in _PROPERTIES and value:
            out[key] = value
    return out


def _css_rules(root) -> list:
    """``(specificity, order, selector parts, declarations)`` of the file's ``<style>`` rules."""
    text = " ".join(el.text or "" for el in root.iter() if _local(el.tag) == "style")
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    rules = []
    for selectors, body in re.findall(r"([^{}]+)\{([^{}]*)\}", text):
        decls = _declarations(body)
        if not decls:
            continue
        for sel in selectors.split(","):
            m = _SIMPLE_SELECTOR.match(sel.strip())
            if not m or not sel.strip() or sel.strip().startswith("@"):
                continue  # descendant, attribute and pseudo selectors are not applied
            tag = m.group(1)
            parts = re.findall(r"[.#][\w-]+", m.group(2))
            ids = [x[1:] for x in parts if x[0] == "#"]
            classes = [x[1:] for x in parts if x[0] == "."]
            spec = (len(ids), len(classes), int(bool(tag) and tag != "*"))
            rules.append((spec, len(rules), (tag, ids, classes), decls))
    rules.sort(key=lambda r: (r[0], r[1]))
    return rules


def _own_style(el, rules) -> dict:
    """The properties an element sets itself: attributes, then CSS rules, then ``style``."""
    out = {k: el.get(k).strip() for k in _PROPERTIES if el.get(k) is not None}
    tag, ident = _local(el.tag), el.get("id")
    classes = set((el.get("class") or "").split())
    for _, _, (rtag, ids, cls), decls in rules:
        if ((rtag in (None, "*") or rtag == tag) and all(i == ident for i in ids)
                and all(c in classes for c in cls)):
            out.update(decls)
    out.update(_declarations(el.get("style")))
    return out


def _fraction(value, what: str) -> float:
    text = str(value).strip()
    try:
        x = float(text[:-1]) / 100.0 if text.endswith("%") else float(text)
    except ValueError:
        raise SvgError(f"{what}: expected a number or a percentage, got {value!r}") from None
    if not math.isfinite(x):
        raise SvgError(f"{what}: expected a number or a percentage, got {value!r}")
    return min(max(x, 0.0), 1.0)


def _paint(style: dict, hidden: str, name: str) -> Paint:
    """How a shape with the computed ``style`` is drawn (``hidden``: why not, from above)."""
    if hidden:
        return Paint(None, hidden)
    if style.get("visibility", "visible").lower() in ("hidden", "collapse"):
        return Paint(None, f"visibility: {style['visibility']}")
    rule = style.get("fill-rule", "nonzero").lower()
    rule = rule if rule in ("nonzero", "evenodd") else "nonzero"
    fill = (style.get("fill", "black").lower() not in _NO_PAINT
            and _fraction(style.get("fill-opacity", "1"), f"{name}: fill-opacity") > 0)
    width = _number(style.get("stroke-width", "1"), f"{name}: stroke-width")
    stroke = (style.get("stroke", "none").lower() not in _NO_PAINT and width > 0
              and _fraction(style.get("stroke-opacity", "1"), f"{name}: stroke-opacity") > 0)
    cap = style.get("stroke-linecap", "butt").lower()
    join = style.get("stroke-linejoin", "miter").lower()
    limit = _number(style.get("stroke-miterlimit", "4"), f"{name}: stroke-miterlimit")
    common = {"fill_rule": rule, "stroke_width": width,
              "linecap": cap if cap in _CAPS else "butt",
              "linejoin": join if join in _JOINS else "miter", "miterlimit": limit,
              "stroked": bool(stroke)}
    if fill:
        return Paint("fill", **common)
    if stroke:
        return Paint("stroke", **common)
    return Paint(None, "no fill and no stroke", **common)


def _shape_of(el, tag, index, mat, tolerance, paint=None):
    from svgpathtools import parse_path

    paint = Paint() if paint is None else paint
    ident = el.get("id")
    name = ident or f"{tag}[{index}]"
    d = _path_data(el, tag, name)
    if not d.strip():
        return SvgShape(ident, tag, index, (), (), paint)
    try:
        path = parse_path(d)
    except Exception as err:  # svgpathtools raises ValueError, IndexError, ...
        raise SvgError(f"{name}: bad path data ({type(err).__name__}: {err})") from err
    if len(path) == 0:
        return SvgShape(ident, tag, index, (), (), paint)
    ends = np.array([[seg.start, seg.end] for seg in path])
    if not np.isfinite(ends).all():
        raise SvgError(f"{name}: path data has a non-finite number")
    try:
        xmin, xmax, ymin, ymax = path.bbox()
    except Exception as err:
        raise SvgError(f"{name}: bad path data ({err})") from err
    # Flattened in the element's own units; a transform scales the error with the shape.
    tol = tolerance * (float(np.hypot(xmax - xmin, ymax - ymin)) or 1.0)
    subpaths, closed, local = [], [], []
    for pts, is_closed in _flatten(path, tol):
        z = np.asarray(pts, dtype=complex)
        xy = np.column_stack([z.real, z.imag, np.ones(len(z))]) @ mat.T
        ring = np.column_stack([xy[:, 0], -xy[:, 1]])  # y-down file -> y-up
        if not np.isfinite(ring).all():
            raise SvgError(f"{name}: path data has a non-finite number")
        closed.append(is_closed)
        subpaths.append(ring)
        local.append((z, is_closed))
    return SvgShape(ident, tag, index, tuple(subpaths), tuple(closed), paint, tuple(local),
                    mat, tol)


def list_shapes(source, tolerance: float = TOLERANCE) -> list:
    """Every shape element of an SVG document, flattened, drawn or not.

    Parameters
    ----------
    source : str, path-like or bytes
        A file name, or the SVG text itself (str starting with ``<`` or bytes).
    tolerance : float
        Largest chord distance when flattening, relative to each shape's size.

    Returns
    -------
    list of SvgShape
        In document order; ``shape.index`` is the position in this list and
        ``shape.paint`` says how (and whether) it is drawn.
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
    rules = _css_rules(root)
    shapes = []
    # (element, transform, inherited style, why hidden by a group, opacity so far)
    stack = [(root, np.eye(3), dict(_INITIAL), "", 1.0)]
    while stack:
        el, parent, inherited, hidden, alpha = stack.pop()
        tag = _local(el.tag)
        if tag in _HIDDEN:
            continue
        name = el.get("id") or f"<{tag}>"
        mat = parent @ _matrix(el.get("transform"), name)
        own = _own_style(el, rules)
        style = {**inherited, **{k: v for k, v in own.items() if k in _INHERITED}}
        if not hidden and own.get("display", "").lower() == "none":
            hidden = "display: none" if el is not root and tag in _SHAPES else \
                f"display: none on {name}"
        if "opacity" in own:
            alpha *= _fraction(own["opacity"], f"{name}: opacity")
            if not hidden and alpha <= 0:
                hidden = "opacity: 0" if tag in _SHAPES else f"opacity: 0 on {name}"
        if tag in _SHAPES:
            index = len(shapes)
            paint = _paint(style, hidden, el.get("id") or f"{tag}[{index}]")
            shapes.append(_shape_of(el, tag, index, mat, tolerance, paint))
        stack.extend((child, mat, style, hidden, alpha) for child in reversed(list(el)))
    return shapes


def _select(shapes, selector):
    """The shape named by ``selector``: an id, else an index as ``growmorph inspect`` prints."""
    hit = [s for s in shapes if s.id == selector]
    if hit:
        return hit[0]
    if selector.isdigit() and int(selector) < len(shapes):
        return shapes[int(selector)]
    known = ", ".join(s.id for s in shapes if s.id)
    known = f"ids in the file: {known}" if known else "the file has no ids"
    count = (f"; indices 0..{len(shapes) - 1}" if shapes else "") if selector.isdigit() else ""
    raise SvgError(f"no shape with id {selector!r} ({known}{count}); "
                   "`growmorph inspect FILE` lists the shapes")


def _region(shapes, selector):
    """The region drawn by the selected shape, or by all shapes united; its name; the shape."""
    if selector is not None:
        shape = _select(shapes, selector)
        if shape.paint.kind is None:
            raise SvgError(f"{shape.name} is not drawn ({shape.paint.why}); make it visible "
                           "or pick another shape (`growmorph inspect FILE` lists them)")
        if shape.region.is_empty:
            raise SvgError(f"{shape.name} draws nothing (no area, no stroke); pick another "
                           "shape")
        return shape.region, shape.name, shape
    drawn = [s for s in shapes if s.drawn]
    if not drawn:
        raise SvgError("the SVG holds no drawn shape (a path, polygon, rect, circle or ellipse "
                       "with a fill or a stroke that is not hidden); draw one, or make a "
                       "hidden one visible")
    if len(drawn) == 1:
        return drawn[0].region, drawn[0].name, drawn[0]
    region = shapely.union_all([s.region for s in drawn])
    polys = [g for g in shapely.get_parts(region) if g.geom_type == "Polygon" and g.area > 0]
    region = polys[0] if len(polys) == 1 else MultiPolygon(polys)
    return region, f"the {len(drawn)} drawn shapes", None


def _source_and_selector(source, shape_id):
    if isinstance(source, (str, Path)) and not str(source).lstrip().startswith("<"):
        source, hash_id = parse_source(source)
        shape_id = shape_id or hash_id
    return source, shape_id


def read_geometry(source, shape_id: str | None = None, tolerance: float = TOLERANCE):
    """Read what an SVG shape draws (or the whole file draws) as a shapely geometry, y-up.

    Parameters
    ----------
    source : str or path-like
        ``file.svg``, ``file.svg#id`` or ``file.svg#index`` (the index that
        ``growmorph inspect`` prints; an id wins over an index); or the SVG text.
    shape_id : str, optional
        Overrides the ``#`` selector of ``source``. Without any: every
        drawn shape of the file, united (what the file shows).
    tolerance : float
        Chord tolerance for curves, arcs and round joins, relative to the shape's size.

    Returns
    -------
    shapely.geometry.Polygon or MultiPolygon
        Valid and non-empty: holes and pieces by the fill rule, a stroke-only
        shape as the outline of its stroke (see the module notes).

    Raises
    ------
    SvgError
        Unreadable, unsafe or malformed file, bad path data, nothing drawn,
        unknown id or index, a selected shape that is not drawn.

    Examples
    --------
    >>> o = read_geometry('<svg xmlns="http://www.w3.org/2000/svg"><path '
    ...                   'd="M0 0H4V4H0Z M1 1H2V2H1Z" fill-rule="evenodd"/></svg>')
    >>> o.area, len(o.interiors)
    (15.0, 1)
    """
    source, shape_id = _source_and_selector(source, shape_id)
    shapes = list_shapes(source, tolerance)
    try:
        geom = _region(shapes, shape_id)[0]
    except SvgError as err:
        raise _named(err, _label(source)) from err
    return _without_slivers(geom, _label(source))


def _without_slivers(geom, label):
    """The geometry less pieces and holes of no width (a union's slivers), which draw
    nothing and which every morph refuses (:func:`growmorph.geometry.as_ring`)."""
    def drawn(coords):
        try:
            as_ring(np.asarray(coords))
        except InvalidShapeError:
            return False
        return True

    polys = []
    for poly in getattr(geom, "geoms", [geom]):
        if drawn(poly.exterior.coords):
            polys.append(Polygon(poly.exterior, [h for h in poly.interiors if drawn(h.coords)]))
    if len(polys) == len(getattr(geom, "geoms", [geom])) and all(
            len(p.interiors) == len(q.interiors)
            for p, q in zip(polys, getattr(geom, "geoms", [geom]))):
        return geom
    if not polys:
        raise SvgError(f"{label}: draws nothing but slivers of no width")
    return polys[0] if len(polys) == 1 else MultiPolygon(polys)


def read_shape(source, shape_id: str | None = None, subpath: int | None = None,
               tolerance: float = TOLERANCE) -> np.ndarray:
    """Read one simple shape from an SVG file as a ring (y-up, counter-clockwise).

    Parameters
    ----------
    source : str or path-like
        ``file.svg``, ``file.svg#id`` or ``file.svg#index``; or the SVG text.
    shape_id : str, optional
        The element's id or index (overrides the ``#`` in ``source``).
        Without one, what the file draws (see :func:`read_geometry`), which
        must then be one simple ring.
    subpath : int, optional
        Take this subpath's outline (of the selected shape, else of the
        largest closed one) instead of what the shape draws.
    tolerance : float
        Chord tolerance for curves and arcs, relative to the shape's size.

    Raises
    ------
    SvgError
        Unreadable, unsafe or malformed file, bad path data, no drawn shape,
        unknown id.
    UnsupportedShapeError
        The shape draws holes or several pieces (and no ``subpath`` given):
        :func:`read_geometry` reads those.
    InvalidShapeError
        The outline is not a simple polygon.
    """
    source, shape_id = _source_and_selector(source, shape_id)
    shapes = list_shapes(source, tolerance)
    try:
        if subpath is not None:
            if shape_id is not None:
                return _select(shapes, shape_id).ring(subpath)
            usable = [s for s in shapes if any(s.closed)]
            if not usable:
                raise SvgError("the SVG holds no closed shape (path, polygon, rect, circle, "
                               "ellipse); draw one, or close an open path with Z")
            return max(usable, key=lambda s: s.area).ring(subpath)
        if shape_id is not None:
            shape = _select(shapes, shape_id)
            if shape.closed == (True,) and shape.paint.kind == "fill":
                return shape.ring()  # one outline: its own checks and messages
        return _simple(*_region(shapes, shape_id))
    except (SvgError, InvalidShapeError, UnsupportedShapeError) as err:
        raise _named(err, _label(source)) from err


def _simple(region, what, shape):
    """``region`` as one ring, or the error saying why it is not one."""
    if shape is not None and shape.paint.kind == "fill" and shape.closed == (True,):
        return shape.ring()  # vertex for vertex as in the file, or where it crosses itself
    if isinstance(region, Polygon) and not len(region.interiors):
        return as_ring(region, what)
    if shape is not None and shape.paint.kind == "fill":
        return shape.ring()  # lists the subpaths
    raise UnsupportedShapeError(
        f"{what} draw{'s' if shape is not None else ''} {describe(region)}; one ring is "
        "wanted here: pick one shape with #id or #index, or read the whole with "
        "read_geometry (every method morphs shapes with holes and several pieces)")


def read_input(source, tolerance: float = TOLERANCE):
    """What the command line morphs: a ring for a simple shape, else a shapely geometry.

    ``source`` is as for :func:`read_geometry`. A shape that draws one
    simple ring gives the same ring as :func:`read_shape`; one with holes
    or pieces its ``Polygon`` or ``MultiPolygon``.
    """
    source, shape_id = _source_and_selector(source, None)
    shapes = list_shapes(source, tolerance)
    try:
        region, what, shape = _region(shapes, shape_id)
        if isinstance(region, Polygon) and not len(region.interiors):
            return _simple(region, what, shape)
        return region
    except (SvgError, InvalidShapeError, UnsupportedShapeError) as err:
        raise _named(err, _label(source)) from err
