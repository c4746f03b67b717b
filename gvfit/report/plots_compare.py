"""Comparison figures: forest plot of G_c, overlay of fitted curves, G_c against x."""

from __future__ import annotations

import numpy as np

from gvfit.report.plots import draw_points, gv_axes, new_axes


def plot_forest(ranked, ax=None):
    """G_c median with 68 % (thick) and 95 % (thin) intervals, one row per formulation.

    Parameters
    ----------
    ranked : sequence of Ranked
        The formulations in ranking order (:attr:`gvfit.fitting.compare.Comparison.ranking`);
        each row is labelled with its ``name`` and draws its ``G_c`` summary (J/m^2).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: new axes sized to the number of rows).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on (log G_c axis).
    """
    ax = ax if ax is not None else new_axes((6.4, 0.45 * len(ranked) + 1.4))
    for i, r in enumerate(ranked):
        s = r.G_c
        if s.median is None:
            ax.annotate(f"{r.name}: no G_c", (0.02, i), xycoords=("axes fraction", "data"), fontsize=8)
            continue
        ax.plot(s.ci95, [i, i], color="k", lw=1.0)
        ax.plot(s.ci68, [i, i], color="k", lw=3.5, solid_capstyle="butt")
        ax.plot([s.median], [i], "o", color="#d62728", ms=6)
    ax.set_yticks(range(len(ranked)), [r.name for r in ranked], fontsize=8)
    ax.invert_yaxis()
    ax.set_xscale("log")
    ax.set_xlabel("G_c [J/m²]  (dot: median; thick: 68 %; thin: 95 %)")
    ax.grid(axis="x", alpha=0.3)
    return ax


def plot_overlay(fits, ax=None):
    """Every formulation's data and best-fit curve on one log-log G-V plot.

    Parameters
    ----------
    fits : sequence of tuple (str, FitResult, DataPoints)
        Name, fit record and data points of each formulation. Without points the curve is
        drawn over the record's predictive velocity grid; a non-final fit is labelled NOT
        FINAL; G_c (J/m^2) is a dashed line.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: new log-log axes).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    from gvfit.report.bands import best_fit_G

    ax = ax if ax is not None else new_axes()
    colours = [f"C{i % 10}" for i in range(len(fits))]
    for (name, result, pts), c in zip(fits, colours, strict=True):
        if pts.available:
            V = np.geomspace(pts.V.min() / 3, pts.V.max() * 3, 200)
            draw_points(ax, pts.V, pts.G, colour=c, ms=3.5)
        else:
            V = np.asarray(result.predictive.get("V") or [], float)
        G = best_fit_G(result, V) if V.size else None
        tag = "" if result.final else " (NOT FINAL)"
        if G is not None:
            ax.plot(V, G, color=c, lw=1.4, label=f"{name}{tag}")
        gc = result.derived.get("G_c")
        if gc is not None and gc.median is not None:
            ax.axhline(gc.median, color=c, lw=0.7, ls="--")
    gv_axes(ax)
    ax.legend(fontsize=7, frameon=False, loc="upper left")
    return ax


def plot_scaling(fit, G_c_summaries: dict, ax=None):
    """Plot log G_c against log x with intervals and the fitted power law (band: 95 % of b).

    Parameters
    ----------
    fit : ScalingFit
        The power law G_c = A x^b across formulations (:class:`gvfit.fitting.scaling.ScalingFit`);
        its stated expected exponent, when there is one, is drawn dashed.
    G_c_summaries : dict of str to Estimate
        G_c summary (J/m^2) of every formulation named in ``fit.x``; each needs a median and a
        95 % interval.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default: new axes).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on (log-log).
    """
    ax = ax if ax is not None else new_axes((5.2, 4.0))
    names = list(fit.x)
    x = np.array([fit.x[k] for k in names])
    for k, xi in zip(names, x, strict=True):
        s = G_c_summaries[k]
        ax.errorbar(
            [xi], [s.median], yerr=[[s.median - s.ci95[0]], [s.ci95[1] - s.median]], fmt="o", color="k", ms=5, capsize=3
        )
        ax.annotate(f" {k}", (xi, s.median), fontsize=7)
    xx = np.geomspace(x.min() / 1.3, x.max() * 1.3, 50)
    x0 = np.exp(np.mean(np.log(x)))
    A = fit.prefactor_at_median_x.median
    ax.plot(xx, A * (xx / x0) ** fit.exponent.median, color="#d62728", label=f"fit: b = {fit.exponent.median:.3g}")
    lo, hi = fit.exponent.ci95
    ax.fill_between(
        xx, A * (xx / x0) ** lo, A * (xx / x0) ** hi, color="#d62728", alpha=0.12, lw=0, label="95 % range of b"
    )
    if getattr(fit, "expected", None) is not None:
        ax.plot(
            xx,
            A * (xx / x0) ** fit.expected,
            color="0.4",
            ls="--",
            lw=0.9,
            label=f"b = {fit.expected:g} ({fit.assumption or 'stated assumption'})",
        )
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(f"{fit.variable} [{fit.unit}]")
    ax.set_ylabel("G_c [J/m²]")
    ax.legend(fontsize=7, frameon=False)
    return ax
