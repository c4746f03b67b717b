"""Least squares on the one objective, from several starts.

scipy's trust-region-reflective ``least_squares`` (its numpy port,
:func:`gvfit.fitting.optimizers.least_squares_trf`) with the settings of lmfit's
``Minimizer.least_squares`` (bounds handled natively, no internal transformation; ftol,
xtol, gtol 1e-8; ``x_scale="jac"``; a residual that is not finite raises, as lmfit's
``nan_policy="raise"``) minimises ``sum R^2`` of :meth:`Objective.residuals` with the
analytic Jacobian :meth:`Objective.production_jacobian` (from
:func:`gvfit.model.log_gradient`; central differences where no analytic form applies:
other noise models, user priors, the scaling limit). It does not go through lmfit because
importing lmfit costs ~1 s (pandas, matplotlib) at every start of ``gvfit fit``, nor
through scipy, whose import costs ~0.4 s (:mod:`gvfit.fitting.optimizers`); the
``lmfit.MinimizerResult`` of the best start is made when first asked for
(:attr:`LeastSquaresFit.lmfit_result`, the same run through lmfit). No covariance
rescaling: the residuals already carry the fitted scatter, so (J^T J)^-1 is the Laplace
covariance of the posterior, not something to rescale by the reduced chi-square.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from gvfit.fitting.leastsq_lean import lean_for
from gvfit.fitting.likelihood import Objective
from gvfit.fitting.optimizers import least_squares_trf
from gvfit.fitting.priors import Array
from gvfit.fitting.start import data_start, grid_starts

# a start "reached the optimum" when its -2 ln posterior is within this of the best
SAME_OPTIMUM = 1e-3
# a parameter is "at a bound" when within this fraction of its coordinate range
AT_BOUND_FRACTION = 1e-3
# a rival optimum: -2 ln posterior within this of the best (posterior density ratio >= 1/20)
# and a transition energy G_c = lam G0 differing from the best one's by more than 2x
RIVAL_COST = 2.0 * np.log(20.0)
RIVAL_G_C_FACTOR = 2.0


@dataclass(frozen=True)
class LeastSquaresFit:
    """Outcome of the multi-start least-squares stage.

    Attributes
    ----------
    theta : Array
        Best coordinate vector (free parameters, in ``Objective.names`` order).
    cost : float
        sum R^2 at the optimum (= -2 ln posterior + const).
    covariance : Array | None
        Laplace covariance of theta, or None if J^T J is singular.
    condition : float
        Condition number of the correlation matrix of theta (inf when singular).
    success : bool
        Whether the best start's optimiser reported success.
    message : str
        The best start's optimiser message.
    nfev : int
        Function evaluations of the best start.
    at_bound : tuple[str, ...]
        Coordinates whose optimum lies within AT_BOUND_FRACTION (1e-3) of the box width of a bound.
    n_starts : int
        Number of starts run.
    n_reached : int
        Number of starts that reached the best cost.
    lmfit_result : Any
        The ``lmfit.MinimizerResult`` of the best start (in memory only), computed on first attribute access
        (:class:`LazyMinimizerResult`).
    rivals : tuple[tuple[float, float], ...]
        Other optima that fit nearly as well but put the jump elsewhere: (G_c [J/m^2], excess -2 ln posterior) each.
        Non-empty means the data do not decide which plateau is the jump (e.g. no slow branch: the w_c plateau reads as
        the threshold w0).
    rival_thetas : tuple[Array, ...]
        The rival optima's coordinate vectors (same order as ``rivals``).
    """

    theta: Array
    cost: float
    covariance: Array | None
    condition: float
    success: bool
    message: str
    nfev: int
    at_bound: tuple[str, ...]
    n_starts: int
    n_reached: int
    lmfit_result: Any
    rivals: tuple[tuple[float, float], ...] = ()
    rival_thetas: tuple[Array, ...] = ()


def _params(obj: Objective, theta: Array) -> Any:
    import lmfit

    pars = lmfit.Parameters()
    for label, u, lo, hi in zip(obj.labels, theta, obj.lower, obj.upper, strict=True):
        # an identifier lmfit accepts: log10(G_c) -> log10_G_c, log10(lam-1) -> log10_lamm1,
        # log10(hypot(sigma,sigma_V)) -> log10_hypot_sigma_sigma_V
        name = re.sub(r"\W", "_", label.replace("(", "_").replace(")", "").replace("-", "m"))
        pars.add(name, value=float(u), min=float(lo), max=float(hi))
    return pars


def _vec(pars: Any) -> Array:
    return np.array([pars[k].value for k in pars])


def _lmfit_run(obj: Objective, start: Array) -> Any:
    """The lmfit ``Minimizer.least_squares`` run from ``start`` (what :func:`_run` mirrors)."""
    import lmfit

    fun, jac = _functions(obj)
    mini = lmfit.Minimizer(lambda pars: fun(_vec(pars)), _params(obj, start), scale_covar=False, nan_policy="raise")
    return mini.minimize(method="least_squares", jac=lambda pars: jac(_vec(pars)), x_scale="jac")


def _functions(obj: Objective) -> tuple[Callable[[Array], Array], Callable[[Array], Array]]:
    """(residuals, Jacobian) of one point: the lean pass where it applies, else the objective's."""
    lean = lean_for(obj)
    if lean is not None:
        return lean.residuals, lean.jacobian
    return obj.residuals, obj.production_jacobian


