"""Quality metrics of morphs, each with its definition.

All functions take a :class:`~growmorph.Morph` (and a number of frames where
they sample it) and return plain numbers or arrays.
"""

import numpy as np
import shapely
from shapely.geometry import Polygon

from ..geometry import crossing_frames, signed_area
from ..morph import PathMorph
from ..tolerance import scale_of, tol

__all__ = [
    "area_curve",
    "crossing_share",
    "edge_length_distortion",
    "endpoint_error",
    "first_crossing_time",
    "growth_containment",
    "travel",
    "turning_distortion",
]


def crossing_share(morph, frames: int = 21) -> tuple:
    """``(frames with a proper crossing, share of inner frames with one)``.

    A proper crossing is two non-adjacent edges of one frame crossing
    transversally; touching, shared vertices and collapsed edges lying on one
    another do not count (:func:`growmorph.crossing_frames`). The first and
    last frames are the inputs and are not counted.
    """
    c = crossing_frames(morph.frames(frames))
    inner = max(frames - 2, 1)
    return int((c > 0).sum()), float((c > 0).sum() / inner)


def _cross(ax, ay, bx, by):
    return ax * by - ay * bx


def first_crossing_time(morph: PathMorph, eps: float | None = None):
    """The exact first time a vertex passes through a non-adjacent edge, or None.

    Between two consecutive knot times of all the paths, every vertex moves
    linearly, so a vertex ``p(t)`` meets the line of a moving edge
    ``a(t) b(t)`` where ``cross(b - a, p - a)``, a quadratic in t, vanishes.
    Each root at which the vertex lies on the edge (its ends included: a
    vertex passing through another one) is a candidate, and so is every knot
    time (stacked vertices may part crossing). Between two consecutive
    candidates nothing can start or stop crossing, so the answer is the
    first candidate after which the outline, looked at half-way to the
    next candidate, has a proper crossing (so a touch, or a vertex sliding
    along an edge's line as growth methods move stacked vertices along core
    arcs, is not). A broad phase (GEOS's STRtree) keeps only pairs whose
    swept boxes meet. This is continuous collision detection in 2D: it finds
    crossings that appear and vanish between two sampled frames.

    Parameters
    ----------
    morph : PathMorph
    eps : float, optional
        Distance below which a value counts as zero (default: relative to the
        morph's size).

    Returns
    -------
    float or None
    """
    vp = morph.paths
    knots = np.unique(np.concatenate([vp.times[i, :c] for i, c in enumerate(vp.counts)]))
    knots = np.unique(np.concatenate([[0.0, 1.0], np.clip(knots, 0.0, 1.0)]))
    pos = vp.evaluate(knots)  # (K, M, 2): between these times everything moves linearly
    m = pos.shape[1]
    scale = scale_of(pos.reshape(-1, 2))
    eps = tol.collinear * scale if eps is None else eps
    nxt = (np.arange(m) + 1) % m
    for k in range(len(knots) - 1):
        p0, p1 = pos[k], pos[k + 1]
        if np.array_equal(p0, p1):
            continue
        # Candidate times: a vertex meets the inside of a moving edge. The
        # first one after which the outline crosses itself is the answer;
        # checking just after it covers vertices that leave an edge they lay
        # on (stacked growth vertices), where the quadratic starts at zero.
        # t = 0 too: stacked vertices that start moving apart at a knot can
        # cross at once, with no vertex inside an edge. Between two candidates
        # nothing can start crossing, so the middle of the gap tells.
        ts = np.union1d([0.0, 1.0], _candidates(p0, p1, nxt, eps, scale))
        mids = 0.5 * (ts[:-1] + ts[1:])
        for lo in range(0, len(mids), 128):  # all the gaps' middles in one sweep
            chunk = mids[lo:lo + 128]
            frames = p0[None] + chunk[:, None, None] * (p1 - p0)[None]
            hit = np.flatnonzero(crossing_frames(frames, inner_only=False))
            if len(hit):
                t = ts[lo + hit[0]]
                return float(knots[k] + t * (knots[k + 1] - knots[k]))
    return None


