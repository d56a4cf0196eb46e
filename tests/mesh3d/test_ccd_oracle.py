"""An exact oracle for the CCD tests (rational arithmetic, fractions.Fraction), and its own tests.

The collision cubic of rational inputs has rational coefficients; its real
roots in [0, 1] are isolated with Sturm sequences and narrowed by exact
bisection, and the inside test is decided exactly at both ends of a root's
bracket (a rational root is found exactly). Slow, for a few hundred queries.
"""

from fractions import Fraction as Fr

import numpy as np

__all__ = ["first_contact_pt", "first_contact_ee", "frac_query"]


def frac_query(q):
    """(8, 3) floats -> list of 8 Fraction triples (exact)."""
    return [[Fr(float(x)) for x in row] for row in np.asarray(q, dtype=np.float64)]


def _sub(x, y):
    return [x[i] - y[i] for i in range(3)]


def _cross(x, y):
    return [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]]


def _dot(x, y):
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]


def _pos(q, t):
    return [[q[2 * j][i] + t * (q[2 * j + 1][i] - q[2 * j][i]) for i in range(3)]
            for j in range(4)]


def _f(kind, q, t):
    p = _pos(q, t)
    if kind == "pt":
        x, a, b, c = p
        return _dot(_cross(_sub(b, a), _sub(c, a)), _sub(x, a))
    a, b, c, d = p
    return _dot(_cross(_sub(b, a), _sub(d, c)), _sub(c, a))


def _coeffs(kind, q):
    """Exact cubic coefficients (low first) by interpolation at t = 0, 1/3, 2/3, 1."""
    ts = [Fr(0), Fr(1, 3), Fr(2, 3), Fr(1)]
    ys = [_f(kind, q, t) for t in ts]
    # Newton's divided differences, then expand
    n = 4
    coef = list(ys)
    for j in range(1, n):
        for i in range(n - 1, j - 1, -1):
            coef[i] = (coef[i] - coef[i - 1]) / (ts[i] - ts[i - j])
    poly = [Fr(0)] * 4
    basis = [Fr(1)]
    for j in range(n):
        for k, b in enumerate(basis):
            poly[k] += coef[j] * b
        basis = [Fr(0)] + basis
        for k in range(len(basis) - 1):
            basis[k] -= ts[j] * basis[k + 1]
    while len(poly) > 1 and poly[-1] == 0:
        poly.pop()
    return poly


def _ev(p, t):
    r = Fr(0)
    for c in reversed(p):
        r = r * t + c
    return r


def _rem(a, b):
    a = list(a)
    while len(a) >= len(b) and any(a):
        k = a[-1] / b[-1]
        sh = len(a) - len(b)
        for i, c in enumerate(b):
            a[sh + i] -= k * c
        a.pop()
    while len(a) > 1 and a[-1] == 0:
        a.pop()
    return a


def _sturm(p):
    d = [i * c for i, c in enumerate(p)][1:] or [Fr(0)]
    seq = [p, d]
    while len(seq[-1]) > 1 or seq[-1][0] != 0:
        if len(seq[-1]) == 1:
            break
        r = _rem(seq[-2], seq[-1])
        if not any(r):
            break
        seq.append([-c for c in r])
    return seq


def _changes(seq, t):
    s = [_ev(p, t) for p in seq]
    s = [x for x in s if x != 0]
    return sum(1 for a, b in zip(s, s[1:]) if (a > 0) != (b > 0))


def roots01(p, bits=70):
    """Brackets (lo, hi) (lo == hi for exact rational roots) of the distinct real
    roots of ``p`` in [0, 1], in order; None if ``p`` is identically zero."""
    if not any(p):
        return None
    if len(p) == 1:
        return []
    seq = _sturm(p)
    out = []
    stack = [(Fr(0), Fr(1))]
    tiny = Fr(1, 2 ** bits)
    while stack:
        lo, hi = stack.pop()
        # roots in (lo, hi]
        n = _changes(seq, lo) - _changes(seq, hi)
        if n == 0:
            continue
        if n == 1 or hi - lo < tiny:
            if _ev(p, hi) == 0:
                out.append((hi, hi))
                continue
            while hi - lo > tiny:
                mid = (lo + hi) / 2
                fm = _ev(p, mid)
                if fm == 0:
                    lo = hi = mid
                    break
                if _changes(seq, lo) - _changes(seq, mid) >= 1:
                    hi = mid
                else:
                    lo = mid
            out.append((lo, hi))
            continue
        mid = (lo + hi) / 2
        stack += [(mid, hi), (lo, mid)]
    if _ev(p, Fr(0)) == 0:
        out.append((Fr(0), Fr(0)))
    return sorted(set(out))


