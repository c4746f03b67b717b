"""numba source of the compiled model kernels (imported only by :mod:`gvfit.model._kernel`).

Every point kernel repeats the numpy reference's arithmetic in the same order (see the
reference function named in each docstring), so that the two agree to the last bit or a few
ulp; only the loop is compiled. ``error_model="numpy"``: a division by zero gives inf/NaN as
in numpy instead of raising. Array drivers take 2-D views of any strides (read-only allowed)
that broadcast (each dimension equal or 1), and return ``(out..., status)``:

* 0: ok;
* 1: some input outside the domain (nu < 0, lam <= 1, Lam < 1 or Lam = inf; the loops check
  without branching, so that they vectorise); 4: shapes do not broadcast; 5: some w/w0 <= 0;
  6: the inverse did not converge; 7: some V0 <= 0.

On a non-zero status the outputs are meaningless and the caller re-runs the numpy reference,
which raises the documented error.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, types

_F8 = types.float64
_I8 = types.int64
_IN = types.Array(_F8, 2, "A", readonly=True)
_IN1 = types.Array(_F8, 1, "A", readonly=True)
_OUT = types.Array(_F8, 2, "C")

_INF = math.inf
_NAN = math.nan
# bracket of the inverse in ln(nu): as gvfit.model.inverse
_T_LO = math.log(1e-300)
_T_HI = math.log(1e60)
_MAX_ITER = 200
_W_TOL = 4.0 * 2.220446049250313e-16  # |w - r| <= 4 ulp of r: converged


# -- point kernels ----------------------------------------------------------------------------


_KV_BIG = 1e20  # a above which the start takes the Kelvin-Voigt root as 1/a (roots._start)


@njit(error_model="numpy", inline="always")
def start_terms(a: float, lb: float) -> tuple[float, float]:
    """(num, den) of the start ``x0 = lb + (1 - lb^2) num/den`` (roots._start, same arithmetic)."""
    N = 2.0 + a
    D = 2.0 + a * N
    kv = N >= lb * D
    big = a > _KV_BIG
    num = (1.0 if big else N * D) if kv else 1.0
    den = (a * (1.0 + a * lb) if big else (a * D + N) * (N + lb * D)) if kv else 2.0 * (a + lb)
    return num, den


@njit(error_model="numpy", inline="always")
def pos_scaled(u: float, lam: float, s: float) -> float:
    """Scaled positive root x(upsilon) of x^3 + a x^2 - x - b (roots._pos_stable).

    Straight-line code (special cases by selection at the end, no early return), so that
    the compiler can vectorise the loops that call it. NaN in gives NaN out as in numpy
    (a NaN start value or coefficient propagates through the polish).
    """
    return pos_lb(u, s, 1.0 / math.sqrt(lam))


@njit(error_model="numpy", inline="always")
def pos_lb(u: float, s: float, lb: float) -> float:
    """:func:`pos_scaled` with its lower bound ``lb = 1/sqrt(lam)`` given (same arithmetic).

    The start (one division), two Chebyshev steps (one division each) and one Newton step:
    roots._pos_stable. A row of points sharing lam computes ``lb`` once.
    """
    a = (1.0 + s) * u
    b = s * u
    num, den = start_terms(a, lb)
    x = lb + (1.0 - lb * lb) * (num / den)
    for _ in range(2):
        h = 3.0 * x + a
        f = x * x * (x + a) - (x + b)
        q = 1.0 / (x * (h + a) - 1.0)
        r = f * q
        x = x - r * (1.0 + r * h * q)
    f = x * x * (x + a) - (x + b)
    x = x - f / (x * (3.0 * x + 2.0 * a) - 1.0)
    x = 1.0 if u == 0.0 else x
    return lb if u == _INF else x


@njit(error_model="numpy", inline="always")
def pos_pair(u: float, v: float, s: float, lb: float) -> tuple[float, float]:
    """The scaled positive roots at upsilon = u and v, one division per step for both.

    roots._pos_pair (same arithmetic): the start and polish of :func:`pos_lb`, with the two
    roots' divisions merged into one (1/(d1 d2) times d2 or d1). No special cases: at
    upsilon = 0 the roots are 1 to an ulp, at inf NaN; the callers (Theorem 1) set w/w0 at
    nu = 0 and inf by selection.
    """
    a = (1.0 + s) * u
    b = s * u
    c = (1.0 + s) * v
    d = s * v
    n1, d1 = start_terms(a, lb)
    n2, d2 = start_terms(c, lb)
    t = (1.0 - lb * lb) / (d1 * d2)
    x = lb + n1 * d2 * t
    y = lb + n2 * d1 * t
    for _ in range(2):
        h = 3.0 * x + a
        f = x * x * (x + a) - (x + b)
        f1 = x * (h + a) - 1.0
        k = 3.0 * y + c
        g = y * y * (y + c) - (y + d)
        g1 = y * (k + c) - 1.0
        t = 1.0 / (f1 * g1)
        q = g1 * t
        r = f * q
        x = x - r * (1.0 + r * h * q)
        p = f1 * t
        z = g * p
        y = y - z * (1.0 + z * k * p)
    f = x * x * (x + a) - (x + b)
    f1 = x * (3.0 * x + 2.0 * a) - 1.0
    g = y * y * (y + c) - (y + d)
    g1 = y * (3.0 * y + 2.0 * c) - 1.0
    t = 1.0 / (f1 * g1)
    return x - f * g1 * t, y - g * f1 * t


@njit(error_model="numpy")
def polish_from(x: float, u: float, lam: float, s: float) -> float:
    """The same root from a warm start ``x`` (the root at a nearby upsilon).

    Halley steps until one moves x by <= 1e-7 relative (the error after it is below
    rounding: cubic convergence), at most 8; a cold start (:func:`pos_scaled`) otherwise.
    """
    if u == _INF:
        return 1.0 / math.sqrt(lam)
    a = (1.0 + s) * u
    b = s * u
    for _ in range(8):
        f = x * x * (x + a) - (x + b)
        f1 = x * (3.0 * x + 2.0 * a) - 1.0
        f2 = 6.0 * x + 2.0 * a
        dx = 2.0 * f * f1 / (2.0 * f1 * f1 - f * f2)
        x = x - dx
        if abs(dx) <= 1e-7 * x:
            return x
    return pos_scaled(u, lam, s)


@njit(error_model="numpy", inline="always")
def xi_point(nu: float, lam: float, Lam: float) -> float:
    """xi_Lam (roots.xi, method="stable")."""
    s = 1.0 / (lam - 1.0)
    rL = math.sqrt(Lam)
    return rL * pos_scaled(nu / rL, lam, s)


@njit(error_model="numpy", inline="always")
def w_inf_point(lam: float, Lam: float) -> float:
    """w_inf/w0 (relation.w_inf_ratio)."""
    t = 1.0 + (math.sqrt(Lam) - 1.0) / lam
    return Lam / (t * t)


@njit(error_model="numpy", inline="always")
def w_theorem(nu: float, Lam: float, rL: float, s: float, x: float, y: float) -> float:
    """Lam (num/den)^2 from the roots x = xi_1 and y = xi_Lam/sqrt(Lam) (relation._eps_ratio).

    Theorem 1 with numerator and denominator multiplied by x y <= 1 (one division, and
    no term larger than in the printed form).
    """
    xiL = rL * y
    P = x * y
    sr = s * rL
    num = nu * ((1.0 + s) * P + sr) + P * (x + xiL)
    den = nu * ((1.0 + s * Lam) * P + sr) + P * (Lam * x + xiL)
    e = num / den
    return Lam * e * e


@njit(error_model="numpy", inline="always")
def w_from_roots(nu: float, lam: float, Lam: float, rL: float, s: float, xi1: float, y: float) -> float:
    """w/w0 from the roots xi1 and y = xi_Lam/sqrt(Lam) (relation._eps_ratio and w_ratio)."""
    w = w_theorem(nu, Lam, rL, s, xi1, y)
    w = 1.0 if nu == 0.0 else w
    return w_inf_point(lam, Lam) if nu == _INF else w


@njit(error_model="numpy", inline="always")
def w_point(nu: float, lam: float, Lam: float) -> float:
    """w/w0 (relation.w_ratio, method="stable"): both roots by :func:`pos_pair`."""
    s = 1.0 / (lam - 1.0)
    rL = math.sqrt(Lam)
    xi1, y = pos_pair(nu, nu * (1.0 / rL), s, 1.0 / math.sqrt(lam))
    return w_from_roots(nu, lam, Lam, rL, s, xi1, y)


@njit(error_model="numpy", inline="always")
def root_derivatives(x: float, u: float, s: float) -> tuple[float, float]:
    """(dx/dupsilon, dx/ds) of the scaled positive root (gradient._root_derivatives)."""
    a = (1.0 + s) * u
    b = s * u
    one_minus_x2 = (1.0 - x) * (1.0 + x)
    x2 = x * x
    direct = (1.0 + s) * x * x - s
    via_root = x * one_minus_x2 / u
    h_u = direct if ((1.0 + s) * (x2 * x2) >= s) | (u == 0.0) else via_root
    h_x = 2.0 * x * x + a * x + (0.0 if b == 0.0 else b / x)
    h_s = -u * one_minus_x2
    return -h_u / h_x, -h_s / h_x


@njit(error_model="numpy", inline="always")
def gradient_from_roots(
    nu: float, lam: float, Lam: float, s: float, xi1: float, xL: float
) -> tuple[float, float, float]:
    """Gradient of ln w in (ln nu, ln(lam-1), ln Lam) from the roots (gradient.log_gradient).

    The roots are xi1 and xL = xi_Lam/sqrt(Lam).
    """
    rL = math.sqrt(Lam)
    uL = nu / rL
    d1_nu, d1_s = root_derivatives(xi1, nu, s)
    dxL_u, dxL_s = root_derivatives(xL, uL, s)
    xiL = rL * xL
    dL_nu = dxL_u
    dL_s = rL * dxL_s
    dL_Lam = (xL - uL * dxL_u) / (2.0 * rL)
    P = xi1 * xiL
    sL = s * Lam
    q = nu * sL / P
    N = nu * (1.0 + s) + q + xi1 + xiL
    D = nu * (1.0 + sL) + q + Lam * xi1 + xiL
    q_nu = sL / P - q * (d1_nu * xiL + xi1 * dL_nu) / P
    N_nu = (1.0 + s) + q_nu + d1_nu + dL_nu
    D_nu = (1.0 + sL) + q_nu + Lam * d1_nu + dL_nu
    q_s = nu * Lam / P - q * (d1_s * xiL + xi1 * dL_s) / P
    N_s = nu + q_s + d1_s + dL_s
    D_s = nu * Lam + q_s + Lam * d1_s + dL_s
    q_L = nu * s / P - q * (xi1 * dL_Lam) / P
    N_L = q_L + dL_Lam
    D_L = nu * s + q_L + xi1 + dL_Lam
    g_nu = 2.0 * nu * (N_nu / N - D_nu / D)
    g_lam = -2.0 * s * (N_s / N - D_s / D)
    g_Lam = 1.0 + 2.0 * Lam * (N_L / N - D_L / D)
    # the limits, by selection (straight-line code, see pos_scaled)
    t = (rL - 1.0) / lam
    lim_lam = 0.0 if lam == _INF else 2.0 * t / (1.0 + t) * (1.0 - 1.0 / lam)
    lim_Lam = 1.0 - rL / lam / (1.0 + t)
    zero = nu == 0.0
    inf = nu == _INF
    g_nu = 0.0 if zero | inf else g_nu
    g_lam = 0.0 if zero | (s == 0.0) else g_lam
    g_lam = lim_lam if inf else g_lam
    g_Lam = 0.0 if zero else g_Lam
    g_Lam = lim_Lam if inf else g_Lam
    return g_nu, g_lam, g_Lam


@njit(error_model="numpy", inline="always")
def slope_from_roots(nu: float, Lam: float, s: float, xi1: float, xL: float) -> float:
    """Slope d ln w / d ln nu only, for 0 < nu < inf (what the inverse needs).

    The ``g_nu`` of :func:`gradient_from_roots`, same arithmetic.
    """
    rL = math.sqrt(Lam)
    uL = nu / rL
    d1_nu = root_derivatives(xi1, nu, s)[0]
    dL_nu = root_derivatives(xL, uL, s)[0]
    xiL = rL * xL
    P = xi1 * xiL
    sL = s * Lam
    q = nu * sL / P
    N = nu * (1.0 + s) + q + xi1 + xiL
    D = nu * (1.0 + sL) + q + Lam * xi1 + xiL
    q_nu = sL / P - q * (d1_nu * xiL + xi1 * dL_nu) / P
    N_nu = (1.0 + s) + q_nu + d1_nu + dL_nu
    D_nu = (1.0 + sL) + q_nu + Lam * d1_nu + dL_nu
    return 2.0 * nu * (N_nu / N - D_nu / D)


@njit(error_model="numpy", inline="always")
def gradient_point(nu: float, lam: float, Lam: float) -> tuple[float, float, float]:
    s = 1.0 / (lam - 1.0)
    rL = math.sqrt(Lam)
    xi1 = pos_scaled(nu, lam, s)
    xL = rL * pos_scaled(nu / rL, lam, s) / rL
    return gradient_from_roots(nu, lam, Lam, s, xi1, xL)


@njit(error_model="numpy", inline="always")
def _newton_any(r: float, a: float, b: float) -> float:
    f = r * r * (r + a) - (r + b)
    f1 = r * (3.0 * r + 2.0 * a) - 1.0
    return r - (f / f1 if f1 != 0.0 else 0.0)


@njit(error_model="numpy", inline="always")
def roots_point(nu: float, lam: float, Lam: float) -> tuple[float, float, float]:
    """(neg1, neg2, pos) (roots.roots, method="stable")."""
    s = 1.0 / (lam - 1.0)
    rL = math.sqrt(Lam)
    upsilon = nu / rL
    pos = rL * pos_scaled(upsilon, lam, s)
    a = (1.0 + s) * upsilon
    b = s * upsilon
    x = pos / rL
    big_b = a + x
    c = b / x
    disc = big_b * big_b - 4.0 * c
    disc = 0.0 if disc < 0.0 else disc  # NaN stays NaN, as np.maximum(disc, 0)
    r1 = -0.5 * (big_b + math.sqrt(disc))
    r2 = c / r1
    r1 = _newton_any(r1, a, b)
    r2 = 0.0 if b == 0.0 else _newton_any(r2, a, b)
    return rL * r1, rL * r2, pos


@njit(error_model="numpy")
def nu_of_w_point(r: float, lam: float, Lam: float) -> tuple[float, float]:
    """(nu, converged) at w/w0 = r (inverse.nu_of_w and inverse._solve), for r > 0.

    The same safeguarded Newton iteration in t = ln nu on the logit of w; w and its
    log-slope share one root solve per iteration, warm-started from the previous iterate.
    """
    if r != r or lam != lam or Lam != Lam:
        return _NAN, 1.0
    if r <= 1.0:
        return 0.0, 1.0
    top = w_inf_point(lam, Lam)
    if r >= top:
        return _INF, 1.0
    s = 1.0 / (lam - 1.0)
    rL = math.sqrt(Lam)
    top_m1 = top - 1.0
    lo, hi = _T_LO, _T_HI
    t = math.log(2.0 * rL * (math.sqrt(r) - 1.0) / (rL - 1.0))
    t = _T_LO if t < _T_LO else (_T_HI if t > _T_HI else t)
    x1 = -1.0
    xL = -1.0
    t_prev = _INF
    H_prev = _INF
    dH_prev = _NAN  # H' at the previous iterate when it took a Newton step, else NaN
    for _ in range(_MAX_ITER):
        nu = math.exp(t)
        if abs(t - t_prev) <= 0.5:
            x1 = polish_from(x1, nu, lam, s)
            xL = polish_from(xL, nu / rL, lam, s)
        else:
            x1 = pos_scaled(nu, lam, s)
            xL = pos_scaled(nu / rL, lam, s)
        w = w_from_roots(nu, lam, Lam, rL, s, x1, xL)
        if w < r:
            lo = t
        if w > r:
            hi = t
        if abs(w - r) <= _W_TOL * r or hi - lo <= 1e-15 * max(1.0, abs(t)):
            return nu, 1.0
        t_new = _INF
        H = _INF
        dH = _NAN
        if 1.0 < w < top:
            slope = slope_from_roots(nu, Lam, s, x1, xL)
            # H = logit(w) - logit(r), as one log1p: the difference of the two logits'
            # arguments is exactly (w - r)(w_inf - 1) / ((w_inf - w)(r - 1))
            H = math.log1p((w - r) * top_m1 / ((top - w) * (r - 1.0)))
            dH = top_m1 / ((w - 1.0) * (top - w)) * w * slope
            t_new = t - H / dH
        # bisect when Newton leaves the bracket or |H| grew (Newton bouncing across a plateau)
        if not math.isfinite(t_new) or t_new <= lo or t_new >= hi or not abs(H) < H_prev:
            t_new = 0.5 * (lo + hi)
            dH = _NAN
        elif dH_prev == dH_prev:
            # two Newton steps in a row: H'' from the two slopes predicts |H(t_new)| (quadratic
            # convergence), which bounds the relative error of w there; when 10x that estimate
            # is below an ulp (2.2e-16), the next evaluation would only confirm it: accept t_new
            step = t_new - t
            if 5.0 * abs((dH - dH_prev) / (t - t_prev)) * step * step <= 2.2e-16:
                return math.exp(t_new), 1.0
        t_prev = t
        dH_prev = dH
        H_prev = abs(H)
        t = t_new
    return math.exp(t), 0.0


# -- array drivers ----------------------------------------------------------------------------


@njit
def _bdim(p: int, q: int) -> int:
    if p == q or q == 1:
        return p
    if p == 1:
        return q
    return -1


@njit
def _shape(a, b, c):  # type: ignore[no-untyped-def]
    # _bdim(-1, q) is -1 for every q: an incompatible pair stays incompatible
    return _bdim(_bdim(a.shape[0], b.shape[0]), c.shape[0]), _bdim(_bdim(a.shape[1], b.shape[1]), c.shape[1])


@njit
def _row(a, i, buf):  # type: ignore[no-untyped-def]
    """Row i of the broadcast view ``a``, copied into the contiguous ``buf``."""
    ia = min(i, a.shape[0] - 1)
    if a.shape[1] == 1:
        v = a[ia, 0]
        for j in range(buf.size):
            buf[j] = v
    else:
        for j in range(buf.size):
            buf[j] = a[ia, j]


@njit(inline="always")
def _bad(nu: float, lam: float, Lam: float) -> int:
    """1 where (nu, lam, Lam) is outside the model's domain (branch-free, for vector loops)."""
    return (nu < 0.0) | (lam <= 1.0) | (Lam < 1.0) | (Lam == _INF)


