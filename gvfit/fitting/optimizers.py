"""The two optimisers of a single-file fit, in numpy: bounded least squares and Nelder-Mead.

Both are ports of scipy's (BSD-3-Clause) implementations, step for step, on dense arrays:

* :func:`least_squares_trf` is ``scipy.optimize.least_squares(method="trf",
  tr_solver="exact", x_scale="jac", loss="linear")``: the trust-region-reflective algorithm
  of Branch, Coleman and Li (1999) with Coleman-Li scaling, reflective and gradient steps
  at the bounds, Moré's Levenberg-Marquardt solution of each trust-region problem from one
  SVD of the augmented Jacobian, and scipy's termination tests and messages;
* :func:`nelder_mead` is ``scipy.optimize.minimize(method="Nelder-Mead")`` without bounds
  (standard coefficients, scipy's initial simplex and xatol/fatol test).

Why not call scipy: one fit solves a few dozen problems of 3-7 coordinates and 30-1000
residuals. At that size scipy's wrappers (argument checks, the cached vector-function
object, the callback machinery) cost more per iteration than the residuals and the analytic
Jacobian, and importing ``scipy.optimize`` with ``scipy.special`` costs ~0.4 s of every
``gvfit fit`` (scipy's array-API layer imports numpy's f2py and testing modules). The
iterates are scipy's (tested against it on the fit's objectives in
``tests/fitting/test_optimizers.py``); a residual that is not finite is left to the
caller's function, which raises (lmfit's ``nan_policy="raise"``).
"""

from __future__ import annotations

from collections.abc import Callable, Generator
from dataclasses import dataclass
from math import copysign

import numpy as np

from gvfit._types import Array

EPS = float(np.finfo(float).eps)

TERMINATION_MESSAGES = {
    0: "The maximum number of function evaluations is exceeded.",
    1: "`gtol` termination condition is satisfied.",
    2: "`ftol` termination condition is satisfied.",
    3: "`xtol` termination condition is satisfied.",
    4: "Both `ftol` and `xtol` termination conditions are satisfied.",
}
"""scipy's messages for each status of the least squares."""


@dataclass(frozen=True)
class LeastSquaresResult:
    """Outcome of :func:`least_squares_trf` (the fields of scipy's ``OptimizeResult`` used here).

    Attributes
    ----------
    x : Array
        The solution.
    cost : float
        Half the sum of squared residuals at ``x`` (scipy's cost).
    fun : Array
        Residuals at ``x``.
    status : int
        0 the cap on evaluations, 1 gtol, 2 ftol, 3 xtol, 4 ftol and xtol.
    nfev : int
        Residual evaluations.
    njev : int
        Jacobian evaluations.
    """

    x: Array
    cost: float
    fun: Array
    status: int
    nfev: int
    njev: int

    @property
    def success(self) -> bool:
        """Whether a tolerance test ended the run."""
        return self.status > 0

    @property
    def message(self) -> str:
        """Scipy's message for the status."""
        return TERMINATION_MESSAGES[self.status]


def _norm(x: Array) -> float:
    return float(np.sqrt(np.dot(x, x)))  # numpy.linalg.norm's arithmetic for a real vector


def _active(x: Array, lb: Array, ub: Array, rtol: float) -> Array:
    active = np.zeros_like(x, dtype=int)
    if rtol == 0:
        active[x <= lb] = -1
        active[x >= ub] = 1
        return active
    lower_dist, upper_dist = x - lb, ub - x
    lower_threshold = rtol * np.maximum(1, np.abs(lb))
    upper_threshold = rtol * np.maximum(1, np.abs(ub))
    active[np.isfinite(lb) & (lower_dist <= np.minimum(upper_dist, lower_threshold))] = -1
    active[np.isfinite(ub) & (upper_dist <= np.minimum(lower_dist, upper_threshold))] = 1
    return active


def _strictly_feasible(x: Array, lb: Array, ub: Array, rstep: float = 1e-10) -> Array:
    x_new = x.copy()
    active = _active(x, lb, ub, rstep)
    lower, upper = active == -1, active == 1
    if rstep == 0:
        x_new[lower] = np.nextafter(lb[lower], ub[lower])
        x_new[upper] = np.nextafter(ub[upper], lb[upper])
    else:
        x_new[lower] = lb[lower] + rstep * np.maximum(1, np.abs(lb[lower]))
        x_new[upper] = ub[upper] - rstep * np.maximum(1, np.abs(ub[upper]))
    tight = (x_new < lb) | (x_new > ub)
    x_new[tight] = 0.5 * (lb[tight] + ub[tight])
    return x_new


