"""Polynomials of degree <= 3 on a time interval, vectorised over rows.

The collision equations of thesis chapter 7 are cubics in t (linear and
quadratic in the special cases of tables 7.1 and 7.2). This module finds,
for each row, where such a polynomial is *numerically zero*: the set
``{t in [lo, hi] : |f(t)| <= eps}``, where ``eps`` bounds the rounding error
of the computed ``f``. Every exact root lies in that set, so reporting its
components (at most three, in time order) never misses a root; a root is
never reported later than it is, because a component starts before it.

The method is appendix C's, made safe:

1. Early rejects (:func:`rejects`): the Bernstein coefficients of ``f`` on
   ``[0, 1]`` bound it (``min b_i <= f <= max b_i``), so all of them above
   ``eps`` (or all below ``-eps``) means no root; and appendix C's test, ``f``
   monotone (``D = c2**2 - 3 c3 c1 < 0`` or no sign change of ``f'``'s
   Bernstein coefficients) with the same sign at both ends.
2. The critical points of ``f`` (roots of the quadratic ``f'``, the stable
   formula) split the interval into at most three monotone pieces
   (:func:`critical_points`).
3. On a monotone piece the numerically-zero set is one interval whose ends
   are roots of ``f -+ eps``, found by Newton's method inside a bisection
   bracket (:func:`bracketed_root`), which always converges. A degree-1
   piece is solved in closed form.
4. :func:`deflate` divides out a found root by Horner's scheme, as appendix C
   does for the next roots; here its quadratic's roots are the Newton start
   of the next piece (a start inside the bracket only: the bracket keeps it
   safe).

Coefficients are ``(R, 4)`` arrays, lowest degree first: ``c[:, k]`` is the
coefficient of ``t**k``.
"""

import numpy as np

__all__ = [
    "bands",
    "bernstein",
    "bracketed_root",
    "critical_points",
    "deflate",
    "degree",
    "horner",
    "horner_derivative",
    "monotone_pieces",
    "newton_band",
    "rejects",
    "rejects_planes",
]

#: Unit roundoff of float64.
UNIT = float(np.finfo(np.float64).eps) / 2
#: Newton-bisection stops when its step is below this (in t, on [0, 1]).
XACC = 4.0 * float(np.finfo(np.float64).eps)
MAX_ITER = 100
#: Newton steps (kept inside the bracket) before bisection takes over.
NEWTON_ITER = 30


def horner(c, t):
    """``f(t)`` by Horner's scheme; ``c`` (R, 4), ``t`` (R,) -> (R,)."""
    return ((c[:, 3] * t + c[:, 2]) * t + c[:, 1]) * t + c[:, 0]


def horner_derivative(c, t):
    """``f'(t)``; ``c`` (R, 4), ``t`` (R,) -> (R,)."""
    return (3.0 * c[:, 3] * t + 2.0 * c[:, 2]) * t + c[:, 1]


def degree(c):
    """The degree of each row (0 to 3) from its exactly-zero leading coefficients.

    >>> degree(np.array([[1.0, 2.0, 0.0, 0.0], [1.0, 0.0, 0.0, 5.0]]))
    array([1, 3])
    """
    nz = np.asarray(c) != 0.0
    deg = np.where(nz[:, 3], 3, np.where(nz[:, 2], 2, np.where(nz[:, 1], 1, 0)))
    return deg.astype(np.int64)


def bernstein(c):
    """Bernstein coefficients on ``[0, 1]`` of the cubics ``c`` (R, 4) -> (R, 4).

    ``f(t) = sum_i b_i C(3, i) t**i (1 - t)**(3 - i)``, so ``f`` lies between
    the smallest and the largest ``b_i`` on ``[0, 1]``; ``b_0 = f(0)``,
    ``b_3 = f(1)``.

    >>> bernstein(np.array([[0.0, 0.0, 0.0, 1.0]]))  # t**3
    array([[0., 0., 0., 1.]])
    """
    c0, c1, c2, c3 = c[:, 0], c[:, 1], c[:, 2], c[:, 3]
    return np.stack([c0, c0 + c1 / 3.0, c0 + (2.0 * c1 + c2) / 3.0, c0 + c1 + c2 + c3], axis=1)