# -- one-call drivers: broadcasting, the domain check and the loop in one compiled call -------
#
# Inputs are C-contiguous 2-D arrays that broadcast; a row of an input is either a whole row
# of the output (shape[1] = n1) or one value (shape[1] = 1). Each output row runs one of
# three loops: all three rows whole (contiguous slices, vectorised), lam and Lam one value
# per row (the sampler's shape: walkers x points; the per-row terms computed once), or any
# other mix (a point loop with index selection).

_INC = types.Array(_F8, 2, "C", readonly=True)


@njit(error_model="numpy")
def _w_row_const(nu, lam, Lam, o):  # type: ignore[no-untyped-def]
    """w/w0 at the velocities ``nu`` sharing (lam, Lam): :func:`w_point`, hoisted.

    The per-row terms (s, 1/sqrt(lam), sqrt(Lam), 1/sqrt(Lam), w_inf) are computed once;
    the same bits.
    """
    s = 1.0 / (lam - 1.0)
    lb = 1.0 / math.sqrt(lam)
    rL = math.sqrt(Lam)
    irL = 1.0 / rL
    top = w_inf_point(lam, Lam)
    bad = 0
    for j in range(o.size):
        v = nu[j]
        bad += v < 0.0
        xi1, y = pos_pair(v, v * irL, s, lb)
        w = w_theorem(v, Lam, rL, s, xi1, y)
        w = 1.0 if v == 0.0 else w
        o[j] = top if v == _INF else w
    return bad


