"""Fitting strategies compared on synthetic data with known truth (issue 6b, 6.2).

Each strategy turns one synthetic measurement into an estimate of G_c = lam G0 and a 95 %
interval. The plain least-squares strategies share one problem: residuals
r_i = ln G_i - ln G_model(V_i) in the coordinates (log10 G0, log10 V0, log10(lam-1),
log10 Lam), sigma profiled out (the least-squares optimum does not depend on it), all from
the same data-read start, covariance s^2 (J^T J)^-1 with s^2 = RSS/(n-k), and the G_c
interval by the delta method in ln G_c. They differ only in the optimiser and the Jacobian.
The gvfit rows run the product's own pipeline (:func:`gvfit.fit`).

Everything here is SYNTHETIC data made by :mod:`gvfit.fitting.synthetic` with fixed seeds.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

import gvfit.model as m

LN10 = np.log(10.0)
Z95 = 1.959963984540054


@dataclass(frozen=True)
class Outcome:
    """One strategy on one dataset.

    Attributes
    ----------
    G_c : float
        Estimated G_c, J/m^2 (nan when the strategy produced no estimate).
    ci95 : tuple of (float, float)
        Its 95 % interval, J/m^2 (nan where there is none).
    seconds : float
        Wall time of the strategy on this dataset, s.
    ok : bool
        An estimate and a finite interval were produced.
    note : str
        Why the run is not final: the optimiser's message, the fit's status, or the error
        raised; ``""`` when final.
    final : bool
        False: the fit or chain did not pass its own convergence checks.
    """

    G_c: float  # nan when the strategy produced no estimate
    ci95: tuple[float, float]
    seconds: float
    ok: bool  # an estimate and a finite interval were produced
    note: str = ""
    final: bool = True  # False: the fit or chain did not pass its own convergence checks


@dataclass(frozen=True)
class Problem:
    """The plain least-squares problem for one dataset.

    Attributes
    ----------
    V : ndarray
        Crack velocities, m/s.
    lnG : ndarray
        ln G of the data (G in J/m^2).
    start : ndarray
        Start (log10 G0, log10 V0, log10(lam-1), log10 Lam), G0 in J/m^2 and V0 in m/s.
    lower, upper : ndarray
        Bounds of the four coordinates.
    method : str
        Root method of the model (``"cardano"`` to show round-off; default ``"stable"``).
    """

    V: np.ndarray
    lnG: np.ndarray
    start: np.ndarray  # (log10 G0, log10 V0, log10(lam-1), log10 Lam)
    lower: np.ndarray
    upper: np.ndarray
    method: str = "stable"  # root method of the model ("cardano" to show round-off)

    def log_model(self, u: np.ndarray) -> np.ndarray:
        """Model ln G (G in J/m^2) at the data velocities for coordinates ``u``.

        Parameters
        ----------
        u : ndarray
            (log10 G0, log10 V0, log10(lam-1), log10 Lam), G0 in J/m^2 and V0 in m/s.

        Returns
        -------
        ndarray
            ln G_model, one per data point (non-finite where the model is).
        """
        G0, V0, lam, Lam = 10 ** u[0], 10 ** u[1], 1 + 10 ** u[2], 10 ** u[3]
        with np.errstate(all="ignore"):
            w = m.w_ratio(self.V / V0, lam, Lam, method=self.method)  # type: ignore[arg-type]
        return np.log(G0) + np.log(w)

    def residual(self, u: np.ndarray) -> np.ndarray:
        """Residuals ln G_data - ln G_model at coordinates ``u`` (see :meth:`log_model`).

        Parameters
        ----------
        u : ndarray
            (log10 G0, log10 V0, log10(lam-1), log10 Lam), G0 in J/m^2 and V0 in m/s.

        Returns
        -------
        ndarray
            One residual per data point (dimensionless).
        """
        return self.lnG - self.log_model(u)

    def jacobian(self, u: np.ndarray) -> np.ndarray:
        """Analytic d r / d u from :func:`gvfit.model.log_gradient`.

        Parameters
        ----------
        u : ndarray
            (log10 G0, log10 V0, log10(lam-1), log10 Lam), G0 in J/m^2 and V0 in m/s.

        Returns
        -------
        ndarray
            The Jacobian of :meth:`residual`, shape (n points, 4).
        """
        V0, lam, Lam = 10 ** u[1], 1 + 10 ** u[2], 10 ** u[3]
        g = m.log_gradient(self.V / V0, lam, Lam)
        return -LN10 * np.column_stack([np.ones_like(self.V), -g.d_ln_nu, g.d_ln_lam_minus_1, g.d_ln_Lam])


def problem_for(meas: Any, method: str = "stable") -> Problem:
    """Plain problem with gvfit's data-read start and default bounds (shared by all rows).

    Parameters
    ----------
    meas : Measurement
        The (synthetic) measurement.
    method : str
        Root method of the model (``"stable"`` or ``"cardano"``).

    Returns
    -------
    Problem
        The least-squares problem in the four log coordinates.
    """
    from gvfit.fitting.inputs import as_fit_data
    from gvfit.fitting.likelihood import Objective
    from gvfit.fitting.parameters import build_parameters
    from gvfit.fitting.start import data_start

    data = as_fit_data(meas, None)
    obj = Objective(data, "zener", "lognormal", build_parameters(("G0", "V0", "lam", "Lam", "sigma")))
    return Problem(data.V, data.lnG, data_start(obj)[:4], obj.lower[:4], obj.upper[:4], method)


def _gc_interval(prob: Problem, u: np.ndarray, J: np.ndarray) -> tuple[float, tuple[float, float]]:
    r = prob.residual(u)
    n, k = J.shape
    s2 = float(r @ r) / (n - k)
    cov = s2 * np.linalg.inv(J.T @ J)
    lnGc = LN10 * u[0] + np.log1p(10 ** u[2])
    grad = np.array([LN10, 0.0, LN10 * 10 ** u[2] / (1 + 10 ** u[2]), 0.0])
    sd = float(np.sqrt(grad @ cov @ grad))
    return float(np.exp(lnGc)), (float(np.exp(lnGc - Z95 * sd)), float(np.exp(lnGc + Z95 * sd)))


def _lmfit_run(prob: Problem, method: str, jac: str, start: np.ndarray | None = None) -> Outcome:
    import lmfit

    names = ("u_G0", "u_V0", "u_lam", "u_Lam")
    pars = lmfit.Parameters()
    x0 = prob.start if start is None else start
    for nm, v, lo, hi in zip(names, x0, prob.lower, prob.upper, strict=True):
        pars.add(nm, value=float(np.clip(v, lo, hi)), min=float(lo), max=float(hi))

    def vec(p: Any) -> np.ndarray:
        return np.array([p[nm].value for nm in names])

    kws: dict[str, Any] = {}
    if method == "least_squares" and jac == "analytic":
        kws["jac"] = lambda p: prob.jacobian(vec(p))
    elif method == "least_squares":
        kws["jac"] = "2-point"
    t = time.perf_counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            if method == "differential_evolution":
                res = lmfit.minimize(
                    lambda p: prob.residual(vec(p)), pars, method="differential_evolution", seed=1, polish=False
                )
                res = lmfit.minimize(
                    lambda p: prob.residual(vec(p)),
                    res.params,
                    method="least_squares",
                    jac=lambda p: prob.jacobian(vec(p)),
                )
            else:
                res = lmfit.minimize(lambda p: prob.residual(vec(p)), pars, method=method, **kws)
        u = vec(res.params)
        G_c, ci = _gc_interval(prob, u, prob.jacobian(u))
        ok = bool(np.all(np.isfinite(ci)))
        final = bool(res.success)
        note = "" if res.success else str(res.message)[:80]
    except (ValueError, np.linalg.LinAlgError, FloatingPointError) as exc:
        G_c, ci, ok, final, note = np.nan, (np.nan, np.nan), False, False, type(exc).__name__
    return Outcome(G_c, ci, time.perf_counter() - t, ok, note, final)


def _gvfit_run(meas: Any, **kw: Any) -> Outcome:
    import gvfit

    t = time.perf_counter()
    try:
        res = gvfit.fit(meas, seed=kw.pop("seed", 0), **kw)
        d = res.derived["G_c"]
        final = res.status in ("final", "least-squares-only")
        return Outcome(
            float(d.median),
            (float(d.ci95[0]), float(d.ci95[1])),
            time.perf_counter() - t,
            True,
            "" if final else res.status,
            final,
        )
    except Exception as exc:  # noqa: BLE001 - a benchmark records failures, it does not stop
        return Outcome(np.nan, (np.nan, np.nan), time.perf_counter() - t, False, type(exc).__name__)


def _log_v_residual(prob: Problem) -> Outcome:
    """Fit with errors in V only: r_i = ln V_i - ln(V0 nu(G_i/G0)).

    Ill-conditioned near the jump, where G hardly changes while V spans decades
    (d ln V/d ln G = 1/slope -> inf).
    """
    import lmfit

    lnV = np.log(prob.V)
    G = np.exp(prob.lnG)

    def resid(p: Any) -> np.ndarray:
        u = np.array([p[k].value for k in ("a", "b", "c", "d")])
        G0, V0, lam, Lam = 10 ** u[0], 10 ** u[1], 1 + 10 ** u[2], 10 ** u[3]
        with np.errstate(all="ignore"):
            nu = m.nu_of_w(G / G0, lam, Lam)
            r = lnV - np.log(V0 * nu)
        return np.where(np.isfinite(r), r, 50.0)  # outside (G0, G_inf): a large, fixed penalty

    pars = lmfit.Parameters()
    for nm, v, lo, hi in zip("abcd", prob.start, prob.lower, prob.upper, strict=True):
        pars.add(nm, value=float(np.clip(v, lo, hi)), min=float(lo), max=float(hi))
    t = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = lmfit.minimize(resid, pars, method="leastsq")
    u = np.array([res.params[k].value for k in "abcd"])
    G_c = float(10 ** u[0] * (1 + 10 ** u[2]))
    sd = None
    if res.covar is not None:
        grad = np.array([LN10, 0.0, LN10 * 10 ** u[2] / (1 + 10 ** u[2]), 0.0])
        sd = float(np.sqrt(grad @ res.covar @ grad))
    ci = (G_c * np.exp(-Z95 * sd), G_c * np.exp(Z95 * sd)) if sd is not None else (np.nan, np.nan)
    return Outcome(
        G_c,
        ci,
        time.perf_counter() - t,
        sd is not None and bool(np.isfinite(sd)),
        "" if res.success else str(res.message)[:80],
        bool(res.success),
    )


def strategies(quick: bool) -> dict[str, Callable[[Any], Outcome]]:
    """The fitting strategies compared, as name -> strategy(measurement) -> Outcome.

    MCMC chain lengths are fixed (min = max steps) on purpose: the row shows what a chain of
    that length gives, gate or no gate.

    Parameters
    ----------
    quick : bool
        Drop the 6000-step chain (chains of 300 and 1500 steps only).

    Returns
    -------
    dict of str to callable
        Strategy name -> function of a measurement returning its :class:`Outcome`.
    """
    chain_lengths = (300, 1500) if quick else (300, 1500, 6000)
    # Callable[..., ...]: mypy cannot infer a lambda with a default argument (n=n below) otherwise
    rows: dict[str, Callable[..., Outcome]] = {
        "lmfit leastsq, FD jac": lambda d: _lmfit_run(problem_for(d), "leastsq", "fd"),
        "lmfit least_squares, 2-point FD jac": lambda d: _lmfit_run(problem_for(d), "least_squares", "fd"),
        "lmfit least_squares, analytic jac": lambda d: _lmfit_run(problem_for(d), "least_squares", "analytic"),
        "global: differential evolution + polish": lambda d: _lmfit_run(
            problem_for(d), "differential_evolution", "analytic"
        ),
        "log-V residual (errors in V only)": lambda d: _log_v_residual(problem_for(d)),
        "gvfit least squares (multistart), Laplace": lambda d: _gvfit_run(d, mcmc=False),
        "gvfit student-t, Laplace": lambda d: _gvfit_run(d, mcmc=False, noise="student-t"),
        "gvfit errors-in-variables, Laplace": lambda d: _gvfit_run(d, mcmc=False, noise="errors-in-variables"),
    }
    for n in chain_lengths:
        rows[f"gvfit + emcee, {n} steps"] = lambda d, n=n: _gvfit_run(d, min_steps=n, max_steps=n)
    return rows


@dataclass(frozen=True)
class StrategyFigures:
    """Summary of one strategy over a set of synthetic datasets.

    Attributes
    ----------
    name : str
        The strategy.
    n_datasets : int
        Datasets it ran on.
    n_failed : int
        Failures (no finite G_c or no interval).
    n_not_converged : int
        Fits that finished but did not converge.
    median_seconds : float
        Median wall time over all datasets, s.
    median_abs_rel_error_G_c : float
        Median |G_c estimate / true G_c - 1| over the successful fits.
    coverage95 : float
        Fraction of the successful fits' 95 % intervals holding the true G_c.
    coverage_mc_error : float
        Binomial standard error of that fraction.
    """

    name: str
    n_datasets: int
    n_failed: int
    n_not_converged: int
    median_seconds: float
    median_abs_rel_error_G_c: float
    coverage95: float
    coverage_mc_error: float


def summarise(name: str, truth_G_c: list[float], outs: list[Outcome]) -> StrategyFigures:
    """Summarise one strategy's outcomes against the true G_c of each dataset.

    Parameters
    ----------
    name : str
        The strategy's name.
    truth_G_c : list of float
        True G_c (J/m^2) of each synthetic dataset.
    outs : list of Outcome
        The strategy's outcome on each dataset, in the same order.

    Returns
    -------
    StrategyFigures
        The coverage standard error is sqrt(max(p(1-p), 0.95·0.05)/n) over the n successful
        fits: binomial, floored at its value for the nominal 95 %.
    """
    ok = [(t, o) for t, o in zip(truth_G_c, outs, strict=True) if o.ok and np.isfinite(o.G_c)]
    errs = [abs(o.G_c / t - 1) for t, o in ok]
    cov = [o.ci95[0] <= t <= o.ci95[1] for t, o in ok]
    p = float(np.mean(cov)) if cov else float("nan")
    n = max(len(cov), 1)
    return StrategyFigures(
        name,
        len(outs),
        len(outs) - len(ok),
        sum(not o.final for _, o in ok),
        float(np.median([o.seconds for o in outs])),
        float(np.median(errs)) if errs else float("nan"),
        p,
        float(np.sqrt(max(p * (1 - p), 0.95 * 0.05) / n)),
    )


# -- data situations that break fitting approaches (issue 6.2) ------------------------------


def situations() -> dict[str, dict[str, Any]]:
    """Named synthetic data situations that break some fitting approaches.

    Each is the keyword arguments of ``synthetic_measurement`` plus an optional ``start``:
    a deliberately bad start for the plain least-squares rows.
    """
    from gvfit.fitting.synthetic import SyntheticTruth

    sbr = SyntheticTruth(G0=3.0, V0=3e-6, lam=1e3, Lam=1e9, sigma=0.07)
    return {
        "both branches (reference)": {"truth": sbr, "branches": ("slow", "plateau", "fast")},
        "no fast branch": {"truth": sbr, "branches": ("slow", "plateau")},
        "no slow branch": {"truth": sbr, "branches": ("plateau", "fast")},
        "points only on the w_c plateau": {"truth": sbr, "branches": ("plateau",)},
        "3 gross outliers (G x 3)": {"truth": sbr, "branches": ("slow", "plateau", "fast"), "outliers": 3},
        "bad start (plain LS from G0=1, V0=1e-2, lam=2, Lam=10)": {
            "truth": sbr,
            "branches": ("slow", "plateau", "fast"),
            "start": np.array([0.0, -2.0, 0.0, 1.0]),
        },
    }


def situation_strategies() -> dict[str, Callable[[Any, np.ndarray | None], Outcome]]:
    """The strategies run on each data situation, as name -> strategy(measurement, start).

    ``start`` (or None) is used by the two plain lmfit least-squares rows only; the log-V
    residual row and gvfit's rows ignore it.
    """
    return {
        "lmfit leastsq, FD jac": lambda d, s: _lmfit_run(problem_for(d), "leastsq", "fd", start=s),
        "lmfit least_squares, analytic jac": lambda d, s: _lmfit_run(
            problem_for(d), "least_squares", "analytic", start=s
        ),
        "log-V residual (errors in V only)": lambda d, s: _log_v_residual(problem_for(d)),
        "gvfit least squares (multistart), Laplace": lambda d, s: _gvfit_run(d, mcmc=False),
        "gvfit student-t, Laplace": lambda d, s: _gvfit_run(d, mcmc=False, noise="student-t"),
    }


def situation_map(n_datasets: int, seed0: int = 700) -> dict[str, dict[str, StrategyFigures]]:
    """Figures per situation and strategy, on ``n_datasets`` SYNTHETIC datasets each.

    Parameters
    ----------
    n_datasets : int
        SYNTHETIC datasets (30 points each) per situation.
    seed0 : int
        Dataset i of every situation uses seed ``seed0 + i``.

    Returns
    -------
    dict of str to dict of str to StrategyFigures
        Situation -> strategy -> its figures.
    """
    from gvfit.fitting.synthetic import synthetic_measurement

    out: dict[str, dict[str, StrategyFigures]] = {}
    for sname, spec in situations().items():
        kw = {k: v for k, v in spec.items() if k not in ("start",)}
        data = [synthetic_measurement(n_points=30, seed=seed0 + i, **kw) for i in range(n_datasets)]
        truth = [d.truth.G_c for d in data]
        out[sname] = {
            name: summarise(name, truth, [f(d, spec.get("start")) for d in data])
            for name, f in situation_strategies().items()
        }
    return out
