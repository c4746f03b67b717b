"""Fitting benchmarks for ``gvfit bench``: strategies (6b), cost growth (6c), model ladder (6.3).

All data are SYNTHETIC (:mod:`gvfit.fitting.synthetic`, fixed seeds); the truth is known,
so each strategy is scored by the error of its G_c and the coverage of its 95 % interval.
"""

from __future__ import annotations

import json
import time
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from gvfit.bench import charts
from gvfit.bench.fit_strategies import StrategyFigures, situation_map, strategies, summarise
from gvfit.bench.model_speed import median_time


def _write(path: Path, obj: Any) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(obj, indent=1, default=float) + "\n")
    tmp.replace(path)


def run_strategies(n_datasets: int, quick: bool, seed0: int = 100) -> list[StrategyFigures]:
    """Run every fitting strategy on the same synthetic datasets and summarise each.

    Prints one line per strategy as it finishes.

    Parameters
    ----------
    n_datasets : int
        Number of synthetic datasets (30 points each, labelled synthetic).
    quick : bool
        Use the short strategy list (shorter MCMC chains).
    seed0 : int
        Seed of the first dataset; dataset i uses ``seed0 + i``.

    Returns
    -------
    list of StrategyFigures
        Per strategy: median wall time (s), median |relative error of G_c|, coverage of the
        95 % interval with its binomial standard error, failures and non-converged fits.
    """
    from gvfit.fitting.synthetic import synthetic_measurement

    data = [synthetic_measurement(n_points=30, seed=seed0 + i) for i in range(n_datasets)]
    truth = [d.truth.G_c for d in data]
    rows = []
    for name, strat in strategies(quick).items():
        rows.append(summarise(name, truth, [strat(d) for d in data]))
        r = rows[-1]
        print(
            f"  {name:<42} {r.median_seconds:8.3f} s  |dG_c/G_c| {r.median_abs_rel_error_G_c:8.2%}  "
            f"coverage95 {r.coverage95:6.1%} +- {r.coverage_mc_error:.1%}  failed {r.n_failed}/{r.n_datasets}"
            f"  not converged {r.n_not_converged}",
            flush=True,
        )
    return rows


def _exponent(x: np.ndarray, t: np.ndarray) -> float:
    """Slope of log t against log x (least squares): the cost-growth exponent."""
    return float(np.polyfit(np.log(x), np.log(t), 1)[0])


def cost_growth(quick: bool) -> dict[str, Any]:
    """Wall time against problem size.

    Time against the number of points (model evaluation and a least-squares fit) and
    against the number of datasets in a batch (2 local processes). SYNTHETIC data.

    Parameters
    ----------
    quick : bool
        Leave out the largest sizes (10^6 model points, 10^5 fitted points, batches of 16 and
        32 datasets).

    Returns
    -------
    dict of str to object
        For ``model_eval``, ``least_squares_fit`` and ``batch_2_processes``: the sizes, the
        median wall times (s) and the growth exponent of time against size over the sizes
        where fixed overheads no longer dominate.
    """
    import concurrent.futures as cf

    import gvfit
    import gvfit.model as m
    from gvfit.fitting.synthetic import synthetic_measurement

    ns_eval = np.array([10, 100, 1000, 10**4, 10**5] + ([] if quick else [10**6]))
    t_eval = np.array([median_time(lambda n=n: m.w_ratio(np.geomspace(1e-3, 1e8, n), 1e3, 1e9), 5) for n in ns_eval])
    ns_fit = np.array([10, 30, 100, 1000, 10**4] + ([] if quick else [10**5]))
    t_fit = np.array(
        [
            median_time(
                lambda n=n: gvfit.fit(synthetic_measurement(n_points=int(n), seed=1), mcmc=False),
                1 if n >= 10**4 else 3,
            )
            for n in ns_fit
        ]
    )
    batches = np.array([1, 2, 4, 8] + ([] if quick else [16, 32]))
    t_batch = []
    with cf.ProcessPoolExecutor(max_workers=2) as ex:
        list(ex.map(_fit_one, [0, 1]))  # warm the workers (imports) outside the timing
        for b in batches:
            t = time.perf_counter()
            list(ex.map(_fit_one, range(int(b))))
            t_batch.append(time.perf_counter() - t)
    t_batch_a = np.array(t_batch)
    big = ns_eval >= 10**4  # exponents from the sizes where fixed overheads no longer dominate
    return {
        "model_eval": {
            "n": ns_eval.tolist(),
            "seconds": t_eval.tolist(),
            "exponent_n>=1e4": _exponent(ns_eval[big], t_eval[big]),
        },
        "least_squares_fit": {
            "n": ns_fit.tolist(),
            "seconds": t_fit.tolist(),
            "exponent_n>=100": _exponent(ns_fit[ns_fit >= 100], t_fit[ns_fit >= 100]),
        },
        "batch_2_processes": {
            "datasets": batches.tolist(),
            "seconds": t_batch_a.tolist(),
            "exponent_datasets>=2": _exponent(batches[batches >= 2], t_batch_a[batches >= 2]),
        },
    }


