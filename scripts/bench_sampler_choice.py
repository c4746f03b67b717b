"""The single-file fit's sampler against emcee on the same posterior, at equal effective samples.

    python scripts/bench_sampler_choice.py [--sets 4] [--steps 2000] [--repeats 2] [--out PATH]

Same SYNTHETIC lab-window files (gvfit.fitting.synthetic.lab_window_measurement, scene
"both", seeds 5000, 5001, ...), same posterior (the full model in the data coordinates,
:meth:`gvfit.fitting.likelihood.Objective.log_posterior`, the fused compiled pass), same
starts (the fit's approximate-posterior draws), same 4 independent ensembles of 12 walkers,
same number of steps, same ESS estimator (the gate's rank-normalised bulk ESS over walkers,
minimum over the coordinates, after the gate's burn-in of 5 tau):

* **own**: :func:`gvfit.fitting.sampling._de_steps`, every moving walker of every ensemble
  in one log-posterior call (DE with g = 2.38/sqrt(2k), g = 1 one step in ten, and the
  prior redraws of t, V1, V2);
* **emcee**: one ``emcee.EnsembleSampler(12, k, log_posterior, vectorize=True,
  moves=[(DEMove(), 0.8), (DESnookerMove(), 0.2)])`` per ensemble, the four run for the
  same steps (the cost of stepping them in lockstep: emcee calls the log-posterior once per
  half-ensemble, 6 walkers a call, and cannot batch walkers of independent samplers).

The figure of merit is wall seconds per effective sample (median over sets and repeats),
and its ratio emcee / own. Decision rule (stated before the run): switch the single-file
fit to emcee if that ratio is <= 1.25.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def _setup(seed: int) -> tuple[Any, np.ndarray]:
    from gvfit.fitting import api
    from gvfit.fitting.synthetic import lab_window_measurement

    s = api._setup(lab_window_measurement(seed, "both"), None, "zener", "lognormal", None, None, None, None, 4.0, 1)
    lf = api._least_squares_stage(s)
    anchors = [(lf.ls.theta, lf.ls.covariance, False)]
    if lf.limit_ls is not None:
        anchors.append((lf.limit_ls.theta, lf.limit_ls.covariance, True))
    start = api._walkers(lf.obj, anchors, np.random.default_rng(seed), None)
    return lf.obj, start


def _min_ess(obj: Any, chain: np.ndarray) -> tuple[float, dict[str, float]]:
    """Bulk ESS per coordinate after the gate's burn-in (5 tau), walkers as chains."""
    from gvfit.fitting.diagnostics import autocorr_time, ess_bulk

    n = chain.shape[0]
    with np.errstate(invalid="ignore", divide="ignore"):
        tau0 = autocorr_time(chain[n // 2 :])
    discard = int(min(n // 2, np.ceil(5.0 * np.nanmax(np.append(tau0, 1.0)))))
    kept = chain[discard:]
    per = np.transpose(kept, (1, 0, 2))
    ess = {nm: ess_bulk(per[:, :, j]) for j, nm in enumerate(obj.names)}
    return min(ess.values()), ess


def run_own(obj: Any, start: np.ndarray, steps: int, seed: int) -> tuple[float, np.ndarray]:
    from gvfit.fitting.sampling import _de_steps

    x = start.copy()
    lp = obj.log_posterior(x)
    t0 = time.perf_counter()
    chain, _, _, _ = _de_steps(obj, x, lp, steps, 4, np.random.default_rng(seed))
    return time.perf_counter() - t0, chain


def run_emcee(obj: Any, start: np.ndarray, steps: int, seed: int) -> tuple[float, np.ndarray]:
    import emcee

    nw, k = start.shape
    W = nw // 4
    chains = []
    t0 = time.perf_counter()
    for e in range(4):
        sampler = emcee.EnsembleSampler(
            W,
            k,
            obj.log_posterior,
            vectorize=True,
            moves=[(emcee.moves.DEMove(), 0.8), (emcee.moves.DESnookerMove(), 0.2)],
        )
        sampler._random = np.random.mtrand.RandomState(seed + e)
        sampler.run_mcmc(start[e * W : (e + 1) * W], steps, progress=False)
        chains.append(sampler.get_chain())
    sec = time.perf_counter() - t0
    return sec, np.concatenate(chains, axis=1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sets", type=int, default=4)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--out", default=str(ROOT / "reports/benchmarks/sampler_choice"))
    args = ap.parse_args()
    import os

    from gvfit.bench.machine import describe

    load_before = os.getloadavg()
    rows = []
    for i in range(args.sets):
        seed = 5000 + i
        obj, start = _setup(seed)
        obj.log_posterior(start)  # compiled pass loaded before timing
        for rep in range(args.repeats):
            for name, fn in (
                (("own", run_own), ("emcee", run_emcee)) if rep % 2 == 0 else (("emcee", run_emcee), ("own", run_own))
            ):
                sec, chain = fn(obj, start, args.steps, 100 * seed + rep)
                ess, per = _min_ess(obj, chain)
                rows.append(
                    {
                        "seed": seed,
                        "repeat": rep,
                        "sampler": name,
                        "seconds": sec,
                        "min_bulk_ess": ess,
                        "ess": per,
                        "seconds_per_effective_sample": sec / ess,
                    }
                )
                print(
                    f"seed {seed} repeat {rep} {name:5s}: {sec:6.2f} s, min bulk ESS {ess:7.0f}, "
                    f"{1e3 * sec / ess:7.2f} ms per effective sample",
                    flush=True,
                )
    load_after = os.getloadavg()
    spe = {
        n: float(np.median([r["seconds_per_effective_sample"] for r in rows if r["sampler"] == n]))
        for n in ("own", "emcee")
    }
    ratios = []
    for r in rows:
        if r["sampler"] == "emcee":
            o = next(q for q in rows if q["sampler"] == "own" and q["seed"] == r["seed"] and q["repeat"] == r["repeat"])
            ratios.append(r["seconds_per_effective_sample"] / o["seconds_per_effective_sample"])
    ratio = float(np.median(ratios))
    decision = "switch to emcee" if ratio <= 1.25 else "keep the own sampler"
    report = {
        "what": "wall seconds per effective sample (min bulk ESS over coordinates) of the single-file fit's own "
        "DE sampler and of emcee (DEMove 0.8 + DESnookerMove 0.2, one vectorised sampler per ensemble), same "
        "posterior, starts, 4 x 12 walkers, steps and ESS estimator; SYNTHETIC lab-window sets",
        "command": "python scripts/bench_sampler_choice.py " + " ".join(sys.argv[1:]),
        "machine": describe(),
        "load_average_before": list(load_before),
        "load_average_after": list(load_after),
        "steps": args.steps,
        "median_seconds_per_effective_sample": spe,
        "median_ratio_emcee_over_own": ratio,
        "ratios": ratios,
        "rule": "switch the single-file fit to emcee if the median ratio is <= 1.25",
        "decision": decision,
        "runs": rows,
    }
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(report, indent=1) + "\n")
    md = [
        "# Sampler of the single-file fit: own DE ensembles against emcee, at equal ESS (SYNTHETIC data)",
        "",
        f"Command: `{report['command']}`; {args.sets} lab-window sets x {args.repeats} repeats, {args.steps} steps, "
        f"4 ensembles x 12 walkers; load average {load_before[0]:.1f} before, {load_after[0]:.1f} after.",
        "",
        "| sampler | median ms per effective sample |",
        "|---|---|",
        f"| own (all ensembles in one log-posterior call, DE + prior redraws) | {1e3 * spe['own']:.2f} |",
        f"| emcee (DEMove 0.8 + DESnookerMove 0.2, one vectorised sampler per ensemble) | {1e3 * spe['emcee']:.2f} |",
        "",
        f"Median ratio emcee / own (paired by set and repeat): {ratio:.2f} "
        f"(range {min(ratios):.2f}-{max(ratios):.2f}). Rule: switch if <= 1.25. Decision: **{decision}**.",
    ]
    out.with_suffix(".md").write_text("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