def rejects(c, eps):
    """Rows whose cubic has no numerically-zero point on ``[0, 1]`` (cheap tests).

    Parameters
    ----------
    c : (R, 4) float64
        Power-basis coefficients.
    eps : (R,) float64
        Bound on the rounding error of ``f``.

    Returns
    -------
    (R,) bool
        True where ``|f| > eps`` on all of ``[0, 1]`` is certain.

    Examples
    --------
    >>> c = np.array([[1.0, 0.0, 0.0, 0.0], [-0.5, 1.0, 0.0, 0.0]])  # 1 and t - 1/2
    >>> rejects(c, np.array([1e-12, 1e-12]))
    array([ True, False])
    """
    return rejects_planes(*np.asarray(c).T, eps)


def rejects_planes(c0, c1, c2, c3, eps):
    """:func:`rejects` on coefficient planes (R,) each, with few temporaries.

    >>> rejects_planes(*np.array([[1.0, -0.5], [0, 1], [0, 0], [0, 0]]), np.full(2, 1e-12))
    array([ True, False])
    """
    # Bernstein coefficients b0 = c0, b1 = c0 + c1/3, b2 = c0 + (2 c1 + c2)/3,
    # b3 = c0 + c1 + c2 + c3: all above eps or all below -eps means no root
    neps = -eps
    b = c1 / 3.0
    b += c0
    pos = (c0 > eps) & (b > eps)
    neg = (c0 < neps) & (b < neps)
    np.multiply(c1, 2.0, out=b)
    b += c2
    b /= 3.0
    b += c0
    pos &= b > eps
    neg &= b < neps
    f1 = c0 + c1
    f1 += c2
    f1 += c3
    pos &= f1 > eps
    neg &= f1 < neps
    out = pos | neg
    # Appendix C: a monotone cubic with the same sign at both ends has no root.
    same = ((c0 > eps) & (f1 > eps)) | ((c0 < neps) & (f1 < neps))
    same &= ~out
    if same.any():
        disc = c2 * c2
        disc -= 3.0 * c3 * c1
        d1 = c1 + c2  # f' in Bernstein form: c1, c1 + c2, c1 + 2 c2 + 3 c3
        d2 = c1 + 2.0 * c2
        d2 += 3.0 * c3
        monotone = disc < 0
        monotone |= (c1 > 0) & (d1 > 0) & (d2 > 0)
        monotone |= (c1 < 0) & (d1 < 0) & (d2 < 0)
        out |= monotone & same
    return out


def critical_points(c):
    """The roots of ``f'`` (R, 2), NaN where there is none, not sorted.

    The stable quadratic formula (no cancellation), degree drops handled.

    >>> critical_points(np.array([[0.0, -3.0, 0.0, 1.0]]))  # t**3 - 3t: t = +-1
    array([[-1.,  1.]])
    """
    a, b, cc = 3.0 * c[:, 3], 2.0 * c[:, 2], c[:, 1]
    out = np.full((len(c), 2), np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):
        lin = (a == 0) & (b != 0)
        out[lin, 0] = -cc[lin] / b[lin]
        quad = a != 0
        disc = b * b - 4.0 * a * cc
        ok = quad & (disc >= 0)
        sq = np.sqrt(np.where(ok, disc, 0.0))
        q = -0.5 * (b + np.where(b >= 0, sq, -sq))
        r1 = q / a
        r2 = np.where(q != 0, cc / q, r1)
        out[ok, 0] = r1[ok]
        out[ok, 1] = r2[ok]
    return out


def deflate(c, r):
    """Divide ``f`` by ``(t - r)`` with Horner's scheme: the quotient's coefficients.

    Returns (R, 4) with a zero cubic coefficient (the quadratic quotient); the
    remainder ``f(r)`` is dropped, so ``r`` should be a root.

    >>> deflate(np.array([[-6.0, 11.0, -6.0, 1.0]]), np.array([1.0]))  # (t-1)(t-2)(t-3)
    array([[ 6., -5.,  1.,  0.]])
    """
    q2 = c[:, 3]
    q1 = c[:, 2] + r * q2
    q0 = c[:, 1] + r * q1
    return np.stack([q0, q1, q2, np.zeros_like(q2)], axis=1)