def _cl_scaling(x: Array, g: Array, lb: Array, ub: Array) -> tuple[Array, Array]:
    """Coleman-Li scaling vector v and its derivative dv."""
    v, dv = np.ones_like(x), np.zeros_like(x)
    mask = (g < 0) & np.isfinite(ub)
    v[mask], dv[mask] = ub[mask] - x[mask], -1
    mask = (g > 0) & np.isfinite(lb)
    v[mask], dv[mask] = x[mask] - lb[mask], 1
    return v, dv


def _solve_tr(n: int, m: int, uf: Array, s: Array, V: Array, delta: float, alpha: float) -> tuple[Array, float]:
    """Moré's solution of the trust-region problem from the SVD (scipy's solve_lsq_trust_region)."""

    def phi_and_derivative(alpha: float) -> tuple[float, float]:
        denom = s**2 + alpha
        p_norm = _norm(suf / denom)
        return p_norm - delta, -float(np.sum(suf**2 / denom**3)) / p_norm

    suf = s * uf
    full_rank = bool(s[-1] > EPS * m * s[0]) if m >= n else False
    if full_rank:
        p = -V.dot(uf / s)
        if _norm(p) <= delta:
            return p, 0.0
    alpha_upper = _norm(suf) / delta
    if full_rank:
        phi, phi_prime = phi_and_derivative(0.0)
        alpha_lower = -phi / phi_prime
    else:
        alpha_lower = 0.0
    if not full_rank and alpha == 0:
        alpha = max(0.001 * alpha_upper, (alpha_lower * alpha_upper) ** 0.5)
    for _ in range(10):
        if alpha < alpha_lower or alpha > alpha_upper:
            alpha = max(0.001 * alpha_upper, (alpha_lower * alpha_upper) ** 0.5)
        phi, phi_prime = phi_and_derivative(alpha)
        if phi < 0:
            alpha_upper = alpha
        ratio = phi / phi_prime
        alpha_lower = max(alpha_lower, alpha - ratio)
        alpha -= (phi + delta) * ratio / delta
        if np.abs(phi) < 0.01 * delta:
            break
    p = -V.dot(suf / (s**2 + alpha))
    p *= delta / _norm(p)
    return p, alpha


def _quadratic(J: Array, g: Array, s: Array, diag: Array) -> float:
    """0.5 s^T (J^T J + diag) s + g^T s."""
    Js = J.dot(s)
    q = np.dot(Js, Js) + np.dot(s * diag, s)
    return float(0.5 * q + np.dot(s, g))


def _quadratic_1d(J: Array, g: Array, s: Array, diag: Array, s0: Array | None = None) -> tuple[float, float, float]:
    v = J.dot(s)
    a = (np.dot(v, v) + np.dot(s * diag, s)) * 0.5
    b = np.dot(g, s)
    c = 0.0
    if s0 is not None:
        u = J.dot(s0)
        b += np.dot(u, v)
        c = 0.5 * np.dot(u, u) + np.dot(g, s0)
        b += np.dot(s0 * diag, s)
        c += 0.5 * np.dot(s0 * diag, s0)
    return float(a), float(b), float(c)


def _min_quadratic_1d(a: float, b: float, lb: float, ub: float, c: float = 0.0) -> tuple[float, float]:
    t = [lb, ub]
    if a != 0:
        extremum = -0.5 * b / a
        if lb < extremum < ub:
            t.append(extremum)
    ta = np.asarray(t)
    y = ta * (a * ta + b) + c
    i = int(np.argmin(y))
    return float(ta[i]), float(y[i])


def _step_to_bound(x: Array, s: Array, lb: Array, ub: Array) -> tuple[float, Array]:
    nz = np.nonzero(s)
    steps = np.full_like(x, np.inf)
    with np.errstate(over="ignore"):
        steps[nz] = np.maximum((lb - x)[nz] / s[nz], (ub - x)[nz] / s[nz])
    min_step = float(np.min(steps))
    return min_step, np.equal(steps, min_step) * np.sign(s).astype(int)


def _intersect_tr(x: Array, s: Array, delta: float) -> tuple[float, float]:
    a = np.dot(s, s)
    if a == 0:
        raise ValueError("`s` is zero.")
    b = np.dot(x, s)
    c = np.dot(x, x) - delta**2
    if c > 0:
        raise ValueError("`x` is not within the trust region.")
    d = np.sqrt(b * b - a * c)
    q = -(b + copysign(d, b))
    t1, t2 = q / a, c / q
    return (t1, t2) if t1 < t2 else (t2, t1)


