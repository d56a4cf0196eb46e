"""Geodesic growing's compiled loops against the array code they replaced, bit for bit.

Each kernel of ``growmorph.core_increment._geodesic_kernels`` is checked
against a numpy reference written here the way ``geodesic.py`` computed it
before (the tables of all candidates at once, ``geometry.box_pairs`` for the
broad phase), on random star-shaped polygons (hypothesis) and on known
cases. Equality is exact (``tobytes``), not approximate: the kernels promise
the array code's numbers. The same tests run with ``NUMBA_DISABLE_JIT=1``
(the kernels as plain Python).
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from growmorph.core_increment import _geodesic_kernels as K
from growmorph.core_increment import geodesic as geo
from growmorph.geometry import box_pairs
from growmorph.tolerance import TINY, scale_of

SCALES = (1e-3, 1.0, 1e3)
PROPERTY = settings(max_examples=25, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])


def same(got, want):
    got, want = np.asarray(got), np.asarray(want)
    assert got.shape == want.shape
    assert got.tobytes() == want.astype(got.dtype).tobytes(), (got, want)


# ------------------------------------------------------- numpy references

def _cross(u, v):
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


def ref_visible(region, p, q, wp, wq):
    """The array code's visibility test; both ends' wedges given."""
    d = q - p
    ok = np.ones(len(p), bool)
    short = np.hypot(d[:, 0], d[:, 1]) <= region.eps_len
    ok &= geo._Region._in_wedge(d, *wp) | short
    ok &= geo._Region._in_wedge(-d, *wq) | short
    idx = np.flatnonzero(ok & ~short)
    if not len(idx):
        return ok
    pi, qi = p[idx], q[idx]
    lo, hi = np.minimum(pi, qi), np.maximum(pi, qi)
    si, ei = box_pairs(lo - region.eps_len, hi + region.eps_len, region.elo, region.ehi,
                       np.argsort(region.elo[:, 0], kind="stable"))
    P, Q = pi[si], qi[si]
    D = Q - P
    a, b = region.ea[ei], region.eb[ei]
    e = b - a
    o1, o2, o3, o4 = _cross(D, a - P), _cross(D, b - P), _cross(e, P - a), _cross(e, Q - a)
    eps = region.eps_area
    bad = (((o1 > eps) & (o2 < -eps)) | ((o1 < -eps) & (o2 > eps))) & (
        ((o3 > eps) & (o4 < -eps)) | ((o3 < -eps) & (o4 > eps)))
    s = (((a - P) * D).sum(axis=1)) / np.maximum((D * D).sum(axis=1), TINY)
    on = (np.abs(o1) <= eps) & (s > 1e-9) & (s < 1 - 1e-9) & ~bad
    if on.any():
        k = np.flatnonzero(on)
        dv, vi = D[k], ei[k]
        good = (geo._Region._in_wedge(dv, region.wedge_out[vi], region.wedge_in[vi])
                & geo._Region._in_wedge(-dv, region.wedge_out[vi], region.wedge_in[vi]))
        bad[k[~good]] = True
    hit = np.zeros(len(idx), bool)
    hit[si[bad]] = True
    ok[idx[hit]] = False
    return ok


def ref_direct(source, x, wx):
    """The array code's straight feet: every candidate's table, first visible in order."""
    region = source.region
    n = len(x)
    e = source.b - source.a
    el2 = np.maximum((e * e).sum(axis=1), TINY)
    s = np.clip(((x[:, None] - source.a[None]) * e[None]).sum(axis=2) / el2, 0.0, 1.0)
    foot = source.a[None] + s[..., None] * e[None]
    at_a, at_b = s <= 1e-12, s >= 1 - 1e-12
    foot = np.where(at_a[..., None], source.a[None], foot)
    foot = np.where(at_b[..., None], source.b[None], foot)
    dist = np.hypot(*(foot - x[:, None]).transpose(2, 0, 1))
    inward = e if source.agrees else -e
    vo, vi = source.vertex_wedges
    order = np.argsort(dist, axis=1, kind="stable")
    best, best_foot, best_sigma = np.full(n, np.inf), np.zeros((n, 2)), np.zeros(n)
    for i in range(n):
        for j in order[i]:
            wo = vo[j + 1] if at_b[i, j] else vo[j] if at_a[i, j] else inward[j]
            wi = vi[j + 1] if at_b[i, j] else vi[j] if at_a[i, j] else -inward[j]
            if ref_visible(region, x[i:i + 1], foot[i, j][None], (wx[0][i:i + 1], wx[1][i:i + 1]),
                           (wo[None], wi[None]))[0]:
                best[i], best_foot[i] = dist[i, j], foot[i, j]
                seg = source.sigma[j + 1] - source.sigma[j]
                best_sigma[i] = (source.sigma[j] if at_a[i, j] else source.sigma[j + 1]
                                 if at_b[i, j] else source.sigma[j] + s[i, j] * seg)
                break
    return best, best_foot, best_sigma


def ref_query(field, x, wx, direct):
    """The array code's bent paths: every node's bound, the best visible one."""
    dist, foot, sigma = direct
    region, r = field.region, len(field.nodes)
    lb = np.hypot(x[:, None, 0] - field.pts[None, :, 0],
                  x[:, None, 1] - field.pts[None, :, 1]) + field.dist[None, :]
    i, j = np.nonzero(lb < (dist - 1e-12 * region.scale)[:, None])
    vis = ref_visible(region, x[i], field.pts[j], (wx[0][i], wx[1][i]),
                      (field.node_wedges[0][j], field.node_wedges[1][j]))
    i, j = i[vis], j[vis]
    best = np.full((len(x), r), np.inf)
    best[i, j] = lb[i, j]
    k = np.argmin(best, axis=1)
    bk = best[np.arange(len(x)), k]
    better = bk < dist - 1e-12 * region.scale
    first = field.root[np.maximum(np.where(better, k, -1), 0)]
    return (np.where(better, bk, dist), np.where(better, k, -1),
            np.where(better[:, None], field.node_foot[first], foot),
            np.where(better, field.node_sigma[first], sigma))


def ref_relax(d0, w):
    r = len(d0)
    dist, pred = d0.copy(), np.full(r, -1)
    for _ in range(r):
        via = dist[:, None] + w
        k = np.argmin(via, axis=0)
        best = via[k, np.arange(r)]
        better = best < dist
        if not better.any():
            break
        dist, pred = np.where(better, best, dist), np.where(better, k, pred)
    return dist, pred


def ref_share_knots(paths, radii, scale):
    """The array code's knot sharing (lexsort of motion keys, searchsorted ranges)."""
    lens = np.array([len(p) for p in paths])
    pts, rad = np.concatenate(paths), np.concatenate(radii)
    owner = np.repeat(np.arange(len(paths)), lens)
    flat = pts, rad, owner
    j = np.flatnonzero(owner[:-1] == owner[1:])
    d = pts[j + 1] - pts[j]
    length = np.hypot(d[:, 0], d[:, 1])
    q = 1e-9 * scale
    real = length > q
    j, d, length = j[real], d[real], length[real]
    if len(j) < 2:
        return flat
    u = d / length[:, None]
    offset = u[:, 0] * pts[j, 1] - u[:, 1] * pts[j, 0]
    origin = rad[j] - (u * pts[j]).sum(axis=1)
    keys = np.column_stack([np.round(np.arctan2(u[:, 1], u[:, 0]) * 1e9),
                            np.round(offset / q), np.round(origin / q)]).astype(np.int64)
    o = np.lexsort(keys.T[::-1])
    ks = keys[o]
    gid = np.cumsum(np.concatenate([[True], (ks[1:] != ks[:-1]).any(axis=1)])) - 1
    group = np.empty(len(keys), np.int64)
    group[o] = gid
    shared = np.bincount(gid)[group] > 1
    if not shared.any():
        return flat
    order = np.argsort(group[shared], kind="stable")
    js, gs = j[shared][order], group[shared][order]
    big = 4.0 * max(float(np.abs(rad).max()), 1.0) + 1.0
    kg, kr = np.concatenate([gs, gs]), np.concatenate([rad[js], rad[js + 1]])
    kp = np.concatenate([pts[js], pts[js + 1]])
    key = kg * big + kr
    o = np.argsort(key, kind="stable")
    key, kr, kp = key[o], kr[o], kp[o]
    keep = np.concatenate([[True], np.diff(key) > 0])
    key, kr, kp = key[keep], kr[keep], kp[keep]
    lo = np.searchsorted(key, gs * big + rad[js], side="right")
    hi = np.searchsorted(key, gs * big + rad[js + 1], side="left")
    counts = np.maximum(hi - lo, 0)
    if not counts.any():
        return flat
    total = int(counts.sum())
    take = np.repeat(lo, counts) + np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
    after = np.repeat(js, counts)
    anchor = np.concatenate([np.arange(len(rad)), after])
    inserted = np.concatenate([np.zeros(len(rad)), np.ones(total)])
    all_r = np.concatenate([rad, kr[take]])
    o = np.lexsort((all_r, inserted, anchor))
    return (np.concatenate([pts, kp[take]])[o], all_r[o],
            np.concatenate([owner, owner[after]])[o])


