"""Trace and corner plots of the posterior chain (in the coordinates the sampler uses)."""

from __future__ import annotations

import logging

import numpy as np

from gvfit.errors import keyword
from gvfit.report.errors import ReportError


class _DropCornerNoise(logging.Filter):
    def filter(self, record: logging.LogRecord) -> bool:
        return "Too few points to create valid contours" not in record.getMessage()


def _labels(result) -> list[str]:
    coords = (result.diagnostics.get("least_squares") or {}).get("coordinates")
    names = list(result.chain_names)
    if coords and len(coords) == len(names):
        return list(coords)
    from gvfit.fitting.coords import Coordinates
    from gvfit.fitting.parameters import default_parameter

    return list(Coordinates(tuple(default_parameter(n) for n in names)).labels)


def _need_chain(result) -> np.ndarray:
    if result.chain is None:
        kw = keyword("mcmc", False)
        raise ReportError(
            f"no posterior chain in this result (fitted with {kw}): trace and corner plots need MCMC",
            value=result.status,
        ).naming(kw)
    return np.asarray(result.chain)


def _sampled(result, chain: np.ndarray) -> tuple[np.ndarray, list[str], list[str]]:
    """(chain, labels, gate keys) in the coordinates the sampler and its gate use.

    Where those are the data's (:class:`gvfit.fitting.coords.Coordinates`, system "data":
    log10 G_c, log10 V1, log10 V2, log10(lam - 1), then the noise; the gate's tau, ESS and
    R-hat are keyed by these names), the stored chain is mapped there with the derived
    quantities' formulas (:func:`gvfit.fitting.derived.derived_samples`: G_c = lam G0,
    V1 = V_jump_start, V2 = V_jump_end); else (e.g. a Kelvin-Voigt fit) the stored coordinates.
    """
    from gvfit.fitting.coords import NOISE_PAIR, Coordinates, pair_of
    from gvfit.fitting.derived import derived_samples
    from gvfit.fitting.parameters import MODEL_PARAMETERS, default_parameter

    names = list(result.chain_names)
    tau = (result.diagnostics.get("gate") or {}).get("tau") or {}
    if not (set(MODEL_PARAMETERS) <= set(names) and "G_c" in tau):
        return chain, _labels(result), names
    params = {n: default_parameter(n) for n in names}
    x = {n: params[n].from_coord(chain[..., j]) for j, n in enumerate(names)}
    d = derived_samples(x, None)
    data = {"G_c": d["G_c"], "V1": d["V_jump_start"], "V2": d["V_jump_end"]}
    coords = Coordinates(tuple(params.values()), system="data")
    if coords.noise_pair:  # errors in variables: the noise pair, from the stored log10 sigma, log10 sigma_V
        pair = pair_of(chain[..., names.index("sigma")], chain[..., names.index("sigma_V")])
        data.update({n: 10.0**v for n, v in zip(NOISE_PAIR, pair, strict=True)})
    cols = [np.log10(data[n]) if n in data else chain[..., names.index(n)] for n in coords.names]
    return np.stack(cols, axis=-1), list(coords.labels), list(coords.names)


def plot_trace(result, fig=None):
    """One panel per coordinate: every walker against step, burn-in shaded; returns the Figure.

    Parameters
    ----------
    result : FitResult
        A fit with a posterior chain (MCMC).
    fig : matplotlib.figure.Figure, optional
        Figure to draw on (default: a new Figure sized to the number of coordinates).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on.

    Raises
    ------
    ReportError
        When the result has no chain (fitted without MCMC).
    """
    from matplotlib.figure import Figure

    chain, labels, keys = _sampled(result, _need_chain(result))
    steps, walkers, k = chain.shape
    fig = fig if fig is not None else Figure(figsize=(7.0, 1.35 * k + 0.6), layout="constrained")
    axes = fig.subplots(k, 1, sharex=True, squeeze=False)[:, 0]
    discard = int((result.diagnostics.get("gate") or {}).get("discard") or 0)
    tau = (result.diagnostics.get("gate") or {}).get("tau") or {}
    x = np.arange(steps) * getattr(result, "chain_thin", 1)  # a saved chain keeps every k-th step
    for j, (ax, lab) in enumerate(zip(axes, labels, strict=True)):
        ax.plot(x, chain[:, :, j], color="k", alpha=max(0.05, min(0.3, 8.0 / walkers)), lw=0.5, rasterized=True)
        ax.axvspan(0, discard, color="0.85", lw=0)
        ax.set_ylabel(lab, fontsize=8)
        t = tau.get(keys[j])
        if t is not None:
            ax.text(0.995, 0.92, f"τ = {t:.1f}", transform=ax.transAxes, ha="right", va="top", fontsize=7)
    axes[-1].set_xlabel(f"step (grey: burn-in of {discard} steps, discarded)")
    return fig


def plot_corner(result, fig=None, max_points: int = 20000):
    """Corner plot of the kept draws in the sampled coordinates (log10 G_c first); returns the Figure.

    Where the sampler works in the data's coordinates (G_c, V1, V2, lam - 1) those are drawn,
    so a direction the data leave to the prior (lam under the scaling-limit scene) is one
    panel running to its bounds, not four ridges of G0, V0, lam, Lam.

    Parameters
    ----------
    result : FitResult
        A fit with a posterior chain (MCMC); the burn-in is discarded.
    fig : matplotlib.figure.Figure, optional
        Figure to draw on (default: a new square Figure).
    max_points : int
        At most this many kept draws are plotted (a fixed-seed random subset beyond it).

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on.

    Raises
    ------
    ReportError
        When the result has no chain (fitted without MCMC).
    """
    import corner
    from matplotlib.figure import Figure

    from gvfit.report.draws import chain_draws

    _need_chain(result)
    kept, _ = result.kept_chain()
    kept, labels, keys = _sampled(result, np.asarray(kept))
    flat = kept.reshape(-1, kept.shape[-1])
    if "G_c" not in keys:
        d = chain_draws(result, max_draws=None)
        G_c = None if d is None else d.get("G_c")
        if G_c is not None and np.all(np.isfinite(G_c)) and G_c.size == flat.shape[0]:
            flat = np.column_stack([flat, np.log10(G_c)])
            labels.append("log10(G_c)")
    if flat.shape[0] > max_points:
        flat = flat[np.random.default_rng(0).choice(flat.shape[0], max_points, replace=False)]
    k = flat.shape[1]
    fig = fig if fig is not None else Figure(figsize=(1.55 * k + 0.6, 1.55 * k + 0.6))
    # corner logs "Too few points to create valid contours" on the root logger for narrow
    # (e.g. fixed-looking) marginals; the plot is still right, so keep the report's log clean
    root = logging.getLogger()
    quiet = _DropCornerNoise()
    root.addFilter(quiet)
    try:
        corner.corner(
            flat,
            labels=labels,
            fig=fig,
            quantiles=[0.16, 0.5, 0.84],
            show_titles=True,
            title_fmt=".3g",
            title_kwargs={"fontsize": 7},
            label_kwargs={"fontsize": 7},
            plot_datapoints=flat.shape[0] < 3000,
        )
    finally:
        root.removeFilter(quiet)
    for ax in fig.axes:
        ax.tick_params(labelsize=6)
        for artist in (*ax.collections, *ax.images):
            artist.set_rasterized(True)  # keeps the SVG small (~100 kB, not MB)
    return fig
