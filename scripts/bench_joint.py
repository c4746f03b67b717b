"""Joint-fit checks on SYNTHETIC temperature series with known truth (fixed seeds).

    python scripts/bench_joint.py coverage --n-laplace 100 --n-mcmc 12
    python scripts/bench_joint.py narrowing --seed 1
    python scripts/bench_joint.py ess --sizes 2,4,8
    python scripts/bench_joint.py moves
    python scripts/bench_joint.py zscores --n 200

``coverage``: fraction of datasets whose 68 % / 95 % intervals cover the truth, for the shared
parameters (G0, V0 at Tref, lam, Lam, C1, C2) and each group's G_c, with binomial standard
errors sqrt(p (1 - p)/n); Laplace intervals over many datasets and MCMC intervals over fewer.
``narrowing``: width in ln of the 95 % interval of lam, joint fit vs each file fitted alone
(``gvfit.fit``, MCMC). ``ess``: ESS per second of the ensemble sampler as the number of pooled
specimens grows. ``moves``: marginal sds under emcee's moves against importance sampling.
Output JSON goes to ``reports/benchmarks/joint_*.json``.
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


def coverage_run(
    n: int, mcmc: bool, seed0: int, partial: dict | None = None, key: str = "", out: str | None = None
) -> dict:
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
            Path(out or OUT / "joint_coverage.json").write_text(json.dumps(partial, indent=1, default=float) + "\n")
    return _summary(hits, status, seconds, mcmc, seed0, n, n)


def _summary(hits: dict, status: list, seconds: list, mcmc: bool, seed0: int, done: int, n: int) -> dict:
    out = {}
    for k, h in hits.items():
        a = np.array(h, dtype=float)
        p68, p95 = a.mean(axis=0)
        out[k] = {
            "coverage68": p68,
            "se68": float(np.sqrt(p68 * (1 - p68) / len(a))),
            "coverage95": p95,
            "se95": float(np.sqrt(p95 * (1 - p95) / len(a))),
            "n": len(a),
        }
    return {
        "intervals": "mcmc" if mcmc else "laplace",
        "n_datasets": done,
        "n_planned": n,
        "first_data_seed": seed0,
        "statuses": {s: status.count(s) for s in set(status)},
        "median_seconds": float(np.median(seconds)),
        "coverage": out,
    }


def narrowing(seed: int, mcmc: bool) -> dict:
    import gvfit

    t = SeriesTruth()
    ms = temperature_series(t, seed=seed)
    r = fit_joint(ms, Tref=t.Tref, seed=0, mcmc=mcmc)
    lj = r.record["parameters"]["lam"]["ci95"]
    joint_w = float(np.log(lj[1] / lj[0]))
    single = {}
    for m in ms:
        label = f"{m.metadata['temperature'] - 273.15:.0f}C"
        try:
            f = gvfit.fit(m, seed=0, mcmc=mcmc)
        except Exception as exc:  # a file alone may not support the fit at all: record why
            single[label] = {"status": "error", "error": str(exc), "ln_width": None}
            continue
        c = f.parameters["lam"].ci95
        ok = f.status in ("final", "least-squares-only") and c is not None
        scene = (f.to_json().get("selection") or {}).get("scene") or {}
        note = None
        if not ok:
            note = (
                "not converged: no valid interval (lam undetermined by this file)"
                if f.status == "not-converged"
                else f"no interval of lam in the chosen scene {scene.get('scene')!r} (lam not determined)"
            )
        single[label] = {
            "status": f.status,
            "scene": scene.get("scene"),
            "ci95": list(c) if c else None,
            "ln_width": float(np.log(c[1] / c[0])) if ok else None,
            "note": note,
        }
    widths = [v["ln_width"] for v in single.values() if v["ln_width"] is not None]
    return {
        "data_seed": seed,
        "intervals": "mcmc" if mcmc else "laplace",
        "joint": {"status": r.status, "ci95": lj, "ln_width": joint_w},
        "single": single,
        "ratio_to_narrowest_single": float(min(widths) / joint_w) if widths else None,
        "ratio_to_median_single": float(np.median(widths) / joint_w) if widths else None,
        "n_single_with_valid_interval": len(widths),
    }


def _engines(obj, emcee_steps: int, hmc_warmup: int, hmc_draws: int) -> dict:
    """emcee and HMC on one objective from the same optimum: ESS/s side by side."""
    from gvfit.fitting.diagnostics import ess_bulk
    from gvfit.fitting.joint_engine import fit_least_squares, sample
    from gvfit.fitting.joint_hmc import hmc

    ls = fit_least_squares(obj)
    cov = ls.covariance if ls.covariance is not None else np.diag((1e-2 * (obj.upper - obj.lower)) ** 2)
    post = sample(obj, ls, np.random.default_rng(0), min_steps=emcee_steps, max_steps=emcee_steps)
    kept = post.chain[emcee_steps // 2 :]
    e_ess = np.array([ess_bulk(kept[:, :, j].T) for j in range(obj.nfree)])
    run = hmc(obj, ls.theta, cov, np.random.default_rng(0), n_warmup=hmc_warmup, n_draws=hmc_draws)
    h_ess = np.array([ess_bulk(run.chain[:, :, j].T) for j in range(obj.nfree)])
    j_lam = obj.names.index("lam[A]")
    row = {
        "n_parameters": obj.nfree,
        "emcee": {
            "walkers": post.chain.shape[1],
            "steps": emcee_steps,
            "seconds": post.seconds,
            "min_ess": float(e_ess.min()),
            "median_ess": float(np.median(e_ess)),
            "worst": obj.names[int(np.argmin(e_ess))],
            "min_ess_per_s": float(e_ess.min() / post.seconds),
            "lam_median": float(obj.free[j_lam].from_coord(np.median(kept[:, :, j_lam]))),
        },
        "hmc": {
            "chains": run.chain.shape[1],
            "warmup": hmc_warmup,
            "draws": hmc_draws,
            "seconds": run.seconds,
            "step_size": run.step_size,
            "acceptance": run.acceptance,
            "gradients_per_chain": run.n_gradients,
            "min_ess": float(h_ess.min()),
            "median_ess": float(np.median(h_ess)),
            "worst": obj.names[int(np.argmin(h_ess))],
            "min_ess_per_s": float(h_ess.min() / run.seconds),
            "lam_median": float(obj.free[j_lam].from_coord(np.median(run.chain[:, :, j_lam]))),
        },
    }
    row["hmc_over_emcee_min_ess_per_s"] = row["hmc"]["min_ess_per_s"] / row["emcee"]["min_ess_per_s"]
    return row


def _narrowing_summary(runs: list[dict]) -> dict:
    """Several series: each run, and the ratios' median and range over the series."""
    r = [x["ratio_to_narrowest_single"] for x in runs if x["ratio_to_narrowest_single"] is not None]
    valid = [x["n_single_with_valid_interval"] for x in runs]
    return {
        "intervals": runs[0]["intervals"],
        "data_seeds": [x["data_seed"] for x in runs],
        "runs": runs,
        "ratio_to_narrowest_single": {
            "median": float(np.median(r)),
            "min": float(np.min(r)),
            "max": float(np.max(r)),
            "n": len(r),
        },
        "joint_ln_width_median": float(np.median([x["joint"]["ln_width"] for x in runs])),
        "n_single_with_valid_interval": {"min": int(min(valid)), "max": int(max(valid))},
    }