def ref_pad(pts, rad, owner, n):
    start = np.concatenate([[True], owner[1:] != owner[:-1]])
    keep = start | np.concatenate([[False], np.diff(rad) > 0])
    pts, rad, owner = pts[keep], rad[keep], owner[keep]
    counts = np.bincount(owner, minlength=n)
    pos = np.arange(len(owner)) - np.repeat(np.cumsum(counts) - counts, counts)
    k = max(2, int(counts.max()))
    out_p, out_r = np.empty((n, k, 2)), np.empty((n, k))
    last = np.cumsum(counts) - 1
    out_p[:] = pts[last][:, None]
    out_r[:] = rad[last][:, None]
    out_p[owner, pos] = pts
    out_r[owner, pos] = rad
    return out_p, out_r, counts


# ------------------------------------------------------------ test data

def random_star(rng, n, scale):
    ang = np.sort(rng.uniform(0, 2 * np.pi, n))
    rad = rng.uniform(0.35, 1.0, n)
    return scale * np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])


def random_part(seed, scale):
    """Region, source, field, moving points and wedges of a random star cut into
    C1 and C0, set up as ``geodesic`` does."""
    rng = np.random.default_rng(seed)
    ring = random_star(rng, int(rng.integers(6, 14)), scale)
    cut = int(rng.integers(2, len(ring) - 2))
    c0 = np.concatenate([ring[cut:], ring[:1]])[::-1]  # from ring[0] back to ring[cut]
    c1 = ring[:cut + 1]
    region = geo._Region([ring], scale_of(ring))
    idx = region.locate(c0)
    agrees = bool(region.next[idx[0]] == idx[1])
    source = geo._Source(c0, region, (region.wedge_out[idx], region.wedge_in[idx]), agrees)
    dense = geo._densify(c1, region.scale / 15)
    chain_agrees = geo._chain_agrees(region, dense)
    x, wx = dense[1:-1], geo._chain_wedges(region, dense, False, chain_agrees)
    field = geo._Field(region, source, region.reflex(), x, wx)
    return rng, ring, region, source, field, x, wx