def _select_step(
    x: Array,
    J_h: Array,
    diag_h: Array,
    g_h: Array,
    p: Array,
    p_h: Array,
    d: Array,
    delta: float,
    lb: Array,
    ub: Array,
    theta: float,
) -> tuple[Array, Array, float]:
    """The best of the trust-region, reflected and gradient steps (scipy's select_step)."""
    if np.all((x + p >= lb) & (x + p <= ub)):
        return p, p_h, -_quadratic(J_h, g_h, p_h, diag_h)
    p_stride, hits = _step_to_bound(x, p, lb, ub)
    r_h = np.copy(p_h)
    r_h[hits.astype(bool)] *= -1
    r = d * r_h
    p = p * p_stride
    p_h = p_h * p_stride
    x_on_bound = x + p
    _, to_tr = _intersect_tr(p_h, r_h, delta)
    to_bound, _ = _step_to_bound(x_on_bound, r, lb, ub)
    r_stride = min(to_bound, to_tr)
    if r_stride > 0:
        r_stride_l = (1 - theta) * p_stride / r_stride
        r_stride_u = theta * to_bound if r_stride == to_bound else to_tr
    else:
        r_stride_l, r_stride_u = 0.0, -1.0
    if r_stride_l <= r_stride_u:
        a, b, c = _quadratic_1d(J_h, g_h, r_h, diag_h, s0=p_h)
        r_stride, r_value = _min_quadratic_1d(a, b, r_stride_l, r_stride_u, c=c)
        r_h *= r_stride
        r_h += p_h
        r = r_h * d
    else:
        r_value = np.inf
    p *= theta
    p_h *= theta
    p_value = _quadratic(J_h, g_h, p_h, diag_h)
    ag_h = -g_h
    ag = d * ag_h
    to_tr = delta / _norm(ag_h)
    to_bound, _ = _step_to_bound(x, ag, lb, ub)
    ag_stride = theta * to_bound if to_bound < to_tr else to_tr
    a, b, _ = _quadratic_1d(J_h, g_h, ag_h, diag_h)
    ag_stride, ag_value = _min_quadratic_1d(a, b, 0, ag_stride)
    ag_h *= ag_stride
    ag *= ag_stride
    if p_value < r_value and p_value < ag_value:
        return p, p_h, -p_value
    if r_value < p_value and r_value < ag_value:
        return r, r_h, -r_value
    return ag, ag_h, -ag_value


