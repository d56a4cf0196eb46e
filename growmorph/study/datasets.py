"""Shapes for studies: glyphs of the fonts that ship with matplotlib, pair files, examples.

No download is needed: matplotlib carries DejaVu Sans, DejaVu Serif,
DejaVu Sans Mono, the STIX and the Computer Modern fonts.
"""

import itertools
import json
from pathlib import Path

import numpy as np
from shapely.geometry import Polygon

from ..errors import GrowmorphError, InvalidShapeError, UnsupportedShapeError
from ..geometry import as_ring
from ..io.atomic import write_text

__all__ = ["example_pairs", "glyph", "glyph_pairs", "load_pairs", "save_pairs"]

DEFAULT_CHARS = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefhiklmnrstuvwxyz12357"


def glyph(char: str, font: str = "DejaVu Sans", size: float = 100.0) -> np.ndarray:
    """The outline of one glyph as a ring, y up, curves flattened by matplotlib.

    Raises
    ------
    UnsupportedShapeError
        The glyph has holes or several pieces ('o', 'i', '8' ...).
    """
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextPath

    if len(char) != 1:
        raise InvalidShapeError(f"glyph: expected one character, got {char!r}")
    path = TextPath((0, 0), char, size=size, prop=FontProperties(family=font))
    polys = [p for p in path.to_polygons(closed_only=True) if len(p) >= 4]
    if len(polys) != 1:
        raise UnsupportedShapeError(
            f"glyph {char!r} of {font} has {len(polys)} contours; only glyphs with one "
            "contour (no holes, one piece) can be morphed for now")
    return as_ring(np.asarray(polys[0])[:-1], f"glyph {char!r}")


def _centred(ring):
    return ring - np.asarray(Polygon(ring).centroid.coords[0])


def glyph_pairs(chars: str = DEFAULT_CHARS, font: str = "DejaVu Sans", n: int | None = 50,
                seed: int = 0, min_overlap: float = 0.05) -> list:
    """Pairs of different glyphs superimposed at their centroids, partial overlaps only.

    Parameters
    ----------
    chars : str
        Candidate characters; glyphs with more than one contour are skipped.
    n : int or None
        How many pairs (drawn at random with ``seed``); None for all.
    min_overlap : float
        Keep pairs whose overlap is at least this share of the smaller glyph,
        and neither glyph inside the other (so each has parts that vanish or
        grow and a core to keep).

    Returns
    -------
    list of dict
        ``{"name", "source", "target"}`` as in the pairs files.
    """
    shapes = {}
    for c in dict.fromkeys(chars):
        try:
            shapes[c] = _centred(glyph(c, font))
        except GrowmorphError:
            continue
    combos = list(itertools.permutations(sorted(shapes), 2))
    rng = np.random.default_rng(seed)
    rng.shuffle(combos)
    out = []
    for a, b in combos:
        pa, pb = Polygon(shapes[a]), Polygon(shapes[b])
        inter = pa.intersection(pb).area
        if inter < min_overlap * min(pa.area, pb.area) or pa.covers(pb) or pb.covers(pa):
            continue
        out.append({"name": f"{font}:{a} -> {font}:{b}", "source": shapes[a].tolist(),
                    "target": shapes[b].tolist()})
        if n is not None and len(out) >= n:
            break
    return out


def example_pairs() -> list:
    """The built-in examples (:mod:`growmorph.examples`) as pairs."""
    from ..examples import EXAMPLES, example_pair

    return [{"name": name, "source": a.tolist(), "target": b.tolist()}
            for name in EXAMPLES for a, b in [example_pair(name)]]


def load_pairs(path) -> list:
    """Read a pairs file: ``{"pairs": [{"name", "source", "target"}, ...]}`` (or a bare list)."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        why = err.strerror if isinstance(err, OSError) and err.strerror else str(err)
        raise GrowmorphError(f"cannot read pairs from {path}: {why}") from err
    pairs = data.get("pairs") if isinstance(data, dict) else data
    if not isinstance(pairs, list):
        raise GrowmorphError(f"{path}: expected {{'pairs': [...]}} or a list of pairs")
    for k, p in enumerate(pairs):
        if not isinstance(p, dict) or "source" not in p or "target" not in p:
            raise GrowmorphError(f"{path}: pair {k} needs 'source' and 'target'")
        p.setdefault("name", f"pair {k}")
    return pairs


def save_pairs(pairs, path, about: str = "") -> Path:
    """Write pairs in the format :func:`load_pairs` reads."""
    path = Path(path)
    rows = [{"name": p["name"], "source": np.asarray(p["source"]).tolist(),
             "target": np.asarray(p["target"]).tolist()} for p in pairs]
    write_text(json.dumps({"about": about, "pairs": rows}), path)
    return path