# ----------------------------------------------------------------- tests

@PROPERTY
@given(st.integers(0, 10**6))
def test_in_wedge_is_the_array_codes_on_random_directions(seed):
    rng = np.random.default_rng(seed)
    d, o, i = (rng.normal(size=(200, 2)) for _ in range(3))
    i[:20] = o[:20] * rng.uniform(0.5, 2.0, (20, 1))  # zero-width wedges
    d[20:40] = o[20:40] * rng.uniform(0.5, 2.0, (20, 1))  # along a side
    d[40:60] = i[40:60] * rng.uniform(0.5, 2.0, (20, 1))
    want = geo._Region._in_wedge(d, o, i)
    got = [K.in_wedge_compiled(*d[k], *o[k], *i[k]) for k in range(len(d))]
    same(np.array(got), want)


def test_in_wedge_known_directions():
    e, n = (1.0, 0.0), (0.0, 1.0)
    assert K.in_wedge_compiled(1.0, 1.0, *e, *n) and not K.in_wedge_compiled(-1.0, -1.0, *e, *n)
    assert K.in_wedge_compiled(-1.0, -1.0, *n, *e)  # three quarters
    assert K.in_wedge_compiled(0.0, -1.0, *e, *e)  # a spike: all around
    assert K.in_wedge_compiled(np.cos(1e-11), -np.sin(1e-11), *e, np.cos(0.5), np.sin(0.5))
    assert not K.in_wedge_compiled(np.cos(1e-6), -np.sin(1e-6), *e, np.cos(0.5), np.sin(0.5))