def _quadratic_roots(c):
    """Real roots (R, 2) of the quotient quadratics ``c`` (R, 4), NaN where none."""
    a, b, cc = c[:, 2], c[:, 1], c[:, 0]
    out = np.full((len(c), 2), np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):
        lin = (a == 0) & (b != 0)
        out[lin, 0] = -cc[lin] / b[lin]
        disc = b * b - 4.0 * a * cc
        ok = (a != 0) & (disc >= 0)
        sq = np.sqrt(np.where(ok, disc, 0.0))
        q = -0.5 * (b + np.where(b >= 0, sq, -sq))
        out[ok, 0] = (q / a)[ok]
        out[ok, 1] = np.where(q != 0, cc / q, q / a)[ok]
    return out


def bracketed_root(c, sign, level, lo, hi, start=None, ftol=None):
    """Root of ``h(t) = sign * f(t) - level`` in ``[lo, hi]``, ``h`` increasing there.

    Newton's method inside a bisection bracket: every evaluation shrinks the
    bracket; a Newton step that would leave it is replaced by bisection, and
    after ``NEWTON_ITER`` steps bisection takes over, so it always converges
    (at worst as bisection: 53 halvings of ``[0, 1]``).

    Parameters
    ----------
    c : (R, 4) float64
    sign, level, lo, hi : (R,) float64
        ``h(lo) < 0 <= h(hi)`` is required.
    start : (R,) float64, optional
        A first guess (used where it lies strictly inside the bracket);
        regula falsi otherwise.
    ftol : (R,) float64, optional
        Stop where ``|h(t)| <= ftol`` (default 0: to the last bit).

    Returns
    -------
    (R,) float64

    Examples
    --------
    >>> c = np.array([[-2.0, 0.0, 1.0, 0.0]])  # t**2 - 2 on [0, 2]
    >>> r = bracketed_root(c, np.ones(1), np.zeros(1), np.zeros(1), np.full(1, 2.0))
    >>> bool(abs(r[0] - 2 ** 0.5) < 1e-15)
    True
    """
    n = len(c)
    lo = np.array(lo, dtype=np.float64)
    hi = np.array(hi, dtype=np.float64)
    hlo = sign * horner(c, lo) - level
    hhi = sign * horner(c, hi) - level
    with np.errstate(divide="ignore", invalid="ignore"):
        t = lo - hlo * (hi - lo) / (hhi - hlo)
    inside = np.isfinite(t) & (t > lo) & (t < hi)
    t = np.where(inside, t, 0.5 * (lo + hi))
    if start is not None:
        good = np.isfinite(start) & (start > lo) & (start < hi)
        t = np.where(good, start, t)
    out = t.copy()
    idx = np.arange(n)
    cc, s, lv = c, sign, level
    ft = np.zeros(n) if ftol is None else np.asarray(ftol, dtype=np.float64)
    for it in range(MAX_ITER):
        if len(idx) == 0:
            break
        h = s * horner(cc, t) - lv
        dh = s * horner_derivative(cc, t)
        neg = h < 0
        lo = np.where(neg, t, lo)
        hi = np.where(neg, hi, t)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            dx = h / dh
            tn = t - dx
        # Newton inside the bracket; bisection where it would leave it, and
        # everywhere after NEWTON_ITER steps (then 53 halvings reach the last bit)
        bad = ~((tn > lo) & (tn < hi)) | (it >= NEWTON_ITER)
        mid = 0.5 * (lo + hi)
        tn = np.where(bad, mid, tn)
        step = np.where(bad, hi - lo, np.abs(dx))
        close = np.abs(h) <= ft
        done = close | (step <= XACC) | (tn == t) | (hi - lo <= XACC)
        out[idx] = np.where(close, t, tn)
        # drop the converged rows (once a good share of them is done: copying
        # the arrays costs about as much as a step)
        ndone = int(done.sum())
        if ndone and (ndone * 4 >= len(done) or ndone == len(done)):
            keep = ~done
            idx, cc, s, lv, ft = idx[keep], cc[keep], s[keep], lv[keep], ft[keep]
            lo, hi, tn = lo[keep], hi[keep], tn[keep]
        else:  # converged rows stay put: their next step is zero or tiny
            tn = np.where(done, out[idx], tn)
        t = tn
    return out


