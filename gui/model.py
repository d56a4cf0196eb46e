"""The editor's state in plain Python (no Qt): shapes, placement, options, time, undo.

Widgets observe an :class:`EditorModel` (``model.subscribe(callback)``) and
change it only through its methods, each of which is an undoable command.
The morph and its decomposition are computed lazily from the state and
cached until the next change; a shape placement the method cannot take
(no overlap, bad outline) is kept as ``model.error`` instead of raised, so
the editor can show it and the user can move the shape on.
"""

import json
import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

import growmorph
from growmorph.errors import GrowmorphError
from growmorph.io.svg_out import write_text

__all__ = ["FORMAT", "ROLES", "EditorModel", "Placement", "ProjectError"]

FORMAT = "growmorph-project"
VERSION = 1
ROLES = ("source", "target")
OPTION_CHOICES = {
    "method": tuple(growmorph.METHODS),
    "schedule": ("simultaneous", "sequential"),
    "timing": ("steps", "arc"),
    "interpolation": ("linear", "cubic"),
    "projection_steps": (1, 2),
    "resample": (None, "auto"),
}
GROWTH_OPTIONS = ("schedule", "timing", "interpolation", "projection_steps", "resample")
GROWTH_METHODS = ("perimeter", "half-line", "projection", "auto")
PART_METHODS = ("perimeter", "half-line", "projection", "projection-2")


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

    def apply(self, ring, centre) -> np.ndarray:
        ring = np.asarray(ring, dtype=np.float64)
        if self.angle == 0.0 and self.scale == 1.0:
            # Exact when only moved: outlines that share vertices (a glyph's
            # stem, an imported pair) must keep sharing them to the last bit.
            return ring + [self.dx, self.dy] if (self.dx or self.dy) else ring.copy()
        c, s = math.cos(self.angle), math.sin(self.angle)
        rot = np.array([[c, s], [-s, c]]) * self.scale
        return (np.asarray(ring) - centre) @ rot + centre + [self.dx, self.dy]