@njit(error_model="numpy")
def _w_row(nu, lam, Lam, o):  # type: ignore[no-untyped-def]
    bad = 0
    for j in range(o.size):
        bad += _bad(nu[j], lam[j], Lam[j])
        o[j] = w_point(nu[j], lam[j], Lam[j])
    return bad


@njit(error_model="numpy")
def _w_row_mixed(nu, lam, Lam, o):  # type: ignore[no-untyped-def]
    bad = 0
    cn, cl, cL = nu.size > 1, lam.size > 1, Lam.size > 1
    for j in range(o.size):
        v, la, La = nu[j if cn else 0], lam[j if cl else 0], Lam[j if cL else 0]
        bad += _bad(v, la, La)
        o[j] = w_point(v, la, La)
    return bad


@njit(cache=True, error_model="numpy")
def w_2d(nu, lam, Lam):  # type: ignore[no-untyped-def]
    """w/w0 on the broadcast of three C-contiguous 2-D arrays, and the status (module doc)."""
    n0, n1 = _shape(nu, lam, Lam)
    if n0 < 0 or n1 < 0:
        return np.empty((0, 0)), 4
    out = np.empty((n0, n1))
    whole = nu.shape[1] == n1
    per_row = whole and lam.shape[1] == 1 and Lam.shape[1] == 1 and n1 > 1
    full = whole and lam.shape[1] == n1 and Lam.shape[1] == n1
    bad = 0
    for i in range(n0):
        a, b, c = nu[min(i, nu.shape[0] - 1)], lam[min(i, lam.shape[0] - 1)], Lam[min(i, Lam.shape[0] - 1)]
        if per_row:
            bad += _bad(0.0, b[0], c[0])
            bad += _w_row_const(a, b[0], c[0], out[i])
        elif full:
            bad += _w_row(a, b, c, out[i])
        else:
            bad += _w_row_mixed(a, b, c, out[i])
    return out, 1 if bad else 0


