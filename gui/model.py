"""The editor's state in plain Python (no Qt): shapes, placement, options, time, undo.

Widgets observe an :class:`EditorModel` (``model.subscribe(callback)``) and
change it only through its methods, each of which is an undoable command.
The morph and its decomposition are computed lazily from the state and
cached until the next change; a shape placement the method cannot take
(no overlap, bad outline) is kept as ``model.error`` instead of raised, so
the editor can show it and the user can move the shape on.

A per-part method is stored with the part's outline (:class:`PartChoice`), in
the coordinates of the shape the part belongs to, and goes to whichever part
overlaps that outline most (:func:`match_choices`): part ids change as
shapes move, the part does not. A choice whose part is gone is not applied
and is listed in :attr:`EditorModel.dropped_part_methods`. :attr:`dirty`
compares the undo history with the state last saved, so undoing back to it
is clean again.

A shape is kept as its rings (:class:`ShapeRings`): one ring for a simple
outline, exactly as drawn or imported, or pieces with holes (an SVG
compound path, a glyph such as "B"). A placement moves, turns and scales
all rings of a shape about one centre, the mean of all its vertices (for
one ring, the ring's mean as before). Editing a vertex or drawing a hole
bakes the placement in, as vertex edits always did: the shape as drawn
becomes the new shape. Per-part methods are for two simple shapes: with
holes or several pieces the library pairs the rings itself and refuses
them, so the model neither applies nor accepts them then, and keeps the
stored ones for when the shapes are simple again.
"""

import json
import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import NamedTuple

import numpy as np

import growmorph
from growmorph import options as opt
from growmorph.errors import GrowmorphError, InvalidOptionError
from growmorph.io.atomic import write_text

__all__ = ["FORMAT", "ROLES", "EditorModel", "PartChoice", "Placement", "ProjectError",
           "Result", "ShapeRings", "glyph_shape", "ring_label"]

FORMAT = "growmorph-project"
#: 3: shapes of several rings ("polygons"); 2: a per-part method stored with its part's
#: outline; 1: per-part methods by id. Every version still reads.
VERSION = 3
READS = (1, 2, 3)
ROLES = ("source", "target")
OPTION_CHOICES = {
    "method": opt.methods(),
    "schedule": (None, *opt.SCHEDULES),  # None: the method's own (sequential for auto)
    "timing": opt.TIMINGS,
    "interpolation": opt.INTERPOLATIONS,
    "projection_steps": opt.PROJECTION_STEPS,
    "resample": (None, "auto"),
}
GROWTH_OPTIONS = ("schedule", "timing", "interpolation", "projection_steps", "resample")
GROWTH_METHODS = opt.growth_methods()
PART_METHODS = opt.part_methods()
#: A per-part method stays with a part while the part's overlap with the part it was set on
#: (intersection over union, in the frame of the shape the part belongs to) is at least this.
MATCH_OVERLAP = 0.5
#: The shape each kind of part belongs to.
PART_ROLE = {"vanish": "source", "grow": "target"}
#: Why per-part methods are off for shapes with holes or several pieces.
PER_PART_REFUSED = ("per-part methods are for two simple shapes; with holes or several "
                    "pieces the rings are paired and grown by the method chosen above")


class ProjectError(GrowmorphError):
    """A project file that cannot be read."""


@dataclass(frozen=True)
class Placement:
    """Where a shape's outline is drawn: scaled and rotated about its centre, then moved.

    Attributes
    ----------
    dx, dy : float
        Translation.
    angle : float
        Rotation in radians, counter-clockwise.
    scale : float
        Uniform scale (> 0).
    """

    dx: float = 0.0
    dy: float = 0.0
    angle: float = 0.0
    scale: float = 1.0

    def _rotation(self):
        c, s = math.cos(self.angle), math.sin(self.angle)
        return np.array([[c, s], [-s, c]]) * self.scale

    def apply(self, ring, centre) -> np.ndarray:
        ring = np.asarray(ring, dtype=np.float64)
        if self.angle == 0.0 and self.scale == 1.0:
            # Exact when only moved: outlines that share vertices (a glyph's
            # stem, an imported pair) must keep sharing them to the last bit.
            return ring + [self.dx, self.dy] if (self.dx or self.dy) else ring.copy()
        return (ring - centre) @ self._rotation() + centre + [self.dx, self.dy]

    def invert(self, points, centre) -> np.ndarray:
        """Points as drawn back to the outline's own coordinates (``apply`` undone)."""
        p = np.asarray(points, dtype=np.float64) - [self.dx, self.dy]
        if self.angle == 0.0 and self.scale == 1.0:
            return p
        return (p - centre) @ np.linalg.inv(self._rotation()) + centre


