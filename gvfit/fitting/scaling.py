r"""The exponent b of G_c ∝ x^b across formulations, with errors in both variables.

x is a structural variable: a known one given per formulation (e.g. the cross-link molar
mass ⟨M⟩, no uncertainty), or the fitted cutoff l = L/Λ, which has a posterior of its own.

* **Paired draws.** Within one formulation G_c and l come from the same posterior draw, so
  their correlation is kept; between formulations the posteriors are independent (separate
  specimens, separate fits). Resampling G_c and l independently breaks the pairing and can
  move and widen b badly.
* **Errors-in-variables regression** (York et al. 2004, Am. J. Phys. 72, 367): with
  (X_i, Y_i) = the posterior means of (ln x, ln G_c) and S_i their 2x2 posterior covariance,
  minimise chi²(a, b) = Σ (Y_i − a − b X_i)² / (S_yy,i − 2 b S_xy,i + b² S_xx,i). With a
  known x (S_xx = S_xy = 0) it is weighted least squares. The 68 %/95 % intervals of b are
  where the profile chi²(b) rises by 1 and 3.84 above its minimum.
* **Goodness of fit.** chi²_min on n − 2 degrees of freedom says whether one power law
  describes the formulations within their uncertainties; if not (p < 0.05), the formulations
  scatter beyond their errors and the profile is scaled by dof / chi²_min (intervals widened
  by √(chi²/dof)), as the statement then says.

What b *means* is the user's assumption, stated, not the tool's: the paper's transition
energy is G_c = w_c L with w_c ∝ l at fixed E∞ and ε_c, so against the fitted l the paper
predicts b = 1; against ⟨M⟩ the prediction depends on how l depends on ⟨M⟩ (e.g. l ∝ ⟨M⟩^½
for Gaussian strands gives b = ½), which the caller gives as ``expected`` or leaves open.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from scipy import optimize, stats

from gvfit.fitting.derived import Estimate
from gvfit.fitting.errors import FitError
from gvfit.fitting.priors import Array

CHI2_68, CHI2_95 = 1.0, float(stats.chi2.ppf(0.95, 1))


@dataclass(frozen=True)
class ScalingFit:
    """The power law G_c = A x^b across formulations.

    Attributes
    ----------
    variable : str
        Name of the composition variable x.
    unit : str
        Unit of x.
    exponent : Estimate
        b (unit 1); ``median`` is the best fit, intervals from the chi² profile.
    prefactor_at_median_x : Estimate
        G_c of the power law at the geometric mean of x, J/m^2 (best fit; intervals from the weighted least-squares
        covariance of (a, b) at the best b).
    chi2 : float
        chi² of the best fit.
    dof : int
        Degrees of freedom of chi² (formulations - 2).
    p_value : float | None
        P(chi² >= chi2) for ``dof``; None when dof <= 0.
    inflated : bool
        Whether p_value < 0.05, so the intervals were widened by chi2/dof.
    x : dict[str, float]
        Geometric-mean x per formulation (unit ``unit``).
    expected : float | None
        The exponent the stated assumption predicts (None: no assumption stated).
    assumption : str | None
        The user's stated meaning of b; None when none was stated.
    statement : str
        The result in words.
    """

    variable: str
    unit: str
    exponent: Estimate
    prefactor_at_median_x: Estimate
    chi2: float
    dof: int
    p_value: float | None
    inflated: bool
    x: dict[str, float]
    expected: float | None
    assumption: str | None
    statement: str


def _moments(G_c: Array, x: Array | None) -> tuple[float, float, float, float, float]:
    """(X, Y, S_xx, S_yy, S_xy) of (ln x, ln G_c); x None means a known x handled outside."""
    y = np.log(np.asarray(G_c, float))
    if x is None:
        return 0.0, float(np.mean(y)), 0.0, float(np.var(y, ddof=1)), 0.0
    lx = np.log(np.asarray(x, float))
    c = np.cov(lx, y)
    return float(np.mean(lx)), float(np.mean(y)), float(c[0, 0]), float(c[1, 1]), float(c[0, 1])


def _chi2_profile(X: Array, Y: Array, Sxx: Array, Syy: Array, Sxy: Array):
    def weights(b: float) -> Array:
        v = Syy - 2 * b * Sxy + b * b * Sxx
        return 1.0 / np.maximum(v, 1e-300)

    def best_a(b: float) -> float:
        w = weights(b)
        return float(np.sum(w * (Y - b * X)) / np.sum(w))

    def chi2(b: float) -> float:
        w = weights(b)
        return float(np.sum(w * (Y - best_a(b) - b * X) ** 2))

    return chi2, best_a, weights


def _interval(chi2, b0: float, c0: float, delta: float, scale: float, span: float) -> tuple[float, float]:
    target = c0 + delta / scale

    def f(b: float) -> float:
        return chi2(b) - target

    out = []
    for sign in (-1.0, 1.0):
        step = max(span, 1e-3)
        far = b0 + sign * step
        n = 0
        while f(far) < 0 and n < 60:
            step *= 2
            far = b0 + sign * step
            n += 1
        if f(far) < 0:
            out.append(sign * np.inf)
        else:
            out.append(optimize.brentq(f, *sorted((b0, far)), xtol=1e-10))
    return out[0], out[1]


def scaling_fit(
    G_c: Mapping[str, Array],
    x: Mapping[str, Array | float],
    variable: str,
    unit: str,
    expected: float | None = None,
    assumption: str | None = None,
) -> ScalingFit:
    """Exponent of G_c ∝ x^b across formulations (see the module notes).

    Parameters
    ----------
    G_c : mapping of name to draws
        Posterior draws of G_c, J/m^2, per formulation.
    x : mapping of name to float or draws
        The structural variable per formulation: one value when known, or posterior draws
        *paired draw by draw with* ``G_c[name]`` when fitted (e.g. l).
    variable, unit : str
        Name and unit of x (for the statement).
    expected : float, optional
        The exponent the stated assumption predicts (e.g. 1 against the fitted l; 0.5 against
        ⟨M⟩ when l ∝ ⟨M⟩^½). None: b is reported without a verdict.
    assumption : str, optional
        The assumption behind ``expected``, in words, for the statement.

    Returns
    -------
    ScalingFit
        The exponent b with its intervals, the prefactor, the fit's chi^2 and the statement.

    Raises
    ------
    FitError
        For fewer than two formulations with both G_c and x.
    """
    names = [k for k in G_c if k in x]
    if len(names) < 2:
        raise FitError(
            f"the scaling of G_c with {variable} needs >= 2 formulations with {variable}, got {len(names)}", value=names
        )
    rows = []
    for k in names:
        g = np.asarray(G_c[k], float).ravel()
        xv = np.asarray(x[k], float).ravel()
        if not (np.all(np.isfinite(xv)) and np.all(xv > 0)):
            raise FitError(f"{variable} of {k!r} must be finite and > 0 for a power law", value=k)
        if not (np.all(np.isfinite(g)) and np.all(g > 0)):
            raise FitError(f"G_c draws of {k!r} must be finite and > 0", value=k)
        if xv.size == 1:
            _, y_mean, sxx, syy, sxy = _moments(g, None)
            x_mean = float(np.log(xv[0]))
        elif xv.size == g.size:
            x_mean, y_mean, sxx, syy, sxy = _moments(g, xv)
        else:
            raise FitError(
                f"{variable} of {k!r} has {xv.size} draws but G_c has {g.size}: fitted x "
                "must be paired draw by draw with G_c (same posterior draws)",
                value=k,
            )
        rows.append((x_mean, y_mean, sxx, syy, sxy))
    X, Y, Sxx, Syy, Sxy = (np.array(c, dtype=float) for c in zip(*rows, strict=True))
    if np.ptp(X) == 0:
        raise FitError(f"all formulations have the same {variable}: no scaling to test", value=float(X[0]))
    chi2, best_a, weights = _chi2_profile(X, Y, Sxx, Syy, Sxy)
    w0 = 1.0 / np.maximum(Syy, 1e-300)
    b_wls = float(np.polyfit(X, Y, 1, w=np.sqrt(w0))[0])
    span = 10.0 * (abs(b_wls) + 1.0)
    # chi²(b) need not have an interior minimum (with errors in x it levels off as |b| -> inf):
    # search a grid, then refine inside the best cell
    grid = np.linspace(b_wls - span, b_wls + span, 801)
    cgrid = np.array([chi2(b) for b in grid])
    i = int(np.argmin(cgrid))
    if 0 < i < grid.size - 1:
        res = optimize.minimize_scalar(
            chi2, bounds=(grid[i - 1], grid[i + 1]), method="bounded", options={"xatol": 1e-10}
        )
        b0, c0 = float(res.x), float(res.fun)
    else:
        b0, c0 = float(grid[i]), float(cgrid[i])
    n = len(names)
    dof = n - 2
    p = float(stats.chi2.sf(c0, dof)) if dof > 0 else None
    inflated = p is not None and p < 0.05
    scale = dof / c0 if inflated else 1.0
    lo68, hi68 = _interval(chi2, b0, c0, CHI2_68, scale, 0.1 * span)
    lo95, hi95 = _interval(chi2, b0, c0, CHI2_95, scale, 0.1 * span)
    b = Estimate(
        b0,
        (lo68, hi68),
        (lo95, hi95),
        "1",
        note="best fit; intervals where the errors-in-variables chi² profile rises by 1 and 3.84",
    )
    x0 = float(np.mean(X))  # ln of the geometric mean of x
    w = weights(b0)
    a0 = best_a(b0)
    design = np.column_stack([np.ones(n), X])
    cov = np.linalg.inv(design.T @ (w[:, None] * design)) / scale
    at = np.array([1.0, x0])
    sd_at_x0 = float(np.sqrt(at @ cov @ at))
    y0 = a0 + b0 * x0
    pref = Estimate(
        float(np.exp(y0)),
        (float(np.exp(y0 - sd_at_x0)), float(np.exp(y0 + sd_at_x0))),
        (float(np.exp(y0 - 1.96 * sd_at_x0)), float(np.exp(y0 + 1.96 * sd_at_x0))),
        "J/m^2",
    )
    how = "errors-in-variables fit of paired posterior draws" if np.any(Sxx > 0) else f"weighted fit; {variable} known"
    statement = f"G_c ∝ {variable}^b with b = {b0:.3g} (95 %: [{lo95:.3g}, {hi95:.3g}]) over {n} formulations ({how})"
    if not (np.isfinite(lo95) and np.isfinite(hi95)):
        statement += (
            f"; the data do not determine b (its 95 % interval is unbounded): {variable} "
            "differs too little between the formulations compared with its uncertainty."
        )
    elif expected is not None:
        consistent = lo95 <= expected <= hi95
        statement += f"; {assumption or 'the stated assumption'} predicts b = {expected:g}: " + (
            "consistent." if consistent else "NOT consistent at 95 %."
        )
    else:
        statement += (
            "; no exponent is asserted: how G_c should scale with "
            f"{variable} depends on an assumption the user states (e.g. G_c ∝ l, paper "
            "Eq. TransitionEnergy, with l ∝ ⟨M⟩^½ for Gaussian strands gives b = ½)."
        )
    if dof == 0:
        statement += " (Two formulations: the power law passes through both; no test of its form.)"
    elif inflated:
        statement += (
            f" The power law does not describe the formulations within their uncertainties "
            f"(chi² = {c0:.3g} on {dof} dof, p = {p:.2g}); the intervals are widened by √(chi²/dof)."
        )
    elif p is not None:
        statement += f" Power law adequate (chi² = {c0:.3g} on {dof} dof, p = {p:.2g})."
    xs = {k: float(np.exp(Xi)) for k, Xi in zip(names, X, strict=True)}
    return ScalingFit(variable, unit, b, pref, c0, dof, p, inflated, xs, expected, assumption, statement)
