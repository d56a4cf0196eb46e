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

Where the time goes (default morphs of glyph pairs, 470-530 vertices,
about 4 ms of work in all before the frames' test was compiled): the exact
search 1.4-3 ms (100 000-200 000 box pairs in x, 40 000-60 000 of them
meeting in y too, about 25 000 quadratics and 2 000-12 000 contact roots per
morph, most of them vertices that meet an edge's end at a knot: stacked
vertices parting, or born at one point, which are contacts but no
crossings), the sampled frames' test about 2 ms with GEOS (building the
rings a sixth of it), evaluating the frames and the endpoint test a few
tenths. The search, the knot simplification, the endpoint trace and the
frames' test are compiled loops (:mod:`growmorph._certificate_kernels`,
:mod:`growmorph._ring_simplicity`): as numpy calls over the box pairs, the
gathers and temporaries cost several times the arithmetic (the array
version took 4-19 ms for the search alone on the same morphs). The knot
search is one binary search per query, and a contact seen by two pieces is
tested once. The frames' test is GEOS's own, compiled with its arithmetic
(the same verdicts, see :func:`invalid_frames`): at the dev corpus's
median (258 vertices) the search takes about 1.1 ms and the 199 frames
0.6 ms (they took 1.3 ms with GEOS).

The two halves are independent, and both release the GIL (the kernels are
compiled ``nogil``). On two cores a one-ring linear morph runs them side by
side in one compiled call on numba's threads, the search on one lane and
the frames on the other (:mod:`growmorph._parallel_certificate`, on TBB:
0.2-0.4 ms less than Python threads at the dev median, and it pays for the
smallest morphs too). Morphs of several rings, cubic ones, and processes
where numba's threads cannot be TBB's (or OpenMP's, where the user chose
it) use two Python threads instead: a helper runs the exact search while
the calling thread tests the sampled frames, in chunks taken in time
order, and the helper joins in when its search is done
(:mod:`growmorph._first_failure`). Frames after an invalid frame already
found are not tested (with Python threads, nor those at or after the first
crossing), so a morph that goes wrong early costs little. The verdict is the
one a single thread gives (the same on the 720 morphs of the dev corpora,
and tests pin it); with Python threads, handing work to the helper costs
about 0.1-0.2 ms, so morphs under about 200 vertices stay on one thread
there.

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

from ._certificate_kernels import (
    COLLAPSED_END,
    TRACED,
    first_crossings_compiled,
    traced_end_compiled,
    traces_compiled,
)
from ._first_failure import first_failure, usable_cores
from ._parallel_certificate import parallel_ready, ring_certificate_compiled
from ._paths_kernel import planar_frames
from ._ring_simplicity import (
    NOT_FINITE,
    SIMPLE,
    frames_simple_compiled,
    path_frames_simple_compiled,
)
from .geometry import crossing_frames, without_repeats
from .tolerance import TINY, scale_of, tol

#: Time slabs of the broad phase (more: smaller boxes, more of them).
_SLABS = 4

#: Vertices times sampled frames from which a helper thread pays: handing work
#: to another thread and back costs about 0.1-0.2 ms, what a morph of 150-200
#: vertices gains (dev morphs of 200-250 vertices: 1.7 ms on one thread, 1.4 on
#: two; 150-200: 1.1-1.2 ms either way).
_THREADED_WORK = 200 * 199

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


def _check_planar(vp):
    """Refuse vertex paths that are not 2D: the certificate is about outlines in the plane."""
    from .errors import UnsupportedShapeError

    if vp.dim != 2:
        raise UnsupportedShapeError(
            f"validity: the certificate takes 2D vertex paths, these have {vp.dim} coordinates "
            "per vertex")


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
    setting = _search_setting(morph, eps)
    return None if setting is None else _first_open(morph, *first_crossings_compiled(*setting))