@dataclass(frozen=True)
class PartChoice:
    """A growing method chosen for one part, tied to the part's outline, not to its id.

    Attributes
    ----------
    method : str
        One of :data:`PART_METHODS`.
    kind : {'vanish', 'grow'}
    ring : (K, 2) float64
        The part when the method was set, in the coordinates of the outline
        it belongs to (the source's for a vanishing part, the target's for a
        growing one), so moving, turning or scaling that shape keeps the tie.
    set_on : int
        The part's id when the method was set (for messages).
    """

    method: str
    kind: str
    ring: np.ndarray = field(repr=False, compare=False)
    set_on: int

    @property
    def role(self) -> str:
        return PART_ROLE[self.kind]

    def describe(self) -> str:
        kind = "vanishing" if self.kind == "vanish" else "growing"
        return f"{self.method} (set on {kind} part {self.set_on})"


class Result(NamedTuple):
    """A computed state: the morph or the error, and how the per-part choices fell."""

    morph: object
    error: object
    applied: dict = {}  # part id -> method, for the choices whose part exists
    dropped: tuple = ()  # the PartChoices whose part is gone


def _region(ring):
    from shapely.geometry import Polygon

    poly = Polygon(ring)
    return poly if poly.is_valid else poly.buffer(0)


def _checked(ring, what: str) -> np.ndarray:
    """A ring as a new (N, 2) float64 array of at least 3 finite points, or an error."""
    new = np.array(ring, dtype=np.float64)
    if new.ndim != 2 or new.shape[1] != 2 or len(new) < 3 or not np.isfinite(new).all():
        raise GrowmorphError(f"{what}: expected an (N, 2) array of at least 3 finite points")
    return new


def _open_coords(ring) -> np.ndarray:
    """A shapely ring's coordinates without the closing duplicate."""
    return np.asarray(ring.coords, dtype=np.float64)[:-1, :2]


@dataclass(frozen=True, eq=False)
class ShapeRings:
    """A shape as the editor keeps it: pieces, each an exterior and its holes.

    Rings are ``(N, 2)`` arrays as drawn or imported (no closing vertex, any
    orientation): the editor addresses vertices by index, so it never
    reorders or normalises them; the library does that when it morphs.

    Attributes
    ----------
    polygons : tuple of tuple of (N, 2) float64
        Per piece its exterior first, then its holes.
    """

    polygons: tuple

    @classmethod
    def of(cls, shape, role: str = "shape") -> "ShapeRings":
        """From an ``(N, 2)`` ring, a shapely Polygon (holes too) or MultiPolygon.

        Each ring is checked to be at least 3 finite points; how the rings sit
        together is the library's to check when it morphs (the error then
        shows in the editor, as for any outline).
        """
        if isinstance(shape, cls):
            return shape
        from shapely.geometry import MultiPolygon, Polygon

        if isinstance(shape, MultiPolygon):
            pieces = list(shape.geoms)
        elif isinstance(shape, Polygon):
            pieces = [shape]
        else:
            return cls(((_checked(shape, role),),))
        if not pieces or any(p.is_empty for p in pieces):
            raise GrowmorphError(f"{role}: the shape is empty")
        return cls(tuple(
            (_checked(_open_coords(p.exterior), f"{role}: piece {k} exterior"),
             *(_checked(_open_coords(h), f"{role}: piece {k} hole {j}")
               for j, h in enumerate(p.interiors)))
            for k, p in enumerate(pieces)))

    @property
    def simple(self) -> bool:
        """One ring: one piece without holes."""
        return len(self.polygons) == 1 and len(self.polygons[0]) == 1

    @property
    def rings(self) -> list:
        """Every ring: per piece its exterior, then its holes (the library's ring order)."""
        return [r for poly in self.polygons for r in poly]

    @property
    def kinds(self) -> list:
        """``'exterior'`` or ``'hole'`` for each ring of :attr:`rings`."""
        return [k for poly in self.polygons for k in ("exterior",) + ("hole",) * (len(poly) - 1)]

    @property
    def centre(self) -> np.ndarray:
        """The mean of all vertices: what a placement turns and scales about."""
        rings = self.rings
        return rings[0].mean(axis=0) if len(rings) == 1 else np.concatenate(rings).mean(axis=0)

    def map(self, fn) -> "ShapeRings":
        """The same structure with ``fn(ring)`` for every ring."""
        return ShapeRings(tuple(tuple(fn(r) for r in poly) for poly in self.polygons))

    def replaced(self, index: int, ring) -> "ShapeRings":
        """The shape with ring ``index`` (in :attr:`rings` order) replaced."""
        k, out = 0, []
        for poly in self.polygons:
            out.append(tuple(ring if k + j == index else r for j, r in enumerate(poly)))
            k += len(poly)
        if not 0 <= index < k:
            raise InvalidOptionError(f"ring {index!r}: the shape has rings 0 to {k - 1}")
        return ShapeRings(tuple(out))

    def with_hole(self, piece: int, ring) -> "ShapeRings":
        polys = list(self.polygons)
        polys[piece] = (*polys[piece], ring)
        return ShapeRings(tuple(polys))

    def morph_input(self):
        """What the library morphs: the ring itself when simple, else a shapely geometry."""
        if self.simple:
            return self.polygons[0][0]
        from shapely.geometry import MultiPolygon, Polygon

        pieces = [Polygon(poly[0], list(poly[1:])) for poly in self.polygons]
        return pieces[0] if len(pieces) == 1 else MultiPolygon(pieces)

    def describe(self) -> str:
        holes = sum(len(p) - 1 for p in self.polygons)
        n = len(self.polygons)
        text = f"{n} piece{'s' if n > 1 else ''}"
        return text + (f" with {holes} hole{'s' if holes > 1 else ''}" if holes else "")

    def to_json(self) -> list:
        return [[r.tolist() for r in poly] for poly in self.polygons]

    @classmethod
    def from_json(cls, data, role: str) -> "ShapeRings":
        polys = []
        for k, poly in enumerate(data):
            if not len(poly):
                raise ValueError(f"{role}: piece {k} has no rings")
            rings = []
            for j, ring in enumerate(poly):
                r = np.asarray(ring, dtype=np.float64)
                if r.ndim != 2 or r.shape[1] != 2 or not np.isfinite(r).all():
                    raise ValueError(f"{role}: bad ring {j} of piece {k}")
                rings.append(r)
            polys.append(tuple(rings))
        if not polys:
            raise ValueError(f"{role}: no rings")
        return cls(tuple(polys))


