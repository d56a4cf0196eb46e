"""A JSON description of a morph that reloads to an equal one.

The format (``"format": "growmorph-morph"``, ``"version": 1``) holds the
normalised source and target rings, the method and its options, the
interpolation, and the vertex paths: per vertex its knot times and points
(the thesis's ``(t_j, P_j)`` lists), unpadded. ``"rings"`` lists the
``[start, stop)`` slices of the rings among the vertices (exteriors
counter-clockwise, holes clockwise; a file without it has one ring); for
several rings ``"source_rings"`` and ``"target_rings"`` cut ``"source"``
and ``"target"`` the same way. Other tools can evaluate it
without growmorph: between knots a vertex moves linearly (or along a
monotone cubic with ``"interpolation": "cubic"``); before its first knot and
after its last it rests.
"""

import json
from pathlib import Path

import numpy as np

from ..errors import GrowmorphError
from ..morphs import PathMorph
from ..paths import VertexPaths
from .atomic import write_text

__all__ = ["FORMAT", "VERSION", "from_dict", "load", "save", "to_dict"]

FORMAT = "growmorph-morph"
VERSION = 1


def _plain(value):
    """Options as JSON values (tuples to lists, numpy scalars to numbers)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def to_dict(morph: PathMorph) -> dict:
    """The JSON-ready description of a :class:`PathMorph`."""
    if not isinstance(morph, PathMorph):
        raise GrowmorphError(f"only vertex-path morphs can be written as JSON, "
                             f"not {type(morph).__name__}")
    vp = morph.paths
    dec = morph.meta.get("decomposition")
    return {
        "format": FORMAT,
        "version": VERSION,
        "method": morph.method,
        "interpolation": morph.interpolation,
        "options": _plain(morph.meta.get("options", {})),
        "part_methods": _plain(morph.meta.get("part_methods", {})),
        "decomposition": dec.summary() if dec is not None else None,
        "source": morph.source.tolist(),
        "target": morph.target.tolist(),
        "rings": [list(r) for r in morph.rings],
        **({"source_rings": _plain(morph.meta["source_rings"]),
            "target_rings": _plain(morph.meta["target_rings"]),
            "ring_pairs": _plain(morph.meta.get("ring_pairs", []))}
           if "source_rings" in morph.meta else {}),
        "paths": [{"t": vp.times[i, :c].tolist(), "p": vp.points[i, :c].tolist()}
                  for i, c in enumerate(vp.counts.tolist())],
    }


def from_dict(data: dict) -> PathMorph:
    """Rebuild a :class:`PathMorph` from :func:`to_dict`'s description."""
    try:
        if data.get("format") != FORMAT:
            raise ValueError(f"not a {FORMAT} document")
        if data.get("version") != VERSION:
            raise ValueError(f"version {data.get('version')!r} is not supported "
                             f"(this growmorph reads version {VERSION})")
        paths = VertexPaths.from_lists([p["t"] for p in data["paths"]],
                                       [p["p"] for p in data["paths"]])
        meta = {"options": data.get("options", {}),
                "part_methods": {int(k): v for k, v in data.get("part_methods", {}).items()},
                "decomposition_summary": data.get("decomposition")}
        for key in ("source_rings", "target_rings"):
            if key in data:
                meta[key] = tuple((int(lo), int(hi)) for lo, hi in data[key])
        if "ring_pairs" in data:
            meta["ring_pairs"] = data["ring_pairs"]
        rings = data.get("rings")
        return PathMorph(np.asarray(data["source"], float), np.asarray(data["target"], float),
                         paths, data["method"], data.get("interpolation", "linear"), meta,
                         rings=None if rings is None else [tuple(r) for r in rings])
    except (KeyError, TypeError, ValueError, AttributeError) as err:
        raise GrowmorphError(f"cannot read the morph description: {err}; write it again "
                             "with growmorph.io.morph_json.save or growmorph --json") from err


def save(morph: PathMorph, path, inputs=()):
    """Write the morph's JSON description to ``path`` (``"-"``: standard output).

    Written by :mod:`growmorph.io.atomic`: atomically, never over one of
    ``inputs``; returns ``path``.
    """
    return write_text(json.dumps(to_dict(morph), separators=(",", ":")), path, inputs)


def load(path) -> PathMorph:
    """Read a morph written by :func:`save`."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except OSError as err:
        raise GrowmorphError(f"cannot read {path}: {err.strerror or err}") from err
    except (UnicodeDecodeError, json.JSONDecodeError) as err:
        raise GrowmorphError(f"cannot read {path}: not a growmorph JSON file ({err})") from err
    try:
        return from_dict(data)
    except GrowmorphError as err:
        raise GrowmorphError(f"{path}: {err}") from err
