r"""numba source of the compiled inverse nu(w/w0) (imported only by :mod:`gvfit.model.inverse`).

Design note
-----------
The inverse is solved in the root variable of the cubic, not in ln(nu). On the scaled cubic
``x^3 + (1+s) u x^2 - x - s u = 0`` (:mod:`gvfit.model.roots`) the velocity is an explicit
function of the positive root,

.. math:: u = g(x) = \frac{x (1 - x^2)}{(1+s) x^2 - s}, \qquad x \in (1/\sqrt\lambda, 1],

decreasing from 0 at x = 1 to inf at x = 1/sqrt(lam). Theorem 1 is therefore an explicit
function of either root once the other is known. The curve w(nu) has two branches joined by
the jump plateau: on the slow branch (nu below the plateau's middle nu_m) w moves with xi_1
while xi_Lam/sqrt(Lam) stays near 1; on the fast branch w moves with xi_Lam while xi_1 stays
near 1/sqrt(lam). Each branch is solved in its own root p (p = xi_1 with nu = g(p) on the
slow branch, p = xi_Lam/sqrt(Lam) with nu = sqrt(Lam) g(p) on the fast branch), the other
root by the forward model's start and polish at that nu. In p, W(p) = w/w0 is close to
linear at both ends of each branch (w - 1 ~ nu ~ 1 - p at the threshold, w_plateau - w ~ 1/nu
~ p - 1/sqrt(lam) on the slow side of the plateau, w - w_plateau ~ nu ~ 1 - p on its fast
side and w_inf - w ~ 1/nu ~ p - 1/sqrt(lam) at the top), where Newton in ln(nu) on w creeps
(one unit of ln nu per step on a saturating curve). From a start by linear interpolation
between the branch's end values, Newton steps are taken in the logit of p in its interval,
u = ln((p - 1/sqrt(lam)) / (1 - p)), on the logit of w in (w0, w_inf), where the power laws
at the ends of both intervals are straight lines (w_inf - w ~ (p - 1/sqrt(lam)) at finite
lam but ~ p^2 at lam = inf; w ~ p^-4 on the slow branch at lam = inf). A bracket on p (W is
monotone in p) with bisection in u catches a step that leaves it or does not reduce the
residual (across an inflection). On a seeded sample of the documented domain (2e5 points)
that takes 3.1 model evaluations per point on average besides the branch test, at most
13; a Newton step below 1e-8 in u is taken as the last (its error, ~ its square, is below rounding).

Vectorised sweeps (:func:`solve_many`): the model evaluations of all open points run in one
loop of selections only (both branches' formulas computed, one kept), which the compiler
vectorises; the step bookkeeping is scalar, and the open points are compacted whenever a
quarter of them have converged. The driver hands the points to :func:`solve_many` in blocks of
``_CHUNK`` (2048), so that the work arrays stay in the cache over the sweeps and come from the
allocator's free lists (on 2e5 points in one block, streaming ~30 MB per sweep and faulting
in fresh pages took about a sixth of the time).
What is still open after the sweeps goes to the scalar :func:`solve_point` (the same
iteration).

Conditioning and the branch test. nu = g(p) from a p with relative error eps has relative
error eps |d ln g / d ln p|: about eps (1/sqrt(lam)) / (p - 1/sqrt(lam)) when the root is near
its lower end and eps / (1 - p) near 1 (``g`` is written as
``p (1-p)(1+p) / (p^2 - s (1-p)(1+p))``, 1 - p exact by Sterbenz, so nothing else cancels).
The branch switches where the two roots are equally far from their ends, xi_1 - 1/sqrt(lam)
= (1 - xi_Lam/sqrt(Lam)) / sqrt(lam); from the roots' asymptotes (xi_1 - 1/sqrt(lam) ~
(1 - 1/lam)^2 / (2 nu), 1 - xi_Lam/sqrt(Lam) ~ nu / (2 sqrt(Lam))) that is at
nu_m = (1 - 1/lam) (min(lam, Lam) Lam)^(1/4) (the min keeps nu_m finite at lam = inf, where
either root is well conditioned up to sqrt(Lam)). w(nu_m) is evaluated once per point: r
below it is solved on the slow branch, above it on the fast one. Each root then stays well
away from the end where it would lose digits that the data do not lose (near nu -> 0 and
nu -> inf both problems are equally ill-conditioned). Measured: the round trip
w(nu_of_w(r)) = r holds to <= 3.1e-15 on 1.9e5 points of the documented domain.

Converged when |w - r| <= 4 ulp of r, or when the bracket on p has closed to 4 ulp of p.
``error_model="numpy"``; the driver takes 2-D views of any strides (read-only allowed) that
broadcast, and returns ``(out, status)``: 0 ok, 1 lam or Lam outside the domain, 4 shapes
do not broadcast, 5 some w/w0 <= 0, 6 no convergence (as :mod:`gvfit.model._numba_kernels`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, types

_F8 = types.float64
_I8 = types.int64
_IN = types.Array(_F8, 2, "A", readonly=True)
_OUT = types.Array(_F8, 2, "C")

_INF = math.inf
_NAN = math.nan
_EPS = 2.220446049250313e-16
_W_TOL = 4.0 * _EPS  # |w - r| <= 4 ulp of r: converged
_MAX_ITER = 200


@njit(error_model="numpy", inline="always")
def _pos(u: float, s: float, lb: float) -> float:
    """Scaled positive root at upsilon = u (roots._pos_stable: the same start and polish).

    A copy of ``_numba_kernels.pos_lb`` (numba's disk cache of this module would not see a
    change to the other module's source).
    """
    a = (1.0 + s) * u
    b = s * u
    N = 2.0 + a
    D = 2.0 + a * N
    kv = N >= lb * D
    big = a > 1e20
    num = (1.0 if big else N * D) if kv else 1.0
    den = (a * (1.0 + a * lb) if big else (a * D + N) * (N + lb * D)) if kv else 2.0 * (a + lb)
    x = lb + (1.0 - lb * lb) * (num / den)
    for _ in range(2):
        h = 3.0 * x + a
        f = x * x * (x + a) - (x + b)
        q = 1.0 / (x * (h + a) - 1.0)
        r = f * q
        x = x - r * (1.0 + r * h * q)
    f = x * x * (x + a) - (x + b)
    x = x - f / (x * (3.0 * x + 2.0 * a) - 1.0)
    return 1.0 if u == 0.0 else x


@njit(error_model="numpy", inline="always")
def _w(nu: float, Lam: float, rL: float, s: float, x: float, y: float) -> float:
    """Theorem 1 from the scaled roots x = xi_1 and y = xi_Lam/sqrt(Lam) (relation._eps_ratio)."""
    xiL = rL * y
    P = x * y
    sr = s * rL
    num = nu * ((1.0 + s) * P + sr) + P * (x + xiL)
    den = nu * ((1.0 + s * Lam) * P + sr) + P * (Lam * x + xiL)
    e = num / den
    return Lam * e * e


@njit(error_model="numpy", inline="always")
def _g(p: float, s: float, lb: float) -> tuple[float, float]:
    """(g(p), dg/dp): the scaled velocity at which p is the positive root (module doc).

    Within a few ulp of the lower bound ``lb = 1/sqrt(lam)`` rounding can make the
    denominator p^2 - s (1 - p^2) = (1 + s)(p^2 - lb^2) <= 0; there it is taken as
    (1 + s)(p - lb)(p + lb), which is > 0 for every p > lb (p - lb is exact there).
    """
    one_m = 1.0 - p
    q = one_m * (1.0 + p)
    num = p * q
    den = p * p - s * q
    if not den > 0.0:
        den = (1.0 + s) * (p - lb) * (p + lb)
    return num / den, ((1.0 - 3.0 * p * p) * den - num * (2.0 * (1.0 + s) * p)) / (den * den)


@njit(error_model="numpy", inline="always")
def _w_and_slope(
    p: float, fast: bool, Lam: float, rL: float, s: float, lb: float, top: float
) -> tuple[float, float, float]:
    """(nu, W, dW/dp) on the branch's root variable p (module doc).

    Where rounding puts p at or below the root's lower bound (g's denominator <= 0), the
    point is at the top: (inf, w_inf/w0, NaN); the caller bisects.
    """
    a = 1.0 + s
    gp, dgp = _g(p, s, lb)
    if not gp > 0.0:
        return _INF, top, _NAN
    if fast:
        nu = rL * gp
        dnu = rL * dgp
        y = p
        x = _pos(nu, s, lb)
        # dx/dnu on the Lam = 1 root: -(a x^2 - s) / g_x, with nu (a x^2 - s) = x (1 - x^2)
        dx = -x * (1.0 - x) * (1.0 + x) / (nu * (x * (3.0 * x + 2.0 * a * nu) - 1.0)) * dnu
        dy = 1.0
    else:
        nu = gp
        dnu = dgp
        x = p
        u = nu / rL
        y = _pos(u, s, lb)
        dx = 1.0
        dy = -(a * y * y - s) / (rL * (y * (3.0 * y + 2.0 * a * u) - 1.0)) * dnu
    xiL = rL * y
    q = s * Lam / (x * xiL)
    N = nu * (a + q) + x + xiL
    D = nu * ((1.0 + s * Lam) + q) + Lam * x + xiL
    e = N / D
    w = Lam * e * e
    # d ln(N/D)/dp = (N' D - N D') / (N D), expanded so that the nu nu' terms of N' D and
    # N D' cancel exactly (near the top they are 1/nu^2 larger than the difference):
    # N' D - N D' = (Lam - 1) T with q' = dq/dp
    dq = -q * (dx / x + dy / y)
    T = (
        dnu * (x + s * rL * (1.0 - y) * (1.0 + y) / y)
        + nu * dq * (nu * s + x)
        + nu * (s * rL * dy - (1.0 + q) * dx)
        + rL * (x * dy - y * dx)
    )
    return nu, w, 2.0 * w * (Lam - 1.0) * T / (N * D)


@njit(error_model="numpy", inline="always")
def _eval(p: float, fast: bool, Lam: float, rL: float, s: float, lb: float, top: float) -> tuple[float, float, float]:
    """:func:`_w_and_slope` written with selections only, so that a loop over points vectorises.

    Both branches' formulas are computed and one is selected (same arithmetic as
    :func:`_w_and_slope` on the selected one).
    """
    a = 1.0 + s
    one_m = 1.0 - p
    qq = one_m * (1.0 + p)
    gnum = p * qq
    den = p * p - s * qq
    den = den if den > 0.0 else (1.0 + s) * (p - lb) * (p + lb)
    gp = gnum / den
    dgp = ((1.0 - 3.0 * p * p) * den - gnum * (2.0 * (1.0 + s) * p)) / (den * den)
    sc = rL if fast else 1.0
    nu = sc * gp
    dnu = sc * dgp
    u = nu / rL
    z = _pos(nu if fast else u, s, lb)
    dz_fast = -z * (1.0 - z) * (1.0 + z) / (nu * (z * (3.0 * z + 2.0 * a * nu) - 1.0)) * dnu
    dz_slow = -(a * z * z - s) / (rL * (z * (3.0 * z + 2.0 * a * u) - 1.0)) * dnu
    x = z if fast else p
    y = p if fast else z
    dx = dz_fast if fast else 1.0
    dy = 1.0 if fast else dz_slow
    xiL = rL * y
    q = s * Lam / (x * xiL)
    N = nu * (a + q) + x + xiL
    D = nu * ((1.0 + s * Lam) + q) + Lam * x + xiL
    e = N / D
    w = Lam * e * e
    dq = -q * (dx / x + dy / y)
    T = (
        dnu * (x + s * rL * (1.0 - y) * (1.0 + y) / y)
        + nu * dq * (nu * s + x)
        + nu * (s * rL * dy - (1.0 + q) * dx)
        + rL * (x * dy - y * dx)
    )
    dw = 2.0 * w * (Lam - 1.0) * T / (N * D)
    ok = gp > 0.0
    return (nu if ok else _INF), (w if ok else top), (dw if ok else _NAN)


@njit(error_model="numpy")
def nu_point(r: float, lam: float, Lam: float) -> tuple[float, float]:
    """(nu, converged) at w/w0 = r, for r > 0 and lam, Lam in the domain or NaN."""
    nu, ok, _ = solve_point(r, lam, Lam)
    return nu, ok


@njit(error_model="numpy")
def solve_point(r: float, lam: float, Lam: float) -> tuple[float, float, int]:
    """(nu, converged, model evaluations after the branch test) at w/w0 = r."""
    if r != r or lam != lam or Lam != Lam:
        return _NAN, 1.0, 0
    if r <= 1.0:
        return 0.0, 1.0, 0
    rL = math.sqrt(Lam)
    tt = 1.0 + (rL - 1.0) / lam
    top = Lam / (tt * tt)
    if r >= top:
        return _INF, 1.0, 0
    s = 1.0 / (lam - 1.0)
    lb = 1.0 / math.sqrt(lam)
    # the middle of the jump plateau decides the branch
    nu_m = (1.0 - 1.0 / lam) * math.sqrt(math.sqrt(min(lam, Lam) * Lam))
    x_m = _pos(nu_m, s, lb)
    y_m = _pos(nu_m / rL, s, lb)
    w_m = _w(nu_m, Lam, rL, s, x_m, y_m)
    fast = r > w_m
    top_m1 = top - 1.0
    if fast:
        # W(lb) = top, W(y_m) = w_m
        lo, hi = lb, y_m
        p = lb + (y_m - lb) * ((top - r) / (top - w_m))
    else:
        # W(x_m) = w_m, W(1) = 1
        lo, hi = x_m, 1.0
        p = 1.0 - (1.0 - x_m) * ((r - 1.0) / (w_m - 1.0))
    if not lo < p < hi:
        p = 0.5 * (lo + hi)
    best, best_diff = _NAN, _INF  # the finite iterate closest to r
    G_prev = _INF
    for it in range(1, _MAX_ITER + 1):
        nu, w, dw = _w_and_slope(p, fast, Lam, rL, s, lb, top)
        diff = w - r
        if abs(diff) <= _W_TOL * r:
            return nu, 1.0, it
        if abs(diff) < best_diff and nu < _INF:
            best, best_diff = nu, abs(diff)
        # W decreases in p: W(lo) > r > W(hi)
        if diff > 0.0:
            lo = p
        else:
            hi = p
        if hi - lo <= 4.0 * _EPS * hi:
            return best, 1.0 if best == best else 0.0, it
        # Newton in the logit of the root in its interval, u = ln((p - lb) / (1 - p)), on
        # the logit of w in (1, w_inf): power laws at either end of either interval are
        # straight lines there (w_inf - w ~ (p - lb) at finite lam, ~ p^2 at lam = inf;
        # w - 1 ~ 1 - p; w ~ p^-4 on the slow branch at lam = inf)
        a = p - lb
        b = 1.0 - p
        # logit(w) - logit(r), as one log1p (the difference of the two logits' arguments)
        G = math.log1p(diff * top_m1 / ((top - w) * (r - 1.0)))
        dGp = dw * top_m1 / ((w - 1.0) * (top - w))
        ea = a * math.exp(-G * (1.0 - lb) / (a * b * dGp))
        scale = (1.0 - lb) / (ea + b)
        a_new = ea * scale
        b_new = b * scale
        p_new = lb + a_new if a_new < b_new else 1.0 - b_new
        if abs(p_new - p) <= 4.0 * _EPS * p:
            # the correction is at the rounding level of p: W cannot get closer
            return nu, 1.0, it
        if not (lo < p_new < hi and abs(G) < G_prev):
            # Newton left the bracket or |G| grew (bouncing across an inflection): bisect
            # in u where both ends are inside the open interval, else in p
            if lo > lb and hi < 1.0:
                R = math.sqrt((lo - lb) / (1.0 - lo) * ((hi - lb) / (1.0 - hi)))
                p_new = lb + (1.0 - lb) * R / (1.0 + R)
                if not lo < p_new < hi:
                    p_new = 0.5 * (lo + hi)
            else:
                p_new = 0.5 * (lo + hi)
        G_prev = abs(G)
        p = p_new
    return best, 0.0, _MAX_ITER


_ACCEPT = 1e-8  # |Newton step in u| below which the step is taken as the last one
_SWEEPS = 40  # vectorised sweeps before the scalar solver takes the points still open
# points per call of solve_many: its 17 work arrays (~280 kB) stay in the L2 cache across the
# sweeps, and are small enough to come from the allocator's free lists, not fresh pages
_CHUNK = 2048


@njit(error_model="numpy", inline="always")
def _step(
    p: float, nu: float, w: float, dw: float, r: float, lb: float, top: float, lo: float, hi: float, G_prev: float
) -> tuple[float, float, float, float, int]:
    """One safeguarded step of :func:`solve_point`: (p, lo, hi, |G|, state).

    state 0: open; 1: converged at ``nu``; 2: bracket closed (the caller takes the best
    iterate); 3: converged at the returned p (a Newton step below ``_ACCEPT``).
    """
    diff = w - r
    if abs(diff) <= _W_TOL * r:
        return p, lo, hi, G_prev, 1
    if diff > 0.0:
        lo = p
    else:
        hi = p
    if hi - lo <= 4.0 * _EPS * hi:
        return p, lo, hi, G_prev, 2
    a = p - lb
    b = 1.0 - p
    top_m1 = top - 1.0
    z = diff * top_m1 / ((top - w) * (r - 1.0))
    # log1p and exp by their series where the step is small (the common case near the
    # root: no library call; truncation error z^5/5, du^5/120 < 1e-16 relative)
    G = z * (1.0 - z * (0.5 - z * (1.0 / 3.0 - 0.25 * z))) if abs(z) <= 1e-3 else math.log1p(z)
    dGp = dw * top_m1 / ((w - 1.0) * (top - w))
    du = -G * (1.0 - lb) / (a * b * dGp)
    ea = a * (1.0 + du * (1.0 + du * (0.5 + du * (1.0 / 6.0 + du / 24.0))) if abs(du) <= 1e-3 else math.exp(du))
    scale = (1.0 - lb) / (ea + b)
    a_new = ea * scale
    b_new = b * scale
    p_new = lb + a_new if a_new < b_new else 1.0 - b_new
    if abs(p_new - p) <= 4.0 * _EPS * p:
        return p, lo, hi, G_prev, 1
    newton = lo < p_new < hi and abs(G) < G_prev
    if newton and abs(du) <= _ACCEPT:
        # quadratic convergence: after a step this small the error in G is ~du^2, below
        # rounding; the confirming evaluation is skipped
        return p_new, lo, hi, abs(G), 3
    if not newton:
        if lo > lb and hi < 1.0:
            R = math.sqrt((lo - lb) / (1.0 - lo) * ((hi - lb) / (1.0 - hi)))
            p_new = lb + (1.0 - lb) * R / (1.0 + R)
            if not lo < p_new < hi:
                p_new = 0.5 * (lo + hi)
        else:
            p_new = 0.5 * (lo + hi)
    return p_new, lo, hi, abs(G), 0


@njit(error_model="numpy")
def solve_many(r, lam, Lam, out):  # type: ignore[no-untyped-def]
    """Solve for nu at w/w0 = r[i], 1-d arrays (lam, Lam in the domain or NaN, r > 0), into ``out``.

    The same iteration as :func:`solve_point`, organised in sweeps over the points still
    open so that the model evaluations (the costly part: two cubic roots, Theorem 1 and its
    derivative) run in a loop that the compiler vectorises; the bookkeeping of each step
    is a scalar loop. Points still open after ``_SWEEPS`` sweeps, or whose bracket closed
    with no finite iterate, are solved by :func:`solve_point`. Returns 0, or 6 when some
    point did not converge.
    """
    n = r.size
    idx = np.empty(n, np.int64)
    # dense state of the open points, filled while the ends are sorted out
    R, S, LB, RL, TOP, LA = np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    P, LO, HI, GP = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    FAST = np.empty(n, np.bool_)
    OPEN = np.empty(n, np.bool_)
    BEST, BDIFF = np.empty(n), np.empty(n)
    NU, W, DW = np.empty(n), np.empty(n), np.empty(n)
    m = 0
    for i in range(n):
        rv, la, La = r[i], lam[i], Lam[i]
        rL = math.sqrt(La)
        tt = 1.0 + (rL - 1.0) / la
        top = La / (tt * tt)
        if rv != rv or la != la or La != La:
            out[i] = _NAN
        elif rv <= 1.0:
            out[i] = 0.0
        elif rv >= top:
            out[i] = _INF
        else:
            idx[m] = i
            R[m], LA[m], RL[m], TOP[m] = rv, La, rL, top
            S[m] = la
            m += 1
    for j in range(m):  # vectorised
        la, La = S[j], LA[j]
        S[j] = 1.0 / (la - 1.0)
        LB[j] = 1.0 / math.sqrt(la)
        NU[j] = (1.0 - 1.0 / la) * math.sqrt(math.sqrt(min(la, La) * La))
    # the branch test at the middle of the plateau (vectorised)
    for j in range(m):
        nu_m, s, lb, rL, La = NU[j], S[j], LB[j], RL[j], LA[j]
        x_m = _pos(nu_m, s, lb)
        y_m = _pos(nu_m / rL, s, lb)
        W[j] = _w(nu_m, La, rL, s, x_m, y_m)
        LO[j] = x_m
        HI[j] = y_m
    for j in range(m):
        rv, lb, top, w_m, x_m, y_m = R[j], LB[j], TOP[j], W[j], LO[j], HI[j]
        fast = rv > w_m
        FAST[j] = fast
        if fast:
            lo, hi = lb, y_m
            p = lb + (y_m - lb) * ((top - rv) / (top - w_m))
        else:
            lo, hi = x_m, 1.0
            p = 1.0 - (1.0 - x_m) * ((rv - 1.0) / (w_m - 1.0))
        if not lo < p < hi:
            p = 0.5 * (lo + hi)
        P[j], LO[j], HI[j], GP[j] = p, lo, hi, _INF
        BEST[j], BDIFF[j] = _NAN, _INF
        OPEN[j] = True
    for _ in range(_SWEEPS):
        if m == 0:
            break
        for j in range(m):  # the model at every point of the block (vectorised)
            NU[j], W[j], DW[j] = _eval(P[j], FAST[j], LA[j], RL[j], S[j], LB[j], TOP[j])
        k = 0
        for j in range(m):  # the steps
            if not OPEN[j]:
                continue
            nu, w = NU[j], W[j]
            diff = abs(w - R[j])
            if diff < BDIFF[j] and nu < _INF:
                BEST[j], BDIFF[j] = nu, diff
            p, lo, hi, g, state = _step(P[j], nu, w, DW[j], R[j], LB[j], TOP[j], LO[j], HI[j], GP[j])
            P[j], LO[j], HI[j], GP[j] = p, lo, hi, g
            if state == 1:
                out[idx[j]] = nu
            elif state == 3:
                out[idx[j]] = _g(p, S[j], LB[j])[0] * (RL[j] if FAST[j] else 1.0)
            elif state == 2 and BEST[j] == BEST[j]:
                out[idx[j]] = BEST[j]
            else:
                k += 1
                continue
            OPEN[j] = False
        if 4 * k < 3 * m:
            # compact the open points once a quarter of the block has converged
            k = 0
            for j in range(m):
                if OPEN[j]:
                    idx[k] = idx[j]
                    R[k], S[k], LB[k], RL[k], TOP[k], LA[k] = R[j], S[j], LB[j], RL[j], TOP[j], LA[j]
                    P[k], LO[k], HI[k], GP[k], FAST[k] = P[j], LO[j], HI[j], GP[j], FAST[j]
                    BEST[k], BDIFF[k], OPEN[k] = BEST[j], BDIFF[j], True
                    k += 1
            m = k
        elif k == 0:
            m = 0
    code = 0
    for j in range(m):
        if not OPEN[j]:
            continue
        i = idx[j]
        nu, ok, _ = solve_point(r[i], lam[i], Lam[i])
        out[i] = nu
        if ok == 0.0:
            code = 6
    return code


@njit
def _bdim(p: int, q: int) -> int:
    if p == q or q == 1:
        return p
    if p == 1:
        return q
    return -1


@njit(types.Tuple((_OUT, _I8))(_IN, _IN, _IN), cache=True, error_model="numpy")
def nu_of_w_2d(r, lam, Lam):  # type: ignore[no-untyped-def]
    """Velocities nu at w/w0 = r on the broadcast of three 2-D arrays, and the status (module doc)."""
    n0 = _bdim(_bdim(r.shape[0], lam.shape[0]), Lam.shape[0])
    n1 = _bdim(_bdim(r.shape[1], lam.shape[1]), Lam.shape[1])
    if n0 < 0 or n1 < 0:
        return np.empty((0, 0)), 4
    n = n0 * n1
    rf, lf, Lf = np.empty(n), np.empty(n), np.empty(n)
    for i in range(n0):
        ir, il, iL = min(i, r.shape[0] - 1), min(i, lam.shape[0] - 1), min(i, Lam.shape[0] - 1)
        for j in range(n1):
            rv = r[ir, min(j, r.shape[1] - 1)]
            la = lam[il, min(j, lam.shape[1] - 1)]
            La = Lam[iL, min(j, Lam.shape[1] - 1)]
            if rv <= 0.0:
                return np.empty((n0, n1)), 5
            if (la <= 1.0) | (La < 1.0) | (La == _INF):
                return np.empty((n0, n1)), 1
            k = i * n1 + j
            rf[k], lf[k], Lf[k] = rv, la, La
    out = np.empty(n)
    code = 0
    for c0 in range(0, n, _CHUNK):  # blocks whose state stays in the cache
        c1 = min(c0 + _CHUNK, n)
        c = solve_many(rf[c0:c1], lf[c0:c1], Lf[c0:c1], out[c0:c1])
        code = c if c else code
    return out.reshape((n0, n1)), code