def _search_setting(morph, eps=None):
    """What :func:`growmorph._certificate_kernels.first_crossings` takes for the morph,
    or None where there is nothing to search (a triangle)."""
    vp = morph.paths
    _check_planar(vp)
    m = len(vp)
    rings = morph.rings
    if m < 4 and len(rings) == 1:
        return None
    scale = scale_of(vp.points.reshape(-1, 2))  # dropping straight knots keeps the box
    eps = tol.collinear * scale if eps is None else eps
    nxt, prv = _ring_neighbours(rings, m)
    return (np.ascontiguousarray(vp.times), np.ascontiguousarray(vp.points),
            np.ascontiguousarray(vp.counts), nxt, prv, float(eps), scale, _SLABS)


def _first_open(morph, t, cv, ce, after):
    """The first of the crossings ``(t, v, e, after)`` whose rings are open then, or None."""
    if len(morph.rings) > 1 and len(t):
        t = t[_rings_open(morph, cv, ce, after)]
    return float(t.min()) if len(t) else None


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


def invalid_frames(frames) -> np.ndarray:
    """Whether each ``(T, M, 2)`` frame is invalid for GEOS after dropping repeats.

    Repeated consecutive vertices (stacked growth vertices) do not count;
    what remains must be a valid polygon: no crossing, no touching, no
    zero-width spike, at least three distinct vertices. For one ring that
    is GEOS's simplicity test of the ring (``is_simple``: no two edges meet
    but neighbours at their shared vertex) once it has three distinct
    vertices, the same verdict as ``is_valid`` on every frame of every method
    on the dev corpus (95 520 frames, 45 068 of them invalid) and on random
    small-grid rings (tests pin both).

    The test itself is GEOS's, compiled (:mod:`growmorph._ring_simplicity`):
    its classification of segment pairs with its own orientation arithmetic,
    so the verdicts are GEOS's bit for bit (tests compare them with
    ``shapely.is_simple`` on every frame of the dev morphs and on random and
    degenerate rings), without building a geometry per frame, and without
    the GIL.
    """
    f = np.ascontiguousarray(frames, dtype=np.float64)
    if f.shape[1] < 3:
        return np.ones(f.shape[0], bool)
    return frames_simple_compiled(f) != SIMPLE


def validity(morph, frames: int = 201, threads: int | None = None) -> Validity:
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
    threads : int, optional
        1 runs the certificate on the calling thread. By default, where the
        process may use two cores or more, the crossing search and the
        sampled frames run side by side: for one ring and linear paths on
        two of numba's threads, in one compiled call
        (:mod:`growmorph._parallel_certificate`); otherwise a helper thread
        runs the search while the calling thread tests the frames, and then
        joins it (:mod:`growmorph._first_failure`), for morphs of about 200
        vertices and more (below that the handover costs what it saves).
        The answer is the same either way.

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
    _check_planar(morph.paths)
    several = len(morph.rings) > 1
    ts = np.linspace(0.0, 1.0, frames)[1:-1]
    if (not several and getattr(morph, "interpolation", "linear") == "linear"
            and (usable_cores() if threads is None else threads) > 1 and parallel_ready()):
        setting = _search_setting(morph)
        if setting is not None:
            return _validity_on_lanes(morph, ts, setting)
    if threads is None and len(morph.paths) * len(ts) < _THREADED_WORK:
        threads = 1
    endpoints = []

    def wrong_endpoints():
        endpoints.extend((_rings_endpoint_mismatch if several else _endpoint_mismatch)(morph))
        return endpoints[0] is not None

    # the crossing search and the sampled frames side by side (two cores),
    # the endpoints tested too: frames at or after the first crossing need
    # no test, and with wrong endpoints the answer is theirs
    t_cross, bad, reason = first_failure(_rings_test(morph) if several else _ring_test(morph),
                                         ts, _crossing_search(morph, frames), threads=threads,
                                         check=wrong_endpoints)
    if endpoints[0] is not None:
        return Validity(False, endpoints[0], None, endpoints[1])
    t_bad = None if bad is None else float(ts[bad])
    if t_bad is None and t_cross is not None:
        return Validity(False, t_cross, t_cross, "crossing")
    if t_bad is not None:
        return Validity(False, t_bad, t_cross, reason)
    return Validity(True, None, None, "")