@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES))
def test_visible_is_the_array_codes_between_vertices_and_inner_points(seed, scale):
    _, ring, region, _, _, x, wx = random_part(seed, scale)
    v = region.v
    i, j = np.triu_indices(len(v), 1)
    w = (region.wedge_out, region.wedge_in)
    wi, wj = (w[0][i], w[1][i]), (w[0][j], w[1][j])
    same(region.visible(v[i], v[j], wi, wj), ref_visible(region, v[i], v[j], wi, wj))
    # the chain's points (on the boundary, with their wedges) to every vertex
    a = np.repeat(np.arange(len(x)), len(v))
    b = np.tile(np.arange(len(v)), len(x))
    wa, wb = (wx[0][a], wx[1][a]), (w[0][b], w[1][b])
    same(region.visible(x[a], v[b], wa, wb), ref_visible(region, x[a], v[b], wa, wb))


@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES))
def test_straight_feet_are_the_array_codes(seed, scale):
    rng, ring, region, source, _, x, wx = random_part(seed, scale)
    got = source.direct(x, wx)
    want = ref_direct(source, x, wx)
    for g, w in zip(got, want):
        same(g, w)
    assert np.isfinite(got[0]).any()


@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES))
def test_bent_feet_are_the_array_codes(seed, scale):
    rng, ring, region, source, field, x, wx = random_part(seed, scale)
    direct = source.direct(x, wx)
    got = field.query(x, wx, direct)
    if len(field.nodes):
        want = ref_query(field, x, wx, direct)
    else:
        want = (direct[0], np.full(len(x), -1), direct[1], direct[2])
    for g, w in zip(got, want):
        same(g, w)



@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES))
def test_feet_into_used_buffers_are_the_feet(seed, scale):
    # the C0-corner search reuses its buffers round after round: what a call
    # leaves in them must not reach the next one
    rng, ring, region, source, field, x, wx = random_part(seed, scale)
    vo, vi = source.vertex_wedges
    args = (x, True, *wx, source.a, source.b, source.agrees, vo, vi, source.sigma,
            *region.kernel_args)
    want = K.straight_feet_compiled(*args)
    n, r = len(x), len(field.nodes)
    dist, foot, sig = rng.normal(size=n), rng.normal(size=(n, 2)), rng.normal(size=n)
    K.straight_feet_into_compiled(*args, dist, foot, sig, rng.normal(size=(5, len(source.a))))
    for g, w in zip((dist, foot, sig), want):
        same(g, w)
    if not r:
        return
    node_args = (field.pts, field.dist, *field.node_wedges, field.node_foot, field.node_sigma,
                 field.root, 1e-12 * region.scale, *region.kernel_args)
    want = K.bent_feet_compiled(x, True, *wx, dist, foot, sig, *node_args)
    via, tried = rng.integers(-3, 3, n), rng.integers(-1, n, r)
    K.bent_feet_into_compiled(x, True, *wx, dist, foot, sig, *node_args, via,
                              rng.normal(size=r), tried)
    for g, w in zip((dist, via, foot, sig), want):
        same(g, w)

def test_bent_feet_take_the_lowest_node_among_equal_paths():
    # two nodes at the same bound: the lower index wins, as argmin's first minimum
    x = np.array([[0.0, 0.0]])
    pts = np.array([[1.0, 1.0], [-1.0, 1.0]])
    wo, wi = np.array([[1.0, 0.0], [1.0, 0.0]]), np.array([[1.0, 0.0], [1.0, 0.0]])
    ring = np.array([[-9, -9], [9, -9], [9, 9], [-9, 9]], float)
    region = geo._Region([ring], scale_of(ring))
    dist, via, foot, sig = K.bent_feet_compiled(
        x, False, x, x, np.array([10.0]), np.zeros((1, 2)), np.zeros(1), pts,
        np.array([1.0, 1.0]), wo, wi, np.array([[5.0, 5.0], [6.0, 6.0]]), np.array([7.0, 8.0]),
        np.array([0, 1]), 0.0, *region.kernel_args)
    same(via, [0])
    same(dist, [np.hypot(1.0, 1.0) + 1.0])
    same(foot, [[5.0, 5.0]])
    same(sig, [7.0])


