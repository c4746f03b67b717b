"""The regime map figure: Psi_soft / Psi_hard around the tip (paper Fig. 5b-c)."""

from __future__ import annotations

import numpy as np

from gvfit.report.regime import RegimeMap

COLOURS = {"soft": "#cfe8cf", "visco": "#fbe3b8", "hard": "#b9cdf0"}


def _regime_index(soft, hard) -> np.ndarray:
    idx = np.ones(soft.shape)  # viscoelastic
    idx = np.where(soft >= 3.0, 0.0, idx)
    idx = np.where(hard >= 3.0, 2.0, idx)
    return np.where(np.isnan(soft) | np.isnan(hard), np.nan, idx)


def _chi_ticks(ax, chi: np.ndarray) -> None:
    lo, hi = float(chi.min()), float(chi.max())
    ax.set_xlim(lo, hi)
    ticks = [0.0]
    for e in range(-2, 9, 2):
        if 10.0**e <= hi * 1.001:
            ticks.append(10.0**e)
        if -(10.0**e) >= lo * 1.001:
            ticks.append(-(10.0**e))
    ax.set_xticks(sorted(ticks))
    ax.set_xticklabels(
        [("0" if t == 0 else f"{'−' if t < 0 else ''}10$^{{{int(np.log10(abs(t)))}}}$") for t in sorted(ticks)],
        fontsize=7,
    )


def plot_regime_map(m: RegimeMap, fig=None, title: str | None = None):
    """Two panels (short, long elements) over (chi, w/w0) with contours Psi = 3, 100.

    Shading: soft-elastic (Psi_soft >= 3, green), viscoelastic (orange), hard-elastic
    (Psi_hard >= 3, blue: the glassy zone). Lines: w0 and w_inf (black dashed), w_c = lam w0
    (red dashed).

    Parameters
    ----------
    m : RegimeMap
        The Psi_soft / Psi_hard grids (:func:`gvfit.report.regime.regime_map`).
    fig : matplotlib.figure.Figure, optional
        Figure to draw on (default: a new Figure).
    title : str, optional
        Figure title (default: lam, Lam and the contour legend).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on.
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    fig = fig if fig is not None else Figure(figsize=(9.0, 4.2), layout="constrained")
    axes = fig.subplots(1, 2, sharey=True, width_ratios=[1, 2])
    cmap = ListedColormap([COLOURS["soft"], COLOURS["visco"], COLOURS["hard"]])
    X, Y = np.meshgrid(m.chi, m.w_ratio)
    panels = (
        ("short elements (length l)", m.short_psi_soft, m.short_psi_hard),
        ("long elements (length (L−l)/2)", m.long_psi_soft, m.long_psi_hard),
    )
    with np.errstate(all="ignore"):
        for ax, (name, soft, hard) in zip(axes, panels, strict=True):
            ax.pcolormesh(
                X, Y, _regime_index(soft, hard), cmap=cmap, vmin=-0.5, vmax=2.5, shading="nearest", rasterized=True
            )
            ls = np.log10(np.where(np.isfinite(soft) & (soft > 0), soft, np.nan))
            lh = np.log10(np.where(np.isfinite(hard) & (hard > 0), hard, np.nan))
            if np.any(np.isfinite(ls)):
                ax.contour(X, Y, ls, levels=np.log10([3.0, 100.0]), colors="#2ca02c", linewidths=[0.9, 1.4])
            if np.any(np.isfinite(lh)):
                ax.contour(X, Y, lh, levels=np.log10([3.0, 100.0]), colors="#1f3f99", linewidths=[0.9, 1.4])
            ax.axhline(m.lam, color="#d62728", ls="--", lw=1.0)
            ax.axhline(m.w_ratio[0], color="k", ls="--", lw=0.8)
            ax.axhline(m.w_ratio[-1], color="k", ls="--", lw=0.8)
            ax.axvline(0.0, color="k", lw=0.6)
            ax.set_xscale("symlog", linthresh=1e-2)
            ax.set_yscale("log")
            _chi_ticks(ax, m.chi if ax is axes[1] else m.chi[m.chi >= 0])
            ax.set_title(name, fontsize=9)
            ax.set_xlabel("χ = x/x₀ (behind the tip < 0 < ahead)")
    axes[0].set_ylabel("applied energy density w/w₀")
    axes[0].annotate(
        "w_c = λw₀", xy=(0.02, m.lam), xycoords=("axes fraction", "data"), va="bottom", fontsize=7, color="#d62728"
    )
    handles = [
        Patch(color=COLOURS["soft"], label="soft-elastic (Ψ_soft ≥ 3)"),
        Patch(color=COLOURS["visco"], label="viscoelastic"),
        Patch(color=COLOURS["hard"], label="hard-elastic / glassy (Ψ_hard ≥ 3)"),
    ]
    fig.legend(handles=handles, loc="outside lower center", ncols=3, fontsize=7, frameon=False)
    fig.suptitle(
        title
        or f"regime map for λ = {m.lam:.3g}, Λ = {m.Lam:.3g}  (contours Ψ = 3 thin, "
        "100 thick; green Ψ_soft, blue Ψ_hard)",
        fontsize=9,
    )
    return fig
