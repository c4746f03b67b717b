"""Figures that the lattice benchmark's documentation quotes, derived from its four JSON files.

The studies of :mod:`gvfit.bench.lattice` write one row per simulated velocity; the prose of
``reports/benchmarks/lattice/README.md`` quotes ranges, growth exponents and medians over those
rows. This module computes them (no simulation: it reads the rows) and writes
``lattice_summary.json`` next to the rows, so that every quoted figure is a
:mod:`gvfit.bench.claims` claim of a committed JSON file::

    python -m gvfit.bench.lattice_summary reports/benchmarks/lattice/full

``gvfit bench --only lattice`` writes the summary as well.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

import gvfit.model as m

#: slow branch away from the threshold and from the jump, in w/w0 (lam = 1e3 map)
SLOW_BRANCH = (2.5, 150.0)
#: "the lattice runs at the terminal velocity": nu_sim / c_s at least this
TERMINAL = 0.9


def _lam(v: Any) -> float:
    return math.inf if v == "inf" else float(v)


def _growth(x: list[float], y: list[float]) -> float:
    """Least-squares exponent b of y ~ x^b (log-log)."""
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def convergence(conv: dict[str, Any]) -> dict[str, Any]:
    """Observed orders at the finest pair by material kind, smallest errors, cost per point.

    Parameters
    ----------
    conv : dict
        The rows of ``lattice_convergence.json`` (:func:`gvfit.bench.lattice.convergence`).

    Returns
    -------
    dict of str to object
        The derived figures the documentation quotes.
    """
    last: dict[str, list[float]] = {"zener": [], "kelvin_voigt": []}
    for o in conv["orders"]:
        p = o["observed_order"][-1]
        if p is not None:
            last["kelvin_voigt" if o["lam"] == "inf" else "zener"].append(p)
    kv = [abs(o["delta_ln_w"][-1]) for o in conv["orders"] if o["lam"] == "inf"]
    cases = []
    for lam, Lam in dict.fromkeys((r["lam"], r["Lam"]) for r in conv["rows"]):
        rows = [r for r in conv["rows"] if r["lam"] == lam and r["Lam"] == Lam]
        cases.append(
            {
                "lam": lam,
                "Lam": Lam,
                "median_seconds": float(np.median([r["seconds"] for r in rows])),
                "nodes_min": min(r["nodes"] for r in rows),
                "nodes_max": max(r["nodes"] for r in rows),
            }
        )
    return {
        "finest_order_zener": {"min": min(last["zener"]), "max": max(last["zener"])},
        "finest_order_kelvin_voigt": {"min": min(last["kelvin_voigt"]), "max": max(last["kelvin_voigt"])},
        "smallest_abs_delta_kelvin_voigt": min(kv),
        "points": sum(r["delta_ln_w"] is not None for r in conv["rows"]),
        "points_lattice_slower": sum(r["delta_ln_w"] is not None and r["delta_ln_w"] < 0 for r in conv["rows"]),
        "max_seconds": max(r["seconds"] for r in conv["rows"]),
        "front_length_over_x0_lam1e3": 1.0 / math.sqrt(1e3),
        "cost_by_case": cases,
    }


def spacing_map(smap: dict[str, Any]) -> dict[str, Any]:
    """Table cells ("trap" or |ln ratio|), slow-branch and near-threshold ranges, fast-branch factors.

    Parameters
    ----------
    smap : dict
        The rows of ``lattice_spacing_map.json`` (:func:`gvfit.bench.lattice.spacing_map`).

    Returns
    -------
    dict of str to object
        The derived figures the documentation quotes.
    """
    a = np.asarray(smap["spacings"])
    w = np.asarray(smap["w_ratio"])
    z = np.array([[np.nan if v is None else v for v in row] for row in smap["abs_ln_ratio"]])
    trap = np.asarray(smap["arrested"])
    cells = [
        ["trap" if t else ("n/a" if v is None else f"{v:.3f}") for v, t in zip(row, tr, strict=True)]
        for row, tr in zip(smap["abs_ln_ratio"], smap["arrested"], strict=True)
    ]
    slow = (w > SLOW_BRANCH[0]) & (w < SLOW_BRANCH[1])
    small = a <= 0.12
    w_c = _lam(smap["lam"])
    w_inf = float(m.w_inf_ratio(_lam(smap["lam"]), float(smap["Lam"])))
    fast = (w > w_c) & (w < 0.5 * w_inf)  # above the jump, off the plateau at w_inf
    rows = [r for r in smap["rows"] if r["ratio"] is not None and r["w_ratio"] > w_c]
    at_l = z[-1][slow & ~trap[-1]]
    thr_ok = [i for i in range(len(a)) if not trap[i][0]]
    return {
        "cells": cells,
        "slow_branch": {
            "w_min": float(w[slow].min()),
            "w_max": float(w[slow].max()),
            "max_small_spacing": float(np.nanmax(z[np.ix_(small, slow)])),
            "largest_small_spacing": float(a[small].max()),
            "at_a_eq_l_min": float(at_l.min()),
            "at_a_eq_l_max": float(at_l.max()),
        },
        "threshold": {
            "w": float(w[0]),
            "untrapped_min": float(np.nanmin(z[thr_ok, 0])),
            "untrapped_max": float(np.nanmax(z[thr_ok, 0])),
            "largest_untrapped_spacing": float(a[thr_ok].max()),
            "smallest_trapped_spacing": float(a[trap[:, 0]].min()),
            "largest_trapped_w_at_a_eq_l": float(w[trap[-1]].max()),
        },
        "fast_branch": {
            "w_min": float(w[fast].min()),
            "w_max": float(w[fast].max()),
            "at_a_eq_l_min": float(np.nanmin(z[-1][fast])),
            "at_a_eq_l_max": float(np.nanmax(z[-1][fast])),
            "points_above_w_c": len(rows),
            "points_lattice_slower": sum(r["ratio"] < 1 for r in rows),
        },
    }


def mass_map(mmap: dict[str, Any]) -> dict[str, Any]:
    """nu_sim/c_s (c_s = V0/sqrt(mass)) per mass and energy, and where it reaches the terminal speed.

    Parameters
    ----------
    mmap : dict
        The rows of ``lattice_mass_map.json`` (:func:`gvfit.bench.lattice.mass_map`).

    Returns
    -------
    dict of str to object
        The derived figures the documentation quotes.
    """
    lam, Lam = _lam(mmap["lam"]), float(mmap["Lam"])
    w_inf = float(m.w_inf_ratio(lam, Lam))
    out = []
    for mass in mmap["masses"]:
        rows = [r for r in mmap["rows"] if r["mass"] == mass]
        if not mass:
            continue
        cs = 1.0 / math.sqrt(mass)
        ratio = [r["nu_simulated"] / cs for r in rows]
        reach = next(i for i, v in enumerate(ratio) if v >= TERMINAL)
        out.append(
            {
                "mass": mass,
                "c_s_over_V0": cs,
                "w_over_w_inf": [r["w_ratio"] / w_inf for r in rows],
                "nu_over_c_s": ratio,
                "reached_at_w_over_w_inf": rows[reach]["w_ratio"] / w_inf,
                "exact_nu_over_c_s_there": rows[reach]["nu_exact"] / cs,
            }
        )
    there = [o["exact_nu_over_c_s_there"] for o in out]
    return {
        "terminal_fraction": TERMINAL,
        "by_mass": out,
        "exact_over_c_s_at_reach": {"min": min(there), "max": max(there)},
    }


def cost(c: dict[str, Any]) -> dict[str, Any]:
    """Growth exponents with the number of nodes, ranges over the energies, exact speeds there.

    Parameters
    ----------
    c : dict
        The rows of ``lattice_cost.json`` (:func:`gvfit.bench.lattice.cost`).

    Returns
    -------
    dict of str to object
        The derived figures the documentation quotes.
    """
    bn = c["by_nodes"]
    nodes = [r["nodes"] for r in bn]
    per_step = [r["integrate"]["seconds_per_step"] for r in bn]
    steady = [r for r in c["by_w"] if r["integrate"]["status"] == "steady"]
    spent = [r for r in c["by_w"] if r["integrate"]["status"] != "steady"]
    periods = [r["accelerated"]["breaks"] for r in bn]
    return {
        "step_growth_exponent": _growth(nodes, per_step),
        "step_seconds_min": min(per_step),
        "step_seconds_max": max(per_step),
        "integrate_growth_exponent": _growth(nodes, [r["integrate"]["seconds"] for r in bn]),
        "accelerated_growth_exponent": _growth(nodes, [r["accelerated"]["seconds"] for r in bn]),
        "periods_min": min(periods),
        "periods_max": max(periods),
        "periods_by_w_min": min(r["accelerated"]["breaks"] for r in c["by_w"]),
        "periods_by_w_max": max(r["accelerated"]["breaks"] for r in c["by_w"]),
        "integrate_steady_count": len(steady),
        "budget_spent_seconds_min": min(r["integrate"]["seconds"] for r in spent) if spent else None,
        "budget_spent_seconds_max": max(r["integrate"]["seconds"] for r in spent) if spent else None,
        "nu_exact_by_w": [float(m.nu_of_w(r["w_ratio"], float(c["lam"]), float(c["Lam"]))) for r in c["by_w"]],
    }


def summarise(conv: dict[str, Any], smap: dict[str, Any], mmap: dict[str, Any], c: dict[str, Any]) -> dict[str, Any]:
    """Every derived figure of the lattice documentation, from the four studies' rows.

    Parameters
    ----------
    conv : dict
        The convergence study.
    smap : dict
        The spacing map.
    mmap : dict
        The mass map.
    c : dict
        The cost study.

    Returns
    -------
    dict of str to dict
        The summaries under ``convergence``, ``spacing_map``, ``mass_map`` and ``cost``.
    """
    return {
        "convergence": convergence(conv),
        "spacing_map": spacing_map(smap),
        "mass_map": mass_map(mmap),
        "cost": cost(c),
    }


def from_folder(folder: Path) -> dict[str, Any]:
    """Read the four ``lattice_*.json`` of one run and summarise them (with the run's command).

    Parameters
    ----------
    folder : pathlib.Path
        A run's output folder.

    Returns
    -------
    dict of str to object
        The run's command, how the summary was derived, and :func:`summarise`.

    Raises
    ------
    OSError
        When one of the four files is missing.
    """
    parts = [
        json.loads((folder / f"lattice_{n}.json").read_text())
        for n in ("convergence", "spacing_map", "mass_map", "cost")
    ]
    return {
        "command": parts[0]["command"],
        "derived_by": "python -m gvfit.bench.lattice_summary " + str(folder),
        **summarise(*parts),
    }


def main(argv: list[str] | None = None) -> int:
    """Command line: write ``lattice_summary.json`` in each given run folder.

    Parameters
    ----------
    argv : list of str, optional
        The run folders (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        0.
    """
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folders", nargs="+", type=Path)
    for folder in ap.parse_args(argv).folders:
        path = folder / "lattice_summary.json"
        path.write_text(json.dumps(from_folder(folder), indent=1) + "\n")
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