def _deflated_guess(cr, root_full, flat, plo, phi, k, j):
    """Newton starts for pieces ``k``: the previous band's root divided out (Horner),
    the quotient's root inside the piece; NaN where there is none."""
    guess = np.full(len(k), np.nan)
    if j == 0:
        return guess
    prev_root = root_full[flat[k] - 1]
    prev = np.isfinite(prev_root)
    if prev.any():
        kp = k[prev]
        q = _quadratic_roots(deflate(cr[kp], prev_root[prev]))
        inb = (q > plo[kp, None]) & (q < phi[kp, None])
        guess[prev] = np.where(inb[:, 0], q[:, 0], np.where(inb[:, 1], q[:, 1], np.nan))
    return guess


def bands(c, eps, lo, hi, _fast=True):
    """The numerically-zero set of ``f`` on ``[lo, hi]``: up to three intervals in order.

    Parameters
    ----------
    c : (R, 4) float64
        Power-basis coefficients (degree <= 3).
    eps : (R,) float64
        Bound on the rounding error of the computed ``f``.
    lo, hi : (R,) float64
        The time interval of each row.

    Returns
    -------
    valid : (R, 3) bool
    start, stop : (R, 3) float64
        Interval ``j`` of a row is ``[start, stop]`` where ``valid``; the
        intervals are in time order, and ``|f| <= eps`` exactly on their union
        (up to rounding of their ends, far below ``eps``'s margin).

    Examples
    --------
    >>> c = np.array([[-0.25, 0.0, 1.0, 0.0]])  # t**2 - 1/4: root 1/2
    >>> v, a, b = bands(c, np.array([1e-12]), np.zeros(1), np.ones(1))
    >>> [round(float(x), 9) for x in a[v]]
    [0.5]
    """
    r = len(c)
    crit = critical_points(c)
    inner = np.isfinite(crit) & (crit > lo[:, None]) & (crit < hi[:, None])
    # The usual row first: monotone on [lo, hi] with a clear sign change, one band.
    flo, fhi = horner(c, lo), horner(c, hi)
    fast = (~inner.any(axis=1) & (np.abs(flo) > eps) & (np.abs(fhi) > eps) & (flo * fhi < 0)
            & (degree(c) >= 2))
    if _fast and fast.sum() > 0.5 * r:
        k = np.flatnonzero(fast)
        s = np.where(fhi[k] > flo[k], 1.0, -1.0)
        ck, ek, lk, hk = c[k], eps[k], lo[k], hi[k]
        rk = bracketed_root(ck, s, np.zeros(len(k)), lk, hk, ftol=0.1 * ek)
        with np.errstate(divide="ignore", invalid="ignore"):
            half = 1.25 * ek / np.abs(horner_derivative(ck, rk))
        ta = np.maximum(rk - half, lk)
        tb = np.minimum(rk + half, hk)
        ok = ((ta == lk) | (s * horner(ck, ta) < -ek)) & ((tb == hk) | (s * horner(ck, tb) > ek))
        ok &= np.isfinite(half)
        valid = np.zeros((r, 3), dtype=bool)
        start, stop = np.zeros((r, 3)), np.zeros((r, 3))
        done = k[ok]
        valid[done, 0], start[done, 0], stop[done, 0] = True, ta[ok], tb[ok]
        todo = np.ones(r, dtype=bool)
        todo[done] = False
        rest = np.flatnonzero(todo)
        if len(rest):
            v2, a2, b2 = bands(c[rest], eps[rest], lo[rest], hi[rest], _fast=False)
            valid[rest], start[rest], stop[rest] = v2, a2, b2
        return valid, start, stop
    crit = np.where(inner, crit, hi[:, None])
    crit.sort(axis=1)
    knots = np.concatenate([lo[:, None], crit, hi[:, None]], axis=1)  # (R, 4)
    # the pieces: [knot j, knot j + 1]; a zero-length piece after the first
    # repeats its neighbour's end and is dropped
    exists = np.ones((r, 3), dtype=bool)
    exists[:, 1:] = knots[:, 2:] > knots[:, 1:3]
    flat = np.flatnonzero(exists.ravel())  # piece index 3 * row + j
    row, piece = flat // 3, flat % 3
    plo = knots[row, piece]
    phi = knots[row, piece + 1]
    cr = c[row]
    flo = horner(cr, plo)
    fhi = horner(cr, phi)
    s = np.where(fhi >= flo, 1.0, -1.0)
    glo, ghi = s * flo, s * fhi
    e = eps[row]
    valid = (glo <= e) & (ghi >= -e)
    start, stop = plo.copy(), phi.copy()
    deg = degree(cr)
    root_full = np.full(3 * r, np.nan)  # an approximate root of f per band, for deflation
    for j in range(3):  # in time order, so piece j can deflate piece j-1's root
        here = valid & (piece == j)
        fast = np.zeros(len(flat), dtype=bool)
        # The usual case, a sign change well inside the piece: one root of f,
        # then the band's ends a little before and after it, each checked
        # (g monotone: g(ta) < -eps means the band starts after ta).
        k = np.flatnonzero(here & (glo < -e) & (ghi > e) & (deg >= 2))
        if len(k):
            guess = _deflated_guess(cr, root_full, flat, plo, phi, k, j)
            rk = bracketed_root(cr[k], s[k], np.zeros(len(k)), plo[k], phi[k], guess,
                                ftol=0.1 * e[k])
            with np.errstate(divide="ignore", invalid="ignore"):
                half = 1.25 * e[k] / np.abs(horner_derivative(cr[k], rk))
            ta = np.maximum(rk - half, plo[k])
            tb = np.minimum(rk + half, phi[k])
            ok_a = (ta == plo[k]) | (s[k] * horner(cr[k], ta) < -e[k])
            ok_b = (tb == phi[k]) | (s[k] * horner(cr[k], tb) > e[k])
            ok = ok_a & ok_b & np.isfinite(half)
            start[k[ok]], stop[k[ok]] = ta[ok], tb[ok]
            root_full[flat[k]] = rk
            fast[k[ok]] = True
        for level_sign, out, side in ((-1.0, start, glo < -e), (1.0, stop, ghi > e)):
            k = np.flatnonzero(here & side & ~fast)
            if len(k) == 0:
                continue
            lin = deg[k] <= 1
            kl = k[lin]
            if len(kl):  # closed form: s * (c0 + c1 t) = level
                with np.errstate(divide="ignore", invalid="ignore"):
                    t = (level_sign * e[kl] * s[kl] - cr[kl, 0]) / cr[kl, 1]
                out[kl] = np.clip(np.where(np.isfinite(t), t, plo[kl]), plo[kl], phi[kl])
            k = k[~lin]
            if len(k) == 0:
                continue
            if level_sign > 0:  # the band's other end plus the band width
                with np.errstate(divide="ignore", invalid="ignore"):
                    d = np.abs(horner_derivative(cr[k], start[k]))
                    guess = start[k] + 2.0 * e[k] / d
            else:
                guess = _deflated_guess(cr, root_full, flat, plo, phi, k, j)
            out[k] = bracketed_root(cr[k], s[k], level_sign * e[k], plo[k], phi[k], guess,
                                    ftol=0.02 * e[k])
        sel = np.flatnonzero(here)
        sel = sel[~np.isfinite(root_full[flat[sel]])]
        root_full[flat[sel]] = 0.5 * (start[sel] + stop[sel])
    v_out = np.zeros(3 * r, dtype=bool)
    a_out = np.zeros(3 * r)
    b_out = np.zeros(3 * r)
    v_out[flat], a_out[flat], b_out[flat] = valid, start, stop
    valid, start, stop = v_out, a_out, b_out
    return valid.reshape(r, 3), start.reshape(r, 3), stop.reshape(r, 3)


