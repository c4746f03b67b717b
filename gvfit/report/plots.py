"""Composable plots of one fit: data + best fit + predictive bands, residuals.

Every function takes an optional ``ax`` and returns it; without one it makes a
:class:`matplotlib.figure.Figure` (no pyplot, so no global state and no backend change;
the report renders it with Agg). matplotlib is imported only when a plot is made; nothing
here calls ``plt.show()``.
"""

from __future__ import annotations

import numpy as np

from gvfit.fitting.plot import BAND, draw_points, gv_axes, new_axes
from gvfit.fitting.plot import plot_fit as draw_fit
from gvfit.fitting.predict import best_fit, best_fit_G
from gvfit.report.points import DataPoints, resolve_points

__all__ = ["BAND", "draw_points", "gv_axes", "new_axes", "plot_fit", "plot_residuals", "residuals"]


def _points(result, measurement, points: DataPoints | None) -> DataPoints:
    if points is not None:
        return points
    return resolve_points(result, None, measurement)


def plot_fit(
    result,
    measurement=None,
    ax=None,
    *,
    points: DataPoints | None = None,
    label: str | None = None,
    bands: bool = True,
    levels: bool = True,
):
    """The fit plot of :meth:`FitResult.plot` (:func:`gvfit.fitting.plot.plot_fit`), on the report's points.

    Parameters
    ----------
    result : FitResult
        The fit record whose best fit and predictive bands are drawn.
    measurement : Measurement, optional
        The data the fit was made on; used for the points when ``points`` is not given
        (:func:`gvfit.report.points.resolve_points`, hash-checked against the record).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: new log-log axes on a new Figure).
    points : DataPoints, optional
        The points to draw (default: those of ``measurement``, else the record's own).
    label : str, optional
        Legend label of the data.
    bands : bool
        Draw the 68 %/95 % posterior predictive bands.
    levels : bool
        Mark G0, G_c, G_inf and the jump velocities.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    return draw_fit(result, ax, points=_points(result, measurement, points), label=label, bands=bands, levels=levels)


def residuals(result, points: DataPoints) -> np.ndarray | None:
    """Log residuals ln G_measured - ln G_best-fit at the measured V (None without points or optimum).

    Parameters
    ----------
    result : FitResult
        The fit record (its best fit).
    points : DataPoints
        The measured points, V in m/s and G in J/m^2.

    Returns
    -------
    ndarray or None
        One dimensionless residual per point; None when the points are unavailable or the
        record has no best fit.
    """
    if not points.available:
        return None
    best = best_fit_G(result, points.V)
    return None if best is None else np.log(points.G) - np.log(best)


def _mark_outliers(ax, result, pts: DataPoints, r: np.ndarray) -> None:
    """Ring the points the outlier screen flags, each labelled with its file line."""
    flagged = result.diagnostics.flagged_points(result.data.points.lines if result.data.points else None)
    if not flagged or len(r) != result.data.n_points:  # points not the record's own: no index to trust
        return
    idx = [p["index"] for p in flagged]
    ax.scatter(
        pts.V[idx], r[idx], s=90, facecolors="none", edgecolors="#d62728", lw=1.2, zorder=5, label="possible outlier"
    )
    for i, p in zip(idx, flagged, strict=True):
        if p.get("line") is not None:
            ax.annotate(f"line {p['line']}", (pts.V[i], r[i]), xytext=(4, 4), textcoords="offset points", fontsize=7)


def _scatter_band(result, p: dict[str, float], V: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """(V grid, s(V)) with s^2 = sigma^2 + k^2 sigma_V^2, k = d ln G/d ln V of the best fit.

    None unless the fit has a scatter of V (errors in variables) and a best-fit curve.
    """
    if p.get("sigma_V") is None or V.size == 0:
        return None
    grid = np.geomspace(float(np.min(V)), float(np.max(V)), 200)
    G = best_fit_G(result, grid)
    if G is None or not np.all(np.isfinite(G) & (G > 0)):
        return None
    k = np.gradient(np.log(G), np.log(grid))
    return grid, np.sqrt(p["sigma"] ** 2 + (k * p["sigma_V"]) ** 2)


def plot_residuals(result, measurement=None, ax=None, *, points: DataPoints | None = None):
    """Residuals ln(G/G_fit) against V, with ±1 and ±2 fitted scatter; possible outliers ringed.

    The scatter is sigma, or under errors in variables s(V) = sqrt(sigma^2 + k^2 sigma_V^2)
    with k = d ln G/d ln V of the best fit (a V error moves ln G by k times it).

    Parameters
    ----------
    result : FitResult
        The fit record (its best fit and fitted scatter sigma).
    measurement : Measurement, optional
        The data the fit was made on, used for the points when ``points`` is not given.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: new axes on a new Figure).
    points : DataPoints, optional
        The points to draw (default: those of ``measurement``, else the record's own).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on; without residuals they carry a note saying why.
    """
    ax = ax if ax is not None else new_axes((6.4, 2.6))
    pts = _points(result, measurement, points)
    r = residuals(result, pts)
    if r is None:
        ax.text(
            0.5,
            0.5,
            pts.note or "no residuals",
            transform=ax.transAxes,
            ha="center",
            va="center",
            fontsize=8,
            wrap=True,
        )
        return ax
    p = best_fit(result) or {}
    sig = p.get("sigma")
    band = None if sig is None else _scatter_band(result, p, pts.V)
    if band is not None:  # errors in variables: a point's scatter of ln G is sqrt(sigma^2 + k^2 sigma_V^2)
        V, s = band
        ax.fill_between(V, -2 * s, 2 * s, color=BAND, alpha=0.12, lw=0, label="±2 s(V) (fitted scatter of G and V)")
        ax.fill_between(V, -s, s, color=BAND, alpha=0.2, lw=0, label="±1 s(V)")
    elif sig is not None:
        ax.axhspan(-2 * sig, 2 * sig, color=BAND, alpha=0.12, lw=0, label="±2σ (fitted scatter)")
        ax.axhspan(-sig, sig, color=BAND, alpha=0.2, lw=0, label="±1σ")
    ax.axhline(0.0, color="k", lw=0.8)
    draw_points(ax, pts.V, r)
    _mark_outliers(ax, result, pts, r)
    ax.set_xscale("log")
    ax.set_xlabel("crack velocity V [m/s]")
    ax.set_ylabel("ln(G / G_fit)")
    # above the axes: the ±2σ band spans the height, so inside it would cover points
    ax.legend(fontsize=7, frameon=False, loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=2)
    return ax