def least_squares_trf(
    fun: Callable[[Array], Array],
    jac: Callable[[Array], Array],
    x0: Array,
    lower: Array,
    upper: Array,
    ftol: float = 1e-8,
    xtol: float = 1e-8,
    gtol: float = 1e-8,
    max_nfev: int | None = None,
) -> LeastSquaresResult:
    """Minimise 0.5 sum fun(x)^2 in the box [lower, upper] from x0 (see the module docstring).

    Parameters
    ----------
    fun : callable
        Residual vector at a point, shape (m,).
    jac : callable
        Its Jacobian, shape (m, k).
    x0 : numpy.ndarray
        Start inside the box, shape (k,).
    lower, upper : numpy.ndarray
        Corners of the box, shape (k,), lower < upper.
    ftol, xtol, gtol : float, optional
        Tolerances of scipy's termination tests.
    max_nfev : int or None, optional
        Cap on residual evaluations; None: 100 k.

    Returns
    -------
    LeastSquaresResult
        The solution and how the run ended.

    Raises
    ------
    ValueError
        For bounds with lower >= upper, a start outside them or residuals not finite there.
    """
    lb, ub = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    x0 = np.atleast_1d(np.asarray(x0, dtype=float))
    if np.any(lb >= ub):
        raise ValueError("Each lower bound must be strictly less than each upper bound.")
    if not np.all((x0 >= lb) & (x0 <= ub)):
        raise ValueError("Initial guess is outside of provided bounds")
    x = _strictly_feasible(x0, lb, ub)
    f = np.atleast_1d(np.asarray(fun(x), dtype=float))
    if not np.all(np.isfinite(f)):
        raise ValueError("Residuals are not finite in the initial point.")
    J = np.asarray(jac(x), dtype=float)
    m, n = J.shape
    nfev = njev = 1
    max_nfev = 100 * n if max_nfev is None else max_nfev
    cost = 0.5 * float(np.dot(f, f))
    g = J.T.dot(f)
    scale_inv = np.sum(J**2, axis=0) ** 0.5
    scale_inv[scale_inv == 0] = 1
    scale = 1 / scale_inv
    v, dv = _cl_scaling(x, g, lb, ub)
    v[dv != 0] *= scale_inv[dv != 0]
    delta = _norm(x * scale_inv / v**0.5) or 1.0
    f_aug = np.zeros(m + n)
    J_aug = np.empty((m + n, n))
    alpha = 0.0
    status: int | None = None
    while True:
        v, dv = _cl_scaling(x, g, lb, ub)
        g_norm = float(np.max(np.abs(g * v)))
        if g_norm < gtol:
            status = 1
        if status is not None or nfev == max_nfev:
            break
        v[dv != 0] *= scale_inv[dv != 0]
        d = v**0.5 * scale
        diag_h = g * dv * scale
        g_h = d * g
        f_aug[:m] = f
        J_aug[:m] = J * d
        J_h = J_aug[:m]
        J_aug[m:] = np.diag(diag_h**0.5)
        U, s, VT = np.linalg.svd(J_aug, full_matrices=False)
        V = VT.T
        uf = U.T.dot(f_aug)
        theta = max(0.995, 1 - g_norm)
        actual_reduction = -1.0
        while actual_reduction <= 0 and nfev < max_nfev:
            p_h, alpha = _solve_tr(n, m, uf, s, V, delta, alpha)
            p = d * p_h
            step, step_h, predicted_reduction = _select_step(x, J_h, diag_h, g_h, p, p_h, d, delta, lb, ub, theta)
            x_new = _strictly_feasible(x + step, lb, ub, rstep=0)
            f_new = np.atleast_1d(np.asarray(fun(x_new), dtype=float))
            nfev += 1
            step_h_norm = _norm(step_h)
            if not np.all(np.isfinite(f_new)):
                delta = 0.25 * step_h_norm
                continue
            cost_new = 0.5 * float(np.dot(f_new, f_new))
            actual_reduction = cost - cost_new
            # the trust radius from the step's quality (scipy's update_tr_radius)
            if predicted_reduction > 0:
                ratio = actual_reduction / predicted_reduction
            elif predicted_reduction == actual_reduction == 0:
                ratio = 1.0
            else:
                ratio = 0.0
            delta_new = delta
            if ratio < 0.25:
                delta_new = 0.25 * step_h_norm
            elif ratio > 0.75 and step_h_norm > 0.95 * delta:
                delta_new = 2.0 * delta
            ftol_ok = actual_reduction < ftol * cost and ratio > 0.25
            xtol_ok = _norm(step) < xtol * (xtol + _norm(x))
            if ftol_ok or xtol_ok:
                status = 4 if ftol_ok and xtol_ok else (2 if ftol_ok else 3)
                break
            alpha *= delta / delta_new
            delta = delta_new
        if actual_reduction > 0:
            x, f, cost = x_new, f_new, cost_new
            J = np.asarray(jac(x), dtype=float)
            njev += 1
            g = J.T.dot(f)
            scale_inv = np.maximum(np.sum(J**2, axis=0) ** 0.5, scale_inv)
            scale = 1 / scale_inv
    return LeastSquaresResult(x=x, cost=cost, fun=f, status=0 if status is None else status, nfev=nfev, njev=njev)


@dataclass(frozen=True)
class SimplexResult:
    """Outcome of :func:`nelder_mead`.

    Attributes
    ----------
    x : Array
        The best vertex.
    fun : float
        The smallest function value met.
    nfev : int
        Function evaluations.
    """

    x: Array
    fun: float
    nfev: int


class _Cap(Exception):
    """The simplex search has used its evaluations (scipy's _MaxFuncCallError)."""