class LazyMinimizerResult:
    """The ``lmfit.MinimizerResult`` of one start, run through lmfit on first attribute access.

    Parameters
    ----------
    obj : Objective
        The objective minimised.
    start : numpy.ndarray
        The start, shape (k,).
    """

    def __init__(self, obj: Objective, start: Array) -> None:
        self._obj, self._start, self._result = obj, np.array(start, dtype=float), None

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        if self._result is None:
            self._result = _lmfit_run(self._obj, self._start)
        return getattr(self._result, name)


def _residual_checked(fun: Callable[[Array], Array], obj: Objective, x: Array) -> Array:
    r = fun(x)
    if not np.all(np.isfinite(r)):
        raise ValueError(
            f"the residuals are not finite at {dict(zip(obj.names, np.round(x, 6).tolist(), strict=True))}"
        )
    return r


def _run(
    obj: Objective, start: Array, max_nfev: int | None = None, trace: list[float] | None = None
) -> tuple[Array, bool, str, int]:
    """One start: (theta, success, message, nfev), with lmfit's least_squares settings.

    ``max_nfev``: the cap on evaluations (default lmfit's, 4000 per coordinate and one);
    ``trace``: a list that receives sum R^2 at every evaluation, in order.
    """
    lo, hi = obj.lower, obj.upper
    x0 = np.clip(np.asarray(start, dtype=float), lo, hi)  # lmfit clips a start into its bounds
    fun, jac = _functions(obj)

    def traced(x: Array) -> Array:
        r = _residual_checked(fun, obj, x)
        if trace is not None:
            trace.append(float(r @ r))
        return r

    ret = least_squares_trf(
        traced,
        jac,
        x0,
        lo,
        hi,
        ftol=1e-8,
        xtol=1e-8,
        gtol=1e-8,
        max_nfev=2 * 2000 * (x0.size + 1) if max_nfev is None else max_nfev,
    )
    return np.asarray(ret.x, dtype=float), ret.success, ret.message, ret.nfev


THIN_POINTS = 1000
"""Above this many points every start first converges on an evenly thinned set of this
size (the same velocities, one point in n/THIN_POINTS) and is then polished on all points:
the optimum is the full data's, and the iterations on all points are a few per start."""


POLISH_NFEV = 100
"""Cap on the evaluations of an errors-in-variables polish, per coordinate and one. It starts
at a log-normal optimum and typically converges in 15-30; where the errors-in-variables
likelihood has a ridge running to a bound of sigma (a window whose points near the jump the
curve can thread while sigma_V carries the rest), trust-region steps crawl along it, up to
lmfit's cap of 28 000 evaluations (about a minute). Capped, such a polish ends where it got
and says so (not converged)."""


SAME_START = 1e-2
"""Thinned optima closer than this (decades, every coordinate) are one optimum: it is
polished on all points once, and each of those starts counts as having reached it."""


START_NFEV = 100
"""Evaluations per coordinate and one within which a start is expected to converge (they
take 10-90 on lab windows). A start still running then is crawling along a ridge of the
cost (a start at large lam on a threshold window crept down one for 10 000 evaluations,
30 s, far above the best optimum): :func:`_settle_crawls` decides whether it can matter."""


