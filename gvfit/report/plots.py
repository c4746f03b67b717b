"""Composable plots of one fit: data + best fit + predictive bands, residuals.

Every function takes an optional ``ax`` and returns it; without one it makes a
:class:`matplotlib.figure.Figure` (no pyplot, so no global state and no backend change;
the report renders it with Agg). matplotlib is imported only when a plot is made; nothing
here calls ``plt.show()``.
"""

from __future__ import annotations

import numpy as np

from gvfit.report.bands import best_fit, best_fit_G, predictive_bands
from gvfit.report.points import DataPoints, resolve_points

BAND = "#1f77b4"
LEVEL_COLOURS = {"G0": "0.35", "G_c": "#d62728", "G_inf": "0.35"}


def new_axes(figsize: tuple[float, float] = (6.4, 4.4)):
    """A fresh Axes on its own Figure (constrained layout)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    return fig.add_subplot()


def _points(result, measurement, points: DataPoints | None) -> DataPoints:
    if points is not None:
        return points
    return resolve_points(result, None, measurement)


def plot_fit(result, measurement=None, ax=None, *, points: DataPoints | None = None,
             label: str | None = None, bands: bool = True, levels: bool = True):
    """Data, best fit and 68 %/95 % posterior predictive bands on log-log G-V axes.

    Parameters
    ----------
    result : FitResult
    measurement : Measurement, optional
        The data (default: found from the record, see :func:`resolve_points`).
    ax : matplotlib Axes, optional
    points : DataPoints, optional
        Already resolved points (takes precedence over ``measurement``).
    label : str, optional
        Legend label of the data.
    bands, levels : bool
        Draw the predictive bands; mark G0, G_c, G_inf and the jump velocities.

    Returns
    -------
    Axes
    """
    ax = ax if ax is not None else new_axes()
    pts = _points(result, measurement, points)
    lo = pts.V.min() / 5 if pts.available else None
    hi = pts.V.max() * 5 if pts.available else None
    grid_V = None if lo is None else np.geomspace(lo, hi, 200)
    b = predictive_bands(result, grid_V)
    if bands:
        if b.new_ci95 is not None:
            ax.fill_between(b.V, *b.new_ci95, color=BAND, alpha=0.15, lw=0,
                            label="95 % predictive (new measurement)")
        if b.new_ci68 is not None:
            ax.fill_between(b.V, *b.new_ci68, color=BAND, alpha=0.30, lw=0,
                            label="68 % predictive")
        if b.curve_ci95 is not None:
            ax.plot(b.V, b.curve_ci95[0], color=BAND, lw=0.6, ls=":")
            ax.plot(b.V, b.curve_ci95[1], color=BAND, lw=0.6, ls=":", label="95 % band of the curve")
    if b.best is not None:
        ax.plot(b.V, b.best, color="k", lw=1.5, label="best fit (least squares)")
    if pts.available:
        ax.plot(pts.V, pts.G, "o", ms=4, mfc="white", mec="k", mew=0.9, label=label or "data")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("crack velocity V [m/s]")
    ax.set_ylabel("fracture energy G [J/m²]")
    if levels:
        _levels(ax, result, pts)
    if not result.final:
        ax.text(0.5, 0.5, "NOT FINAL", transform=ax.transAxes, ha="center", va="center",
                fontsize=36, color="#d62728", alpha=0.25, rotation=20, weight="bold")
    ax.legend(fontsize=7, loc="upper left", frameon=False)
    return ax


def _levels(ax, result, pts: DataPoints) -> None:
    d = result.derived
    ymin, ymax = ax.get_ylim()
    G0 = result.parameters.get("G0")
    marks = (("G0", "G₀", G0), ("G_c", "G_c", d.get("G_c")), ("G_inf", "G∞", d.get("G_inf")))
    for key, name, s in marks:
        if s is None or s.median is None:
            continue
        if not ymin <= s.median <= ymax * 3:
            ax.annotate(f"{name} = {s.median:.3g} J/m² (off scale)", xy=(0.99, 0.02 if s.median < ymin else 0.97),
                        xycoords="axes fraction", ha="right", va="bottom" if s.median < ymin else "top",
                        fontsize=7, color=LEVEL_COLOURS[key])
            continue
        ax.axhline(s.median, color=LEVEL_COLOURS[key], lw=0.8, ls="--")
        if s.ci95 is not None and key == "G_c":
            ax.axhspan(*s.ci95, color=LEVEL_COLOURS[key], alpha=0.12, lw=0)
        ax.annotate(f" {name} = {s.median:.4g} J/m²", xy=(1.0, s.median), xycoords=("axes fraction", "data"),
                    ha="right", va="bottom", fontsize=7, color=LEVEL_COLOURS[key])
    xmin, xmax = ax.get_xlim()
    for key, name in (("V_jump_start", "√λ V₀"), ("V_jump_end", "√Λ V₀")):
        s = d.get(key)
        if s is None or s.median is None or not xmin <= s.median <= xmax:
            continue
        ax.axvline(s.median, color="#ff7f0e", lw=0.8, ls=":")
        ax.annotate(f"{name}\n{s.median:.3g} m/s", xy=(s.median, 0.02), xycoords=("data", "axes fraction"),
                    ha="center", va="bottom", fontsize=7, color="#ff7f0e",
                    bbox={"fc": "white", "ec": "none", "alpha": 0.7, "pad": 1})
    ax.set_ylim(ymin, ymax)


def residuals(result, points: DataPoints) -> np.ndarray | None:
    """ln G_measured - ln G_best-fit at the measured V (None without points or optimum)."""
    if not points.available:
        return None
    best = best_fit_G(result, points.V)
    return None if best is None else np.log(points.G) - np.log(best)


def plot_residuals(result, measurement=None, ax=None, *, points: DataPoints | None = None):
    """Residuals ln(G/G_fit) against V, with ±1 and ±2 fitted scatter sigma."""
    ax = ax if ax is not None else new_axes((6.4, 2.6))
    pts = _points(result, measurement, points)
    r = residuals(result, pts)
    if r is None:
        ax.text(0.5, 0.5, pts.note or "no residuals", transform=ax.transAxes, ha="center",
                va="center", fontsize=8, wrap=True)
        return ax
    p = best_fit(result) or {}
    sig = p.get("sigma")
    if sig is not None:
        ax.axhspan(-2 * sig, 2 * sig, color=BAND, alpha=0.12, lw=0, label="±2σ (fitted scatter)")
        ax.axhspan(-sig, sig, color=BAND, alpha=0.2, lw=0, label="±1σ")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.plot(pts.V, r, "o", ms=4, mfc="white", mec="k", mew=0.9)
    ax.set_xscale("log")
    ax.set_xlabel("crack velocity V [m/s]")
    ax.set_ylabel("ln(G / G_fit)")
    ax.legend(fontsize=7, frameon=False, loc="upper left")
    return ax
