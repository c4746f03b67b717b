"""Where each evaluation method fails, and where the asymptotic forms are safe.

Failure, for a method at a point (nu, lam, Lam): relative error of w/w0 above 1e-8 against
the mpmath reference, or a NaN, an infinity or a complex value. The map is drawn over
(log10 nu, log10(lam - 1)) for a few Lam values.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import gvfit.model as m
from gvfit.bench import reference
from gvfit.bench.model_speed import timing

FAIL_RTOL = 1e-8

# failure codes of the map
OK, INACCURATE, NAN, INF = 0, 1, 2, 3


@dataclass(frozen=True)
class StabilityMap:
    """Failure code per grid point: OK, INACCURATE (> FAIL_RTOL), NAN, INF, per method.

    Attributes
    ----------
    log10_nu : ndarray
        The grid's log10(V/V0) values.
    log10_lam_minus_1 : ndarray
        The grid's log10(lam - 1) values.
    Lam_values : tuple of float
        The L/l values mapped.
    codes : dict of str to ndarray
        Root method -> int array of failure codes, shape (n_Lam, n_lam, n_nu).
    rel_error : dict of str to ndarray
        Root method -> relative error of w/w0 against the mpmath reference, same shape.
    """

    log10_nu: np.ndarray
    log10_lam_minus_1: np.ndarray
    Lam_values: tuple[float, ...]
    codes: dict[str, np.ndarray]  # method -> int array (n_Lam, n_lam, n_nu)
    rel_error: dict[str, np.ndarray]


def stability_map(n_nu: int, n_lam: int, Lam_values: tuple[float, ...]) -> StabilityMap:
    """Where each root method of w/w0 fails, against the mpmath reference.

    The grid is log10 nu in [-10, 16] by log10(lam - 1) in [-6, 12], for each Lam given; the
    methods are ``"stable"``, ``"cardano"`` and ``"trig"``. A point is INACCURATE when the
    relative error exceeds ``FAIL_RTOL``, NAN or INF when the method returns that.

    Parameters
    ----------
    n_nu : int
        Grid points in nu = V/V0.
    n_lam : int
        Grid points in lam - 1.
    Lam_values : tuple of float
        The values of Lam = L/l (dimensionless) mapped.

    Returns
    -------
    StabilityMap
        Failure codes and relative errors per method, shape (n_Lam, n_lam, n_nu).
    """
    lnu = np.linspace(-10, 16, n_nu)
    llam = np.linspace(-6, 12, n_lam)
    L3, LL, NU = np.meshgrid(np.array(Lam_values), 1 + 10**llam, 10**lnu, indexing="ij")
    ref = np.array(
        [float(reference.w_ratio(a, b, c)) for a, b, c in zip(NU.ravel(), LL.ravel(), L3.ravel(), strict=True)]
    ).reshape(NU.shape)
    codes, errs = {}, {}
    for method in ("stable", "cardano", "trig"):
        with np.errstate(all="ignore"):
            w = np.asarray(m.w_ratio(NU, LL, L3, method=method))
            err = np.abs(w / ref - 1)
        c = np.full(w.shape, OK)
        c[err > FAIL_RTOL] = INACCURATE
        c[np.isinf(w)] = INF
        c[np.isnan(w)] = NAN
        codes[method], errs[method] = c, err
    return StabilityMap(lnu, llam, tuple(Lam_values), codes, errs)


@dataclass(frozen=True)
class AsymptoteFigures:
    """Speed and safe region of one asymptotic form against the exact relation.

    Attributes
    ----------
    name : str
        The asymptotic form.
    target : float
        The relative accuracy asked of it.
    safe_fraction_of_grid : float
        Fraction of the nu grid where it meets ``target``.
    safe_rule : str
        Where it meets ``target``, in words (a nu interval when contiguous).
    seconds_per_point_asymptote : float
        Its CPU time per point, s.
    seconds_per_point_exact : float
        The exact relation's CPU time per point, s (default backend).
    """

    name: str
    target: float
    safe_fraction_of_grid: float
    safe_rule: str
    seconds_per_point_asymptote: float
    seconds_per_point_exact: float


def asymptote_study(target: float = 1e-6, n: int = 400, repeats: int = 5) -> tuple[list[AsymptoteFigures], dict]:
    """Where the asymptotic forms match the exact w/w0, and what they cost per point.

    Theorem 2's low/high-velocity forms and the Kelvin-Voigt limit are compared with the
    exact w/w0 to ``target`` (relative) at lam = 1e3, Lam = 1e9 (a conventional elastomer)
    on nu in [1e-8, 1e14]. Times are CPU times per point
    (:func:`gvfit.bench.model_speed.timing`), the exact relation by the default backend.

    Parameters
    ----------
    target : float
        Relative accuracy a form must meet.
    n : int
        Points of the log-spaced nu grid.
    repeats : int
        Timing repeats (the median is kept).

    Returns
    -------
    figures : list of AsymptoteFigures
        One per form.
    curves : dict
        ``"nu"``: the grid; every form's name: its relative error at each nu (NaN where
        not finite), for :func:`gvfit.bench.charts.asymptote_chart`.
    """
    lam, Lam = 1e3, 1e9
    nu = np.logspace(-8, 14, n)
    exact = m.w_ratio(nu, lam, Lam)
    big = np.repeat(nu, 2500)
    t_exact = timing(lambda: m.w_ratio(big, lam, Lam), repeats).median / big.size
    forms = {
        "low-velocity (Theorem 2)": (lambda v: m.w_ratio_low_velocity(v, Lam)),
        "high-velocity (Theorem 2)": (lambda v: m.w_ratio_high_velocity(v, lam, Lam)),
        "Kelvin-Voigt closed form": (lambda v: Lam * np.asarray(m.kelvin_voigt_eps_ratio(v, Lam)) ** 2),
    }
    out, curves = [], {"nu": nu.tolist()}
    for name, f in forms.items():
        with np.errstate(all="ignore"):
            err = np.abs(f(nu) / exact - 1)
        ok = err <= target
        t = timing(lambda f=f: f(big), repeats).median / big.size
        if ok.any():
            lo, hi = nu[ok].min(), nu[ok].max()
            rule = (
                f"nu in [{lo:.3g}, {hi:.3g}]"
                if ok[(nu >= lo) & (nu <= hi)].all()
                else f"{ok.mean():.0%} of the grid, nu between {lo:.3g} and {hi:.3g} (not contiguous)"
            )
        else:
            rule = "nowhere on the grid"
        out.append(AsymptoteFigures(name, target, float(ok.mean()), rule, t, t_exact))
        curves[name] = np.where(np.isfinite(err), err, np.nan).tolist()
    return out, curves