def _settle_crawls(
    obj: Objective,
    residuals: Callable[[Array], Array],
    results: list[tuple[float, Array, tuple[bool, str, int, Array]]],
    crawling: dict[int, list[float]],
) -> None:
    """Set aside, or run to lmfit's cap, the starts of ``results`` stopped at START_NFEV.

    ``residuals``: the residual function the costs are sums of squares of; ``crawling`` maps
    each such start's index to its cost at every evaluation. Its pace is
    the fall of its lowest cost over the second half of those evaluations, per evaluation. It
    is set aside (not converged, where it got) when, even descending at that pace for the
    rest of lmfit's cap, it would stay more than RIVAL_COST above the best start that
    converged: it can be neither the optimum nor a rival reading (trust-region crawls slow
    down as they go, so the pace over-estimates what the rest would gain). Otherwise, or when
    no start converged, it is run again from its start to lmfit's cap, as every start used to be.
    """
    if not crawling:
        return
    done = [r[0] for i, r in enumerate(results) if i not in crawling]
    best = min(done) if done else np.inf
    for i, trace in crawling.items():
        cost, theta, (_, _, nfev, s) = results[i]
        full = 2 * 2000 * (len(theta) + 1)
        half = len(trace) // 2
        pace = max(min(trace[:half]) - min(trace), 0.0) / max(len(trace) - half, 1)
        floor = cost - pace * (full - nfev)
        if floor > best + RIVAL_COST:
            message = (
                f"set aside after {nfev} evaluations: crawling at -2 ln p {cost:.1f}, which its pace could "
                f"lower to {floor:.1f} within the cap, more than {RIVAL_COST:.1f} above the best start's {best:.1f}"
            )
            results[i] = (cost, theta, (False, message, nfev, s))
        else:
            again, ok, message, n2 = _run(obj, s)
            results[i] = (float(np.sum(residuals(again) ** 2)), again, (ok, message, nfev + n2, s))


def _lognormal_surrogate(obj: Objective) -> Objective | None:
    """``obj`` under log-normal noise when it has the errors-in-variables noise pair, else None.

    The curve's optimum under errors in variables is that of the log-normal model with the
    points reweighted by their slopes: each start first converges under the log-normal model
    (its lean least squares and analytic Jacobian), with sigma standing for sigma_total, and is
    then polished under errors in variables, a few iterations of central differences.
    """
    if obj.noise != "errors-in-variables" or not obj.coords.noise_pair:
        return None
    return replace(obj, noise="lognormal", parameters=tuple(p for p in obj.parameters if p.name != "sigma_V"))


def _via_surrogate(obj: Objective, pre: Objective, start: Array) -> tuple[Array, int]:
    """``start`` (obj's coordinates) converged under ``pre`` and mapped back, and pre's nfev.

    The pair's log10 sigma_total takes the surrogate's log10 sigma; log10 V_share stays the start's.
    """
    j = obj.names.index("sigma_total")
    x = np.delete(np.asarray(start, dtype=float), j + 1)
    theta, _, _, nfev = _run(pre, x)
    out = np.asarray(start, dtype=float).copy()
    out[: j + 1] = theta  # the curve's coordinates and sigma_total; V_share stays the start's
    return out, nfev


def _thinned(obj: Objective) -> Objective | None:
    """``obj`` on THIN_POINTS points evenly spaced in the order of V, or None when smaller."""
    d = obj.data
    if d.n <= THIN_POINTS:
        return None
    order = np.argsort(d.V, kind="stable")
    keep = np.sort(order[np.round(np.linspace(0, d.n - 1, THIN_POINTS)).astype(int)])
    data = replace(d, V=d.V[keep], G=d.G[keep], u_lnG=d.u_lnG[keep], u_lnV=d.u_lnV[keep])
    return replace(obj, data=data)