def _candidates(p0, p1, nxt, eps, scale):
    """Sorted times in [0, 1) of one linear interval at which a vertex meets an edge."""
    # swept boxes of vertices and of edges
    vlo, vhi = np.minimum(p0, p1), np.maximum(p0, p1)
    elo = np.minimum(vlo, vlo[nxt])
    ehi = np.maximum(vhi, vhi[nxt])
    # broad phase in GEOS: which swept vertex boxes meet which swept edge boxes
    tree = shapely.STRtree(shapely.box(elo[:, 0], elo[:, 1], ehi[:, 0], ehi[:, 1]))
    v, e = tree.query(shapely.box(vlo[:, 0], vlo[:, 1], vhi[:, 0], vhi[:, 1]),
                      predicate="intersects")
    keep = (v != e) & (v != nxt[e])
    v, e = v[keep], e[keep]
    if len(v) == 0:
        return []
    a0, b0, q0 = p0[e], p0[nxt[e]], p0[v]
    da, db, dq = p1[e] - a0, p1[nxt[e]] - b0, p1[v] - q0
    e0, de = b0 - a0, db - da
    w0, dw = q0 - a0, dq - da
    c0 = _cross(e0[:, 0], e0[:, 1], w0[:, 0], w0[:, 1])
    c1 = _cross(e0[:, 0], e0[:, 1], dw[:, 0], dw[:, 1]) + _cross(de[:, 0], de[:, 1], w0[:, 0],
                                                                  w0[:, 1])
    c2 = _cross(de[:, 0], de[:, 1], dw[:, 0], dw[:, 1])
    zero = eps * scale  # cross products are lengths squared
    moving = (np.abs(c0) + np.abs(c1) + np.abs(c2)) > zero  # not sliding along the line
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = c1 * c1 - 4 * c2 * c0
        sq = np.sqrt(np.maximum(disc, 0.0))
        quad = np.abs(c2) > zero
        r1 = np.where(quad, (-c1 - np.copysign(sq, c1)) / (2 * c2), -c0 / c1)
        r2 = np.where(quad, c0 / (c2 * r1), np.nan)
        # on the line at the start: the roots are 0 and -c1 / c2
        start = np.abs(c0) <= zero
        r2 = np.where(start, np.where(quad, -c1 / c2, np.nan), r2)
        r1 = np.where(start, 0.0, r1)
    times = []
    for r in (r1, r2):
        ok = moving & np.isfinite(r) & (r >= 0) & (r < 1) & (disc >= -zero * zero)
        idx = np.flatnonzero(ok)
        if not len(idx):
            continue
        t = r[idx]
        et = e0[idx] + de[idx] * t[:, None]
        wt = w0[idx] + dw[idx] * t[:, None]
        s = (et * wt).sum(axis=1) / np.maximum((et * et).sum(axis=1), 1e-300)
        # inside the edge or at its ends: a vertex passing through another
        # vertex (an edge folding over) is an event too
        times.append(t[(s >= -1e-9) & (s <= 1 + 1e-9)])
    if not times:
        return []
    # stacked vertices give the same root many times over, up to rounding
    return np.unique(np.round(np.concatenate(times), 12))


def area_curve(morph, frames: int = 65) -> dict:
    """Signed area per frame and summaries.

    Returns
    -------
    dict
        ``areas`` (T,), ``min_area_ratio`` (smallest area over the smaller
        end area: 1 means the shape never thins below its ends),
        ``monotonic`` (areas change in one direction only).
    """
    f = morph.frames(frames)
    areas = np.array([signed_area(r) for r in f])
    lo = min(abs(areas[0]), abs(areas[-1]))
    d = np.diff(areas)
    mono = bool((d >= -1e-12 * lo).all() or (d <= 1e-12 * lo).all())
    return {"areas": areas, "min_area_ratio": float(areas.min() / lo) if lo else float("nan"),
            "monotonic": mono}


