"""Charts of the benchmark results (matplotlib, imported lazily, Agg backend)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def pareto_front(cost: Sequence[float], error: Sequence[float]) -> list[int]:
    """Indices of the points no other point beats in both cost and error (lower is better).

    Parameters
    ----------
    cost : sequence of float
        Cost of each point (e.g. seconds per call).
    error : sequence of float
        Error of each point, same length as ``cost``.

    Returns
    -------
    list of int
        The indices of the non-dominated points, in order of increasing cost.
    """
    idx = []
    for i, (c, e) in enumerate(zip(cost, error, strict=True)):
        if not any((c2 <= c and e2 <= e) and (c2 < c or e2 < e) for c2, e2 in zip(cost, error, strict=True)):
            idx.append(i)
    return sorted(idx, key=lambda i: cost[i])


def speed_accuracy_chart(
    path: Path,
    labels: Sequence[str],
    cost: Sequence[float],
    error: Sequence[float],
    *,
    xlabel: str,
    ylabel: str,
    title: str,
    median_error: Sequence[float] | None = None,
    floor: float = 1e-17,
    ceiling: float = 1e3,
    series_label: str = "max error",
) -> None:
    """Log-log scatter of cost against error with the Pareto front.

    Optionally the median error is drawn too, as open squares. Exact zeros are drawn at
    ``floor``; non-finite errors (the method returned inf or NaN somewhere) at ``ceiling``
    and marked so. With more than five points they are numbered and named in a key beside
    the axes.

    Parameters
    ----------
    path : pathlib.Path
        Where the figure is saved (format from the suffix).
    labels : sequence of str
        Name of each method.
    cost : sequence of float
        Cost of each method (unit as ``xlabel`` says, e.g. s per point).
    error : sequence of float
        Largest error of each method (e.g. relative error, dimensionless).
    xlabel, ylabel, title : str
        Axis labels and title.
    median_error : sequence of float, optional
        Median error of each method, drawn as open squares.
    floor : float
        Value at which exact zeros are drawn.
    ceiling : float
        Value at which non-finite errors are drawn (errors above it are clipped to it).
    series_label : str
        Legend label of the ``error`` points.
    """
    plt = _plt()
    err = np.array(error, dtype=float)
    shown = np.where(np.isfinite(err), np.clip(err, floor, ceiling), ceiling)
    many = len(labels) > 5
    fig, ax = plt.subplots(figsize=(9.5 if many else 6.4, 4.6), layout="constrained")
    ax.scatter(cost, shown, color="tab:blue", zorder=3, label=series_label)
    if median_error is not None:
        med = np.clip(np.nan_to_num(np.array(median_error, dtype=float), nan=ceiling, posinf=ceiling), floor, ceiling)
        ax.scatter(cost, med, facecolors="none", edgecolors="tab:blue", marker="s", zorder=3, label="median error")
    key = []
    for k, (lab, c, e, raw) in enumerate(zip(labels, cost, shown, err, strict=True)):
        note = "" if np.isfinite(raw) else " (inf/NaN somewhere)"
        if many:
            ax.annotate(str(k + 1), (c, e), textcoords="offset points", xytext=(4, 4), fontsize=8)
            key.append(f"{k + 1}  {lab}{note}")
        else:
            ax.annotate(lab + note, (c, e), textcoords="offset points", xytext=(6, -12 if k % 2 else 5), fontsize=8)
    front = pareto_front(list(cost), list(shown))
    ax.plot(
        np.array(cost)[front],
        shown[front],
        color="tab:orange",
        lw=1.2,
        label=f"Pareto front ({series_label})",
        zorder=2,
    )
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(floor / 3, ceiling * 30)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8, loc="upper center")
    if key:
        fig.text(
            1.0, 0.5, "\n".join(key), fontsize=7.5, va="center", ha="left", family="monospace", transform=ax.transAxes
        )
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def stability_chart(path: Path, smap: Any) -> None:
    """One panel per (method, Lam): green ok, orange inaccurate (> 1e-8), red NaN, black inf.

    Parameters
    ----------
    path : pathlib.Path
        Where the figure is saved (format from the suffix).
    smap : StabilityMap
        The failure codes over the (log10 nu, log10(lam - 1)) grid
        (:class:`gvfit.bench.stability.StabilityMap`).
    """
    plt = _plt()
    from matplotlib.colors import ListedColormap

    methods = list(smap.codes)
    nL = len(smap.Lam_values)
    fig, axes = plt.subplots(
        len(methods),
        nL,
        figsize=(3.2 * nL, 2.6 * len(methods)),
        squeeze=False,
        sharex=True,
        sharey=True,
        layout="constrained",
    )
    cmap = ListedColormap(["#3a9e4f", "#f0a030", "#d03030", "#000000"])
    ext = (smap.log10_nu[0], smap.log10_nu[-1], smap.log10_lam_minus_1[0], smap.log10_lam_minus_1[-1])
    for i, meth in enumerate(methods):
        for j, Lam in enumerate(smap.Lam_values):
            ax = axes[i][j]
            ax.imshow(
                smap.codes[meth][j],
                origin="lower",
                aspect="auto",
                extent=ext,
                cmap=cmap,
                vmin=-0.5,
                vmax=3.5,
                interpolation="nearest",
            )
            bad = np.mean(smap.codes[meth][j] != 0)
            ax.set_title(f"{meth}, Lam=1e{np.log10(Lam):.0f}: {bad:.0%} fail", fontsize=8)
            if i == len(methods) - 1:
                ax.set_xlabel("log10 nu")
            if j == 0:
                ax.set_ylabel("log10(lam-1)")
    fig.suptitle("where each method fails: orange rel. error > 1e-8, red NaN, black inf", fontsize=9)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def asymptote_chart(path: Path, curves: dict[str, Any], target: float) -> None:
    """Log-log chart of each asymptotic form's relative error of w/w0 against nu = V/V0.

    Parameters
    ----------
    path : Path
        Where the figure is saved (format from the suffix).
    curves : dict
        ``"nu"``: the velocities nu = V/V0 (dimensionless); every other key: a form's name
        and its relative errors at those nu (drawn floored at 1e-17).
    target : float
        The accuracy target, drawn as a dashed line.
    """
    plt = _plt()
    nu = np.array(curves["nu"])
    fig, ax = plt.subplots(figsize=(6, 4), layout="constrained")
    for name, err in curves.items():
        if name == "nu":
            continue
        ax.loglog(nu, np.maximum(np.array(err, dtype=float), 1e-17), label=name)
    ax.axhline(target, color="k", ls="--", lw=0.8, label=f"target {target:g}")
    ax.set_xlabel("nu = V/V0")
    ax.set_ylabel("relative error of w/w0")
    ax.set_title("asymptotic forms vs the exact relation (lam=1e3, Lam=1e9)", fontsize=10)
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def situation_chart(path: Path, smap: dict[str, dict[str, Any]]) -> None:
    """Heat map of fitting strategies (columns) over data situations (rows).

    The colour is the median |relative error of G_c|; the text of each cell gives that
    error, the coverage of the 95 % interval and the failures.

    Parameters
    ----------
    path : pathlib.Path
        Where the figure is saved (format from the suffix).
    smap : dict of str to dict of str to StrategyFigures
        Situation -> strategy -> its figures (:func:`gvfit.bench.fit_strategies.situation_map`);
        every situation has the same strategies.
    """
    plt = _plt()
    sits = list(smap)
    strats = list(next(iter(smap.values())))
    err = np.array([[smap[s][k].median_abs_rel_error_G_c for k in strats] for s in sits], dtype=float)
    fig, ax = plt.subplots(figsize=(2.3 * len(strats) + 3, 0.8 * len(sits) + 1.8), layout="constrained")
    im = ax.imshow(
        np.log10(np.clip(np.nan_to_num(err, nan=10.0), 1e-3, 10.0)), cmap="RdYlGn_r", vmin=-3, vmax=1, aspect="auto"
    )
    for i, s in enumerate(sits):
        for j, k in enumerate(strats):
            r = smap[s][k]
            bad = r.n_failed + r.n_not_converged
            e = r.median_abs_rel_error_G_c
            txt = f"{e:.1%}\ncov {r.coverage95:.0%}" if np.isfinite(e) else "no estimate"
            if bad:
                txt += f"\n{bad}/{r.n_datasets} not final"
            ax.text(j, i, txt, ha="center", va="center", fontsize=7)
    ax.set_xticks(range(len(strats)), [k.replace(", ", ",\n") for k in strats], fontsize=7)
    ax.set_yticks(range(len(sits)), sits, fontsize=7)
    fig.colorbar(im, ax=ax, label="log10 median |G_c error| / G_c")
    ax.set_title("which data situations break which fitting approach (SYNTHETIC data)", fontsize=9)
    fig.savefig(path, dpi=120)
    plt.close(fig)