def _even_odd_shape(contours):
    """Contours that neither cross nor touch, filled even-odd: a Polygon or MultiPolygon.

    A contour inside an even number of others is an exterior, inside an odd
    number a hole of the innermost contour around it. Read from each
    contour's first vertex (nested contours contain one another wholly).
    """
    import shapely
    from shapely.geometry import MultiPolygon, Polygon

    polys = [Polygon(c) for c in contours]
    inside = np.array([[j != i and shapely.contains_xy(polys[j], *contours[i][0])
                        for j in range(len(contours))] for i in range(len(contours))])
    depth = inside.sum(axis=1)
    holes = {i: [] for i in np.flatnonzero(depth % 2 == 0)}
    for i in np.flatnonzero(depth % 2 == 1):
        around = np.flatnonzero(inside[i])
        parent = around[np.argmax(depth[around])]
        holes[parent].append(contours[i])
    pieces = [Polygon(contours[i], holes[i]) for i in sorted(holes)]
    return pieces[0] if len(pieces) == 1 else MultiPolygon(pieces)


def glyph_shape(char: str, font: str = "DejaVu Sans", size: float = 100.0):
    """A glyph's outline: a ring when it has one contour, else its pieces with holes.

    One contour gives exactly :func:`growmorph.study.datasets.glyph`'s ring.
    Several ("B", "8", "i", "%") are filled even-odd, as a font's
    non-overlapping contours are, into a shapely Polygon or MultiPolygon.

    Raises
    ------
    InvalidShapeError
        Not one character, or contours the library cannot take.
    """
    from growmorph.errors import UnsupportedShapeError
    from growmorph.shapes import as_polygons
    from growmorph.study.datasets import glyph

    try:
        return glyph(char, font, size)
    except UnsupportedShapeError:
        pass
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextPath

    path = TextPath((0, 0), char, size=size, prop=FontProperties(family=font))
    contours = [np.asarray(p, dtype=np.float64)[:-1]
                for p in path.to_polygons(closed_only=True) if len(p) >= 4]
    shape = _even_odd_shape(contours)
    as_polygons(shape, f"glyph {char!r}")  # the library's checks and messages
    return shape


def ring_label(index: int, plan) -> str:
    """One line for a ring of a morph of several rings: ``'1: hole, paired, core-increment'``."""
    if plan.source is not None and plan.target is not None:
        fate = "paired"
    elif plan.target is None:
        fate = "closes" if plan.kind == "hole" else "vanishes"
    else:
        fate = "opens" if plan.kind == "hole" else "appears"
    return f"{index}: {plan.kind}, {fate}, {plan.motion}"


#: What the material does in a part of a hole: where a hole's region vanishes, material
#: grows in; where it grows, material vanishes.
HOLE_MATERIAL = {"vanish": "grow", "grow": "vanish"}