def ess_growth(sizes: list[int], emcee_steps: int, hmc_warmup: int, hmc_draws: int, out: Path) -> dict:
    """ESS/s of emcee (the fit's engine) and HMC with the analytic gradient, side by side, on
    the same pooled posteriors (specimens of one formulation), both from the same optimum, in
    the centred (offsets d) and non-centred (d = tau z) parametrisations of the pooling."""
    from gvfit.fitting.joint_groups import make_groups
    from gvfit.fitting.joint_objective import build_objective

    t = SeriesTruth()
    rows = []
    for n in sizes:
        reps, _ = replicate_set(t, n_specimens=n, seed=100 + n)
        row: dict = {"n_specimens": n}
        for label, nc in (("centred", False), ("noncentred", True)):
            obj = build_objective(make_groups(reps), share=(), pooled=True, noncentred=nc)
            row[label] = _engines(obj, emcee_steps, hmc_warmup, hmc_draws)
            print(n, label, json.dumps(row[label]), flush=True)
        rows.append(row)
        out.write_text(json.dumps({"rows": rows, "partial": True}, indent=1) + "\n")
    return {
        "statistic": "min over parameters of bulk ESS (Vehtari et al. 2021) / wall seconds incl. warm-up",
        "emcee": (
            f"differential evolution (emcee DEMove), max(32, 4k) walkers, {emcee_steps} steps, first half discarded"
        ),
        "hmc": (
            f"static HMC, dense metric (Laplace, then warm-up covariance), dual averaging to 0.8, 4 chains, "
            f"{hmc_warmup} warm-up + {hmc_draws} draws"
        ),
        "rows": rows,
    }