def _fit_one(seed: int) -> float:
    import gvfit
    from gvfit.fitting.synthetic import synthetic_measurement

    return float(gvfit.fit(synthetic_measurement(n_points=30, seed=seed), mcmc=False).derived["G_c"].median)


def ladder_accuracy(n: int) -> dict[str, Any]:
    """How often model="auto" picks the right rung, on data drawn from each rung.

    Parameters
    ----------
    n : int
        SYNTHETIC datasets (30 points, seeds 500, 501, ...) per rung (Zener and Kelvin-Voigt).

    Returns
    -------
    dict of str to dict
        Per true rung: ``n``, the fraction of fits that picked it, the wall time per fit (s)
        and the truth.
    """
    import gvfit
    from gvfit.fitting.synthetic import SyntheticTruth, synthetic_measurement

    # Kelvin-Voigt-like truth: lam >> Lam, so no jump; its data can only lie on the one branch
    truths = {
        "zener": (SyntheticTruth(), ("slow", "fast")),
        "kelvin-voigt": (SyntheticTruth(lam=1e12, Lam=1e6), ("slow",)),
    }
    out: dict[str, Any] = {}
    for name, (truth, branches) in truths.items():
        picks = []
        t = time.perf_counter()
        for s in range(n):
            d = synthetic_measurement(truth, n_points=30, seed=500 + s, branches=branches)
            picks.append(gvfit.fit(d, model="auto", mcmc=False).model)
        out[name] = {
            "n": n,
            "picked_right": float(np.mean([p == name for p in picks])),
            "seconds_per_fit": (time.perf_counter() - t) / n,
            "truth": asdict(truth),
        }
    return out


FIT_PARTS = ("strategies", "situations", "growth", "ladder")


def run(out: Path, *, quick: bool, command: str, machine: dict[str, Any], parts: tuple[str, ...] = FIT_PARTS) -> None:
    """Run the fitting benchmark parts and write their JSON (and charts) under ``out``.

    Parameters
    ----------
    out : Path
        Output folder (``fit_strategies.json``, ``fit_situations.json``,
        ``cost_growth.json``, ``model_ladder.json`` and charts).
    quick : bool
        Fewer datasets and shorter runs (a smoke run, not the quoted figures).
    command : str
        The command line that made the output, recorded in each JSON.
    machine : dict
        The machine description (:func:`gvfit.bench.machine.describe`), recorded too.
    parts : tuple of str
        Which of :data:`FIT_PARTS` to run.
    """
    if "strategies" in parts:
        _run_strategies(out, quick, command, machine)
    if "situations" in parts:
        _run_situations(out, quick, command, machine)
    if "growth" in parts:
        _run_growth(out, quick, command, machine)
    if "ladder" in parts:
        _run_ladder(out, quick, command, machine)