@njit(error_model="numpy")
def _ws_row_const(nu, lam, Lam, o, k):  # type: ignore[no-untyped-def]
    """w/w0 and d ln w/d ln nu at the velocities ``nu`` sharing (lam, Lam), from one root solve.

    w as :func:`_w_row_const` (the same bits); the slope as :func:`slope_from_roots` on the
    same roots (0 at nu = 0 and inf, as :func:`gvfit.model.dlogw_dlognu`).
    """
    s = 1.0 / (lam - 1.0)
    lb = 1.0 / math.sqrt(lam)
    rL = math.sqrt(Lam)
    irL = 1.0 / rL
    top = w_inf_point(lam, Lam)
    bad = 0
    for j in range(o.size):
        v = nu[j]
        bad += v < 0.0
        xi1, y = pos_pair(v, v * irL, s, lb)
        w = w_theorem(v, Lam, rL, s, xi1, y)
        w = 1.0 if v == 0.0 else w
        o[j] = top if v == _INF else w
        g = slope_from_roots(v, Lam, s, xi1, y)
        k[j] = 0.0 if (v == 0.0) | (v == _INF) else g
    return bad


@njit(error_model="numpy")
def _ws_row_mixed(nu, lam, Lam, o, k):  # type: ignore[no-untyped-def]
    bad = 0
    cn, cl, cL = nu.size > 1, lam.size > 1, Lam.size > 1
    for j in range(o.size):
        v, la, La = nu[j if cn else 0], lam[j if cl else 0], Lam[j if cL else 0]
        bad += _bad(v, la, La)
        o[j] = w_point(v, la, La)
        k[j] = gradient_point(v, la, La)[0]
    return bad


