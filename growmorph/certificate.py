"""Is a morph's outline simple for every t in [0, 1]? One home for the answer.

A vertex-path morph moves every vertex linearly between its knots. Between
the knots of three vertices ``p``, ``a``, ``b`` all three move linearly, so
``p(t)`` meets the line of the edge ``a(t) b(t)`` where
``cross(b - a, p - a)``, a quadratic in t, vanishes. An outline can only
start to cross itself where some vertex passes through some non-adjacent
edge, so these roots (inside the edge, ends included) are the only times at
which a proper crossing can begin: this is continuous collision detection in
2D, exact up to rounding, and it finds crossings that live between two
sampled frames.

The broad phase works on pieces of motion, not on frames: every vertex's
path segment (between its own knots, with knots where nothing bends
dropped) and every edge's piece (between the knots of its two ends) gets a
box in space, cut into a few time slabs laid side by side; a sweep
(:func:`growmorph.geometry.box_pairs`) pairs the boxes that meet, pairs
whose time spans do not overlap are dropped, and so are pairs that both
rest and edges of zero length (between stacked vertices). The
narrow phase solves all quadratics at once; at each root the vertex's two
edges are tested against the edge just after it (half-way to the next root
of the same pair): a proper crossing there is a crossing of the outline.

The quality standard is stricter than "no proper crossing": a frame must be
a valid polygon for GEOS after dropping repeated consecutive vertices (no
self-touching, no zero-width spike). Touching lasts an instant or stays
over an interval; the certificate samples the second kind on a grid of
``frames`` times (201 by default, the quality standard's) and reports the
first invalid one. So ``first_invalid_t`` is exact for crossings and
``1 / (frames - 1)``-accurate for touching and spikes.

Several rings (``morph.rings``) are one set of edges for the exact search:
non-adjacent edges within a ring and every pair across rings. A ring
collapsed to a point or a segment (a hole being born or closing,
:func:`growmorph.morphs.open_ring`) is absent: a crossing it takes part in
does not count, and the sampled frames drop it. Once open it must be
simple and clear of the others; a crossing it already has when it opens is
seen by the sampled frames, not by the exact search.

Where the time goes (line profiles, default morphs of the dev corpus, 200-550
vertices): the exact search some two thirds (20 000-50 000 box pairs and
3 000-14 000 contact roots per morph, most of them vertices that meet an
edge's end at a knot: stacked vertices parting, or born at one point, which
are contacts but no crossings), the sampled frames most of the rest
(evaluating 199 frames and GEOS's simplicity test of each, which takes
the frames with their repeated vertices as they are), the endpoint test a
few per cent. The narrow phase works on complex numbers ``x + iy`` (one
numpy pass per operation where ``(n, 2)`` arrays take several), the knot
search is laid out once per morph, and a contact seen by two pieces is
tested once.

Three ways to go further were measured and left: sampling GEOS only near
contacts found by the exact search covers most frames of growth morphs
anyway (stacked vertices that agree only to rounding, which GEOS does see,
touch their neighbours' edges over whole pieces); more time slabs do not
cut the box pairs, since a front of N vertices sweeping a part of width L
with spacing h gives about N L / h pairs for any number of slabs; and
dropping the vertex pieces inside a stack (both neighbours equal to the
vertex over the piece, so both its edges have zero length and the stack's
end vertices take its contacts: sound) needs the pieces cut at the
neighbours' knots too, which adds more pieces than it drops on most
morphs (box pairs -40 % on a glyph pair with long stacks, +3-10 % on the
rest; slower at the median).
"""

from typing import NamedTuple

import numpy as np
import shapely

from .geometry import box_pairs, crossing_frames
from .tolerance import TINY, scale_of, tol

#: Time slabs of the broad phase (more: smaller boxes, more of them).
_SLABS = 4

__all__ = ["Validity", "first_crossing_time", "invalid_frames", "ring_frame_problems",
           "validity"]


