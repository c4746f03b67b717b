r"""Comparison of formulations: ranking by G_c, pairwise probabilities, the scaling G_c ∝ l.

* **P(G_c,A > G_c,B)**: the posteriors of different formulations are independent (separate
  specimens, separate fits), so P = (1/(n m)) sum_i #{j : b_j < a_i} over *all* pairs of
  draws (ties count 1/2), computed exactly by sorting (:func:`prob_greater`).
* **Ranking**: by posterior median of G_c, with P(rank 1) from joint independent draws.
* **Scaling** (paper Eq. TransitionEnergy, Fig. 1e: G_c = w_c L ∝ l at fixed E_inf, eps_c,
  L): the exponent b of G_c ∝ x^b, x the structural variable (e.g. the cross-link molar
  mass ⟨M⟩ when the files give it, else the fitted l = L/Λ). For each joint draw (one G_c —
  and one l when x is l — per formulation) an ordinary least-squares slope of log G_c on
  log x; the interval of b is the spread of those slopes (measurement uncertainty only).
  A chi-square of the power law at the medians, with the posterior sd of ln G_c, says
  whether the law describes the formulations within their uncertainties; if not
  (p < 0.05), the slopes' spread is inflated by sqrt(chi2 / dof) and the statement says so.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import stats

from gvfit.fitting.derived import Summary
from gvfit.report.draws import Array
from gvfit.report.errors import ReportError


def prob_greater(a: Array, b: Array) -> float:
    """P(A > B) for independent A, B given by draws a, b (all pairs; ties count 1/2)."""
    a, b = np.asarray(a, float).ravel(), np.sort(np.asarray(b, float).ravel())
    if a.size == 0 or b.size == 0:
        raise ReportError("prob_greater needs draws of both quantities", value=(a.size, b.size))
    below = np.searchsorted(b, a, side="left")
    equal = np.searchsorted(b, a, side="right") - below
    return float((below.sum() + 0.5 * equal.sum()) / (a.size * b.size))


@dataclass(frozen=True)
class Ranked:
    name: str
    G_c: Summary
    p_best: float
    """P(this formulation has the highest G_c)."""


def joint_draws(draws: dict[str, Array], n: int = 20000, seed: int = 0) -> dict[str, Array]:
    """n independent draws per formulation (resampled with replacement), aligned by index."""
    rng = np.random.default_rng(seed)
    return {k: np.asarray(v, float)[rng.integers(0, len(v), n)] for k, v in draws.items()}


def ranking(draws: dict[str, Array], seed: int = 0) -> list[Ranked]:
    """Formulations ordered by median G_c (highest first), with P(rank 1)."""
    if not draws:
        return []
    J = joint_draws(draws, seed=seed)
    names = list(J)
    M = np.column_stack([J[k] for k in names])
    best = np.bincount(np.argmax(M, axis=1), minlength=len(names)) / M.shape[0]
    out = [Ranked(k, Summary.of(draws[k], "J/m^2"), float(best[i])) for i, k in enumerate(names)]
    return sorted(out, key=lambda r: -(r.G_c.median or 0.0))


def pairwise(draws: dict[str, Array]) -> dict[tuple[str, str], float]:
    """P(G_c,A > G_c,B) for every ordered pair A != B."""
    return {(a, b): prob_greater(draws[a], draws[b]) for a in draws for b in draws if a != b}


@dataclass(frozen=True)
class ScalingFit:
    variable: str
    unit: str
    exponent: Summary
    """b of G_c ∝ x^b (unit 1)."""
    prefactor_at_median_x: Summary
    """G_c of the power law at the geometric mean of x, J/m^2."""
    chi2: float
    dof: int
    p_value: float | None
    inflated: bool
    x: dict[str, float]
    statement: str


def scaling_fit(G_c: dict[str, Array], x: dict[str, Array | float], variable: str, unit: str,
                expected: float = 1.0, seed: int = 0) -> ScalingFit:
    """Exponent of G_c ∝ x^b across formulations (see the module notes).

    Parameters
    ----------
    G_c : dict name -> draws, J/m^2
    x : dict name -> value or draws (draws when x is itself fitted, e.g. l)
    variable, unit : str
        Name and unit of x (for the statement).
    expected : float
        The exponent the principle predicts (1 for x = l or ⟨M⟩ ∝ l).
    """
    names = [k for k in G_c if k in x]
    if len(names) < 2:
        raise ReportError(f"the scaling of G_c with {variable} needs >= 2 formulations with "
                          f"{variable}, got {len(names)}", value=names)
    xs = {k: np.atleast_1d(np.asarray(x[k], float)) for k in names}
    bad = [k for k in names if not np.all(xs[k] > 0) or not np.all(np.isfinite(xs[k]))]
    if bad:
        raise ReportError(f"{variable} must be finite and > 0 for a power law; not for {bad}", value=bad)
    med_x = np.array([np.median(xs[k]) for k in names])
    if np.ptp(np.log(med_x)) == 0:
        raise ReportError(f"all formulations have the same {variable}: no scaling to test", value=med_x[0])
    n = 8000
    J = joint_draws({k: G_c[k] for k in names}, n, seed)
    Jx = joint_draws({k: xs[k] for k in names}, n, seed + 1)
    Y = np.log(np.column_stack([J[k] for k in names]))
    X = np.log(np.column_stack([Jx[k] for k in names]))
    Xc = X - X.mean(axis=1, keepdims=True)
    slopes = np.sum(Xc * (Y - Y.mean(axis=1, keepdims=True)), axis=1) / np.sum(Xc**2, axis=1)
    lx0 = float(np.mean(np.log(med_x)))
    pref = np.exp(Y.mean(axis=1) + slopes * (lx0 - X.mean(axis=1)))
    # goodness of fit of the power law at the medians, weights from the posterior sd of ln G_c
    y = np.log([np.median(G_c[k]) for k in names])
    s = np.array([np.std(np.log(G_c[k])) for k in names])
    s = np.where(s > 0, s, 1e-12)
    A = np.column_stack([np.ones(len(names)), np.log(med_x)])
    coef, *_ = np.linalg.lstsq(A / s[:, None], y / s, rcond=None)
    chi2 = float(np.sum(((y - A @ coef) / s) ** 2))
    dof = len(names) - 2
    p = float(stats.chi2.sf(chi2, dof)) if dof > 0 else None
    inflated = p is not None and p < 0.05
    if inflated:
        m = np.median(slopes)
        slopes = m + (slopes - m) * np.sqrt(chi2 / dof)
    b = Summary.of(slopes, "1")
    lo, hi = b.ci95 or (np.nan, np.nan)
    consistent = lo <= expected <= hi
    statement = (f"G_c ∝ {variable}^b with b = {b.median:.3g} (95 %: [{lo:.3g}, {hi:.3g}]) over "
                 f"{len(names)} formulations; the principle w_c ∝ l predicts b = {expected:g}: "
                 + ("consistent." if consistent else "NOT consistent at 95 %."))
    if dof == 0:
        statement += " (Two formulations: the power law passes through both; no test of its form.)"
    elif inflated:
        statement += (f" The power law does not describe the formulations within their "
                      f"uncertainties (chi² = {chi2:.3g} on {dof} dof, p = {p:.2g}); the interval "
                      "is widened by √(chi²/dof).")
    elif p is not None:
        statement += f" Power law adequate (chi² = {chi2:.3g} on {dof} dof, p = {p:.2g})."
    return ScalingFit(variable, unit, b, Summary.of(pref, "J/m^2"), chi2, dof, p, inflated,
                      {k: float(v) for k, v in zip(names, med_x, strict=True)}, statement)