def zscores(n: int, seed0: int) -> dict:
    """(Estimate - truth)/sd of the plain Gaussian at the least-squares optimum, and the fitted scatter.

    The diagnosis of the first Laplace intervals: a spread of z above 1 with no bias in its
    mean is intervals too short; the mean fitted sigma against the truth says why.
    """
    from gvfit.fitting.joint_engine import fit_least_squares
    from gvfit.fitting.joint_groups import make_groups
    from gvfit.fitting.joint_objective import MATERIAL, build_objective

    t = SeriesTruth()
    truth = {"G0": t.G0, "V0": t.V0, "lam": t.lam, "Lam": t.Lam, "C1": t.C1, "C2": t.C2}
    z: dict[str, list[float]] = {k: [] for k in truth}
    sig: list[float] = []
    for i in range(n):
        obj = build_objective(
            make_groups(temperature_series(t, seed=seed0 + i)), share=MATERIAL, shift="wlf", Tref=t.Tref
        )
        ls = fit_least_squares(obj)
        for k, v in truth.items():
            j = obj.names.index(k)
            z[k].append(float((ls.theta[j] - obj.free[j].to_coord(v)) / np.sqrt(ls.covariance[j, j])))
        sig += [float(obj.free[j].from_coord(ls.theta[j])) for j, nm in enumerate(obj.names) if nm.startswith("sigma[")]
    return {
        "n_datasets": n,
        "first_data_seed": seed0,
        "true_sigma": t.sigma,
        "mean_fitted_sigma": float(np.mean(sig)),
        "z": {
            k: {
                "mean": float(np.mean(v)),
                "sd": float(np.std(v, ddof=1)),
                "coverage95": float(np.mean(np.abs(v) < 1.959964)),
            }
            for k, v in z.items()
        },
        "z_sd_min": float(min(np.std(v, ddof=1) for v in z.values())),
        "z_sd_max": float(max(np.std(v, ddof=1) for v in z.values())),
    }