class Validity(NamedTuple):
    """The certificate of a morph.

    Attributes
    ----------
    certified : bool
        No proper crossing at any t in [0, 1] and every sampled inner frame
        valid for GEOS.
    first_invalid_t : float or None
        The first time the outline crosses itself (exact) or a sampled frame
        is invalid, whichever comes first.
    first_crossing_t : float or None
        The exact first time of a proper crossing.
    reason : str
        ``''``, ``'crossing'`` or what GEOS says of the first invalid frame.
    """

    certified: bool
    first_invalid_t: float | None
    first_crossing_t: float | None
    reason: str


def _cross(u, w):
    """z-component of the cross product of 2D vectors given as complex numbers."""
    return u.real * w.imag - u.imag * w.real


def _dot(u, w):
    return u.real * w.real + u.imag * w.imag


def _locator(vp):
    """``positions(rows, ts)``: places of vertices ``rows`` at times ``ts`` (pairwise).

    Places are complex numbers ``x + iy``: arithmetic on them is one pass
    where an ``(n, 2)`` array takes several.

    The segment of each query comes from one binary search in all inner
    knots at once, each row's shifted by twice its index (times are in
    [0, 1]), so that rows never mix; the shifted knots are laid out once
    for all the queries of one certificate.
    """
    m, k = vp.times.shape
    times, counts = vp.times, vp.counts
    points = np.ascontiguousarray(vp.points).view(np.complex128)[..., 0]  # (M, K): x + iy
    if k > 2:
        q = np.arange(k - 2)[None, :]
        inner = np.where(q < (counts - 2)[:, None], times[:, 1:-1], 1.5)  # pads: past t
        flat = (inner + 2.0 * np.arange(m)[:, None]).ravel()  # sorted: rows in order

    def positions(rows, ts):
        if k > 2:
            seg = np.searchsorted(flat, ts + 2.0 * rows, side="right") - rows * (k - 2)
            seg = np.clip(seg, 0, np.maximum(counts[rows] - 2, 0))
        else:
            seg = np.zeros(len(rows), np.int64)
        t0 = times[rows, seg]
        t1 = times[rows, seg + 1]
        p0 = points[rows, seg]
        p1 = points[rows, seg + 1]
        h = t1 - t0
        with np.errstate(divide="ignore", invalid="ignore"):
            f = np.clip(np.where(h > 0, (ts - t0) / h, 1.0), 0.0, 1.0)
        return p0 + f * (p1 - p0)

    return positions


def _positions_of(positions, rows_list, ts_list):
    """``positions`` of several (rows, ts) queries in one search, split again."""
    sizes = np.cumsum([len(r) for r in rows_list])[:-1]
    return np.split(positions(np.concatenate(rows_list), np.concatenate(ts_list)), sizes)


def _pieces(vp, rows_of_piece_ends, grid):
    """Time pieces over which the given vertices all move linearly.

    ``rows_of_piece_ends`` is a tuple of (M,) row arrays (one for a vertex,
    two for an edge); pieces are also cut at the ``grid`` times, so that each
    lies in one time slab. Returns (owner, t0, t1, slab) for every piece.
    """
    m = len(vp)
    knots = [vp.times[r] for r in rows_of_piece_ends]
    allk = np.concatenate(knots + [np.broadcast_to(grid, (m, len(grid)))], axis=1)
    allk = np.sort(np.clip(allk, 0.0, 1.0), axis=1)
    t0, t1 = allk[:, :-1], allk[:, 1:]
    keep = t1 > t0
    owner = np.broadcast_to(np.arange(m)[:, None], t0.shape)[keep]
    t0, t1 = t0[keep], t1[keep]
    slab = np.minimum(np.searchsorted(grid, 0.5 * (t0 + t1), side="right") - 1, len(grid) - 2)
    return owner, t0, t1, slab