def _simplex_steps(x0: Array, xatol: float, fatol: float) -> Generator[Array, float, SimplexResult]:
    """Scipy's Nelder-Mead as a generator: it yields each point to evaluate and is sent its value.

    Driven by :func:`nelder_mead` (one search) or :func:`nelder_mead_many` (several searches,
    their evaluations batched); the steps are those of scipy's ``_minimize_neldermead``
    without bounds: standard coefficients, its initial simplex, its xatol/fatol test and
    its cap of 200 k evaluations and iterations.
    """
    rho, chi, psi, sigma = 1.0, 2.0, 0.5, 0.5
    x0 = np.atleast_1d(np.asarray(x0, dtype=float)).flatten()
    N = len(x0)
    maxfun = maxiter = 200 * N
    sim = np.empty((N + 1, N))
    sim[0] = x0
    for k in range(N):
        y = np.array(x0, copy=True)
        y[k] = (1 + 0.05) * y[k] if y[k] != 0 else 0.00025
        sim[k + 1] = y
    calls = 0

    def f(x: Array) -> Generator[Array, float, float]:
        nonlocal calls
        if calls >= maxfun:
            raise _Cap
        calls += 1
        return float((yield np.copy(x)))

    fsim = np.full((N + 1,), np.inf)
    try:
        for k in range(N + 1):
            fsim[k] = yield from f(sim[k])
    except _Cap:
        pass
    ind = np.argsort(fsim)
    sim, fsim = np.take(sim, ind, 0), np.take(fsim, ind, 0)
    iterations = 1
    while calls < maxfun and iterations < maxiter:
        try:
            if np.max(np.ravel(np.abs(sim[1:] - sim[0]))) <= xatol and np.max(np.abs(fsim[0] - fsim[1:])) <= fatol:
                break
            xbar = np.add.reduce(sim[:-1], 0) / N
            xr = (1 + rho) * xbar - rho * sim[-1]
            fxr = yield from f(xr)
            shrink = False
            if fxr < fsim[0]:
                xe = (1 + rho * chi) * xbar - rho * chi * sim[-1]
                fxe = yield from f(xe)
                if fxe < fxr:
                    sim[-1], fsim[-1] = xe, fxe
                else:
                    sim[-1], fsim[-1] = xr, fxr
            elif fxr < fsim[-2]:
                sim[-1], fsim[-1] = xr, fxr
            elif fxr < fsim[-1]:  # outside contraction
                xc = (1 + psi * rho) * xbar - psi * rho * sim[-1]
                fxc = yield from f(xc)
                if fxc <= fxr:
                    sim[-1], fsim[-1] = xc, fxc
                else:
                    shrink = True
            else:  # inside contraction
                xcc = (1 - psi) * xbar + psi * sim[-1]
                fxcc = yield from f(xcc)
                if fxcc < fsim[-1]:
                    sim[-1], fsim[-1] = xcc, fxcc
                else:
                    shrink = True
            if shrink:
                for j in range(1, N + 1):
                    sim[j] = sim[0] + sigma * (sim[j] - sim[0])
                    fsim[j] = yield from f(sim[j])
            iterations += 1
        except _Cap:
            pass
        ind = np.argsort(fsim)
        sim, fsim = np.take(sim, ind, 0), np.take(fsim, ind, 0)
    return SimplexResult(x=sim[0], fun=float(np.min(fsim)), nfev=calls)


def nelder_mead(func: Callable[[Array], float], x0: Array, xatol: float = 1e-4, fatol: float = 1e-4) -> SimplexResult:
    """Minimise ``func`` from x0 by scipy's Nelder-Mead (no bounds; see the module docstring).

    Parameters
    ----------
    func : callable
        Scalar function of a point, shape (k,).
    x0 : numpy.ndarray
        Start, shape (k,).
    xatol, fatol : float, optional
        The simplex's spread in x and in func below which the search stops.

    Returns
    -------
    SimplexResult
        The best vertex and value (at most 200 k evaluations and iterations).
    """
    return nelder_mead_many(lambda X: np.array([func(x) for x in X]), np.atleast_2d(x0), xatol, fatol)[0]


def nelder_mead_many(
    func_rows: Callable[[Array], Array], starts: Array, xatol: float = 1e-4, fatol: float = 1e-4
) -> list[SimplexResult]:
    """:func:`nelder_mead` from each start, the searches' evaluations batched.

    Each search takes its own steps (those of :func:`nelder_mead` from its start); in each
    round the points all unfinished searches ask for are evaluated in one call, so a function
    of many rows at once (one array operation per row batch) is called about as often as by
    one search.

    Parameters
    ----------
    func_rows : callable
        Values at the rows of an array of points, shape (b, k) -> (b,); a row's value must
        not depend on the other rows.
    starts : numpy.ndarray
        Starts, shape (s, k).
    xatol, fatol : float, optional
        As in :func:`nelder_mead`.

    Returns
    -------
    list of SimplexResult
        One per start, in order.
    """
    gens = [_simplex_steps(x0, xatol, fatol) for x0 in np.atleast_2d(starts)]
    out: list[SimplexResult | None] = [None] * len(gens)
    pending: dict[int, Array] = {}
    for i, g in enumerate(gens):
        try:
            pending[i] = next(g)
        except StopIteration as stop:
            out[i] = stop.value
    while pending:
        order = list(pending)
        values = np.asarray(func_rows(np.array([pending[i] for i in order])), dtype=float)
        for i, v in zip(order, values, strict=True):
            try:
                pending[i] = gens[i].send(float(v))
            except StopIteration as stop:
                out[i] = stop.value
                del pending[i]
    return [r for r in out if r is not None]
