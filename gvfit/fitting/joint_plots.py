"""Plots of a joint fit: the master curve at Tref and the shift factors a_T(T).

Composable: each takes the result (and the measurements it was fitted to) and an optional
``ax``, draws, and returns the Axes; matplotlib is imported only when a plot is drawn.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from gvfit.fitting.joint_groups import make_groups
from gvfit.fitting.joint_record import JointResult
from gvfit.model import w_ratio

BAND_DRAWS = 200


def _axes(ax: Any) -> Any:
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(6, 4.2))
    return ax


def plot_master_curve(result: JointResult, measurements: Iterable[Any], ax: Any = None) -> Any:
    """Draw every group's data shifted to Tref with the fitted master curve.

    The data at V a_T (posterior-median a_T) with the fitted curve
    G0 w_ratio(V/V0(Tref); lam, Lam) and its 95 % band. Needs the shared G0, V0, lam, Lam.

    Parameters
    ----------
    result : JointResult
        A joint fit with a shared G0, V0, lam, Lam.
    measurements : iterable
        The measurements it fitted, in the same order.
    ax : matplotlib.axes.Axes or None, optional
        Where to draw; None: a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The Axes drawn on.
    """
    ax = _axes(ax)
    rec = result.record
    groups = make_groups(measurements, names=list(rec["groups"]))
    for g in groups:
        la = rec["groups"][g.name].get("log10_aT", {"median": 0.0})["median"]
        ax.loglog(g.V * 10.0**la, np.exp(g.lnG), "o", ms=4, label=g.name)
    lo = min(
        float((g.V * 10.0 ** rec["groups"][g.name].get("log10_aT", {"median": 0.0})["median"]).min()) for g in groups
    )
    hi = max(
        float((g.V * 10.0 ** rec["groups"][g.name].get("log10_aT", {"median": 0.0})["median"]).max()) for g in groups
    )
    V = np.geomspace(lo / 3, hi * 3, 300)
    s = result.samples
    if all(k in s for k in ("G0", "V0", "lam", "Lam")):
        rng = np.random.default_rng(0)
        idx = rng.choice(s["G0"].size, size=min(BAND_DRAWS, s["G0"].size), replace=False)
        curves = s["G0"][idx, None] * w_ratio(V[None, :] / s["V0"][idx, None], s["lam"][idx, None], s["Lam"][idx, None])
        q = np.quantile(curves, [0.025, 0.5, 0.975], axis=0)
        ax.fill_between(V, q[0], q[2], color="0.8", label="95 % band")
        ax.loglog(V, q[1], "k-", lw=1.5, label="fit")
    Tref = rec.get("shift", {}).get("Tref", {}).get("value")
    ax.set_xlabel("V a_T [m/s]" + (f" (shifted to Tref = {Tref - 273.15:.1f} °C)" if Tref else ""))
    ax.set_ylabel("G [J/m²]")
    ax.legend(fontsize=7)
    return ax


def plot_shift_factors(result: JointResult, ax: Any = None) -> Any:
    """Draw log10 a_T of every group against its temperature.

    Medians with 95 % intervals, and the
    fitted WLF/Arrhenius curve (posterior median parameters) when the shift has one.

    Parameters
    ----------
    result : JointResult
        A joint fit with a time-temperature shift.
    ax : matplotlib.axes.Axes or None, optional
        Where to draw; None: a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The Axes drawn on (temperature in degC against log10 a_T).
    """
    ax = _axes(ax)
    rec = result.record
    sh = rec["shift"]
    T, med, lo, hi = [], [], [], []
    for g in rec["groups"].values():
        T.append(g["temperature"]["value"] - 273.15)
        e = g["log10_aT"]
        med.append(e["median"])
        lo.append(e["median"] - e["ci95"][0])
        hi.append(e["ci95"][1] - e["median"])
    ax.errorbar(T, med, yerr=[lo, hi], fmt="o", capsize=3, label="groups (95 %)")
    Tref = sh["Tref"]["value"]
    grid = np.linspace(min(T) - 5, max(T) + 5, 200) + 273.15
    p = {k: v["median"] for k, v in sh["parameters"].items()}
    if sh["kind"] == "wlf":
        from gvfit.model.shift import log10_shift_wlf

        ok = p["C2"] + grid - Tref > 0
        ax.plot(grid[ok] - 273.15, log10_shift_wlf(grid[ok], Tref, p["C1"], p["C2"]), "k-", label="WLF")
    elif sh["kind"] == "arrhenius":
        from gvfit.model.shift import log10_shift_arrhenius

        ax.plot(grid - 273.15, log10_shift_arrhenius(grid, Tref, p["Ea"]), "k-", label="Arrhenius")
    ax.axvline(Tref - 273.15, color="0.6", ls=":")
    ax.set_xlabel("T [°C]")
    ax.set_ylabel("log10 a_T")
    ax.legend(fontsize=8)
    return ax
