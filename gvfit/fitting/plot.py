"""The plot of one fit: data, best fit and 68 %/95 % posterior predictive bands on log-log axes.

:meth:`FitResult.plot` and the report's figure both draw it. It takes an optional ``ax`` and
returns it; without one it makes a :class:`matplotlib.figure.Figure` (no pyplot, so no global
state). matplotlib is imported only when a plot is made; nothing here calls ``plt.show()``.
The points come from the record (``result.data.points``) unless others are given.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from gvfit.fitting.predict import predict

BAND = "#1f77b4"
LEVEL_COLOURS = {"G0": "0.35", "G_c": "#d62728", "G_inf": "0.35"}


def new_axes(figsize: tuple[float, float] = (6.4, 4.4)):
    """A fresh Axes on its own Figure (constrained layout).

    Parameters
    ----------
    figsize : tuple of (float, float), optional
        Figure width and height, inches.

    Returns
    -------
    matplotlib.axes.Axes
        The Axes of a new :class:`matplotlib.figure.Figure` not registered with pyplot.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    return fig.add_subplot()


def draw_points(ax: Any, V: Any, G: Any, *, colour: str = "k", label: str | None = None, ms: float = 4.0) -> Any:
    """Measured points as every gvfit plot draws them: open circles (V in m/s, G in J/m^2 or any y).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    V : array_like
        Crack velocities, m/s (the x values).
    G : array_like
        Fracture energies, J/m^2 (or any y values), same length as ``V``.
    colour : str, optional
        Marker edge colour; black points get a white face, others none.
    label : str or None, optional
        Legend label.
    ms : float, optional
        Marker size, points.

    Returns
    -------
    list of matplotlib.lines.Line2D
        What ``ax.plot`` returns.
    """
    return ax.plot(V, G, "o", ms=ms, mfc="white" if colour == "k" else "none", mec=colour, mew=0.9, label=label)


def gv_axes(ax: Any) -> Any:
    """Log-log G-V axes with the labels every G-V plot uses.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The Axes to set up.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``, with log scales and the V [m/s] and G [J/m^2] labels.
    """
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("crack velocity V [m/s]")
    ax.set_ylabel("fracture energy G [J/m²]")
    return ax


def _record_points(result: Any) -> Any:
    from types import SimpleNamespace

    rec = getattr(result.data, "points", None)
    V, G = rec.arrays() if rec is not None else (np.empty(0), np.empty(0))
    return SimpleNamespace(V=V, G=G, available=V.size > 0)


def plot_fit(
    result: Any,
    ax: Any = None,
    *,
    points: Any = None,
    label: str | None = None,
    bands: bool = True,
    levels: bool = True,
) -> Any:
    """Data, best fit and 68 %/95 % posterior predictive bands on log-log G-V axes.

    Parameters
    ----------
    result : FitResult
        The fit record whose best fit and predictive bands are drawn.
    ax : matplotlib Axes, optional
        Axes to draw on (default: new log-log axes).
    points : object with arrays ``V`` (m/s) and ``G`` (J/m^2), optional
        The points to draw (default: the record's own, ``result.data.points``).
    label : str, optional
        Legend label of the data.
    bands, levels : bool
        Draw the predictive bands; mark G0, G_c, G_inf and the jump velocities.

    Returns
    -------
    Axes
    """
    ax = ax if ax is not None else new_axes()
    pts = points if points is not None else _record_points(result)
    available = bool(getattr(pts, "available", np.asarray(pts.V).size > 0))
    grid_V = np.geomspace(pts.V.min() / 5, pts.V.max() * 5, 200) if available else None
    b = predict(result, grid_V)
    if bands:
        if b.new_ci95 is not None:
            ax.fill_between(b.V, *b.new_ci95, color=BAND, alpha=0.15, lw=0, label="95 % predictive (new measurement)")
        if b.new_ci68 is not None:
            ax.fill_between(b.V, *b.new_ci68, color=BAND, alpha=0.30, lw=0, label="68 % predictive")
        if b.curve_ci95 is not None:
            ax.plot(b.V, b.curve_ci95[0], color=BAND, lw=0.6, ls=":")
            ax.plot(b.V, b.curve_ci95[1], color=BAND, lw=0.6, ls=":", label="95 % band of the curve")
    if b.best is not None:
        ax.plot(b.V, b.best, color="k", lw=1.5, label="best fit (least squares)")
    if available:
        draw_points(ax, pts.V, pts.G, label=label or "data")
    gv_axes(ax)
    if levels:
        _levels(ax, result, pts)
    if not result.final:
        ax.text(
            0.5,
            0.5,
            "NOT FINAL",
            transform=ax.transAxes,
            ha="center",
            va="center",
            fontsize=36,
            color="#d62728",
            alpha=0.25,
            rotation=20,
            weight="bold",
        )
    ax.legend(fontsize=7, loc="upper left", frameon=False)
    return ax


def _levels(ax: Any, result: Any, pts: Any) -> None:
    d = result.derived
    ymin, ymax = ax.get_ylim()
    G0 = result.parameters.get("G0")
    marks = (("G0", "G₀", G0), ("G_c", "G_c", d.get("G_c")), ("G_inf", "G∞", d.get("G_inf")))
    for key, name, s in marks:
        if s is None or s.median is None:
            continue
        if not ymin <= s.median <= ymax * 3:
            ax.annotate(
                f"{name} = {s.median:.3g} J/m² (off scale)",
                xy=(0.99, 0.02 if s.median < ymin else 0.97),
                xycoords="axes fraction",
                ha="right",
                va="bottom" if s.median < ymin else "top",
                fontsize=7,
                color=LEVEL_COLOURS[key],
            )
            continue
        ax.axhline(s.median, color=LEVEL_COLOURS[key], lw=0.8, ls="--")
        if s.ci95 is not None and key == "G_c":
            ax.axhspan(*s.ci95, color=LEVEL_COLOURS[key], alpha=0.12, lw=0)
        ax.annotate(
            f"{name} = {s.median:.4g} J/m²",
            xy=(0.99, s.median),
            xycoords=("axes fraction", "data"),
            ha="right",
            va="bottom",
            fontsize=7,
            color=LEVEL_COLOURS[key],
        )
    xmin, xmax = ax.get_xlim()
    for key, name in (("V_jump_start", "√λ V₀"), ("V_jump_end", "√Λ V₀")):
        s = d.get(key)
        if s is None or s.median is None or not xmin <= s.median <= xmax:
            continue
        ax.axvline(s.median, color="#ff7f0e", lw=0.8, ls=":")
        ax.annotate(
            f"{name}\n{s.median:.3g} m/s",
            xy=(s.median, 0.02),
            xycoords=("data", "axes fraction"),
            ha="center",
            va="bottom",
            fontsize=7,
            color="#ff7f0e",
            bbox={"fc": "white", "ec": "none", "alpha": 0.7, "pad": 1},
        )
    ax.set_ylim(ymin, ymax)