def ring_regions(morph) -> dict:
    """The decomposition of a morph of several rings, as regions to draw.

    Returns
    -------
    dict
        ``"core"``: the material the morph never touches (a shapely
        geometry): the cores of the paired exteriors, less every hole's
        region (source and target), plus the cores of pieces inside holes,
        depth by depth. ``"parts"``: ``(ring index, kind, geometry)`` for the
        parts of every paired ring and for every unpaired ring, ``kind``
        being what the *material* does there (``'vanish'`` or ``'grow'``):
        a hole's part in which the hole vanishes is material growing in
        (:data:`HOLE_MATERIAL`). An unpaired exterior vanishes or grows
        whole; an unpaired hole closes (material grows) or opens.
        ``"points"``: ``(ring index, (x, y))`` where an unpaired ring is
        collapsed.
    """
    from shapely.geometry import Polygon

    plans = morph.meta.get("ring_plan") or []
    start, end = morph.at(0.0), morph.at(1.0)
    core, parts, points = Polygon(), [], []
    for depth in sorted({p.depth for p in plans}):
        for k, plan in enumerate(plans):
            if plan.depth != depth:
                continue
            lo, hi = morph.rings[k]
            dec = plan.morph.meta.get("decomposition") if (
                plan.morph is not None and plan.motion == "core-increment") else None
            flip = HOLE_MATERIAL if plan.kind == "hole" else {"vanish": "vanish", "grow": "grow"}
            if dec is not None:
                parts.extend((k, flip[p.kind], _region(p.ring)) for p in dec.parts)
                if plan.kind == "exterior":
                    core = core.union(_region(dec.core))
            elif plan.target is None or plan.source is None:
                ring = (start if plan.target is None else end)[lo:hi]
                parts.append((k, flip["vanish" if plan.target is None else "grow"], _region(ring)))
                if plan.point is not None:
                    points.append((k, tuple(plan.point)))
            if plan.kind == "hole":
                for ring in (start[lo:hi], end[lo:hi]):
                    if abs(_region(ring).area) > 0:
                        core = core.difference(_region(ring))
    return {"core": core, "parts": parts, "points": points}


def match_choices(choices, decomposition, local) -> tuple:
    """Which part each choice belongs to now: ``({part id: method}, dropped choices)``.

    See :func:`claims`, which this reports.
    """
    owner = claims(choices, decomposition, local)
    applied = {pid: choices[k].method for pid, k in sorted(owner.items())}
    taken = set(owner.values())
    return applied, tuple(c for k, c in enumerate(choices) if k not in taken)


def claims(choices, decomposition, local) -> dict:
    """``{part id: index of the choice it takes}``.

    ``local(role, ring)`` maps a part as drawn into its shape's own
    coordinates. A choice goes to the part of its kind that overlaps the
    part it was set on most (intersection over union at least
    :data:`MATCH_OVERLAP`); each part takes at most one choice, the later
    one when two claim it.
    """
    if not choices:
        return {}
    parts = [(p.id, p.kind, _region(local(PART_ROLE[p.kind], p.ring)))
             for p in decomposition.parts]
    scored = []
    for k, choice in enumerate(choices):
        mine = _region(choice.ring)
        for pid, kind, region in parts:
            if kind != choice.kind or mine.area <= 0:
                continue
            inter = mine.intersection(region).area
            union = mine.area + region.area - inter
            iou = inter / union if union > 0 else 0.0
            if iou >= MATCH_OVERLAP:
                scored.append((iou, k, pid))
    scored.sort(key=lambda x: (-x[0], -x[1]))
    owner, placed = {}, set()
    for _iou, k, pid in scored:
        if k in placed or pid in owner:
            continue
        owner[pid] = k
        placed.add(k)
    return owner


@dataclass
class _State:
    outlines: dict = field(default_factory=dict)  # role -> ShapeRings as drawn or imported
    placements: dict = field(default_factory=dict)  # role -> Placement
    options: dict = field(default_factory=lambda: {
        "method": opt.default_method(), "schedule": None, "timing": "steps",
        "interpolation": "linear", "projection_steps": 1, "resample": None})
    choices: tuple = ()  # PartChoice, in the order they were set
    time: float = 0.0