def _pt_inside(q, t):
    """Exact: is the point in the (closed) triangle at time t, given it is in the plane?
    Returns -1 (outside), 0 (on the boundary), 1 (inside)."""
    x, a, b, c = _pos(q, t)
    n = _cross(_sub(b, a), _sub(c, a))
    s = [_dot(n, _cross(_sub(b, a), _sub(x, a))), _dot(n, _cross(_sub(c, b), _sub(x, b))),
         _dot(n, _cross(_sub(a, c), _sub(x, c)))]
    if min(s) < 0:
        return -1
    return 0 if min(s) == 0 else 1


def _ee_inside(q, t):
    a, b, c, d = _pos(q, t)
    u, v, w = _sub(b, a), _sub(d, c), _sub(c, a)
    n = _cross(u, v)
    nn = _dot(n, n)
    if nn == 0:
        return None  # parallel at the root: not decided here
    s = _dot(_cross(w, v), n) / nn
    r = _dot(_cross(w, u), n) / nn
    if s < 0 or s > 1 or r < 0 or r > 1:
        return -1
    return 0 if s in (0, 1) or r in (0, 1) else 1


def _first(kind, q, inside):
    p = _coeffs(kind, q)
    rts = roots01(p)
    if rts is None:
        return "degenerate"
    for lo, hi in rts:
        a, b = inside(q, lo), inside(q, hi)
        if a is None or b is None:
            return "ambiguous"
        if lo == hi:
            if a >= 0:
                return (lo, hi)
            continue
        if a > 0 and b > 0:
            return (lo, hi)
        if a < 0 and b < 0:
            continue
        return "ambiguous"
    return None


def first_contact_pt(q):
    """Exact first contact of a point-triangle query (8, 3): (lo, hi) bracket, None,
    'ambiguous' (a root on the boundary not decided) or 'degenerate' (f == 0)."""
    return _first("pt", frac_query(q), _pt_inside)


def first_contact_ee(q):
    """Exact first contact of an edge-edge query (8, 3), as :func:`first_contact_pt`."""
    return _first("ee", frac_query(q), _ee_inside)


# --- the oracle's own tests --------------------------------------------------------------------


def test_roots01_exact_and_irrational():
    assert roots01([Fr(-6), Fr(11), Fr(-6), Fr(1)]) == [(Fr(1), Fr(1))]  # (t-1)(t-2)(t-3)
    (lo, hi), = roots01([Fr(-1, 2), Fr(0), Fr(1)])  # t**2 - 1/2
    assert lo < Fr(1, 2) ** 0 and lo * lo < Fr(1, 2) < hi * hi and hi - lo < Fr(1, 2 ** 60)
    assert roots01([Fr(0)]) is None
    assert roots01([Fr(1), Fr(1)]) == []
    assert [r[0] for r in roots01([Fr(0), Fr(-1, 4), Fr(0), Fr(1)])] == [Fr(0), Fr(1, 2)]


def test_oracle_on_known_queries():
    a, b, c = [0.0, 0, 0], [1.0, 0, 0], [0.0, 1, 0]
    hit = np.array([[0.25, 0.25, 1], [0.25, 0.25, -1], a, a, b, b, c, c])
    assert first_contact_pt(hit) == (Fr(1, 2), Fr(1, 2))
    miss = hit.copy()
    miss[:2, 0] = -0.25
    assert first_contact_pt(miss) is None
    edge = hit.copy()
    edge[:2, :2] = 0.5  # exactly on the edge bc at t = 1/2
    assert first_contact_pt(edge) == (Fr(1, 2), Fr(1, 2))
    assert first_contact_pt(np.array([[0.25, 0.25, 0]] * 2 + [a, a, b, b, c, c])) == "degenerate"
    ee = np.array([a, a, b, b, [0.5, -1, 1], [0.5, -1, -1], [0.5, 1, 1], [0.5, 1, -1]])
    assert first_contact_ee(ee) == (Fr(1, 2), Fr(1, 2))