def _simplified(vp):
    """The same motion with the knots where nothing changes dropped.

    A knot between two segments of equal velocity (geodesic growth shares
    knots between stacked vertices, perimeter growth walks straight core
    edges) does not bend the motion; fewer knots mean fewer pieces.
    """
    from .paths import VertexPaths

    m, k = vp.times.shape
    if k <= 2:
        return vp
    dt = np.diff(vp.times, axis=1)
    dp = np.diff(vp.points, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        vel = np.where(dt[..., None] > 0, dp / dt[..., None], np.nan)
        scale = scale_of(vp.points.reshape(-1, 2))
        # NaN (a padding step) compares False: such knots stay
        same = np.all(np.abs(vel[:, 1:] - vel[:, :-1]) <= 1e-9 * scale, axis=2)  # (m, k-2)
    q = np.arange(k)[None, :]
    keep = q < vp.counts[:, None]
    keep[:, 1:-1] &= ~same
    keep[np.arange(m), vp.counts - 1] = True
    counts = keep.sum(axis=1)
    order = np.argsort(~keep, axis=1, kind="stable")
    kk = int(counts.max())
    idx = np.minimum(np.arange(kk)[None, :], (counts - 1)[:, None])
    idx = np.take_along_axis(order, idx, axis=1)
    return VertexPaths(np.take_along_axis(vp.times, idx, axis=1),
                       np.take_along_axis(vp.points, idx[..., None], axis=1), counts)


def _ring_neighbours(rings, m):
    """(M,) next and previous vertex of every vertex along its own ring."""
    nxt = np.arange(1, m + 1)
    prv = np.arange(-1, m - 1)
    for lo, hi in rings:
        nxt[hi - 1] = lo
        prv[lo] = hi - 1
    return nxt, prv


def first_crossing_time(morph, eps: float | None = None):
    """The exact first time a vertex passes through a non-adjacent edge, or None.

    See the module notes. Touching, or a vertex sliding along an edge's line
    (growth methods move stacked vertices along core arcs), is not a
    crossing. With several rings (``morph.rings``) the edges are those of
    every ring, non-adjacent within a ring and all pairs across rings; a
    crossing in which a collapsed ring (:func:`growmorph.morphs.open_ring`)
    takes part does not count, since that ring is absent from the frame.

    Parameters
    ----------
    morph : PathMorph
    eps : float, optional
        Distance below which a value counts as zero (default: relative to the
        morph's size).

    Returns
    -------
    float or None

    Examples
    --------
    >>> import numpy as np, growmorph
    >>> from growmorph.morphs import PathMorph
    >>> sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> end = sq.copy(); end[2] = [-1, 0.5]    # vertex 2 passes through edge 3-0
    >>> vp = growmorph.VertexPaths(np.tile([0.0, 1.0], (4, 1)), np.stack([sq, end], axis=1))
    >>> round(first_crossing_time(PathMorph(sq, end, vp, "linear")), 6)
    0.5
    """
    vp = _simplified(morph.paths)
    m = len(vp)
    rings = morph.rings
    if m < 4 and len(rings) == 1:
        return None
    scale = scale_of(vp.points.reshape(-1, 2))
    eps = tol.collinear * scale if eps is None else eps
    nxt, prv = _ring_neighbours(rings, m)
    # pieces of vertex motion and of edge motion, with their swept boxes; cut
    # into time slabs laid side by side in x, so that long motions give small
    # boxes and boxes of different slabs never meet
    grid = np.linspace(0.0, 1.0, _SLABS + 1)
    vo, v0, v1, vs = _pieces(vp, (np.arange(m),), grid)
    eo, e0, e1, es = _pieces(vp, (np.arange(m), nxt), grid)
    positions = _locator(vp)
    pv0, pv1, pa0, pa1, pb0, pb1 = _positions_of(
        positions, [vo, vo, eo, eo, nxt[eo], nxt[eo]], [v0, v1, e0, e1, e0, e1])
    vlo, vhi = _boxes([pv0, pv1], (3.0 * scale) * vs, 0.0)
    elo, ehi = _boxes([pa0, pa1, pb0, pb1], (3.0 * scale) * es, eps)
    # nothing starts between two pieces that both rest, and an edge of zero
    # length (between stacked vertices) cannot be crossed properly
    v_moves = pv0 != pv1
    e_moves = (pa0 != pa1) | (pb0 != pb1)
    e_real = (pa0 != pb0) | (pa1 != pb1)
    found = []
    for vsel, esel in ((v_moves, e_real), (~v_moves, e_real & e_moves)):
        vi, ei = np.flatnonzero(vsel), np.flatnonzero(esel)
        if len(vi) and len(ei):
            a, b = box_pairs(vlo[vi], vhi[vi], elo[ei], ehi[ei])
            found.append((vi[a], ei[b]))
    if not found:
        return None
    iv = np.concatenate([f[0] for f in found])
    ie = np.concatenate([f[1] for f in found])
    v, e = vo[iv], eo[ie]
    lo = np.maximum(v0[iv], e0[ie])
    hi = np.minimum(v1[iv], e1[ie])
    keep = (v != e) & (v != nxt[e]) & (hi > lo)
    iv, ie, v, e, lo, hi = iv[keep], ie[keep], v[keep], e[keep], lo[keep], hi[keep]
    if not len(v):
        return None
    # everything is linear on [lo, hi]: interpolate within the pieces
    fv = [(x - v0[iv]) / (v1[iv] - v0[iv]) for x in (lo, hi)]
    fe = [(x - e0[ie]) / (e1[ie] - e0[ie]) for x in (lo, hi)]
    dq, da, db = pv1 - pv0, pa1 - pa0, pb1 - pb0
    q0, q1 = (pv0[iv] + f * dq[iv] for f in fv)
    a0, a1 = (pa0[ie] + f * da[ie] for f in fe)
    b0, b1 = (pb0[ie] + f * db[ie] for f in fe)
    # A vertex stacked on an end of the edge for the whole piece (equal to
    # the bit at both ends of it, all three linear there: equal throughout)
    # sits on the edge's end, never in its inside: no crossing starts there,
    # and such pairs are most of the candidates of growth morphs. Any
    # rounding difference keeps the pair, so this can only skip safely.
    stacked = ((q0 == a0) & (q1 == a1)) | ((q0 == b0) & (q1 == b1))
    if stacked.any():
        live = ~stacked
        q0, q1, a0, a1, b0, b1 = q0[live], q1[live], a0[live], a1[live], b0[live], b1[live]
        v, e, lo, hi = v[live], e[live], lo[live], hi[live]
    roots, ok = _contact_roots(q0, q1, a0, a1, b0, b1, eps, scale)
    cand_t, cand_v, cand_e = [], [], []
    for r, good in zip(roots, ok):
        # a root at the end of a piece is the root at the start of the next
        # pieces, which are looked at anyway (nothing starts at t = 1)
        idx = np.flatnonzero(good & ((r < 1.0) | (hi >= 1.0)))
        cand_t.append(lo[idx] + r[idx] * (hi[idx] - lo[idx]))
        cand_v.append(v[idx])
        cand_e.append(e[idx])
    # a vertex starting or ending a piece on an edge: a knot may turn it across
    if not sum(len(c) for c in cand_t):
        return None
    t = np.concatenate(cand_t)
    cv = np.concatenate(cand_v)
    ce = np.concatenate(cand_e)
    order = np.lexsort((t, ce, cv))
    t, cv, ce = t[order], cv[order], ce[order]
    # the same contact seen by two pieces or as a double root: once
    fresh = np.concatenate([[True], (t[1:] != t[:-1]) | (cv[1:] != cv[:-1]) | (ce[1:] != ce[:-1])])
    t, cv, ce = t[fresh], cv[fresh], ce[fresh]
    # look just after each root: half-way to the next root of the same pair,
    # or a small step if none follows soon
    same_next = np.concatenate([(cv[1:] == cv[:-1]) & (ce[1:] == ce[:-1]), [False]])
    nxt_t = np.where(same_next, np.concatenate([t[1:], [1.0]]), 1.0)
    after = np.minimum(t + np.minimum(0.5 * (nxt_t - t), 1e-6), 1.0)
    after = np.where(after <= t, np.minimum(t + 1e-9, 1.0), after)
    crossing = _crosses_after(positions, cv, ce, after, nxt, prv, eps)
    if len(rings) > 1 and crossing.any():
        crossing[crossing] = _rings_open(morph, cv[crossing], ce[crossing], after[crossing])
    if not crossing.any():
        return None
    return float(t[crossing].min())


def _rings_open(morph, v, e, ts):
    """Whether the rings of vertex ``v`` and of edge ``e`` are both open at ``ts``."""
    from .morphs import open_ring

    ring_of = np.repeat(np.arange(len(morph.rings)), [hi - lo for lo, hi in morph.rings])
    times, which = np.unique(ts, return_inverse=True)
    frames = morph.paths.evaluate(times)
    out = np.ones(len(v), bool)
    for k, (i, j) in enumerate(zip(ring_of[v], ring_of[e])):
        frame = frames[which[k]]
        for r in {int(i), int(j)}:
            lo, hi = morph.rings[r]
            out[k] &= open_ring(frame[lo:hi]) is not None
    return out


def _contact_roots(q0, q1, a0, a1, b0, b1, eps, scale):
    """Roots in [0, 1] of ``cross(b - a, q - a)`` with q inside the edge."""
    e0, de = b0 - a0, (b1 - b0) - (a1 - a0)
    w0, dw = q0 - a0, (q1 - q0) - (a1 - a0)
    c0 = _cross(e0, w0)
    c1 = _cross(e0, dw) + _cross(de, w0)
    c2 = _cross(de, dw)
    zero = eps * scale  # cross products are lengths squared
    moving = (np.abs(c0) + np.abs(c1) + np.abs(c2)) > zero
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        disc = c1 * c1 - 4 * c2 * c0
        sq = np.sqrt(np.maximum(disc, 0.0))
        quad = np.abs(c2) > zero
        r1 = np.where(quad, (-c1 - np.copysign(sq, c1)) / (2 * c2), -c0 / c1)
        r2 = np.where(quad, c0 / (c2 * r1), np.nan)
        start = np.abs(c0) <= zero
        r2 = np.where(start, np.where(quad, -c1 / c2, np.nan), r2)
        r1 = np.where(start, 0.0, r1)
    out, oks = [], []
    for r in (r1, r2):
        ok = moving & np.isfinite(r) & (r >= 0) & (r <= 1) & (disc >= -zero * zero)
        rr = np.where(ok, r, 0.0)
        et = e0 + de * rr
        wt = w0 + dw * rr
        s = _dot(et, wt) / np.maximum(_dot(et, et), 1e-300)
        ok &= (s >= -1e-9) & (s <= 1 + 1e-9)
        out.append(rr)
        oks.append(ok)
    return out, oks


def _crosses_after(positions, v, e, ts, nxt, prv_of, eps):
    """Whether an edge at vertex ``v`` properly crosses edge ``e`` at times ``ts``."""
    prv = prv_of[v]
    p, q, r, a, b = _positions_of(positions, [prv, v, nxt[v], e, nxt[e]], [ts] * 5)
    out = np.zeros(len(v), bool)
    for (u, w), (pu, pw) in zip(((prv, v), (v, nxt[v])), ((p, q), (q, r))):
        skip = (u == e) | (u == nxt[e]) | (w == e) | (w == nxt[e])
        out |= _proper(pu, pw, a, b, eps) & ~skip
    return out


def _proper(p, q, a, b, eps):
    d1, d2 = q - p, b - a
    ea = eps * np.abs(d1)
    eb = eps * np.abs(d2)
    o1 = _cross(d1, a - p)
    o2 = _cross(d1, b - p)
    o3 = _cross(d2, p - a)
    o4 = _cross(d2, q - a)
    return ((((o1 > ea) & (o2 < -ea)) | ((o1 < -ea) & (o2 > ea)))
            & (((o3 > eb) & (o4 < -eb)) | ((o3 < -eb) & (o4 > eb))))


def _boxes(corners, shift, pad):
    """Lower and upper corners, ``(n, 2)``, of the boxes around complex points.

    Each box is moved by ``shift`` in x (its time slab) and grown by ``pad``.
    """
    x = np.stack([c.real for c in corners])
    y = np.stack([c.imag for c in corners])
    lo = np.column_stack([x.min(axis=0) + shift - pad, y.min(axis=0) - pad])
    hi = np.column_stack([x.max(axis=0) + shift + pad, y.max(axis=0) + pad])
    return lo, hi


def invalid_frames(frames) -> np.ndarray:
    """Whether each ``(T, M, 2)`` frame is invalid for GEOS after dropping repeats.

    Repeated consecutive vertices (stacked growth vertices) do not count;
    what remains must be a valid polygon: no crossing, no touching, no
    zero-width spike, at least three distinct vertices. For one ring that
    is GEOS's simplicity test of the ring (``is_simple``: no two edges meet
    but neighbours at their shared vertex) plus "not collapsed to one
    point", which ``is_simple`` passes; it skips the topology graph that
    ``is_valid`` builds (three quarters of the time), with the same verdict on
    every frame of every method on the dev corpus (95 520 frames, 45 068 of
    them invalid) and on random small-grid rings (tests pin both). Repeats
    need not be dropped first: GEOS's noding drops zero-length segments
    itself (a test pins this too).
    """
    f = np.asarray(frames, dtype=np.float64)
    if f.shape[1] < 3:
        return np.ones(f.shape[0], bool)
    finite = np.isfinite(f).all(axis=(1, 2))
    out = ~finite
    g = f if finite.all() else f[finite]
    # closed by us: shapely closes open rings one at a time, three times slower
    rings = shapely.linearrings(np.concatenate([g, g[:, :1]], axis=1))
    out[finite] = ~shapely.is_simple(rings) | (g == g[:, :1]).all(axis=(1, 2))
    return out


def validity(morph, frames: int = 201) -> Validity:
    """The validity certificate of a vertex-path morph (see the module notes).

    Certified means: the first and last frames are the input shapes (the
    area of the symmetric difference at most ``tol.relative`` of theirs), no
    proper crossing at any t, and every sampled inner frame valid for GEOS.
    Crossings are found exactly for linear paths between knots; with
    ``interpolation="cubic"`` they are searched on ``4 * frames`` samples
    instead (the exact search assumes straight motion between knots).

    With several rings (``morph.rings``) every ring must stay simple and
    the rings must never cross or touch each other: the exact search runs
    over the edges of all rings, and a sampled frame is valid when its open
    rings (a ring collapsed to a point or a segment is absent, see
    :func:`growmorph.morphs.open_ring`) are each simple (GEOS ``is_simple``),
    their even-odd region (:meth:`growmorph.Morph.geometry`) is valid for
    GEOS (so rings neither cross nor share a stretch of outline; they may
    meet in single points, as GEOS allows and inputs do: holes of an icon
    meeting at a corner), and every ring runs the way
    its nesting says (an exterior, inside an even number of rings,
    counter-clockwise; a hole clockwise), so that even-odd and nonzero
    fills agree. A ring that opens must be clear of the others from then on.
    When no ring is open the frame is invalid ("collapsed").

    Parameters
    ----------
    morph : PathMorph
    frames : int
        Sampled frames for touching and spikes.

    Returns
    -------
    Validity

    Raises
    ------
    UnsupportedShapeError
        A morph that is not made of vertex paths.

    Examples
    --------
    >>> import growmorph
    >>> sq = [[0, 0], [2, 0], [2, 2], [0, 2]]
    >>> m = growmorph.morph(sq, [[1, 1], [3, 1], [3, 3], [1, 3]], method="geodesic")
    >>> growmorph.validity(m).certified
    True
    """
    from .errors import UnsupportedShapeError

    if not hasattr(morph, "paths"):
        raise UnsupportedShapeError(
            f"validity: {type(morph).__name__} is not made of vertex paths; "
            "the certificate takes vertex-path morphs (every method but edge-angle)")
    several = len(morph.rings) > 1
    off, why = (_rings_endpoint_mismatch(morph) if several else (_endpoint_mismatch(morph), ""))
    if off is not None:
        return Validity(False, off, None, why or f"the frame at t = {off:g} is not the input shape")
    if getattr(morph, "interpolation", "linear") == "cubic":
        ts = np.linspace(0.0, 1.0, 4 * frames)
        if several:
            hit = np.flatnonzero([bool(p) for p in ring_frame_problems(morph, ts)])
        else:
            hit = np.flatnonzero(crossing_frames(morph.frames(ts), inner_only=False))
        t_cross = float(ts[hit[0]]) if len(hit) else None
    else:
        t_cross = first_crossing_time(morph)
    ts = np.linspace(0.0, 1.0, frames)[1:-1]
    if t_cross is not None:
        ts = ts[ts < t_cross]
    t_bad, reason = None, ""
    if len(ts) and several:
        problems = ring_frame_problems(morph, ts)
        bad = [k for k, why in enumerate(problems) if why]
        if bad:
            t_bad, reason = float(ts[bad[0]]), problems[bad[0]]
    elif len(ts):
        bad = np.flatnonzero(invalid_frames(morph.frames(ts)))
        if len(bad):
            t_bad = float(ts[bad[0]])
            from shapely.geometry import Polygon
            from shapely.validation import explain_validity

            ring = morph.at(t_bad)
            ring = ring[np.any(ring != np.roll(ring, 1, axis=0), axis=1)]
            reason = explain_validity(Polygon(ring)) if len(ring) >= 3 else "collapsed"
    if t_bad is None and t_cross is not None:
        return Validity(False, t_cross, t_cross, "crossing")
    if t_bad is not None:
        return Validity(False, t_bad, t_cross, reason)
    return Validity(True, None, None, "")


def ring_frame_problems(morph, ts) -> list:
    """What is wrong with the frame of several rings at each time (``''``: nothing).

    The sampled check of :func:`validity` for morphs of several rings (see
    there); benchmarks and studies use it on any morph with ``rings``.
    """
    stack = morph.frames(np.asarray(ts, dtype=np.float64))
    return [_ring_frame_problem(frame, morph.rings) for frame in stack]


def _ring_frame_problem(frame, rings) -> str:
    """``''`` when the rings of one frame are valid (see :func:`validity`), else why not."""
    from .geometry import signed_area
    from .morphs import even_odd_geometry, nesting, open_ring

    kept = [(k, open_ring(frame[lo:hi])) for k, (lo, hi) in enumerate(rings)]
    kept = [(k, r) for k, r in kept if r is not None]
    if not kept:
        return "collapsed"
    which, open_rings = [k for k, _ in kept], [r for _, r in kept]
    closed = [np.vstack([r, r[:1]]) for r in open_rings]
    owner = np.repeat(np.arange(len(closed)), [len(c) for c in closed])
    simple = shapely.is_simple(shapely.linearrings(np.concatenate(closed), indices=owner))
    if not np.all(simple):
        return f"ring {which[int(np.argmin(simple))]} crosses or touches itself"
    geom = even_odd_geometry(open_rings)
    if not shapely.is_valid(geom):
        return shapely.is_valid_reason(geom)
    depth, _ = nesting(open_rings)
    for k, r, d in zip(which, open_rings, depth):
        if (signed_area(r) > 0) != (d % 2 == 0):
            kind = "hole (clockwise)" if signed_area(r) < 0 else "exterior (counter-clockwise)"
            return f"ring {k}, a {kind}, lies inside {d} ring(s): even-odd and nonzero fills differ"
    return ""


def _endpoint_mismatch(morph):
    """0.0 or 1.0 where the frame's region is not the input shape's, else None."""
    from shapely.geometry import Polygon

    for t, shape in ((0.0, morph.source), (1.0, morph.target)):
        ring = np.asarray(morph.at(t))
        ring = ring[np.any(ring != np.roll(ring, 1, axis=0), axis=1)]
        shape = np.asarray(shape, float)
        if len(ring) < 3:
            return t
        if _traces(ring, shape):
            continue
        want = shapely.make_valid(Polygon(shape))
        got = shapely.make_valid(Polygon(ring))  # what a frame fills (spikes drop out)
        if got.symmetric_difference(want).area > tol.relative * max(want.area, TINY):
            return t
    return None


def _traces(ring, shape) -> bool:
    """Whether ``ring`` runs along ``shape`` exactly: its vertices in order, in the same
    direction, and every other vertex of ``ring`` on the edge of ``shape`` it lies between.

    The usual endpoint of a morph is its input with vertices added on its
    edges; this recognises it without an overlay. False only means "not
    recognised" (the caller then compares regions).
    """
    n, m = len(shape), len(ring)
    if n < 3 or m < n:
        return False
    keys = np.ascontiguousarray(ring).view(np.dtype((np.void, 16))).ravel()
    want = np.ascontiguousarray(shape).view(np.dtype((np.void, 16))).ravel()
    order = np.argsort(keys, kind="stable")
    pos = np.searchsorted(keys[order], want)
    if (pos >= m).any():
        return False
    at = order[pos]
    if (keys[at] != want).any() or len(np.unique(at)) != n:
        return False
    first = int(np.argmin(at))  # the input's vertex that the ring meets first
    at, shape = np.roll(at, -first), np.roll(shape, -first, axis=0)
    gaps = np.diff(np.concatenate([at, at[:1] + m]))
    if (gaps <= 0).any() or gaps.sum() != m:
        return False  # the input's vertices out of order, or visited twice
    # every ring vertex on the input edge from at[j] to at[j + 1], moving forward
    edge = np.repeat(np.arange(n), gaps)
    rolled = np.roll(ring, -int(at[0]), axis=0)
    a, b = shape[edge], shape[(edge + 1) % n]
    d = b - a
    w = rolled - a
    length2 = (d * d).sum(axis=1)
    s = (w * d).sum(axis=1) / np.maximum(length2, TINY)
    off = np.abs(d[:, 0] * w[:, 1] - d[:, 1] * w[:, 0]) / np.sqrt(np.maximum(length2, TINY))
    run = np.arange(m) - np.repeat(np.cumsum(gaps) - gaps, gaps)
    inner = run > 0
    if not inner.any():
        return True
    size = scale_of(shape)
    ok = (off[inner] <= tol.length * size) & (s[inner] > 0) & (s[inner] < 1)
    # strictly forward along each edge: no vertex turns back (a spike)
    step = np.diff(s)
    forward = step[inner[1:]] > 0
    return bool(ok.all() and forward.all())


def _rings_endpoint_mismatch(morph):
    """(t, reason) where the frame of several rings is not the input region, else (None, '')."""
    from .morphs import even_odd_geometry, open_ring

    for t, shape, key in ((0.0, morph.source, "source_rings"), (1.0, morph.target, "target_rings")):
        points = np.asarray(shape, dtype=np.float64)
        frame = np.asarray(morph.at(t))
        slices = morph.meta.get(key) or _input_slices(points, frame, morph.rings)
        if slices is None:
            return t, (f"the frame at t = {t:g} cannot be compared with the input: its rings "
                       f"are not known (meta[{key!r}])")
        want = shapely.make_valid(even_odd_geometry(
            [r for r in (open_ring(points[lo:hi]) for lo, hi in slices) if r is not None]))
        got = shapely.make_valid(morph.geometry(t))
        if got.symmetric_difference(want).area > tol.relative * max(want.area, TINY):
            return t, f"the frame at t = {t:g} is not the input shape"
    return None, ""


def _input_slices(points, frame, rings):
    """The rings of the stacked input ``points`` read off the frame that shows them.

    Each ring of the frame that runs through input vertices gives the span
    of those vertices; the spans must cut the input into consecutive rings.
    None when they do not.
    """
    if len(points) == len(frame) and np.array_equal(points, frame):
        return rings
    index = {tuple(p): k for k, p in enumerate(points.tolist())}
    spans = []
    for lo, hi in rings:
        hits = [index[q] for q in map(tuple, frame[lo:hi].tolist()) if q in index]
        if hits:
            spans.append((min(hits), max(hits) + 1))
    spans.sort()
    if (not spans or spans[0][0] != 0 or spans[-1][1] != len(points)
            or any(a[1] != b[0] for a, b in zip(spans, spans[1:]))):
        return None
    return tuple(spans)