def moves_check(seed: int, walkers: int, steps: int) -> dict:
    """Marginal sds of one joint posterior under emcee's moves, against importance sampling.

    Same posterior (a SYNTHETIC temperature series), same start; each move alone (and the
    80/20 DE/snooker mix the joint engine used before), ``walkers`` walkers, ``steps`` steps,
    the first third discarded. Importance sampling (:func:`gvfit.fitting.joint._laplace`,
    Student-t proposal, exact weights) is the reference; emcee's stretch move a second one.
    """
    import emcee

    from gvfit.fitting.joint import _laplace
    from gvfit.fitting.joint_engine import fit_least_squares, initial_walkers
    from gvfit.fitting.joint_groups import make_groups
    from gvfit.fitting.joint_objective import MATERIAL, build_objective

    t = SeriesTruth()
    obj = build_objective(make_groups(temperature_series(t, seed=seed)), share=MATERIAL, shift="wlf", Tref=t.Tref)
    ls = fit_least_squares(obj)
    x, info = _laplace(obj, ls, np.random.default_rng(0))
    ref = x.std(axis=0)
    out = {
        "data_seed": seed,
        "walkers": walkers,
        "steps": steps,
        "parameters": list(obj.names),
        "importance": {"sd": ref.tolist(), "ess": info["ess"]},
        "moves": {},
    }
    for name, moves in (
        ("DE", emcee.moves.DEMove()),
        ("snooker", emcee.moves.DESnookerMove()),
        ("DE80_snooker20", [(emcee.moves.DEMove(), 0.8), (emcee.moves.DESnookerMove(), 0.2)]),
        ("stretch", emcee.moves.StretchMove()),
    ):
        rng = np.random.default_rng(1)
        s = emcee.EnsembleSampler(walkers, obj.nfree, obj.log_posterior, vectorize=True, moves=moves)
        s.random_state = np.random.RandomState(7).get_state()
        s.run_mcmc(initial_walkers(obj, ls, walkers, rng), steps)
        sd = s.get_chain(discard=steps // 3, flat=True).std(axis=0)
        ratio = sd / ref
        out["moves"][name] = {
            "sd": sd.tolist(),
            "sd_over_importance": ratio.tolist(),
            "median_sd_ratio": float(np.median(ratio)),
            "acceptance": float(np.mean(s.acceptance_fraction)),
        }
        print(name, np.round(ratio, 3), flush=True)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    c = sub.add_parser("coverage")
    c.add_argument("--n-laplace", type=int, default=100)
    c.add_argument("--n-mcmc", type=int, default=12)
    c.add_argument("--out", default=None, help="output JSON (default reports/benchmarks/joint_coverage.json)")
    c.add_argument(
        "--laplace-seed0",
        type=int,
        default=1000,
        help="first data seed of the Laplace datasets (5000: the MCMC study's datasets)",
    )
    nn = sub.add_parser("narrowing")
    nn.add_argument("--seed", type=int, default=1)
    nn.add_argument("--seeds", default=None, help="comma-separated data seeds (several series; overrides --seed)")
    nn.add_argument("--mcmc", action="store_true", help="MCMC intervals (default: Laplace, for speed)")
    nn.add_argument("--out", default=None, help="output JSON (default reports/benchmarks/joint_narrowing*.json)")
    e = sub.add_parser("ess")
    e.add_argument("--sizes", default="2,4,8", help="numbers of pooled specimens")
    e.add_argument("--emcee-steps", type=int, default=3000)
    e.add_argument("--hmc-warmup", type=int, default=300)
    e.add_argument("--hmc-draws", type=int, default=400)
    e.add_argument("--out", default=None, help="output JSON (default reports/benchmarks/joint_ess.json)")
    zs = sub.add_parser("zscores")
    zs.add_argument("--n", type=int, default=200)
    mv = sub.add_parser("moves")
    mv.add_argument("--seed", type=int, default=5000)
    mv.add_argument("--walkers", type=int, default=100)
    mv.add_argument("--steps", type=int, default=3000)
    args = ap.parse_args()
    meta = {
        "command": "python " + " ".join(sys.argv),
        "machine": platform.machine(),
        "cpus": os.cpu_count(),
        "synthetic": True,
        "truth": SeriesTruth().__dict__,
    }
    t0 = time.perf_counter()
    if args.what == "coverage":
        res = dict(meta)
        if args.n_laplace:
            res["laplace"] = coverage_run(args.n_laplace, False, args.laplace_seed0, res, "laplace", args.out)
        if args.n_mcmc:
            res["mcmc"] = coverage_run(args.n_mcmc, True, 5000, res, "mcmc", args.out)
    elif args.what == "narrowing":
        seeds = [int(x) for x in args.seeds.split(",")] if args.seeds else [args.seed]
        runs = []
        for sd in seeds:
            runs.append(narrowing(sd, args.mcmc))
            print(json.dumps({k: runs[-1][k] for k in ("data_seed", "ratio_to_narrowest_single")}), flush=True)
            if args.out and len(seeds) > 1:  # a study cut short keeps the series it finished
                part = {**_narrowing_summary(runs), **meta, "n_planned": len(seeds)}
                Path(args.out).write_text(json.dumps(part, indent=1, default=float) + "\n")
        res = runs[0] if len(runs) == 1 else _narrowing_summary(runs)
    elif args.what == "zscores":
        res = zscores(args.n, 1000)
    elif args.what == "moves":
        res = moves_check(args.seed, args.walkers, args.steps)
    else:
        res = ess_growth(
            [int(x) for x in args.sizes.split(",")],
            args.emcee_steps,
            args.hmc_warmup,
            args.hmc_draws,
            Path(args.out or OUT / "joint_ess.json"),
        )
    res.update(meta)
    res["wall_seconds"] = time.perf_counter() - t0
    suffix = "_mcmc" if getattr(args, "mcmc", False) else ""
    path = Path(getattr(args, "out", None) or OUT / f"joint_{args.what}{suffix}.json")
    path.write_text(json.dumps(res, indent=1, default=float) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