def monotone_pieces(c0, c1, c2, c3):
    """The monotone pieces of ``f`` on ``[0, 1]``, coefficient planes (R,) each.

    Returns ``(k1, k2)``, (R,) each, ``0 < k1 <= k2 <= 1``: the critical
    points inside ``(0, 1)`` in order (1 where there are fewer), so the pieces
    are ``[0, k1]``, ``[k1, k2]`` (where ``k2 > k1``) and ``[k2, 1]`` (where
    ``k2 < 1``); the same as :func:`critical_points` sorts, on planes.

    >>> k1, k2 = monotone_pieces(*np.array([[0.0], [-3.0], [0.0], [4.0]]))  # 4t**3 - 3t
    >>> float(k1[0]), float(k2[0])
    (0.5, 1.0)
    """
    a = 3.0 * c3
    b = 2.0 * c2
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        sq = np.sqrt(b * b - 4.0 * a * c1)  # NaN: no real critical point
        q = b + np.where(b >= 0, sq, -sq)
        q *= -0.5
        r1 = q / a
        r2 = c1 / q
        lin = a == 0
        if lin.any():
            r1 = np.where(lin, -c1 / b, r1)
            r2[lin] = np.nan
    k1 = np.where((r1 > 0) & (r1 < 1), r1, 1.0)
    k2 = np.where((r2 > 0) & (r2 < 1), r2, 1.0)
    return np.minimum(k1, k2), np.maximum(k1, k2)