def _validity_on_lanes(morph, ts, setting):
    """:func:`validity` of a one-ring linear morph by one call on numba's threads
    (:mod:`growmorph._parallel_certificate`); the endpoints first, on this thread."""
    t_end, why = _endpoint_mismatch(morph)
    if t_end is not None:
        return Validity(False, t_end, None, why)
    t_cross, bad, verdict = ring_certificate_compiled(ts, *setting)
    t_cross = float(t_cross) if np.isfinite(t_cross) else None
    if bad >= 0 and (t_cross is None or ts[bad] < t_cross):  # frames from the crossing on
        return Validity(False, float(ts[bad]), t_cross, _frame_reason(morph, float(ts[bad]),
                                                                      verdict))
    if t_cross is not None:
        return Validity(False, t_cross, t_cross, "crossing")
    return Validity(True, None, None, "")


def _crossing_search(morph, frames):
    """The first crossing's search: exact for linear paths, on ``4 * frames`` samples for
    cubic ones."""
    if getattr(morph, "interpolation", "linear") != "cubic":
        # the setting here, on the calling thread: the helper then starts with the
        # compiled search, without the GIL, instead of holding it up for its Python
        setting = _search_setting(morph)
        if setting is None:
            return lambda: None
        return lambda: _first_open(morph, *first_crossings_compiled(*setting))

    def sampled():
        ts = np.linspace(0.0, 1.0, 4 * frames)
        if len(morph.rings) > 1:
            hit = np.flatnonzero([bool(p) for p in ring_frame_problems(morph, ts)])
        else:
            hit = np.flatnonzero(crossing_frames(morph.frames(ts), inner_only=False))
        return float(ts[hit[0]]) if len(hit) else None

    return sampled


def _ring_test(morph):
    """The sampled test of a one-ring morph for :func:`first_failure`: GEOS's simplicity
    test, compiled, of the frames (evaluated by the compiled pass over the paths where
    they are linear and planar, without the morph's checks, once per chunk)."""
    vp = morph.paths
    if getattr(morph, "interpolation", "linear") == "linear" and vp.dim == 2:
        times, points = np.ascontiguousarray(vp.times), np.ascontiguousarray(vp.points)
        counts = np.ascontiguousarray(vp.counts)

        def verdicts_at(ts):
            return path_frames_simple_compiled(np.ascontiguousarray(ts, dtype=np.float64),
                                               times, points, counts)
    else:
        def verdicts_at(ts):
            return frames_simple_compiled(np.ascontiguousarray(morph.frames(ts)))

    def test(ts):
        verdicts = verdicts_at(ts)
        if not verdicts.any():  # all SIMPLE
            return None, None
        k = int(np.flatnonzero(verdicts != SIMPLE)[0])
        return k, _frame_reason(morph, float(ts[k]), verdicts[k])

    return test


def _frame_reason(morph, t, verdict) -> str:
    """What is wrong with the one-ring frame at ``t`` that the compiled test did not
    call simple (its ``verdict``), in GEOS's words."""
    if verdict == NOT_FINITE:
        return "coordinates that are not finite numbers"
    from shapely.geometry import Polygon
    from shapely.validation import explain_validity

    ring = without_repeats(morph.at(t))
    return explain_validity(Polygon(ring)) if len(ring) >= 3 else "collapsed"


def _rings_test(morph):
    """The sampled test of a morph of several rings for :func:`first_failure`."""
    def test(ts):
        for k, why in enumerate(ring_frame_problems(morph, ts)):
            if why:
                return k, why
        return None, None

    return test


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

    if why := _not_finite(frame):
        return why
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


def _not_finite(frame) -> str:
    """Why a frame with coordinates that are not numbers is no shape (GEOS refuses
    them), or ''."""
    return "" if np.isfinite(frame).all() else "coordinates that are not finite numbers"