@pytest.mark.parametrize("r", [1, 2, 5, 17, 40])
def test_relax_dense_is_the_array_codes_on_random_graphs(r):
    rng = np.random.default_rng(r)
    for _ in range(5):
        w = np.where(rng.random((r, r)) < 0.3, rng.uniform(0.1, 2.0, (r, r)), np.inf)
        w = np.minimum(w, w.T)
        d0 = np.where(rng.random(r) < 0.3, rng.uniform(0.0, 3.0, r), np.inf)
        dist, pred = K.relax_dense_compiled(d0, w)
        want_dist, want_pred = ref_relax(d0, w)
        same(dist, want_dist)
        same(pred, want_pred)


def test_relax_dense_takes_the_lowest_predecessor_among_equal_offers():
    inf = np.inf
    # node 2 is 1 + 1 from either 0 or 1
    w = np.array([[inf, inf, 1.0], [inf, inf, 1.0], [1.0, 1.0, inf]])
    dist, pred = K.relax_dense_compiled(np.array([1.0, 1.0, inf]), w)
    same(dist, [1.0, 1.0, 2.0])
    same(pred, [-1, -1, 0])


def test_chain_roots_follow_predecessors_to_the_first_node():
    same(K.chain_roots_compiled(np.array([-1, 0, 1, -1, 3, 2])), [0, 0, 0, 3, 3, 0])
    same(K.chain_roots_compiled(np.zeros(0, np.int64)), np.zeros(0, np.int64))


@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES))
def test_node_graph_is_the_pairwise_visibility_of_the_nodes(seed, scale):
    _, ring, region, _, field, _, _ = random_part(seed, scale)
    nodes = np.arange(len(region.v))  # every vertex, reflex or not, for more pairs
    pts, wo, wi = region.v[nodes], region.wedge_out[nodes], region.wedge_in[nodes]
    w = K.node_graph_compiled(pts, wo, wi, *region.kernel_args)
    i, j = np.triu_indices(len(nodes), 1)
    vis = ref_visible(region, pts[i], pts[j], (wo[i], wi[i]), (wo[j], wi[j]))
    want = np.full((len(nodes), len(nodes)), np.inf)
    i, j = i[vis], j[vis]
    want[i, j] = want[j, i] = np.hypot(*(pts[i] - pts[j]).T)
    same(w, want)


def stacked_paths(rng, scale):
    """Paths from points of a few lines, many along one motion (shared knots)."""
    paths, radii = [], []
    for _ in range(int(rng.integers(2, 9))):
        u = rng.choice([[1.0, 0.0], [0.6, 0.8], [0.0, -1.0]])
        base = scale * rng.choice([0.0, 1.0], size=2)
        r = np.sort(rng.choice(np.arange(6), size=int(rng.integers(2, 5)), replace=False))
        r = scale * r.astype(float) / 5
        paths.append(base[None] + r[:, None] * np.asarray(u)[None])
        radii.append(r)
    return paths, radii


@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES))
def test_share_knots_is_the_array_codes(seed, scale):
    rng = np.random.default_rng(seed)
    paths, radii = stacked_paths(rng, scale)
    got = geo._share_knots(paths, radii, scale)
    want = ref_share_knots(paths, radii, scale)
    for g, w in zip(got[:3], want):
        same(g, w)
    assert got[3] == len(paths)


@PROPERTY
@given(st.integers(0, 10**6))
def test_padded_paths_are_the_array_codes(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 7))
    counts = rng.integers(1, 6, n)
    owner = np.repeat(np.arange(n), counts)
    rad = np.round(rng.uniform(0, 3, len(owner)), 1)  # repeats: some knots are dropped
    pts = rng.normal(size=(len(owner), 2))
    got = K.padded_paths_compiled(pts, rad, owner, n)
    for g, w in zip(got, ref_pad(pts, rad, owner, n)):
        same(g, w)


