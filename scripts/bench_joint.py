"""Joint-fit checks on SYNTHETIC temperature series with known truth (fixed seeds).

    python scripts/bench_joint.py coverage --n-laplace 100 --n-mcmc 12
    python scripts/bench_joint.py narrowing --seed 1
    python scripts/bench_joint.py ess --max-groups 6

``coverage``: fraction of datasets whose 68 % / 95 % intervals cover the truth, for the shared
parameters (G0, V0 at Tref, lam, Lam, C1, C2) and each group's G_c, with binomial standard
errors sqrt(p (1 - p)/n); Laplace intervals over many datasets and MCMC intervals over fewer.
``narrowing``: width in ln of the 95 % interval of lam, joint fit vs each file fitted alone
(``gvfit.fit``, MCMC). ``ess``: ESS per second of the ensemble sampler as the number of pooled
specimens grows. Output JSON goes to ``reports/benchmarks/joint_*.json``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

from gvfit.fitting.joint import fit_joint
from gvfit.fitting.joint_synthetic import SeriesTruth, replicate_set, temperature_series

OUT = Path(__file__).resolve().parents[1] / "reports" / "benchmarks"


def _covers(est: dict, truth: float) -> tuple[bool, bool]:
    return (est["ci68"][0] <= truth <= est["ci68"][1], est["ci95"][0] <= truth <= est["ci95"][1])


def coverage_run(n: int, mcmc: bool, seed0: int, partial: dict | None = None, key: str = "") -> dict:
    t = SeriesTruth()
    truth = {"G0": t.G0, "V0": t.V0, "lam": t.lam, "Lam": t.Lam, "C1": t.C1, "C2": t.C2}
    hits: dict[str, list[tuple[bool, bool]]] = {}
    status, seconds = [], []
    for i in range(n):
        ms = temperature_series(t, seed=seed0 + i)
        t0 = time.perf_counter()
        r = fit_joint(ms, Tref=t.Tref, mcmc=mcmc, seed=i, min_steps=1000, max_steps=8000)
        seconds.append(time.perf_counter() - t0)
        rec = r.record
        status.append(rec["status"])
        ests = {**rec["parameters"], **rec["shift"]["parameters"]}
        for k, v in truth.items():
            hits.setdefault(k, []).append(_covers(ests[k], v))
        for g, entry in rec["groups"].items():
            hits.setdefault(f"G_c[{g}]", []).append(_covers(entry["derived"]["G_c"], t.G_c))
        print(f"  {'mcmc' if mcmc else 'laplace'} {i + 1}/{n}: {rec['status']} {seconds[-1]:.1f} s", flush=True)
        if partial is not None:  # written after every dataset: a study cut short keeps what it measured
            partial[key] = _summary(hits, status, seconds, mcmc, seed0, i + 1, n)
            (OUT / "joint_coverage.json").write_text(json.dumps(partial, indent=1, default=float) + "\n")
    return _summary(hits, status, seconds, mcmc, seed0, n, n)


def _summary(hits: dict, status: list, seconds: list, mcmc: bool, seed0: int, done: int, n: int) -> dict:
    out = {}
    for k, h in hits.items():
        a = np.array(h, dtype=float)
        p68, p95 = a.mean(axis=0)
        out[k] = {"coverage68": p68, "se68": float(np.sqrt(p68 * (1 - p68) / len(a))),
                  "coverage95": p95, "se95": float(np.sqrt(p95 * (1 - p95) / len(a))), "n": len(a)}
    return {"intervals": "mcmc" if mcmc else "laplace", "n_datasets": done, "n_planned": n,
            "first_data_seed": seed0,
            "statuses": {s: status.count(s) for s in set(status)}, "median_seconds": float(np.median(seconds)),
            "coverage": out}


def narrowing(seed: int, mcmc: bool) -> dict:
    import gvfit

    t = SeriesTruth()
    ms = temperature_series(t, seed=seed)
    r = fit_joint(ms, Tref=t.Tref, seed=0, mcmc=mcmc)
    lj = r.record["parameters"]["lam"]["ci95"]
    joint_w = float(np.log(lj[1] / lj[0]))
    single = {}
    for m in ms:
        f = gvfit.fit(m, seed=0, mcmc=mcmc)
        c = f.parameters["lam"].ci95
        label = f"{m.metadata['temperature'] - 273.15:.0f}C"
        single[label] = {"status": f.status, "ci95": list(c) if c else None,
                         "ln_width": float(np.log(c[1] / c[0])) if c else None}
    widths = [v["ln_width"] for v in single.values() if v["ln_width"] is not None]
    return {"data_seed": seed, "intervals": "mcmc" if mcmc else "laplace", "joint": {"status": r.status, "ci95": lj, "ln_width": joint_w}, "single": single,
            "ratio_to_narrowest_single": float(min(widths) / joint_w),
            "ratio_to_median_single": float(np.median(widths) / joint_w)}


def ess_growth(max_groups: int) -> dict:
    t = SeriesTruth()
    rows = []
    for n in range(2, max_groups + 1, 2):
        reps, _ = replicate_set(t, n_specimens=n, seed=n)
        t0 = time.perf_counter()
        r = fit_joint(reps, pool=True, seed=0, min_steps=1500, max_steps=1500)
        gate = r.record["diagnostics"]["gate"]
        ess = np.array(list(gate["ess"].values()))
        rows.append({"n_specimens": n, "n_parameters": len(gate["ess"]), "seconds_mcmc": gate["seconds"],
                     "seconds_total": time.perf_counter() - t0, "min_ess": float(ess.min()),
                     "median_ess": float(np.median(ess)), "min_ess_per_s": float(ess.min() / gate["seconds"])})
        print(rows[-1], flush=True)
    return {"engine": "emcee ensemble (DE 80 % + snooker 20 %), 1500 steps, 4k walkers", "rows": rows}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    c = sub.add_parser("coverage")
    c.add_argument("--n-laplace", type=int, default=100)
    c.add_argument("--n-mcmc", type=int, default=12)
    nn = sub.add_parser("narrowing")
    nn.add_argument("--seed", type=int, default=1)
    nn.add_argument("--mcmc", action="store_true", help="MCMC intervals (default: Laplace, for speed)")
    e = sub.add_parser("ess")
    e.add_argument("--max-groups", type=int, default=6)
    args = ap.parse_args()
    meta = {"command": "python " + " ".join(sys.argv), "machine": platform.machine(), "cpus": os.cpu_count(),
            "synthetic": True, "truth": SeriesTruth().__dict__}
    t0 = time.perf_counter()
    if args.what == "coverage":
        res = dict(meta)
        res["laplace"] = coverage_run(args.n_laplace, False, 1000, res, "laplace")
        res["mcmc"] = coverage_run(args.n_mcmc, True, 5000, res, "mcmc") if args.n_mcmc else None
    elif args.what == "narrowing":
        res = narrowing(args.seed, args.mcmc)
    else:
        res = ess_growth(args.max_groups)
    res.update(meta)
    res["wall_seconds"] = time.perf_counter() - t0
    path = OUT / f"joint_{args.what}.json"
    path.write_text(json.dumps(res, indent=1, default=float) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