@dataclass
class _State:
    outlines: dict = field(default_factory=dict)  # role -> (N, 2) ring as drawn or imported
    placements: dict = field(default_factory=dict)  # role -> Placement
    options: dict = field(default_factory=lambda: {
        "method": "perimeter", "schedule": "simultaneous", "timing": "steps",
        "interpolation": "linear", "projection_steps": 1, "resample": None})
    part_methods: dict = field(default_factory=dict)  # part id -> method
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
        self._last = (None, None)  # the latest computed (morph, error), shown while one is pending
        self.version = 0  # counts edits, so a result computed elsewhere can be matched to its state
        self.defer = False  # set by the editor while a slow morph is computed off the UI thread
        self.compute_seconds = 0.0  # how long the last morph took here
        self.dirty = False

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
        if merge_key is not None and self._undo and self._undo[-1][2] == merge_key:
            old_undo = self._undo[-1][1]
            self._undo[-1] = (setter, old_undo, merge_key, what)
        else:
            self._undo.append((setter, undo, merge_key, what))
        self._redo.clear()
        setter()
        self._changed(what)

    def _changed(self, what):
        if what != "time":
            self.version += 1
            self._cache = None
            self.dirty = True
        self._notify(what)

    def end_merge(self):
        """Close the current merged step (the end of a drag): the next change is a new one."""
        if self._undo:
            do, undo, _, what = self._undo[-1]
            self._undo[-1] = (do, undo, None, what)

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
            raise ValueError(f"role: expected one of {ROLES}, got {role!r}")
        new = np.array(ring, dtype=np.float64)
        if new.ndim != 2 or new.shape[1] != 2 or len(new) < 3 or not np.isfinite(new).all():
            raise GrowmorphError(f"{role}: expected an (N, 2) array of at least 3 finite points")
        st = self._state
        old = (st.outlines.get(role), st.placements.get(role))

        def do():
            st.outlines[role] = new
            st.placements[role] = Placement()

        def undo():
            for d, v in ((st.outlines, old[0]), (st.placements, old[1])):
                if v is None:
                    d.pop(role, None)
                else:
                    d[role] = v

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

    def place(self, role: str, merge: bool = False, **changes):
        """Change a shape's placement (``dx``, ``dy``, ``angle``, ``scale``)."""
        if role not in self._state.outlines:
            raise ValueError(f"no {role} shape to place")
        if "scale" in changes and not changes["scale"] > 0:
            raise ValueError("scale: expected a value > 0")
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
            raise ValueError(f"option: expected one of {tuple(OPTION_CHOICES)}, got {name!r}")
        if value not in OPTION_CHOICES[name]:
            raise ValueError(f"{name}: expected one of {OPTION_CHOICES[name]}, got {value!r}")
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
        return dict(self._state.part_methods)

    def set_part_method(self, part_id: int, method):
        """Set one part's growing method; ``None`` goes back to the global method."""
        if method is not None and method not in PART_METHODS:
            raise ValueError(f"part method: expected one of {PART_METHODS}, got {method!r}")
        st = self._state
        old = st.part_methods.get(part_id)

        def put(v):
            if v is None:
                st.part_methods.pop(part_id, None)
            else:
                st.part_methods[part_id] = v

        self._apply("options", lambda: put(method), lambda: put(old))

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
            return version, lambda: (None, None)
        source, target = self.placed("source"), self.placed("target")
        opts = dict(self._state.options)
        method = opts.pop("method")
        kwargs = {k: opts[k] for k in GROWTH_OPTIONS} if method in GROWTH_METHODS else {}
        parts = dict(self._state.part_methods) if method in GROWTH_METHODS else {}

        def compute():
            try:
                if parts:
                    # Part ids follow the current overlap: keep the choices whose part exists.
                    n = len(growmorph.decompose(source, target).parts)
                    kwargs["part_methods"] = {k: v for k, v in parts.items() if k < n}
                return growmorph.morph(source, target, method=method, **kwargs), None
            except GrowmorphError as err:
                return None, err

        return version, compute

    def current_morph(self):
        """The morph of the current state, computed now if need be (for exports)."""
        if self._cache is None:
            self._cache = self._last = self.job()[1]()
        return self._cache[0]

    def set_result(self, version: int, result) -> bool:
        """Take a morph computed by :meth:`job`; ignored if the state has changed since."""
        if version != self.version:
            return False
        self._cache = self._last = result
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
            "part_methods": {str(k): v for k, v in st.part_methods.items()},
            "time": st.time,
        }

    def save(self, path):
        """Write the project atomically (a temporary file in the same folder, then a rename)."""
        path = write_text(json.dumps(self.to_dict()), path)
        self.dirty = False
        return path

    def open(self, path):
        """Replace the whole state by a project file's (not undoable; the history is cleared)."""
        other = type(self).load(path)
        self._state = other._state
        self._undo.clear()
        self._redo.clear()
        self._cache = None
        self.version += 1
        self.dirty = False
        self._notify("all")

    @classmethod
    def load(cls, path) -> "EditorModel":
        """Read a project file; a broken one raises :class:`ProjectError` with the reason."""
        try:
            data = json.loads(Path(path).read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
            raise ProjectError(f"cannot read the project {path}: {err}") from None
        model = cls()
        try:
            if data.get("format") != FORMAT:
                raise ValueError(f"not a {FORMAT} file")
            if data.get("version") != VERSION:
                raise ValueError(f"version {data.get('version')!r} is not supported")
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
            st.part_methods = {int(k): v for k, v in data.get("part_methods", {}).items()
                               if v in PART_METHODS}
            st.time = min(max(float(data.get("time", 0.0)), 0.0), 1.0)
        except (KeyError, TypeError, ValueError, AttributeError) as err:
            raise ProjectError(f"cannot read the project {path}: {err}") from None
        return model
