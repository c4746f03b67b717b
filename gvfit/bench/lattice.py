"""gvfit bench, part "lattice": where the exact curve describes its lattice, and what a lattice costs.

Four studies of :func:`gvfit.simulate.simulate` (all overdamped unless a mass is given):

* convergence: ln-w discrepancy delta(a) = ln(w_exact(nu_sim)/w) and nu_sim/nu_exact for
  spacings a, a/2, ... at w/w0 = (w_inf/w0)^q, with the observed order of convergence;
* spacing map: |ln(nu_sim/nu_exact)| over (a/x0, w/w0), the discreteness error on the jump;
* mass map: nu_sim over (mass, w/w0) near and beyond w_inf, the terminal velocity that replaces
  the divergence of the overdamped continuum;
* cost: seconds per simulated velocity against the number of nodes and against w/w0, for the
  accelerated period map and for plain time integration (the baseline: running the lattice until
  its break intervals stop changing), same points, same repeats, medians.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any

import numpy as np

import gvfit.model as m
from gvfit.simulate import simulate


def _w_at(q: float, lam: float, Lam: float) -> float:
    return math.exp(q * math.log(float(m.w_inf_ratio(lam, Lam))))


def _record(res: Any, w: float, lam: float, Lam: float) -> dict[str, Any]:
    ne = float(m.nu_of_w(w, lam, Lam))
    ok = res.status == "steady" and res.nu > 0
    delta = math.log(float(m.w_ratio(res.nu, lam, Lam)) / w) if ok else None
    ratio = res.nu / ne if ok and math.isfinite(ne) else None
    return {
        "lam": lam if math.isfinite(lam) else "inf",
        "Lam": Lam,
        "w_ratio": w,
        "spacing": res.spacing,
        "mass": res.mass,
        "status": res.status,
        "nu_simulated": res.nu,
        "nu_simulated_err": res.nu_err,
        "nu_exact": ne if math.isfinite(ne) else None,
        "ratio": ratio,
        "abs_ln_ratio": abs(math.log(ratio)) if ratio else None,
        "delta_ln_w": delta,
        "breaks": res.breaks,
        "steps": res.steps,
        "nodes": res.nodes,
        "seconds": res.seconds,
    }


CASES = ((10.0, 1e4), (1e2, 1e6), (1e3, 1e9), (math.inf, 1e4))


def convergence(quick: bool) -> dict[str, Any]:
    """delta(a) and its observed order at several w for the four (lam, Lam) of the test.

    Parameters
    ----------
    quick : bool
        Three energies and three spacings (a/x0 = 0.05 to 0.0125) instead of six and five.

    Returns
    -------
    dict of str to list
        ``rows``: one record per simulation; ``orders``: per material and energy, delta_ln_w
        over the halving spacings and the observed order log2(delta(a)/delta(a/2)).
    """
    qs = (0.05, 0.5, 0.97) if quick else (0.05, 0.3, 0.5, 0.7, 0.9, 0.97)
    spacings = (0.05, 0.025, 0.0125) if quick else (0.1, 0.05, 0.025, 0.0125, 0.00625)
    rows, orders = [], []
    for lam, Lam in CASES:
        for q in qs:
            w = _w_at(q, lam, Lam)
            recs = [_record(simulate(lam, Lam, w, a), w, lam, Lam) for a in spacings]
            rows += recs
            d = [r["delta_ln_w"] for r in recs]
            p = [
                math.log2(d[i] / d[i + 1]) if d[i] and d[i + 1] and d[i] * d[i + 1] > 0 else None
                for i in range(len(d) - 1)
            ]
            orders.append(
                {
                    "lam": lam if math.isfinite(lam) else "inf",
                    "Lam": Lam,
                    "q": q,
                    "w_ratio": w,
                    "spacings": list(spacings),
                    "delta_ln_w": d,
                    "observed_order": p,
                }
            )
    return {"rows": rows, "orders": orders}


def spacing_map(quick: bool, lam: float = 1e3, Lam: float = 1e9) -> dict[str, Any]:
    """|ln(nu_sim/nu_exact)| over (a/x0, w/w0) for one material.

    Parameters
    ----------
    quick : bool
        A 5 x 7 grid instead of 9 x 15.
    lam : float
        E_inf/E0 of the material (dimensionless).
    Lam : float
        L/l of the material (dimensionless).

    Returns
    -------
    dict of str to object
        The spacings a/x0, energies w/w0, the grid of |ln(nu_sim/nu_exact)| (None where not
        steady or arrested), which cells are arrested (the lattice crack is trapped), and the
        rows.
    """
    n_a, n_w = (5, 7) if quick else (9, 15)
    spacings = np.exp(np.linspace(math.log(0.005), math.log(2.45), n_a))
    top = float(m.w_inf_ratio(lam, Lam))
    ws = np.exp(np.linspace(math.log(1.05), math.log(0.98 * top), n_w))
    grid = np.full((n_a, n_w), np.nan)
    rows = []
    for i, a in enumerate(spacings):
        for j, w in enumerate(ws):
            rec = _record(simulate(lam, Lam, float(w), float(a)), float(w), lam, Lam)
            rows.append(rec)
            if rec["status"] == "arrested":
                grid[i, j] = np.inf
            elif rec["abs_ln_ratio"] is not None:
                grid[i, j] = rec["abs_ln_ratio"]
    return {
        "lam": lam,
        "Lam": Lam,
        "spacings": spacings.tolist(),
        "w_ratio": ws.tolist(),
        "abs_ln_ratio": [[None if not np.isfinite(v) else float(v) for v in row] for row in grid],
        "arrested": [[bool(np.isinf(v)) for v in row] for row in grid],
        "rows": rows,
    }


def mass_map(quick: bool, lam: float = math.inf, Lam: float = 1e2, spacing: float = 0.2) -> dict[str, Any]:
    """nu_sim over (mass, w/w0) up to w -> w_inf (plain integration: inertia has no accelerated map).

    Parameters
    ----------
    quick : bool
        Three masses and three energies instead of five and eight.
    lam : float
        E_inf/E0 (default inf, Kelvin-Voigt).
    Lam : float
        L/l.
    spacing : float
        Lattice spacing a/x0.

    Returns
    -------
    dict of str to object
        The material, spacing, masses (V0/c_s)^2, energies w/w0 and one record per
        simulation.
    """
    masses = (0.0, 1e-3, 1e-1) if quick else (0.0, 1e-4, 1e-3, 1e-2, 1e-1)
    top = float(m.w_inf_ratio(lam, Lam))
    fr = (0.3, 0.9, 0.999) if quick else (0.1, 0.3, 0.6, 0.9, 0.97, 0.99, 0.999, 0.9999)
    ws = [f * top for f in fr]
    rows = []
    for mass in masses:
        for w in ws:
            rows.append(_record(simulate(lam, Lam, w, spacing, mass, max_breaks=20_000), w, lam, Lam))
    return {
        "lam": lam if math.isfinite(lam) else "inf",
        "Lam": Lam,
        "spacing": spacing,
        "masses": list(masses),
        "w_ratio": ws,
        "rows": rows,
    }


def _timed(repeats: int, **kw: Any) -> tuple[float, float, Any]:
    """Median CPU seconds of this process (robust on a shared, loaded machine) and median wall seconds."""
    cpu, wall, res = [], [], None
    for _ in range(repeats):
        c, t = time.process_time(), time.perf_counter()
        res = simulate(**kw)
        cpu.append(time.process_time() - c)
        wall.append(time.perf_counter() - t)
    return float(np.median(cpu)), float(np.median(wall)), res


def cost(quick: bool, lam: float = 10.0, Lam: float = 1e4) -> dict[str, Any]:
    """Median CPU seconds per simulated velocity: accelerated vs plain integration, vs nodes and vs w/w0.

    Parameters
    ----------
    quick : bool
        One repeat, a budget of 2000 breaks and three spacings and energies (else 3 repeats,
        5000 breaks, six of each).
    lam : float
        E_inf/E0 of the material (dimensionless).
    Lam : float
        L/l of the material (dimensionless).

    Returns
    -------
    dict of str to object
        ``by_nodes`` and ``by_w``: per spacing (at w/w0 = (w_inf/w0)^0.3) and per energy (at
        a/x0 = 0.05), both methods' median CPU and wall seconds, status, speed, breaks, steps
        and nodes.
    """
    repeats = 1 if quick else 3
    budget = 2_000 if quick else 5_000
    spacings = (0.2, 0.05, 0.0125) if quick else (0.2, 0.1, 0.05, 0.025, 0.0125, 0.00625)
    w_fixed = _w_at(0.3, lam, Lam)
    by_nodes = []
    for a in spacings:
        row: dict[str, Any] = {"spacing": a, "w_ratio": w_fixed}
        for meth in ("accelerated", "integrate"):
            sec, wall, res = _timed(
                repeats, lam=lam, Lam=Lam, w_ratio=w_fixed, spacing=a, method=meth, max_breaks=budget
            )
            row[meth] = {
                "seconds": sec,
                "wall_seconds": wall,
                "status": res.status,
                "nu": res.nu,
                "breaks": res.breaks,
                "steps": res.steps,
                "nodes": res.nodes,
                "seconds_per_step": sec / max(res.steps, 1),
            }
        row["nodes"] = row["accelerated"]["nodes"]
        by_nodes.append(row)
    qs = (0.05, 0.5, 0.9) if quick else (0.05, 0.3, 0.5, 0.7, 0.9, 0.97)
    by_w = []
    for q in qs:
        w = _w_at(q, lam, Lam)
        row = {"q": q, "w_ratio": w, "spacing": 0.05}
        for meth in ("accelerated", "integrate"):
            sec, wall, res = _timed(repeats, lam=lam, Lam=Lam, w_ratio=w, spacing=0.05, method=meth, max_breaks=budget)
            row[meth] = {
                "seconds": sec,
                "wall_seconds": wall,
                "status": res.status,
                "nu": res.nu,
                "breaks": res.breaks,
                "steps": res.steps,
                "nodes": res.nodes,
            }
        by_w.append(row)
    return {
        "lam": lam,
        "Lam": Lam,
        "repeats": repeats,
        "statistic": "median CPU seconds of the process",
        "break_budget": budget,
        "by_nodes": by_nodes,
        "by_w": by_w,
    }


def run(out: Path, quick: bool, command: str, machine: dict[str, Any], write: Any) -> None:
    """Run the four studies, print their figures, write lattice_*.json and lattice_*.png.

    ``lattice_summary.json`` holds the derived figures the documentation quotes.

    Parameters
    ----------
    out : pathlib.Path
        Output folder.
    quick : bool
        Small sizes (see each study).
    command : str
        The command line that ran, recorded in every JSON file.
    machine : dict
        The machine's description (:func:`gvfit.bench.machine.describe`), recorded too.
    write : callable
        ``write(path, obj)`` writes one JSON file.
    """
    from gvfit.bench import lattice_charts, lattice_summary

    print("\n== lattice: convergence of the simulated lattice to the exact relation (overdamped) ==")
    conv = convergence(quick)
    for o in conv["orders"]:
        p = ", ".join("-" if v is None else f"{v:.2f}" for v in o["observed_order"])
        d = ", ".join("-" if v is None else f"{v:.2e}" for v in o["delta_ln_w"])
        print(
            f"  lam={o['lam']!s:>6} Lam={o['Lam']:.0e} q={o['q']:<5} w/w0={o['w_ratio']:<10.4g} "
            f"delta_ln_w(a={o['spacings'][0]:g}..{o['spacings'][-1]:g}) = [{d}]  order = [{p}]"
        )
    write(out / "lattice_convergence.json", {"command": command, "machine": machine, **conv})

    print("\n== lattice: |ln(nu_sim/nu_exact)| over (a/x0, w/w0), lam=1e3, Lam=1e9 ==")
    smap = spacing_map(quick)
    for a, row in zip(smap["spacings"], smap["abs_ln_ratio"], strict=True):
        cells = " ".join(
            "  trap" if v is None and arr else (" n/a " if v is None else f"{v:6.3f}")
            for v, arr in zip(row, smap["arrested"][smap["spacings"].index(a)], strict=True)
        )
        print(f"  a/x0={a:<8.3g} {cells}")
    print("  columns w/w0 = " + " ".join(f"{w:.3g}" for w in smap["w_ratio"]))
    write(out / "lattice_spacing_map.json", {"command": command, "machine": machine, **smap})
    lattice_charts.spacing_map_chart(out / "lattice_spacing_map.png", smap)

    print("\n== lattice: inertia, nu_sim over (mass, w/w_inf), Kelvin-Voigt Lam=1e2, a/x0=0.2 ==")
    mmap = mass_map(quick)
    for r in mmap["rows"]:
        print(
            f"  mass={r['mass']:<7g} w/w_inf={r['w_ratio'] / mmap['Lam']:<8.5g} nu_sim={r['nu_simulated']:<10.5g} "
            f"nu_exact={r['nu_exact'] if r['nu_exact'] is not None else float('inf'):<10.5g} {r['status']}"
            + (f"  nu/c_s={r['nu_simulated'] * math.sqrt(r['mass']):.3g}" if r["mass"] else "")
        )
    write(out / "lattice_mass_map.json", {"command": command, "machine": machine, **mmap})
    lattice_charts.mass_map_chart(out / "lattice_mass_map.png", mmap)

    print("\n== lattice: cost per simulated velocity (lam=10, Lam=1e4; median CPU seconds of repeats) ==")
    c = cost(quick)
    for r in c["by_nodes"]:
        a, p = r["accelerated"], r["integrate"]
        print(
            f"  a/x0={r['spacing']:<8g} nodes={r['nodes']:<6d} accelerated {a['seconds']:.3g} s "
            f"({a['breaks']} periods, {a['seconds_per_step'] * 1e6:.0f} us/step)  plain {p['seconds']:.3g} s "
            f"({p['breaks']} breaks, {p['status']})  ratio {p['seconds'] / a['seconds']:.2g}x"
        )
    for r in c["by_w"]:
        a, p = r["accelerated"], r["integrate"]
        print(
            f"  w/w0={r['w_ratio']:<9.4g} accelerated {a['seconds']:.3g} s ({a['breaks']} periods, {a['status']})  "
            f"plain {p['seconds']:.3g} s ({p['breaks']} breaks, {p['status']})"
        )
    write(out / "lattice_cost.json", {"command": command, "machine": machine, **c})
    lattice_charts.cost_chart(out / "lattice_cost.png", c)
    write(out / "lattice_summary.json", {"command": command, **lattice_summary.summarise(conv, smap, mmap, c)})