@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES))
def test_corner_search_is_the_array_codes(seed, scale):
    rng, ring, region, source, field, x, wx = random_part(seed, scale)
    # gaps of the chain and targets along C0 (some hit, some not)
    dense = np.concatenate([source.pts[-1:], x, source.pts[:1]])
    gap = rng.integers(0, len(dense) - 1, 6)
    a, d = dense[gap], dense[gap + 1] - dense[gap]
    wo, wi = d, -d
    # C0's vertices (where the search is used: a fan of points has its foot
    # there, so probes hit) and arbitrary positions
    want = np.where(rng.random(6) < 0.7, source.sigma[rng.integers(0, len(source.sigma), 6)],
                    rng.uniform(0, source.sigma[-1], 6))
    eps = 1e-9 * source.sigma[-1]
    searching = rng.random(6) < 0.8
    found, s = K.corner_search_compiled(
        a, d, wo, wi, want, searching, eps, 9, False, np.zeros(6), float(source.sigma[-1]),
        source.a, source.b, source.agrees, *source.vertex_wedges, source.sigma, field.pts,
        field.dist, *field.node_wedges, field.node_foot, field.node_sigma, field.root,
        1e-12 * region.scale, *region.kernel_args)
    # the array code's search: rounds over all corners, one query per round
    ref_found, ref_s = np.zeros(6, bool), np.zeros(6)
    lo, hi = np.zeros(6), np.ones(6)
    probes = np.array([0.25, 0.5, 0.75])
    for _ in range(9):
        act = np.flatnonzero(searching & ~ref_found)
        if not len(act):
            break
        mid = lo[act, None] + (hi[act] - lo[act])[:, None] * probes[None, :]
        px = (a[act, None] + mid[..., None] * d[act, None]).reshape(-1, 2)
        rep = np.repeat(act, 3)
        sig = field.query(px, (wo[rep], wi[rep]))[3].reshape(-1, 3)
        hit = np.abs(sig - want[act, None]) <= eps
        any_hit = hit.any(axis=1)
        ref_s[act[any_hit]] = mid[any_hit, np.argmax(hit[any_hit], axis=1)]
        ref_found[act[any_hit]] = True
        n_below = (sig < want[act, None]).sum(axis=1)
        rows = np.arange(len(act))
        new_lo = np.where(n_below > 0, mid[rows, np.maximum(n_below - 1, 0)], lo[act])
        new_hi = np.where(n_below < 3, mid[rows, np.minimum(n_below, 2)], hi[act])
        lo[act], hi[act] = new_lo, new_hi
    same(found, ref_found)
    same(s, ref_s)


def test_corner_search_finds_the_corner_of_a_bent_c0():
    # C0 bends at a reflex corner (1, 0.5) of P; the C1 point whose foot is the
    # corner lies in its fan, straight above the corner on the top edge
    c0 = np.array([[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]])
    c1 = np.array([[0.0, 0.0], [0.0, 2.0], [2.0, 2.0], [2.0, 0.0]])
    ring = np.concatenate([c1, c0[-2:0:-1]])[::-1]  # counter-clockwise
    region = geo._Region([ring], scale_of(ring))
    idx = region.locate(c0)
    agrees = bool(region.next[idx[0]] == idx[1])
    source = geo._Source(c0, region, (region.wedge_out[idx], region.wedge_in[idx]), agrees)
    field = geo._Field(region, source, region.reflex())
    assert region.v[field.nodes].tolist() == [[1.0, 0.5]] and agrees
    a, d = np.array([[0.0, 2.0]]), np.array([[2.0, 0.0]])
    found, s = K.corner_search_compiled(
        a, d, -d, d, source.sigma[1:2], np.array([True]), 1e-9 * source.sigma[-1], 9, False,
        np.zeros(1), float(source.sigma[-1]), source.a, source.b, source.agrees,
        *source.vertex_wedges, source.sigma, field.pts, field.dist, *field.node_wedges,
        field.node_foot, field.node_sigma, field.root, 1e-12 * region.scale, *region.kernel_args)
    assert found[0]
    _, _, foot, sig = field.query(a + s[0] * d, (-d, d))
    same(foot, c0[1:2])
    same(sig, source.sigma[1:2])


@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from([0.0, 1e-12, 1e-9, 1.1e-9, 1e-7, 9e-7, 1e-6, 1.1e-6,
                                                1e-3]))