def _endpoint_mismatch(morph):
    """(t, reason) at t = 0.0 or 1.0 where the frame's region is not the input shape's,
    else (None, '')."""
    from shapely.geometry import Polygon

    vp = morph.paths
    linear = getattr(morph, "interpolation", "linear") == "linear" and vp.dim == 2
    if linear:  # both ends in one compiled pass over the paths
        ends = planar_frames(np.array([0.0, 1.0]), np.ascontiguousarray(vp.times),
                             np.ascontiguousarray(vp.points), np.ascontiguousarray(vp.counts),
                             np.empty((2, len(vp), 2)))
    for k, (t, shape) in enumerate(((0.0, morph.source), (1.0, morph.target))):
        shape = np.ascontiguousarray(shape, dtype=np.float64)
        mismatch = (t, f"the frame at t = {t:g} is not the input shape")
        if linear:
            # the usual case in one compiled call: finite, repeats dropped, traced
            verdict = traced_end_compiled(ends[k], shape, _off_tolerance(shape))
            if verdict == TRACED:
                continue
            if verdict == COLLAPSED_END:
                return mismatch
            ring = ends[k]
        else:
            ring = np.asarray(morph.at(t))
        if why := _not_finite(ring):
            return t, f"the frame at t = {t:g} has {why}"
        ring = without_repeats(ring)
        if len(ring) < 3:
            return mismatch
        if not linear and _traces(ring, shape):
            continue
        want = shapely.make_valid(Polygon(shape))
        got = shapely.make_valid(Polygon(ring))  # what a frame fills (spikes drop out)
        if got.symmetric_difference(want).area > _area_slack(want, shape):
            return mismatch
    return None, ""


def _traces(ring, shape) -> bool:
    """Whether ``ring`` runs along ``shape`` exactly: its vertices in order, in the same
    direction, and every other vertex of ``ring`` on the edge of ``shape`` it lies between
    (within ``tol.length`` of the shape's size, or :func:`_rounding` far from the origin),
    moving forward.

    The usual endpoint of a morph is its input with vertices added on its
    edges; this recognises it without an overlay, in one walk around the
    ring (:func:`growmorph._certificate_kernels.traces`). False only means
    "not recognised" (the caller then compares regions).
    """
    shape = np.ascontiguousarray(shape, dtype=np.float64)
    return bool(traces_compiled(np.ascontiguousarray(ring, dtype=np.float64), shape,
                                _off_tolerance(shape)))


def _off_tolerance(shape) -> float:
    """How far off the input's edge a vertex of a frame tracing it may lie (see :func:`_traces`)."""
    return max(tol.length * scale_of(shape), _rounding(shape))


def _rounding(points) -> float:
    """How far off an input edge a vertex that a morph put on it may round: four ulps
    of the largest coordinate. Below the size-relative tolerances near the origin, it is
    what counts for shapes far from it (a glyph of size 100 at 1e9: 5e-7 against
    ``tol.length * size = 1e-10``)."""
    points = np.asarray(points, dtype=np.float64)
    return 4.0 * float(np.spacing(np.abs(points).max())) if points.size else 0.0


def _area_slack(want, points) -> float:
    """The area by which an endpoint frame may differ from the input region ``want``:
    ``tol.relative`` of it, plus its outline swept by :func:`_rounding`."""
    return tol.relative * max(want.area, TINY) + want.length * _rounding(points)


def _rings_endpoint_mismatch(morph):
    """(t, reason) where the frame of several rings is not the input region, else (None, '')."""
    from .morphs import even_odd_geometry, open_ring

    for t, shape, key in ((0.0, morph.source, "source_rings"), (1.0, morph.target, "target_rings")):
        points = np.asarray(shape, dtype=np.float64)
        frame = np.asarray(morph.at(t))
        if why := _not_finite(frame):
            return t, f"the frame at t = {t:g} has {why}"
        slices = morph.meta.get(key) or _input_slices(points, frame, morph.rings)
        if slices is None:
            return t, (f"the frame at t = {t:g} cannot be compared with the input: its rings "
                       f"are not known (meta[{key!r}])")
        want = shapely.make_valid(even_odd_geometry(
            [r for r in (open_ring(points[lo:hi]) for lo, hi in slices) if r is not None]))
        got = shapely.make_valid(morph.geometry(t))
        if got.symmetric_difference(want).area > _area_slack(want, points):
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