@njit(cache=True, error_model="numpy")
def w_slope_2d(nu, lam, Lam):  # type: ignore[no-untyped-def]
    """w/w0 and its log-slope on the broadcast of three 2-D arrays, and the status (module doc).

    Rows sharing one (lam, Lam) (the walkers x points shape) solve each point's roots once for
    both; any other mix takes :func:`w_point` and :func:`gradient_point`.
    """
    n0, n1 = _shape(nu, lam, Lam)
    if n0 < 0 or n1 < 0:
        e = np.empty((0, 0))
        return e, e, 4
    out, k = np.empty((n0, n1)), np.empty((n0, n1))
    per_row = nu.shape[1] == n1 and lam.shape[1] == 1 and Lam.shape[1] == 1 and n1 > 1
    bad = 0
    for i in range(n0):
        a, b, c = nu[min(i, nu.shape[0] - 1)], lam[min(i, lam.shape[0] - 1)], Lam[min(i, Lam.shape[0] - 1)]
        if per_row:
            bad += _bad(0.0, b[0], c[0])
            bad += _ws_row_const(a, b[0], c[0], out[i], k[i])
        else:
            bad += _ws_row_mixed(a, b, c, out[i], k[i])
    return out, k, 1 if bad else 0


@njit(error_model="numpy")
def _g_row_mixed(nu, lam, Lam, o1, o2, o3):  # type: ignore[no-untyped-def]
    bad = 0
    cn, cl, cL = nu.size > 1, lam.size > 1, Lam.size > 1
    for j in range(o1.size):
        v, la, La = nu[j if cn else 0], lam[j if cl else 0], Lam[j if cL else 0]
        bad += _bad(v, la, La)
        o1[j], o2[j], o3[j] = gradient_point(v, la, La)
    return bad