def test_in_wedge_by_signs_is_the_angles_verdict_next_to_the_sides(seed, off):
    # directions a little off a side (or off its opposite), of lengths far apart:
    # where the signs decide, they must give the angles' verdict
    rng = np.random.default_rng(seed)
    n = 300
    a = rng.uniform(-np.pi, np.pi, n)
    special = rng.choice([1e-12, np.pi, 2 * np.pi - 1e-8], n)
    b = a + np.where(rng.uniform(size=n) < 0.5, rng.uniform(0, 2 * np.pi, n), special)
    side = np.where(rng.uniform(size=n) < 0.5, a, b) + rng.choice([0.0, np.pi], n)
    t = side + rng.choice([-1.0, 1.0], n) * off
    length = np.exp(rng.uniform(-30, 30, (3, n, 1)))
    o = length[0] * np.column_stack([np.cos(a), np.sin(a)])
    i = length[1] * np.column_stack([np.cos(b), np.sin(b)])
    d = length[2] * np.column_stack([np.cos(t), np.sin(t)])
    for k in range(n):
        assert K.in_wedge_compiled(*d[k], *o[k], *i[k]) == K.wedge_by_angles_compiled(
            *d[k], *o[k], *i[k]), (d[k], o[k], i[k])


def test_in_wedge_of_zero_or_huge_directions_is_the_array_codes_verdict():
    # out of the range where products are safe the kernel goes by the angles: it must still
    # say what the array code says (compared with it, not with the kernel's own fallback)
    e, n = (1.0, 0.0), (0.0, 1.0)
    for d in [(0.0, 0.0), (1e-200, 1e-200), (1e200, -1e200), (-1e-170, 3e-170), (np.nan, 1.0)]:
        for o, i in [(e, n), (n, e), ((1e-160, 0.0), (0.0, 1e160)), ((0.0, 0.0), e)]:
            want = bool(geo._Region._in_wedge(np.array(d), np.array(o), np.array(i)))
            assert K.in_wedge_compiled(*d, *o, *i) == want, (d, o, i)


@PROPERTY
@given(st.integers(0, 10**6), st.integers(0, 200))
def test_lex_order_is_numpy_s_lexsort_and_stable_order_its_stable_argsort(seed, n):
    rng = np.random.default_rng(seed)
    k0, k1, k2 = rng.integers(-2, 3, (3, n))
    same(K.lex_order_compiled(k0, k1, k2), np.lexsort((k2, k1, k0)))
    x = rng.choice([0.0, -0.0, 1.0, -1.5, np.nan, np.inf, -np.inf], n)
    y = rng.choice([0.0, np.nan, 2.0], n)
    same(K.stable_order_compiled(x), np.argsort(x, kind="stable"))
    same(K.lex_order_compiled(x, y, y), np.lexsort((y, x)))
    same(K.stable_order_compiled(np.zeros(n)), np.arange(n))  # all equal: as they came



