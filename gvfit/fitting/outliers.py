"""Which points lie far from the fitted curve: a residual screen after the fit (advice only).

A gross outlier (a row typed wrong, a G computed from the wrong force) inflates the fitted
scatter sigma, and measured against that inflated sigma it no longer looks far: the fit
masks it. The screen therefore standardises by a *robust* scale that the outlier cannot
inflate:

1. residuals ``r_i = ln G_i - ln G_fit(V_i)`` at the least-squares optimum of the chosen
   model (the best fit, not the posterior-median curve: it is the one curve every fit has,
   least squares only, MCMC or the one-branch grid alike, it costs no draws, and it makes the
   screen a function of the data alone, so the false-flag rate measured with least-squares
   fits in ``scripts/bench_outliers.py`` is exactly that of full fits);
2. divided by each point's noise sd of the fitted noise model, ``s_i^2 = u_i^2 + sigma^2``
   (``+ k_i^2 (u_V,i^2 + sigma_V^2)`` with errors in variables; the one definition,
   :class:`gvfit.fitting.likelihood.Objective`), so file uncertainties and the curve's slope
   weigh as the fit weighs them;
3. divided by ``sqrt(1 - h_i)``, ``h_i`` the point's leverage (the diagonal of the hat matrix
   of the curve's parameters at the optimum): an end point the curve can bend to follow (the
   last fast-branch point near G_inf, the first near G0) pulls the fit towards itself and
   would otherwise hide; ``h_i`` is capped at :data:`MAX_LEVERAGE`;
4. divided by ``sqrt(1 + rho k_i^2)``, ``k_i = d ln G/d ln V`` the curve's log-slope at the
   point: scatter in V moves a point along ln G by ``k_i`` times its ln V error, so where the
   curve is steep (near the threshold, on the fast branch) the residuals are wider than on the
   plateau, and a noise model with no V error (the default) leaves that to sigma alone. The
   ratio ``rho`` (V scatter over G scatter, squared) is fitted robustly: the value on a grid
   (:data:`RHO_GRID`, 0 included) that maximises a Student-t (4 degrees of freedom)
   likelihood of the residuals with these sds, so a few gross outliers cannot set it;
5. rescaled by the robust spread of those, ``c = 1.4826 median |a_i|`` with
   ``a_i = r_i / (s_i sqrt(1 - h_i) sqrt(1 + rho k_i^2))`` (the MAD about the curve, the sd
   for normal scatter), so ``z_i = a_i / c``; the effective sd is floored at :data:`SD_FLOOR`
   in ln G (no lab measures G to better than 1 %, and near noise-free data would otherwise flag
   rounding).

Points with ``|z| >`` :data:`THRESHOLD` are flagged. Student-t fits are screened too: that
noise model already downweights such points, but the user should still look at the rows.
Nothing is dropped or changed: the record lists the points, the summary names their lines.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from gvfit.fitting.coords import NOISE_COORDS
from gvfit.fitting.priors import Array

THRESHOLD = 5.5
"""|z| above which a point is flagged. Chosen on a pilot of clean synthetic lab windows (seeds
7000-7019, four scenes: one of 80 data sets above 5.0, none above 5.5) so that about 1 % or
fewer of 30-point data sets raise a false flag; measured on fresh seeds by
``scripts/bench_outliers.py`` (reports/benchmarks/outliers.json)."""

MAD_TO_SD = 1.4826
"""1 / Phi^-1(3/4): the median absolute deviation times this is the sd of normal scatter."""

MAX_LEVERAGE = 0.95
"""Largest leverage used (sqrt(1 - h) >= 0.22): a point that alone sets a parameter has h -> 1
and a residual of round-off size, which must not be blown up."""

RHO_GRID = np.concatenate([[0.0], np.logspace(-3, 2, 51)])
"""Candidate ratios rho = (V scatter / G scatter)^2 of step 4 (0: no V scatter seen)."""

T_DOF = 4.0
"""Degrees of freedom of the Student-t likelihood that chooses rho (heavy tails: outliers do not
pull it)."""

SD_FLOOR = 0.01
"""Smallest effective sd of ln G a point is measured against (1 % in G)."""

MIN_POINTS = 12
"""Fewer points than this are not screened: with only a few points beyond the curve's
parameters the residuals are pinned near zero and their median says nothing about the
scatter."""

METHOD = (
    "z = (ln G - ln G_fit(V)) / (c s_i sqrt(1 - h_i) sqrt(1 + rho k_i^2)) at the least-squares "
    "optimum; s_i: the point's sd under the fitted noise model; h_i: its leverage on the curve "
    f"(capped at {MAX_LEVERAGE:g}); k_i: the curve's log-slope d ln G/d ln V there, rho the V "
    "scatter it carries (fitted robustly, Student-t likelihood on a grid); c = 1.4826 median of "
    f"|z| before rescaling (robust, so an outlier cannot inflate it); the sd floored at {SD_FLOOR:g} "
    "in ln G"
)


def slope_weight(a: Array, slope: Array) -> float:
    """The ratio rho of step 4: how much V scatter the residuals carry where the curve is steep.

    Parameters
    ----------
    a : numpy.ndarray
        Residuals already divided by their sd and leverage root, shape (n,).
    slope : numpy.ndarray
        The curve's log-slope d ln G/d ln V at each point, shape (n,).

    Returns
    -------
    float
        The value of :data:`RHO_GRID` maximising the Student-t (:data:`T_DOF`) likelihood of
        ``a`` with sds ``c(rho) sqrt(1 + rho slope^2)``, c(rho) their robust spread.
    """
    spread = np.sqrt(1.0 + RHO_GRID[:, None] * slope[None, :] ** 2)  # (grid, n)
    b = a[None, :] / spread
    c = np.maximum(MAD_TO_SD * np.median(np.abs(b), axis=1), 1e-300)[:, None]
    nll = np.sum(np.log(c * spread) + 0.5 * (T_DOF + 1.0) * np.log1p((b / c) ** 2 / T_DOF), axis=1)
    return float(RHO_GRID[int(np.argmin(nll))])


def robust_z(residual: Array, sd: Array, leverage: Array) -> tuple[Array, float]:
    """Residuals standardised by their robust spread: ``(z, c)``, ``z = r / (max(c s, floor) sqrt(1 - h))``.

    Parameters
    ----------
    residual : numpy.ndarray
        ``ln G - ln G_fit`` of each point, shape (n,).
    sd : numpy.ndarray
        Each point's sd of ln G under the fitted noise model, shape (n,), > 0.
    leverage : numpy.ndarray
        Each point's leverage h on the fitted curve, shape (n,), in [0, 1].

    Returns
    -------
    z : numpy.ndarray
        Standardised residuals, shape (n,).
    c : float
        The robust scale: 1.4826 x the median of ``|r / s|`` (1 when the scatter is as the
        fitted noise model says).
    """
    root = np.sqrt(1.0 - np.minimum(leverage, MAX_LEVERAGE))
    c = MAD_TO_SD * float(np.median(np.abs(residual / (sd * root))))
    return residual / (np.maximum(c * sd, SD_FLOOR) * root), c


def leverage(obj: Any, theta: Array) -> Array:
    """Each point's leverage on the fitted curve: the diagonal of the hat matrix at ``theta``.

    The hat matrix of the standardised residuals' Jacobian in the curve's coordinates (the
    noise coordinates sigma, sigma_V left out: they scale the residuals, they do not move the
    curve); it does not depend on how the curve is parametrised.

    Parameters
    ----------
    obj : Objective
        The fitted objective.
    theta : numpy.ndarray
        The optimum in ``obj``'s coordinates, shape (k,).

    Returns
    -------
    numpy.ndarray
        h_i in [0, 1], shape (n,); they sum to the number of curve coordinates the data see.
    """
    n = obj.data.n
    curve = [i for i, name in enumerate(obj.names) if name not in NOISE_COORDS]
    J = obj.production_jacobian(np.asarray(theta, dtype=float))[:n, curve]
    if J.shape[1] == 0:
        return np.zeros(n)
    u, sv, _ = np.linalg.svd(J, full_matrices=False)
    u = u[:, sv > sv[0] * 1e-10] if sv.size and sv[0] > 0 else u[:, :0]
    return np.clip(np.sum(u * u, axis=1), 0.0, 1.0)


def standardised(obj: Any, theta: Array) -> tuple[Array, float, float, Array, Array]:
    """Every point's z of the screen (steps 1-5 of the module docstring) at ``theta``.

    Parameters
    ----------
    obj : Objective
        The chosen model's objective.
    theta : numpy.ndarray
        The least-squares optimum in ``obj``'s coordinates, shape (k,).

    Returns
    -------
    z : numpy.ndarray
        Standardised residuals, shape (n,).
    c : float
        The robust scale of step 5.
    rho : float
        The slope weight of step 4 (:func:`slope_weight`).
    ln_fit : numpy.ndarray
        ln G of the fitted curve at the data's V, shape (n,).
    residual : numpy.ndarray
        ln G - ln_fit, shape (n,).
    """
    d = obj.data
    phys = obj.physical(np.atleast_2d(theta))
    ln_fit = obj.log_model(phys)[0]
    var, _ = obj._variance(phys)  # the likelihood's own per-point variance
    r = d.lnG - ln_fit
    h = leverage(obj, theta)
    step = 1e-5  # d ln G/d ln V of the fitted curve, central difference
    slope = (obj.log_model(phys, d.V * np.exp(step))[0] - obj.log_model(phys, d.V * np.exp(-step))[0]) / (2 * step)
    slope = np.where(np.isfinite(slope), slope, 0.0)
    a = r / (np.sqrt(var[0]) * np.sqrt(1.0 - np.minimum(h, MAX_LEVERAGE)))
    rho = slope_weight(a, slope)
    z, c = robust_z(r, np.sqrt(var[0] * (1.0 + rho * slope**2)), h)
    return z, c, rho, ln_fit, r


def screen(obj: Any, theta: Array, lines: list[int] | None = None) -> dict[str, Any]:
    """The outlier screen of a fit at its optimum, as the record's ``diagnostics.outliers``.

    Parameters
    ----------
    obj : Objective
        The chosen model's objective (its data, noise model and coordinates).
    theta : numpy.ndarray
        The least-squares optimum in ``obj``'s coordinates, shape (k,).
    lines : list of int, optional
        1-based file line of each point (``data.points.lines``); None when not known here
        (then each flagged point carries its ``index`` and :func:`with_lines` adds the line).

    Returns
    -------
    dict
        ``threshold``, ``scale`` (c), ``robust_sd_lnG`` (1.4826 median |r|), ``screened``,
        ``method`` and ``flagged``: one ``{index, line, V, G, G_fit, z}`` per point with
        ``|z| > threshold`` (V m/s, G J/m^2), in file order.
    """
    d = obj.data
    out: dict[str, Any] = {
        "screened": d.n >= MIN_POINTS,
        "threshold": THRESHOLD,
        "scale": None,
        "slope_weight": None,
        "robust_sd_lnG": None,
        "method": METHOD,
        "flagged": [],
    }
    if not out["screened"]:
        out["note"] = f"not screened: {d.n} points, fewer than {MIN_POINTS} (no robust scale from so few)"
        return out
    z, c, rho, ln_fit, r = standardised(obj, theta)
    out["scale"] = c
    out["slope_weight"] = rho
    out["robust_sd_lnG"] = MAD_TO_SD * float(np.median(np.abs(r)))
    out["flagged"] = [
        {
            "index": int(i),
            "line": None if lines is None else int(lines[i]),
            "V": float(d.V[i]),
            "G": float(d.G[i]),
            "G_fit": float(np.exp(ln_fit[i])),
            "z": float(z[i]),
        }
        for i in np.flatnonzero(np.abs(z) > THRESHOLD)
    ]
    return out


def with_lines(outliers: dict[str, Any], lines: list[int] | None) -> dict[str, Any]:
    """``outliers`` with each flagged point's file line filled from its index.

    Parameters
    ----------
    outliers : dict
        A ``diagnostics.outliers`` record.
    lines : list of int or None
        1-based file line of each point (``data.points.lines``); None leaves it as it is.

    Returns
    -------
    dict
        A copy whose flagged points carry ``line`` (unchanged when ``lines`` is None).
    """
    if lines is None:
        return outliers
    flagged = [{**p, "line": int(lines[p["index"]])} for p in outliers.get("flagged", [])]
    return {**outliers, "flagged": flagged}
