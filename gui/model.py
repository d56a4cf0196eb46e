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
           "Result"]

FORMAT = "growmorph-project"
VERSION = 2  # 2: a per-part method is stored with its part's outline; 1 (by id) still reads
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
    outlines: dict = field(default_factory=dict)  # role -> (N, 2) ring as drawn or imported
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
    def set_shape(self, role: str, ring, merge: bool = False):
        """Put an outline in a role (replacing the old one, placement reset).

        Vertex edits bake the placement in: the edited outline, as drawn,
        becomes the new outline. ``merge`` joins a vertex drag into one step.
        """
        if role not in ROLES:
            raise InvalidOptionError(f"role: expected one of {ROLES}, got {role!r}")
        new = np.array(ring, dtype=np.float64)
        if new.ndim != 2 or new.shape[1] != 2 or len(new) < 3 or not np.isfinite(new).all():
            raise GrowmorphError(f"{role}: expected an (N, 2) array of at least 3 finite points")
        st = self._state
        old = (st.outlines.get(role), st.placements.get(role))
        old_choices = st.choices
        # The new outline is given as drawn: its frame is the drawing's. Choices on this
        # shape's parts move into it, so they stay tied to the same parts.
        if old[0] is not None and old[1] is not None:
            centre = old[0].mean(axis=0)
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

    def outline(self, role: str):
        """The outline as stored (before placement), or None."""
        return self._state.outlines.get(role)

    def placement(self, role: str) -> Placement:
        return self._state.placements.get(role, Placement())

    def placed(self, role: str):
        """The outline with its placement applied, or None."""
        ring = self._state.outlines.get(role)
        if ring is None:
            return None
        return self.placement(role).apply(ring, ring.mean(axis=0))

    def _local(self):
        """``local(role, points)``: points as drawn, in the role's outline coordinates."""
        frames = {r: (self.placement(r), self._state.outlines[r].mean(axis=0))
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
        return self._state.options["method"] in GROWTH_METHODS and self.ready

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
        choices = self._state.choices if method in GROWTH_METHODS else ()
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
        """The core and parts of a core-increment morph, or None."""
        m = self.morph
        return None if m is None else m.meta.get("decomposition")

    def frame(self, t=None):
        """The morph's outline at ``t`` (default: the model's time), or None."""
        m = self.morph
        return None if m is None else m.at(self.time if t is None else t)

    def crossing_frames(self, frames: int = 21) -> np.ndarray:
        m = self.morph
        return np.zeros(frames, int) if m is None else growmorph.crossing_frames(m.frames(frames))

    # -- files -------------------------------------------------------------------------
    def to_dict(self) -> dict:
        st = self._state
        return {
            "format": FORMAT, "version": VERSION,
            "shapes": {r: {"outline": st.outlines[r].tolist(),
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
            if data.get("version") not in (1, VERSION):
                raise ValueError(f"version {data.get('version')!r} is not supported "
                                 f"(this editor reads versions 1 and {VERSION})")
            st = model._state
            for role, shape in data.get("shapes", {}).items():
                if role not in ROLES:
                    raise ValueError(f"unknown role {role!r}")
                ring = np.asarray(shape["outline"], dtype=np.float64)
                if ring.ndim != 2 or ring.shape[1] != 2 or not np.isfinite(ring).all():
                    raise ValueError(f"{role}: bad outline")
                st.outlines[role] = ring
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