def _run_strategies(out: Path, quick: bool, command: str, machine: dict[str, Any]) -> None:
    n = 6 if quick else 40
    print(f"\n== fitting strategies on {n} synthetic datasets (30 points, truth G_c = 5 kJ/m^2) ==")
    rows = run_strategies(n, quick)
    _write(
        out / "fit_strategies.json",
        {"command": command, "machine": machine, "n_datasets": n, "rows": [asdict(r) for r in rows]},
    )
    plot_strategies(out, rows, n)


def plot_strategies(out: Path, rows: list[StrategyFigures], n: int) -> None:
    """The two charts of the strategy study (also remade from fit_strategies.json).

    Parameters
    ----------
    out : pathlib.Path
        Folder the charts ``fit_time_vs_error.png`` and ``fit_time_vs_coverage.png`` go into.
    rows : list of StrategyFigures
        The strategies' figures; those without a finite error are left out.
    n : int
        Number of synthetic datasets, quoted in the titles.
    """
    ok = [r for r in rows if np.isfinite(r.median_abs_rel_error_G_c)]
    names = [r.name + (f" (not converged {r.n_not_converged}/{r.n_datasets})" if r.n_not_converged else "") for r in ok]
    charts.speed_accuracy_chart(
        out / "fit_time_vs_error.png",
        names,
        [r.median_seconds for r in ok],
        [r.median_abs_rel_error_G_c for r in ok],
        xlabel="median wall time per fit [s]",
        ylabel="median |G_c error| / G_c",
        title=f"fitting strategies, {n} synthetic datasets",
        floor=1e-3,
        ceiling=10.0,
        series_label="median |G_c error|",
    )
    charts.speed_accuracy_chart(
        out / "fit_time_vs_coverage.png",
        names,
        [r.median_seconds for r in ok],
        [abs(r.coverage95 - 0.95) + 1e-3 for r in ok],
        xlabel="median wall time per fit [s]",
        ylabel="|coverage of the 95 % interval - 0.95| (+1e-3)",
        title=f"interval calibration against cost, {n} synthetic datasets",
        floor=1e-3,
        ceiling=1.0,
        series_label="coverage miss",
    )


def _run_situations(out: Path, quick: bool, command: str, machine: dict[str, Any]) -> None:
    n_sit = 4 if quick else 12
    print(f"\n== data situations that break fitting approaches ({n_sit} synthetic datasets each) ==")
    smap = situation_map(n_sit)
    print(f"  {'situation':<56} {'strategy':<42} {'|dG_c/G_c|':>10} {'cov95':>6} {'failed':>6}")
    for sname, rows_s in smap.items():
        for name, r in rows_s.items():
            print(
                f"  {sname:<56} {name:<42} {r.median_abs_rel_error_G_c:10.2%} {r.coverage95:6.0%} "
                f"{r.n_failed + r.n_not_converged:3d}/{r.n_datasets}"
            )
    _write(
        out / "fit_situations.json",
        {
            "command": command,
            "machine": machine,
            "n_datasets": n_sit,
            "map": {s: {k: asdict(v) for k, v in d.items()} for s, d in smap.items()},
        },
    )
    charts.situation_chart(out / "fit_situations.png", smap)


def _run_growth(out: Path, quick: bool, command: str, machine: dict[str, Any]) -> None:
    print("\n== cost growth ==")
    growth = cost_growth(quick)
    for k, v in growth.items():
        expo = next(val for key, val in v.items() if key.startswith("exponent"))
        print(
            f"  {k:<20} exponent {expo:.2f}   "
            + ", ".join(f"{a}: {b:.3g}s" for a, b in zip(next(iter(v.values())), v["seconds"], strict=True))
        )
    _write(out / "cost_growth.json", {"command": command, "machine": machine, **growth})


def _run_ladder(out: Path, quick: bool, command: str, machine: dict[str, Any]) -> None:
    print("\n== model ladder: how often model='auto' picks the rung the data came from ==")
    ladder = ladder_accuracy(5 if quick else 40)
    for k, v in ladder.items():
        print(
            f"  data from {k:<13} picked right {v['picked_right']:.0%} of {v['n']}  ({v['seconds_per_fit']:.2f} s/fit)"
        )
    _write(out / "model_ladder.json", {"command": command, "machine": machine, **ladder})