def least_squares(
    obj: Objective, starts: list[Array] | None = None, extra_start: Array | None = None
) -> LeastSquaresFit:
    """Minimise from the data start, the grid starts and ``extra_start`` (if given).

    Parameters
    ----------
    obj : Objective
        The objective whose residuals are minimised.
    starts : list of numpy.ndarray or None, optional
        Start vectors, each shape (k,); None: the data start and the grid starts.
    extra_start : numpy.ndarray or None, optional
        One more start tried first, shape (k,).

    Returns
    -------
    LeastSquaresFit
        The best optimum, its covariance and the other optima found.
    """
    if starts is None:
        starts = [data_start(obj), *grid_starts(obj)]
    if extra_start is not None:
        starts = [np.asarray(extra_start, float), *starts]
    sub = _thinned(obj)
    pre = _lognormal_surrogate(obj if sub is None else sub)
    # V_share is not converged by the surrogate alone: not compared then
    keep = np.ones(len(obj.names), dtype=bool)
    if pre is not None and sub is None:
        keep[obj.names.index("V_share")] = False
    residuals = _functions(obj)[0]
    results: list[tuple[float, Array, tuple[bool, str, int, Array]]] = []
    crawling: dict[int, list[float]] = {}  # starts not converged within START_NFEV: their costs
    polished: list[tuple[Array, tuple[Array, bool, str, int]]] = []
    for s in starts:
        nfev0 = 0
        if pre is not None:  # converge under the log-normal model first (errors in variables)
            s, nfev0 = _via_surrogate(obj, pre, s)
        if sub is not None:  # converge on the thinned set (then polish on all points)
            s, _, _, n_sub = _run(sub, s)
            nfev0 += n_sub
        if pre is not None or sub is not None:
            # starts that reached the same optimum of the first stages share one polish
            done = next((r for t, r in polished if np.max(np.abs(t - s)[keep]) < SAME_START), None)
            if done is None:
                done = _run(obj, s, None if pre is None else POLISH_NFEV * (len(s) + 1))
                polished.append((s, done))
            theta, ok, message, nfev = done
        else:
            trace: list[float] = []
            theta, ok, message, nfev = _run(obj, s, START_NFEV * (len(s) + 1), trace)
            if not ok:
                crawling[len(results)] = trace
        cost = float(np.sum(residuals(theta) ** 2))
        results.append((cost, theta, (ok, message, nfev + nfev0, s)))
    _settle_crawls(obj, residuals, results, crawling)
    costs = np.array([r[0] for r in results])
    best = int(np.argmin(costs))
    cost, theta, res = results[best]
    n_reached = int(np.sum(costs <= cost + SAME_OPTIMUM))
    J = obj.jacobian(theta)
    H = J.T @ J
    cov: Array | None
    try:
        cov = np.linalg.inv(H)
        sd = np.sqrt(np.diag(cov))
        if not np.all(np.isfinite(sd)) or np.any(np.diag(cov) <= 0):
            raise np.linalg.LinAlgError("non-positive variance")
        cond = float(np.linalg.cond(cov / np.outer(sd, sd)))
    except np.linalg.LinAlgError:
        cov, cond = None, float("inf")
    span = obj.upper - obj.lower
    at_bound = tuple(
        n
        for n, u, lo, hi, w in zip(obj.names, theta, obj.lower, obj.upper, span, strict=True)
        if min(u - lo, hi - u) <= AT_BOUND_FRACTION * w
    )
    if obj.coords.noise_pair:  # the bounds of sigma and sigma_V are curved in the noise pair
        for n, v in obj.coords.noise_log10(theta[None, :]).items():
            lo, hi = obj.coords.param(n).coord_bounds
            if min(v[0] - lo, hi - v[0]) <= AT_BOUND_FRACTION * (hi - lo):
                at_bound = (*at_bound, n)
    rivals = _rivals(obj, results, best)
    return LeastSquaresFit(
        rivals=tuple((g, d) for g, d, _ in rivals),
        rival_thetas=tuple(t for _, _, t in rivals),
        theta=theta,
        cost=cost,
        covariance=cov,
        condition=cond,
        success=res[0],
        message=res[1],
        nfev=int(sum(r[2][2] for r in results)),
        at_bound=at_bound,
        n_starts=len(results),
        n_reached=n_reached,
        lmfit_result=LazyMinimizerResult(obj, res[3]),
    )


def _rivals(
    obj: Objective, results: list[tuple[float, Array, Any]], best: int
) -> tuple[tuple[float, float, Array], ...]:
    """Distinct optima (by G_c) within RIVAL_COST of the best, best first by cost."""
    if obj.model != "zener":
        return ()

    def g_c(theta: Array) -> float:
        phys = obj.physical(theta)
        return float(phys["G_c"][0]) if "G_c" in phys else float(phys["lam"][0] * phys["G0"][0])

    best_cost, best_theta = results[best][0], results[best][1]
    seen = [g_c(best_theta)]
    out = []
    for cost, theta, _ in sorted(results, key=lambda r: r[0]):
        d = cost - best_cost
        if not np.isfinite(cost) or d > RIVAL_COST:
            continue
        gc = g_c(theta)
        if all(abs(np.log(gc / s)) > np.log(RIVAL_G_C_FACTOR) for s in seen):
            seen.append(gc)
            out.append((gc, float(d), theta))
    return tuple(out)