@njit(cache=True, error_model="numpy")
def gradient_2d(nu, lam, Lam):  # type: ignore[no-untyped-def]
    """The three components of :func:`gradient_point` on the broadcast of three 2-D arrays."""
    n0, n1 = _shape(nu, lam, Lam)
    if n0 < 0 or n1 < 0:
        e = np.empty((0, 0))
        return e, e, e, 4
    o1, o2, o3 = np.empty((n0, n1)), np.empty((n0, n1)), np.empty((n0, n1))
    bad = 0
    for i in range(n0):
        a, b, c = nu[min(i, nu.shape[0] - 1)], lam[min(i, lam.shape[0] - 1)], Lam[min(i, Lam.shape[0] - 1)]
        bad += _g_row_mixed(a, b, c, o1[i], o2[i], o3[i])
    return o1, o2, o3, 1 if bad else 0


@njit(error_model="numpy")
def _xi_row_mixed(nu, lam, Lam, o):  # type: ignore[no-untyped-def]
    bad = 0
    cn, cl, cL = nu.size > 1, lam.size > 1, Lam.size > 1
    for j in range(o.size):
        v, la, La = nu[j if cn else 0], lam[j if cl else 0], Lam[j if cL else 0]
        bad += _bad(v, la, La)
        o[j] = xi_point(v, la, La)
    return bad