def _h(c0, c1, c2, c3, t):
    f = c3 * t
    f += c2
    f *= t
    f += c1
    f *= t
    f += c0
    return f


def newton_band(c0, c1, c2, c3, s, lo, hi, glo, ghi, eps, max_iter=40):
    """The band ``|f| <= eps`` on a piece where ``h = s f`` increases through it.

    ``h(lo) = glo < -eps`` and ``h(hi) = ghi > eps``, all (R,): the usual
    case of :func:`bands`, a clear sign change on a monotone piece. Newton's
    method from the false-position point, kept inside a shrinking bracket
    (bisection where a step would leave it), on the rows not yet converged;
    then the band is a little interval around the root, each end checked to
    be outside the band (``h(ta) < -eps``, ``h(tb) > eps``: with ``h``
    monotone, the band lies between them), as :func:`bands` does.

    Returns
    -------
    ok : (R,) bool
        False where the check failed (the caller solves these rows the
        careful way): the band of the other rows is exactly enclosed.
    ta, tb : (R,) float64
        The band's ends (where ``ok``).

    Examples
    --------
    >>> one = np.ones(1)
    >>> ok, ta, tb = newton_band(-0.25 * one, 0 * one, one, 0 * one, one, 0 * one, one,
    ...                          -0.25 * one, 0.75 * one, 1e-12 * one)
    >>> bool(ok[0]), round(float(ta[0]), 9), round(float(tb[0]), 9)
    (True, 0.5, 0.5)
    """
    d2, d1 = 3.0 * c3, 2.0 * c2
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # h = s f: the coefficients times s, once
        a0, a1, a2, a3 = s * c0, s * c1, s * c2, s * c3
        e1, e2 = 2.0 * a2, 3.0 * a3
        t = glo / (ghi - glo)
        t *= lo - hi
        t += lo
        t = np.where((t > lo) & (t < hi), t, 0.5 * (lo + hi))
        out = t
        idx = None  # all rows
        bl, bh, ft = lo.copy(), hi.copy(), 0.1 * eps
        for _ in range(max_iter):
            h = _h(a0, a1, a2, a3, t)
            dh = e2 * t
            dh += e1
            dh *= t
            dh += a1
            neg = h < 0
            np.copyto(bl, t, where=neg)
            np.copyto(bh, t, where=~neg)
            dx = h / dh
            tn = t - dx
            np.abs(h, out=h)
            done = h <= ft
            np.abs(dx, out=dx)
            done |= dx <= XACC  # converged to the last bits (or no step)
            done |= bh - bl <= XACC
            bad = ~((tn >= bl) & (tn <= bh))  # NaN too
            bad &= ~done
            if bad.any():
                np.copyto(tn, 0.5 * (bl + bh), where=bad)
            np.copyto(tn, t, where=done)
            if idx is None:
                out = tn
            else:
                out[idx] = tn
            nd = int(np.count_nonzero(done))
            if nd == len(done):
                break
            if nd * 4 >= len(done):  # compress: the converged rows are final
                keep = np.flatnonzero(~done)
                idx = keep if idx is None else idx[keep]
                a0, a1, a2, a3, bl, bh, ft, e1, e2 = (x[keep] for x in (
                    a0, a1, a2, a3, bl, bh, ft, e1, e2))
                tn = tn[keep]
            t = tn
    rk = out
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        dfk = ((d2 * rk + d1) * rk + c1)
        half = 1.25 * eps / np.abs(dfk)
        ta = np.maximum(rk - half, lo)
        tb = np.minimum(rk + half, hi)
        ok = np.isfinite(half)
        ok &= (ta == lo) | (s * _h(c0, c1, c2, c3, ta) < -eps)
        ok &= (tb == hi) | (s * _h(c0, c1, c2, c3, tb) > eps)
    return ok, ta, tb
