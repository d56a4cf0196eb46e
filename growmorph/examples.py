"""Built-in example shapes, in the spirit of the thesis's figures (chapter 8.3).

Each pair is ``(source, target)`` rings, already placed so that they overlap
the way core-increment wants: the target grows out of the source.
"""

import numpy as np

__all__ = ["EXAMPLES", "example_pair", "horns", "seed", "spiral_arm", "tentacles"]


def seed(n: int = 64) -> np.ndarray:
    """A round seed, slightly flattened."""
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([1.1 * np.cos(a), 0.9 * np.sin(a)])


def tentacles(n: int = 400, arms: int = 5) -> np.ndarray:
    """A body with curling tentacles: the arms bend more the further out they reach."""
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    reach = np.maximum(0.0, np.cos(arms * a)) ** 8
    r = 0.8 + 1.6 * reach
    bend = a + 0.5 * (r - 0.8) ** 1.5
    return np.column_stack([r * np.cos(bend), r * np.sin(bend)])


def horns(n: int = 64, per_horn: int = 80) -> np.ndarray:
    """The seed with two curved horns on top.

    Each horn spans a few of the seed's edges and starts and ends at seed
    vertices; elsewhere the outline is the seed's, vertex for vertex, so the
    head is the core and each horn is one growing part.
    """
    base = np.linspace(0, 2 * np.pi, n, endpoint=False)
    pieces, windows, start = [], [], 0
    for c in (np.pi / 3, 2 * np.pi / 3):
        lo, hi = np.searchsorted(base, [c - 0.35, c + 0.35])
        pieces += [base[start:lo], np.linspace(base[lo], base[hi], per_horn)]
        windows.append((base[lo], base[hi]))
        start = hi + 1
    a = np.concatenate(pieces + [base[start:]])
    r = np.ones_like(a)
    for lo, hi in windows:
        u = np.clip((a - lo) / (hi - lo), 0.0, 1.0)
        r += 1.4 * np.sin(np.pi * u) ** 6  # exactly 0 at the window's ends
    bend = a + 0.3 * (r - 1.0) * np.sign(np.cos(a))  # the horns lean outwards
    return np.column_stack([1.1 * r * np.cos(bend), 0.9 * r * np.sin(bend)])


def spiral_arm(turns: float = 1.0, n: int = 60, width: float = 0.1, disc: int = 48):
    """A unit disc, and the same disc with one curled arm (the thesis's spiral part).

    Returns ``(disc, body)``: the disc with the arm's two base points on its
    outline, and the body (disc plus arm) made of the same vertices, with
    as many vertices on each side of the arm.
    """
    s = np.linspace(0, 1, n)
    ang = 2 * np.pi * turns * s**2  # leaves the disc radially, then curls
    rad = 1.0 + 1.6 * s
    centre = np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])
    tangent = np.gradient(centre, s, axis=0)
    normal = np.column_stack([-tangent[:, 1], tangent[:, 0]])
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    w = (width * (1 - 0.8 * s))[:, None]
    right, left = centre - w * normal, centre + w * normal
    alpha = np.arcsin(width)
    right[0], left[0] = [np.cos(alpha), -np.sin(alpha)], [np.cos(alpha), np.sin(alpha)]
    a = np.linspace(alpha, 2 * np.pi - alpha, disc)
    arc = np.column_stack([np.cos(a), np.sin(a)])  # from the left base point round to the right
    return arc, np.vstack([arc, right[1:], left[:0:-1]])


#: name -> (function returning (source, target), morph options, description)
EXAMPLES = {
    "tentacles": (lambda: (seed(), tentacles()),
                  {"method": "auto"},
                  "a seed grows five curling tentacles"),
    "horns": (lambda: (seed(), horns()), {"method": "projection"}, "a head grows two horns"),
    "spiral": (spiral_arm, {"method": "perimeter"}, "a disc grows a spiral arm"),
}


def example_pair(name: str):
    """``(source, target)`` of a built-in example (see :data:`EXAMPLES`)."""
    try:
        return EXAMPLES[name][0]()
    except KeyError:
        raise KeyError(f"no example {name!r}; the examples are {sorted(EXAMPLES)}") from None
