"""Charts of the lattice benchmark (matplotlib, Agg; one function per figure)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def spacing_map_chart(path: Path, smap: dict[str, Any]) -> None:
    """Heat map of |ln(nu_sim/nu_exact)| over (w/w0, a/x0); hatched: the lattice crack is trapped.

    Parameters
    ----------
    path : pathlib.Path
        Where the figure is saved (format from the suffix).
    smap : dict
        The study of :func:`gvfit.bench.lattice.spacing_map`.
    """
    plt = _plt()
    a = np.asarray(smap["spacings"])
    w = np.asarray(smap["w_ratio"])
    z = np.array([[np.nan if v is None else v for v in row] for row in smap["abs_ln_ratio"]])
    trapped = np.asarray(smap["arrested"])
    fig, ax = plt.subplots(figsize=(6.4, 4.2), layout="constrained")
    pc = ax.pcolormesh(w, a, np.log10(np.maximum(z, 1e-4)), shading="nearest", cmap="viridis", vmin=-4, vmax=1)
    if trapped.any():
        ax.pcolormesh(
            w,
            a,
            np.where(trapped, 1.0, np.nan),
            shading="nearest",
            cmap="Greys",
            vmin=0,
            vmax=1.2,
            hatch="//",
            alpha=0.6,
        )
    if np.isfinite(z).sum() > 4:
        ax.contour(
            w,
            a,
            np.log10(np.maximum(np.nan_to_num(z, nan=10.0), 1e-4)),
            levels=[math.log10(0.05)],
            colors="w",
            linewidths=1.2,
        )
    ax.set_xscale("log")
    ax.set_yscale("log")
    lam, Lam = smap["lam"], smap["Lam"]
    ax.axvline(lam, color="tab:red", ls="--", lw=0.8)
    ax.axhline(1.0 / math.sqrt(lam), color="w", ls=":", lw=0.8)
    ax.axhline(2.45, color="tab:orange", ls=":", lw=0.8)
    ax.set_xlabel("w/w0 (applied energy density)")
    ax.set_ylabel("lattice spacing a/x0")
    ax.set_title(
        f"|ln(nu_lattice/nu_exact)|, lam={lam:g}, Lam={Lam:g}\n(white: 0.05; red: w_c; dotted: x0/sqrt(lam), a = l)",
        fontsize=9,
    )
    fig.colorbar(pc, ax=ax, label="log10 |ln(nu_sim/nu_exact)|")
    fig.savefig(path, dpi=120)
    plt.close(fig)


def mass_map_chart(path: Path, mmap: dict[str, Any]) -> None:
    """nu_sim against w/w_inf for each mass, with the exact (overdamped continuum) curve.

    Parameters
    ----------
    path : pathlib.Path
        Where the figure is saved (format from the suffix).
    mmap : dict
        The study of :func:`gvfit.bench.lattice.mass_map`.
    """
    plt = _plt()
    import gvfit.model as m

    Lam = float(mmap["Lam"])
    lam = math.inf if mmap["lam"] == "inf" else float(mmap["lam"])
    top = float(m.w_inf_ratio(lam, Lam))
    fig, (hm, ax) = plt.subplots(1, 2, figsize=(11.0, 4.2), layout="constrained")
    masses = list(mmap["masses"])
    ws = list(mmap["w_ratio"])
    z = np.full((len(masses), len(ws)), np.nan)
    for r in mmap["rows"]:
        if r["abs_ln_ratio"] is not None:
            z[masses.index(r["mass"]), ws.index(r["w_ratio"])] = r["abs_ln_ratio"]
    labels = [f"{mm:g}" for mm in masses]
    pc = hm.pcolormesh(
        np.arange(len(ws)),
        np.arange(len(masses)),
        np.log10(np.maximum(z, 1e-4)),
        shading="nearest",
        cmap="viridis",
        vmin=-3,
        vmax=1,
    )
    hm.set_xticks(np.arange(len(ws)), [f"{1 - w / top:.0e}" for w in ws], rotation=45, fontsize=7)
    hm.set_yticks(np.arange(len(masses)), labels)
    hm.set_xlabel("1 - w/w_inf")
    hm.set_ylabel("mass (V0/c_s)^2")
    hm.set_title("log10 |ln(nu_lattice/nu_exact)|", fontsize=9)
    fig.colorbar(pc, ax=hm)
    wf = 1.0 - np.logspace(-4.5, -0.05, 300)
    ax.loglog(1.0 - wf, np.asarray(m.nu_of_w(wf * top, lam, Lam)), color="k", label="exact (a->0, no inertia)")
    for mass in mmap["masses"]:
        rows = [r for r in mmap["rows"] if r["mass"] == mass and r["status"] == "steady"]
        x = [1.0 - r["w_ratio"] / top for r in rows]
        y = [r["nu_simulated"] for r in rows]
        line = ax.loglog(
            x, y, "o-", ms=4, label=f"lattice, mass={mass:g}" + (f" (c_s={1 / math.sqrt(mass):.3g})" if mass else "")
        )
        if mass:
            ax.axhline(1.0 / math.sqrt(mass), color=line[0].get_color(), ls=":", lw=0.8)
    ax.invert_xaxis()
    ax.set_xlabel("1 - w/w_inf")
    ax.set_ylabel("nu = V/V0")
    ax.set_title(
        f"inertia replaces the divergence at w_inf (lam={mmap['lam']}, Lam={Lam:g}, a/x0={mmap['spacing']:g})",
        fontsize=9,
    )
    ax.legend(fontsize=7)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def cost_chart(path: Path, c: dict[str, Any]) -> None:
    """Seconds per simulated velocity against nodes (left) and w/w0 (right), both methods.

    Parameters
    ----------
    path : pathlib.Path
        Where the figure is saved (format from the suffix).
    c : dict
        The study of :func:`gvfit.bench.lattice.cost`.
    """
    plt = _plt()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9.0, 3.8), layout="constrained")
    for meth, mk in (("accelerated", "o-"), ("integrate", "s--")):
        n = [r["nodes"] for r in c["by_nodes"]]
        a1.loglog(n, [r[meth]["seconds"] for r in c["by_nodes"]], mk, label=meth)
        a2.loglog([r["w_ratio"] for r in c["by_w"]], [r[meth]["seconds"] for r in c["by_w"]], mk, label=meth)
    for r in c["by_w"]:
        if r["integrate"]["status"] != "steady":
            a2.annotate("budget spent", (r["w_ratio"], r["integrate"]["seconds"]), fontsize=7)
    a1.set_xlabel("nodes")
    a1.set_ylabel("CPU seconds per simulated velocity (median)")
    a2.set_xlabel("w/w0 (a/x0 = 0.05)")
    from matplotlib.ticker import NullFormatter

    for ax in (a1, a2):
        ax.legend(fontsize=8)
        ax.xaxis.set_minor_formatter(NullFormatter())
    fig.suptitle(f"lattice cost, lam={c['lam']:g}, Lam={c['Lam']:g}", fontsize=9)
    fig.savefig(path, dpi=120)
    plt.close(fig)