@njit(cache=True, error_model="numpy")
def xi_2d(nu, lam, Lam):  # type: ignore[no-untyped-def]
    """xi_Lam (:func:`xi_point`) on the broadcast of three 2-D arrays, and the status."""
    n0, n1 = _shape(nu, lam, Lam)
    if n0 < 0 or n1 < 0:
        return np.empty((0, 0)), 4
    out = np.empty((n0, n1))
    bad = 0
    for i in range(n0):
        a, b, c = nu[min(i, nu.shape[0] - 1)], lam[min(i, lam.shape[0] - 1)], Lam[min(i, Lam.shape[0] - 1)]
        bad += _xi_row_mixed(a, b, c, out[i])
    return out, 1 if bad else 0


@njit(error_model="numpy")
def _roots_row_mixed(nu, lam, Lam, o1, o2, o3):  # type: ignore[no-untyped-def]
    bad = 0
    cn, cl, cL = nu.size > 1, lam.size > 1, Lam.size > 1
    for j in range(o1.size):
        v, la, La = nu[j if cn else 0], lam[j if cl else 0], Lam[j if cL else 0]
        bad += _bad(v, la, La)
        o1[j], o2[j], o3[j] = roots_point(v, la, La)
    return bad


@njit(cache=True, error_model="numpy")
def roots_2d(nu, lam, Lam):  # type: ignore[no-untyped-def]
    """(neg1, neg2, pos) (:func:`roots_point`) on the broadcast of three 2-D arrays."""
    n0, n1 = _shape(nu, lam, Lam)
    if n0 < 0 or n1 < 0:
        e = np.empty((0, 0))
        return e, e, e, 4
    o1, o2, o3 = np.empty((n0, n1)), np.empty((n0, n1)), np.empty((n0, n1))
    bad = 0
    for i in range(n0):
        a, b, c = nu[min(i, nu.shape[0] - 1)], lam[min(i, lam.shape[0] - 1)], Lam[min(i, Lam.shape[0] - 1)]
        bad += _roots_row_mixed(a, b, c, o1[i], o2[i], o3[i])
    return o1, o2, o3, 1 if bad else 0