class EditorModel:
    """Shapes with roles and placements, morph options, per-part methods and time.

    Every setter is a command: it records how to undo itself, notifies the
    observers with the name of what changed (``"shapes"``, ``"options"``,
    ``"time"``, ``"all"``), and clears the redo stack. Consecutive
    placements of one shape (a drag) merge into one undo step when
    ``merge=True``.
    """

    def __init__(self):
        self._state = _State()
        self._undo, self._redo = [], []
        self._observers = []
        self._cache = None
        self._regions = None  # (morph, its ring_regions)
        self._last = Result(None, None)  # the latest result, shown while one is pending
        self.version = 0  # counts edits, so a result computed elsewhere can be matched to its state
        self.defer = False  # set by the editor while a slow morph is computed off the UI thread
        self.compute_seconds = 0.0  # how long the last morph took here
        self._stamps = 0  # numbers the undo steps, so the saved state can be recognised
        self._saved = 0  # the stamp of the state last saved or opened (0: the empty history)

    @property
    def dirty(self) -> bool:
        """Whether the state differs from the one last saved or opened (undo can clear it)."""
        return self._stamp() != self._saved

    def _stamp(self) -> int:
        return self._undo[-1][4] if self._undo else 0

    # -- observers ---------------------------------------------------------------
    def subscribe(self, callback):
        """Call ``callback(what)`` after every change; returns an unsubscribe function."""
        self._observers.append(callback)
        return lambda: self._observers.remove(callback)

    def _notify(self, what):
        for cb in list(self._observers):
            cb(what)

    # -- commands ------------------------------------------------------------------
    def _apply(self, what, setter, undo, merge_key=None):
        self._stamps += 1  # a merged step is a new state too
        if merge_key is not None and self._undo and self._undo[-1][2] == merge_key:
            old_undo = self._undo[-1][1]
            self._undo[-1] = (setter, old_undo, merge_key, what, self._stamps)
        else:
            self._undo.append((setter, undo, merge_key, what, self._stamps))
        self._redo.clear()
        setter()
        self._changed(what)

    def _changed(self, what):
        if what != "time":
            self.version += 1
            self._cache = None
        self._notify(what)

    def end_merge(self):
        """Close the current merged step (the end of a drag): the next change is a new one."""
        if self._undo:
            do, undo, _, what, stamp = self._undo[-1]
            self._undo[-1] = (do, undo, None, what, stamp)

    def _step(self, source: list, dest: list, forward: bool) -> bool:
        """Move the newest step from one stack to the other, redoing or undoing it."""
        if not source:
            return False
        step = source.pop()
        (step[0] if forward else step[1])()
        dest.append(step)
        self._changed(step[3])
        return True

    def undo(self) -> bool:
        return self._step(self._undo, self._redo, forward=False)

    def redo(self) -> bool:
        return self._step(self._redo, self._undo, forward=True)

    @property
    def can_undo(self) -> bool:
        return bool(self._undo)

    @property
    def can_redo(self) -> bool:
        return bool(self._redo)

    # -- shapes ----------------------------------------------------------------------
    def set_shape(self, role: str, shape, merge: bool = False):
        """Put a shape in a role (replacing the old one, placement reset).

        ``shape`` is an ``(N, 2)`` ring, a shapely Polygon (holes too), a
        MultiPolygon or a :class:`ShapeRings`. Vertex edits bake the
        placement in: the edited shape, as drawn, becomes the new shape.
        ``merge`` joins a vertex drag into one step.
        """
        if role not in ROLES:
            raise InvalidOptionError(f"role: expected one of {ROLES}, got {role!r}")
        new = ShapeRings.of(shape, role)
        st = self._state
        old = (st.outlines.get(role), st.placements.get(role))
        old_choices = st.choices
        # The new outline is given as drawn: its frame is the drawing's. Choices on this
        # shape's parts move into it, so they stay tied to the same parts.
        if old[0] is not None and old[1] is not None:
            centre = old[0].centre
            new_choices = tuple(
                replace(c, ring=old[1].apply(c.ring, centre)) if c.role == role else c
                for c in old_choices)
        else:
            new_choices = old_choices

        def do():
            st.outlines[role] = new
            st.placements[role] = Placement()
            st.choices = new_choices

        def undo():
            for d, v in ((st.outlines, old[0]), (st.placements, old[1])):
                if v is None:
                    d.pop(role, None)
                else:
                    d[role] = v
            st.choices = old_choices

        self._apply("shapes", do, undo, merge_key=("shape", role) if merge else None)

    def set_ring(self, role: str, index: int, ring, merge: bool = False):
        """Replace one ring of a shape by ``ring`` as drawn (a vertex edit).

        The placement is baked in (see :meth:`set_shape`); ``index`` counts
        the rings as :attr:`ShapeRings.rings` does (0: the only ring of a
        simple shape, where this is ``set_shape(role, ring)``).
        """
        shape = self.placed_shape(role)
        if shape is None:
            raise InvalidOptionError(f"no {role} shape to edit: import or draw one first")
        self.set_shape(role, shape.replaced(index, _checked(ring, role)), merge=merge)

    def add_hole(self, role: str, ring):
        """Cut a hole, drawn as ``ring``, into the piece of the shape that holds it.

        The hole goes to the piece whose exterior contains it; the shape as
        drawn becomes the new shape (placement baked in, one undo step).

        Raises
        ------
        InvalidShapeError
            No piece contains the hole, or the shape with it is not one the
            library takes (the hole crosses or touches another, or the
            outline); nothing changes then.
        """
        from shapely.geometry import Polygon

        from growmorph.errors import InvalidShapeError
        from growmorph.shapes import as_polygons

        shape = self.placed_shape(role)
        if shape is None:
            raise InvalidOptionError(f"no {role} shape to cut a hole in: import or draw one first")
        hole = _checked(ring, f"{role}: hole")
        drawn = _region(hole)
        pieces = [k for k, poly in enumerate(shape.polygons)
                  if drawn.area > 0 and _region(poly[0]).contains(drawn)]
        if not pieces:
            raise InvalidShapeError(
                f"{role}: a hole must be drawn inside the shape, clear of its outline; "
                "this one is not inside any of its pieces")
        new = shape.with_hole(pieces[0], hole)
        if not Polygon(hole).is_valid:
            raise InvalidShapeError(f"{role}: the hole crosses itself; draw it again")
        as_polygons(new.morph_input(), role)  # the library's checks, word for word
        self.set_shape(role, new)

    def shape(self, role: str):
        """The :class:`ShapeRings` as stored (before placement), or None."""
        return self._state.outlines.get(role)

    def outline(self, role: str):
        """A simple shape's ring as stored (before placement), or None.

        For a shape of several rings, its first exterior (see :meth:`shape`).
        """
        shape = self._state.outlines.get(role)
        return None if shape is None else shape.rings[0]

    def is_simple(self, role: str) -> bool:
        """Whether the role's shape is one ring (True when there is none)."""
        shape = self._state.outlines.get(role)
        return shape is None or shape.simple

    def placement(self, role: str) -> Placement:
        return self._state.placements.get(role, Placement())

    def placed_shape(self, role: str):
        """The :class:`ShapeRings` with the placement applied to every ring, or None."""
        shape = self._state.outlines.get(role)
        if shape is None:
            return None
        placement, centre = self.placement(role), shape.centre
        return shape.map(lambda ring: placement.apply(ring, centre))

    def placed_rings(self, role: str):
        """Every ring of the shape as drawn (:attr:`ShapeRings.rings` order), or None."""
        shape = self.placed_shape(role)
        return None if shape is None else shape.rings

    def placed(self, role: str):
        """The shape as drawn, as the library takes it, or None.

        The ``(N, 2)`` ring of a simple shape (as always); a shapely Polygon
        with holes or a MultiPolygon for a shape of several rings.
        """
        shape = self.placed_shape(role)
        return None if shape is None else shape.morph_input()

    def _local(self):
        """``local(role, points)``: points as drawn, in the role's outline coordinates."""
        frames = {r: (self.placement(r), self._state.outlines[r].centre)
                  for r in ROLES if r in self._state.outlines}

        def local(role, points):
            placement, centre = frames[role]
            return placement.invert(points, centre)

        return local

    def place(self, role: str, merge: bool = False, **changes):
        """Change a shape's placement (``dx``, ``dy``, ``angle``, ``scale``)."""
        if role not in self._state.outlines:
            raise InvalidOptionError(f"no {role} shape to place: import or draw one first")
        if "scale" in changes and not changes["scale"] > 0:
            raise InvalidOptionError("scale: expected a value > 0")
        st = self._state
        old = self.placement(role)
        new = replace(old, **changes)

        def do():
            st.placements[role] = new

        def undo():
            st.placements[role] = old

        self._apply("shapes", do, undo, merge_key=("place", role) if merge else None)

    def move(self, role: str, dx: float, dy: float, merge: bool = False):
        p = self.placement(role)
        self.place(role, merge=merge, dx=p.dx + dx, dy=p.dy + dy)

    # -- options -----------------------------------------------------------------------
    @property
    def options(self) -> dict:
        return dict(self._state.options)

    def set_option(self, name: str, value):
        if name not in OPTION_CHOICES:
            raise InvalidOptionError(f"option: expected one of {tuple(OPTION_CHOICES)}, "
                                     f"got {name!r}")
        if value not in OPTION_CHOICES[name]:
            raise InvalidOptionError(f"{name}: expected one of {OPTION_CHOICES[name]}, "
                                     f"got {value!r}")
        st = self._state
        old = st.options[name]
        if old == value:
            return

        def do():
            st.options[name] = value

        def undo():
            st.options[name] = old

        self._apply("options", do, undo)

    @property
    def part_methods(self) -> dict:
        """``{part id: method}`` of the per-part choices whose part exists now."""
        return dict(self._compute().applied) if self._can_choose() else {}

    @property
    def dropped_part_methods(self) -> tuple:
        """The :class:`PartChoice` s whose part is gone (not applied; undo brings them back)."""
        return tuple(self._compute().dropped) if self._can_choose() else ()

    @property
    def part_choices(self) -> tuple:
        """Every per-part choice as stored, applied or not."""
        return self._state.choices

    def _can_choose(self) -> bool:
        return self._state.options["method"] in GROWTH_METHODS and self.ready and self.simple

    @property
    def simple(self) -> bool:
        """Whether both shapes (those there are) are one ring each: per-part methods apply."""
        return all(self.is_simple(r) for r in ROLES)

    def set_part_method(self, part_id: int, method):
        """Set one part's growing method; ``None`` goes back to the global method.

        The choice is tied to the part's outline: it follows the part while
        the shapes move, and is dropped (see :attr:`dropped_part_methods`)
        once no part overlaps the one it was set on.

        Raises
        ------
        InvalidOptionError
            An unknown method, or no part with that id now.
        """
        if method is not None and method not in PART_METHODS:
            raise InvalidOptionError(f"part method: expected one of {PART_METHODS}, "
                                     f"got {method!r}")
        if not self.simple:
            raise InvalidOptionError(PER_PART_REFUSED)
        dec = self.decomposition
        ids = [p.id for p in dec.parts] if dec is not None else []
        if isinstance(part_id, bool) or not isinstance(part_id, (int, np.integer)) \
                or part_id not in ids:
            have = (f"the parts are {', '.join(map(str, ids))}" if ids else
                    "there are no parts now" if dec is not None else
                    "there is no decomposition now"
                    + (f" ({self.error})" if self.error is not None else ""))
            raise InvalidOptionError(f"part {part_id!r}: no such part; {have}")
        part = dec.parts[ids.index(part_id)]
        st = self._state
        old = st.choices
        local = self._local()
        here = claims(old, dec, local).get(part_id)  # the choice on this part now is replaced
        if method is None and here is None:
            return
        keep = tuple(c for k, c in enumerate(old) if k != here)
        new = keep if method is None else keep + (
            PartChoice(method, part.kind, local(PART_ROLE[part.kind], part.ring), part_id),)

        def do():
            st.choices = new

        def undo():
            st.choices = old

        self._apply("options", do, undo)

    # -- time --------------------------------------------------------------------------
    @property
    def time(self) -> float:
        return self._state.time

    def set_time(self, t: float):
        """Playback time in [0, 1]; not an undo step (scrubbing is not an edit)."""
        t = min(max(float(t), 0.0), 1.0)
        if t != self._state.time:
            self._state.time = t
            self._notify("time")

    # -- derived -----------------------------------------------------------------------
    @property
    def ready(self) -> bool:
        return all(r in self._state.outlines for r in ROLES)

    def job(self):
        """``(version, compute)``: a snapshot of the inputs and a function that morphs them.

        ``compute()`` touches no model state, so it can run on another thread;
        hand its result to :meth:`set_result` with the version.
        """
        version = self.version
        if not self.ready:
            return version, lambda: Result(None, None)
        source, target = self.placed("source"), self.placed("target")
        opts = dict(self._state.options)
        method = opts.pop("method")
        kwargs = {k: opts[k] for k in GROWTH_OPTIONS} if method in GROWTH_METHODS else {}
        choices = self._state.choices if method in GROWTH_METHODS and self.simple else ()
        local = self._local()

        def compute():
            try:
                applied, dropped = {}, ()
                if choices:
                    dec = growmorph.decompose(source, target)
                    applied, dropped = match_choices(choices, dec, local)
                m = growmorph.morph(source, target, method=method, part_methods=applied,
                                    **kwargs) if applied else \
                    growmorph.morph(source, target, method=method, **kwargs)
                if choices and "decomposition" in m.meta:
                    # resampling may number the parts differently: match on the morph's own
                    again = match_choices(choices, m.meta["decomposition"], local)
                    if again[0] != applied:
                        applied, dropped = again
                        m = growmorph.morph(source, target, method=method,
                                            part_methods=applied, **kwargs)
                return Result(m, None, applied, dropped)
            except GrowmorphError as err:
                return Result(None, err)

        return version, compute

    def notify_certified(self):
        """Tell the observers that the morph's certificate has been computed (not an edit)."""
        self._notify("certified")

    def current_morph(self):
        """The morph of the current state, computed now if need be (for exports)."""
        if self._cache is None:
            self._cache = self._last = self.job()[1]()
        return self._cache[0]

    def set_result(self, version: int, result) -> bool:
        """Take a morph computed by :meth:`job`; ignored if the state has changed since."""
        if version != self.version:
            return False
        self._cache = self._last = Result(*result)
        self._notify("computed")
        return True

    def _compute(self):
        if self._cache is not None:
            return self._cache
        if self.defer:
            return self._last  # a result for this state is on its way
        t0 = time.perf_counter()
        self._cache = self._last = self.job()[1]()
        self.compute_seconds = time.perf_counter() - t0
        return self._cache

    @property
    def morph(self):
        """The morph of the current state, or None (see :attr:`error`)."""
        return self._compute()[0]

    @property
    def error(self):
        """Why there is no morph (a GrowmorphError), or None."""
        return self._compute()[1]

    @property
    def decomposition(self):
        """The core and parts of a core-increment morph of two simple shapes, or None."""
        m = self.morph
        return None if m is None else m.meta.get("decomposition")

    @property
    def ring_plan(self):
        """How each ring moves, for a core-increment morph of several rings, or None.

        One :class:`growmorph.core_increment.compound.RingPlan` per ring of
        ``morph.rings``.
        """
        m = self.morph
        return None if m is None else m.meta.get("ring_plan")

    @property
    def ring_regions(self):
        """The decomposition of a morph of several rings as regions (:func:`ring_regions`)."""
        m = self.morph
        if m is None or not self.ring_plan:
            return None
        if self._regions is None or self._regions[0] is not m:
            self._regions = (m, ring_regions(m))
        return self._regions[1]

    def frame(self, t=None):
        """The morph's vertices at ``t`` (default: the model's time), or None."""
        m = self.morph
        return None if m is None else m.at(self.time if t is None else t)

    def frame_rings(self, t=None):
        """The morph's rings at ``t`` (split by ``morph.rings``), or None."""
        m = self.morph
        if m is None:
            return None
        f = m.at(self.time if t is None else t)
        return [f[lo:hi] for lo, hi in m.rings]

    def crossing_frames(self, frames: int = 21) -> np.ndarray:
        """Per frame, how many crossings (0 at both ends: they are the inputs).

        One ring: proper crossings (:func:`growmorph.crossing_frames`).
        Several: 1 for a frame whose rings cross or touch, one another or
        themselves (its even-odd region, :meth:`growmorph.Morph.geometry`, is
        invalid for GEOS), else 0; a ring collapsed to a point is absent.
        """
        m = self.morph
        if m is None:
            return np.zeros(frames, int)
        if len(m.rings) == 1:
            return growmorph.crossing_frames(m.frames(frames))
        import shapely

        out = np.zeros(frames, int)
        for k, t in enumerate(np.linspace(0.0, 1.0, frames)[1:-1], start=1):
            out[k] = int(not shapely.is_valid(m.geometry(t)))
        return out

    # -- files -------------------------------------------------------------------------
    def to_dict(self) -> dict:
        st = self._state
        return {
            "format": FORMAT, "version": VERSION,
            "shapes": {r: {"polygons": st.outlines[r].to_json(),
                           "placement": vars(self.placement(r)).copy()}
                       for r in ROLES if r in st.outlines},
            "options": dict(st.options),
            "part_methods": [{"method": c.method, "kind": c.kind, "part": c.set_on,
                              "ring": np.asarray(c.ring).tolist()} for c in st.choices],
            "time": st.time,
        }

    def save(self, path, inputs=()):
        """Write the project (through :mod:`growmorph.io.atomic`); the state is then saved."""
        path = write_text(json.dumps(self.to_dict()), path, inputs)
        self._saved = self._stamp()
        return path

    def write_copy(self, path):
        """Write the project without counting it as saved (a recovery copy)."""
        return write_text(json.dumps(self.to_dict()), path)

    def open(self, path):
        """Replace the whole state by a project file's (not undoable; the history is cleared)."""
        other = type(self).load(path)
        self._state = other._state
        self._undo.clear()
        self._redo.clear()
        self._cache = None
        self.version += 1
        self._saved = self._stamp()
        self._notify("all")

    @classmethod
    def load(cls, path) -> "EditorModel":
        """Read a project file; a broken one raises :class:`ProjectError` with the reason."""
        try:
            data = json.loads(Path(path).read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
            reason = getattr(err, "strerror", None) or err
            raise ProjectError(f"cannot read the project {path}: {reason}") from err
        model = cls()
        try:
            if data.get("format") != FORMAT:
                raise ValueError(f"not a {FORMAT} file")
            if data.get("version") not in READS:
                raise ValueError(f"version {data.get('version')!r} is not supported "
                                 f"(this editor reads versions 1 to {VERSION})")
            st = model._state
            for role, shape in data.get("shapes", {}).items():
                if role not in ROLES:
                    raise ValueError(f"unknown role {role!r}")
                if "polygons" in shape:  # version 3 (read whatever the version says)
                    st.outlines[role] = ShapeRings.from_json(shape["polygons"], role)
                else:  # versions 1 and 2: one ring
                    ring = np.asarray(shape["outline"], dtype=np.float64)
                    if ring.ndim != 2 or ring.shape[1] != 2 or not np.isfinite(ring).all():
                        raise ValueError(f"{role}: bad outline")
                    st.outlines[role] = ShapeRings(((ring,),))
                st.placements[role] = Placement(**{k: float(v) for k, v in
                                                   shape.get("placement", {}).items()})
            for name, value in data.get("options", {}).items():
                if name not in OPTION_CHOICES or value not in OPTION_CHOICES[name]:
                    raise ValueError(f"bad option {name}={value!r}")
                st.options[name] = value
            st.choices = model._read_choices(data.get("part_methods", {}), data["version"])
            st.time = min(max(float(data.get("time", 0.0)), 0.0), 1.0)
        except (KeyError, TypeError, ValueError, AttributeError) as err:
            raise ProjectError(f"cannot read the project {path}: {err}") from err
        return model

    def _read_choices(self, stored, version) -> tuple:
        if version == 1:  # {part id: method}: tie each to the part with that id now
            wanted = {int(k): v for k, v in dict(stored).items() if v in PART_METHODS}
            if not wanted or not self.ready:
                return ()
            try:
                dec = growmorph.decompose(self.placed("source"), self.placed("target"))
            except GrowmorphError:
                return ()
            local = self._local()
            return tuple(PartChoice(wanted[p.id], p.kind, local(PART_ROLE[p.kind], p.ring), p.id)
                         for p in dec.parts if p.id in wanted)
        choices = []
        for c in stored:
            ring = np.asarray(c["ring"], dtype=np.float64)
            if c["method"] not in PART_METHODS or c["kind"] not in PART_ROLE or \
                    ring.ndim != 2 or ring.shape[1] != 2 or not np.isfinite(ring).all():
                raise ValueError(f"bad part method {c!r:.80}")
            choices.append(PartChoice(c["method"], c["kind"], ring, int(c.get("part", -1))))
        return tuple(choices)