def travel(morph, frames: int = 65) -> float:
    """Total distance travelled by all vertices, relative to the size of the shapes.

    For vertex-path morphs the exact length of every path; otherwise summed
    over ``frames`` samples.
    """
    size = scale_of(morph.source, morph.target)
    if isinstance(morph, PathMorph):
        return float(morph.paths.travel().sum() / size)
    f = morph.frames(frames)
    return float(np.linalg.norm(np.diff(f, axis=0), axis=2).sum() / size)


def edge_length_distortion(morph, frames: int = 65) -> float:
    """How far the edge lengths stray from the straight blend of their end lengths.

    At each frame, every edge's length is compared with ``(1 - t) L(0) + t L(1)``;
    the metric is the mean absolute difference over all edges and frames,
    relative to the mean blended edge length. Zero when every edge changes
    length linearly (uniform scaling, Sederberg's edge-angle blend); large
    when edges collapse half-way (a shape turning by straight vertex paths)
    or stretch and come back.
    """
    ts = np.linspace(0.0, 1.0, frames)
    f = morph.frames(ts)
    length = np.hypot(*(np.roll(f, -1, axis=1) - f).transpose(2, 0, 1))
    blend = (1 - ts)[:, None] * length[0] + ts[:, None] * length[-1]
    unit = max(float(blend.mean()), tol.length * scale_of(f.reshape(-1, 2)))
    return float(np.abs(length - blend).mean() / unit)


def turning_distortion(morph, frames: int = 65) -> float:
    """Mean absolute change of the turning angles between consecutive frames, in radians.

    Zero-length edges (stacked vertices) are skipped; low values mean the
    outline bends smoothly over time, high values that corners flip.
    """
    f = morph.frames(frames)
    d = np.roll(f, -1, axis=1) - f
    ang = np.arctan2(d[..., 1], d[..., 0])
    turn = (ang - np.roll(ang, 1, axis=1) + np.pi) % (2 * np.pi) - np.pi
    real = np.hypot(d[..., 0], d[..., 1]) > tol.length * scale_of(f.reshape(-1, 2))
    ok = real & np.roll(real, 1, axis=1)
    both = ok[1:] & ok[:-1]
    change = np.abs((turn[1:] - turn[:-1] + np.pi) % (2 * np.pi) - np.pi)
    return float(change[both].mean()) if both.any() else 0.0


def endpoint_error(morph) -> float:
    """Largest relative area of the symmetric difference between an end frame and its input."""
    errs = []
    for ring, ref in ((morph.at(0.0), morph.source), (morph.at(1.0), morph.target)):
        region = shapely.make_valid(Polygon(ring))
        region = shapely.union_all([g for g in shapely.get_parts(region)
                                    if g.geom_type in ("Polygon", "MultiPolygon")])
        ref = Polygon(ref)
        errs.append(region.symmetric_difference(ref).area / ref.area)
    return float(max(errs))


def growth_containment(morph, frames: int = 21) -> dict:
    """For core-increment morphs: how well the frames respect core and parts.

    Returns
    -------
    dict
        ``core_covered``: the smallest share of the core covered by a frame
        (1: the core never shows through); ``vanish_monotonic`` /
        ``grow_monotonic``: whether the area of each vanishing part inside
        the frame only shrinks, and of each growing part only grows (within
        1e-9 of the part's area). Empty for other morphs.
    """
    dec = morph.meta.get("decomposition")
    if dec is None:
        return {}
    core = Polygon(dec.core)
    parts = [(p.kind, Polygon(p.ring).buffer(0)) for p in dec.parts]
    covered, inside = [], []
    for ring in morph.frames(frames):
        region = shapely.make_valid(Polygon(ring))
        covered.append(region.intersection(core).area / core.area)
        inside.append([region.intersection(poly).area for _, poly in parts])
    inside = np.array(inside).reshape(frames, len(parts))
    ok = {"vanish": True, "grow": True}
    for k, (kind, poly) in enumerate(parts):
        d = np.diff(inside[:, k])
        slack = 1e-9 * max(poly.area, 1e-300)
        ok[kind] &= bool((d <= slack).all() if kind == "vanish" else (d >= -slack).all())
    return {"core_covered": float(min(covered)), "vanish_monotonic": ok["vanish"],
            "grow_monotonic": ok["grow"]}