@njit(cache=True, error_model="numpy")
def w_rows(V, V0, lam, Lam):  # type: ignore[no-untyped-def]
    """w/w0 at nu = V[j] / V0[i] with lam[i], Lam[i]: shape (len(V0), len(V)).

    The caller takes the logarithm (numpy's vectorised log is faster than a loop of libm's).
    """
    k = V0.shape[0]
    if lam.shape[0] != k or Lam.shape[0] != k:
        return np.empty((0, 0)), 4
    n = V.shape[0]
    out = np.empty((k, n))
    Vc = np.ascontiguousarray(V)
    nu = np.empty(n)
    bad = 0
    for i in range(k):
        la, La, v0 = lam[i], Lam[i], V0[i]
        if v0 <= 0.0:
            return out, 7
        bad += _bad(0.0, la, La)
        o = out[i]
        for j in range(n):
            nu[j] = Vc[j] / v0
        bad += _w_row_const(nu, la, La, o)
    return out, 1 if bad else 0


@njit(cache=True, error_model="numpy")
def nu_of_w_2d(r, lam, Lam):  # type: ignore[no-untyped-def]
    n0, n1 = _shape(r, lam, Lam)
    if n0 < 0 or n1 < 0:
        return np.empty((0, 0)), 4
    out = np.empty((n0, n1))
    b0, b1, b2 = np.empty(n1), np.empty(n1), np.empty(n1)
    for i in range(n0):
        _row(r, i, b0)
        _row(lam, i, b1)
        _row(Lam, i, b2)
        for j in range(n1):
            if b0[j] <= 0.0:
                return out, 5
            if _bad(1.0, b1[j], b2[j]):
                return out, 1
            nu, ok = nu_of_w_point(b0[j], b1[j], b2[j])
            if ok == 0.0:
                return out, 6
            out[i, j] = nu
    return out, 0


SIGNATURES = {
    "w_2d": types.Tuple((_OUT, _I8))(_INC, _INC, _INC),
    "gradient_2d": types.Tuple((_OUT, _OUT, _OUT, _I8))(_INC, _INC, _INC),
    "w_slope_2d": types.Tuple((_OUT, _OUT, _I8))(_INC, _INC, _INC),
    "xi_2d": types.Tuple((_OUT, _I8))(_INC, _INC, _INC),
    "roots_2d": types.Tuple((_OUT, _OUT, _OUT, _I8))(_INC, _INC, _INC),
    "w_rows": types.Tuple((_OUT, _I8))(_IN1, _IN1, _IN1, _IN1),
    "nu_of_w_2d": types.Tuple((_OUT, _I8))(_IN, _IN, _IN),
}
"""The one signature each array driver is compiled for (:func:`gvfit.model._kernel.get` loads
it from numba's disk cache, or compiles it once, and then disables further compiles: another
argument type is a TypeError, as with a signature given to the decorator)."""