@PROPERTY
@given(st.integers(0, 10**6), st.integers(0, 300), st.integers(1, 5))
def test_lex_order_of_keys_mostly_in_order_is_numpy_s(seed, n, pieces):
    # runs already in order are copied, not merged: sorted blocks (ties, NaN
    # last within each) joined end to end, and one block out of place
    rng = np.random.default_rng(seed)
    x = np.sort(rng.choice([0.0, 1.0, 2.5, np.nan, -np.inf], n))
    y = rng.choice([0.0, np.nan, 1.0], n)
    cuts = np.sort(rng.integers(0, n + 1, pieces))
    blocks = np.split(x, cuts)
    rng.shuffle(blocks)
    for keys in (x, np.concatenate(blocks), x[::-1].copy()):
        same(K.lex_order_compiled(keys, y, y), np.lexsort((y, keys)))
        same(K.stable_order_compiled(keys), np.argsort(keys, kind="stable"))
    ints = np.repeat(np.arange(n // 7 + 1), 7)[:n]
    same(K.lex_order_compiled(ints, -ints, ints), np.lexsort((ints, -ints, ints)))

def test_lex_order_known_answers():
    same(K.lex_order_compiled(np.array([2, 1, 2, 1]), np.array([0, 5, 0, 5]),
                              np.array([1, 0, 0, 0])), np.array([1, 3, 2, 0]))
    same(K.stable_order_compiled(np.array([np.nan, 1.0, np.nan, 0.0])), np.array([3, 1, 0, 2]))
    same(K.stable_order_compiled(np.zeros(0)), np.zeros(0, np.int64))


@pytest.mark.parametrize("scale", SCALES)
def test_straight_feet_take_the_lowest_edge_among_equal_distances(scale):
    # x sees both ends of a V-shaped C0 at one distance: the first edge's foot wins,
    # though only squares within 1e-12 of the least get their hypot at first
    c0 = scale * np.array([[-1.0, 1.0], [0.0, 0.0], [1.0, 1.0]])
    ring = np.vstack([c0, scale * np.array([[1.0, 3.0], [-1.0, 3.0]])])
    region = geo._Region([ring], scale_of(ring))
    idx = region.locate(c0)
    source = geo._Source(c0, region, (region.wedge_out[idx], region.wedge_in[idx]),
                         bool(region.next[idx[0]] == idx[1]))
    x = scale * np.array([[0.0, 2.0], [0.1, 2.0]])
    dist, foot, sig = source.direct(x, None)
    same(foot, c0[[0, 2]])  # the first edge's end among equals; the nearer end
    same(sig, source.sigma[[0, 2]])
    same(dist, np.hypot(*(foot - x).T))


@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES))
def test_bent_feet_at_bounds_a_few_ulps_from_the_limit(seed, scale):
    # node distances set so that each bound |x - u| + D(u) lies within ulps of the
    # straight distance less the cut: the nodes taken are those whose bound is below,
    # by hypot exactly, the nearest visible first (in a square, every node is seen)
    rng = np.random.default_rng(seed)
    ring = scale * np.array([[-9, -9], [9, -9], [9, 9], [-9, 9]], float)
    region = geo._Region([ring], scale_of(ring))
    x = scale * rng.uniform(-1, 1, (30, 2))
    pts = scale * rng.uniform(-2, 2, (6, 2))
    straight = np.full(len(x), 5.0 * scale)
    cut = 1e-12 * scale
    limit = straight - cut
    h = np.hypot(x[:, None, 0] - pts[None, :, 0], x[:, None, 1] - pts[None, :, 1])
    k = rng.integers(-3, 4, len(pts))
    node_dist = np.array([limit[0] - h[0, j] for j in range(len(pts))])
    node_dist = node_dist + k * np.spacing(node_dist)
    wo = np.tile([1.0, 0.0], (len(pts), 1))  # a zero-width wedge: all around
    dist, via, foot, sig = K.bent_feet_compiled(
        x, False, x, x, straight, np.zeros((len(x), 2)), np.zeros(len(x)), pts, node_dist,
        wo, wo, scale * rng.uniform(-1, 1, (len(pts), 2)), rng.uniform(0, 1, len(pts)),
        np.arange(len(pts)), cut, *region.kernel_args)
    lb = h + node_dist[None, :]
    for i in range(len(x)):
        below = np.flatnonzero(lb[i] < limit[i])
        if not len(below):
            assert via[i] == -1 and dist[i] == straight[i]
            continue
        best = below[np.argsort(lb[i, below], kind="stable")[0]]
        assert via[i] == best and dist[i] == lb[i, best]


@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES), st.integers(-40, 40))
def test_straight_feet_of_a_point_an_ulp_from_a_tie(seed, scale, k):
    # a V-shaped C0 seen from a point moved k ulps off its axis: the feet at both
    # ends are at nearly one distance; the nearest by hypot wins, the first among equal
    rng = np.random.default_rng(seed)
    w = rng.uniform(0.5, 2.0)
    c0 = scale * np.array([[-w, 1.0], [0.0, 0.0], [w, 1.0]])
    ring = np.vstack([c0, scale * np.array([[w, 9.0], [-w, 9.0]])])
    region = geo._Region([ring], scale_of(ring))
    idx = region.locate(c0)
    source = geo._Source(c0, region, (region.wedge_out[idx], region.wedge_in[idx]),
                         bool(region.next[idx[0]] == idx[1]))
    y = scale * (1.0 + w * w) + scale * rng.uniform(0.0, 0.5)  # both feet at the ends
    x = np.array([[k * np.spacing(scale), y]])
    dist, foot, sig = source.direct(x, None)
    d = np.hypot(*(c0[[0, 2]] - x).T)
    j = 0 if d[0] <= d[1] else 1
    same(foot, c0[[2 * j]])
    same(dist, d[[j]])
