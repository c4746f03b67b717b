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


LAM_PRIOR_TOP = 1.0 + 1e8
"""Upper bound of lam's prior (single-file and joint fits alike)."""


def _bound_of(note: str | None) -> float | None:
    """The lower bound B of a note "... lam >= B ..." of a single-file fit, else None."""
    import re

    m = re.search(r"lam >= ([0-9.eE+-]+)", note or "")
    return float(m.group(1)) if m else None


def narrowing(seed: int, mcmc: bool) -> dict:
    """The joint fit's 95 % interval of lam against each file fitted alone, file by file.

    ``ratio`` per file = (ln width of the file's 95 % interval) / (ln width of the joint one),
    only where the file gives a two-sided interval from a converged fit. A file whose chosen
    scene is the scaling limit, or whose full-model posterior runs to the prior edge, gives lam
    only as a lower bound B: its width is then at least ln(lam_max/B) (lam_max the prior's top),
    recorded as ``ratio_at_least``. A file whose fit does not converge has no valid interval;
    its (invalid) interval's ratio is recorded for information only.
    """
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
            single[label] = {"status": "error", "error": str(exc), "ln_width": None, "kind": "error"}
            continue
        est = f.parameters["lam"]
        c, note = est.ci95, getattr(est, "note", None)
        j = f.to_json()
        scene = (j.get("selection") or {}).get("scene") or {}
        bound = _bound_of(note)
        converged = f.status in ("final", "least-squares-only")
        if not converged:
            kind = "not-converged"
        elif bound is not None:
            kind = "lower-bound"
        elif c is not None:
            kind = "two-sided"
        else:
            kind = "none"
        w = float(np.log(c[1] / c[0])) if c is not None else None
        single[label] = {
            "status": f.status,
            "scene": scene.get("scene"),
            "ln_bayes_factor_full_vs_limit": scene.get("ln_bayes_factor_full_vs_limit"),
            "kind": kind,
            "ci95": list(c) if c else None,
            "lower_bound": bound,
            "note": note,
            "ln_width": w if kind == "two-sided" else None,
            "ratio": w / joint_w if kind == "two-sided" else None,
            "ratio_at_least": float(np.log(LAM_PRIOR_TOP / bound) / joint_w) if bound is not None else None,
            "ratio_of_invalid_interval": w / joint_w if kind == "not-converged" and w is not None else None,
        }
    widths = [v["ln_width"] for v in single.values() if v.get("ln_width") is not None]
    return {
        "data_seed": seed,
        "intervals": "mcmc" if mcmc else "laplace",
        "joint": {"status": r.status, "ci95": lj, "ln_width": joint_w},
        "single": single,
        "ratio_to_narrowest_single": float(min(widths) / joint_w) if widths else None,
        "ratio_to_median_single": float(np.median(widths) / joint_w) if widths else None,
        "n_single_with_valid_interval": len(widths),
    }


def information(seeds: list[int]) -> dict:
    """Where the joint fit's information on lam comes from (Laplace + importance sampling).

    For each SYNTHETIC series, the ln width of lam's 95 % interval of the default joint fit
    (WLF with C1, C2 free) and of variants on the same data: C1, C2 known (fixed at the truth),
    a free a_T per temperature (i.e. a free V0 per temperature), every parameter but lam and
    the scatters known (the ceiling these data allow), and each file left out in turn.
    """
    t = SeriesTruth()
    known_shift = {"C1": t.C1, "C2": t.C2}
    known_all = {"G0": t.G0, "V0": t.V0, "Lam": t.Lam, **known_shift}
    runs = []
    for seed in seeds:
        ms = temperature_series(t, seed=seed)
        labels = [f"{m.metadata['temperature'] - 273.15:.0f}C" for m in ms]
        variants: dict[str, dict] = {
            "joint": {},
            "C1_C2_known": {"fix": known_shift},
            "free_shift": {"shift": "free", "share": ("G0", "V0", "lam", "Lam")},
            "all_but_lam_known": {"fix": known_all},
        }
        row: dict = {"data_seed": seed, "variants": {}}
        for name, kw in variants.items():
            row["variants"][name] = _lam_width(ms, t, kw)
        for k, lab in enumerate(labels):
            rest = [m for i, m in enumerate(ms) if i != k]
            row["variants"][f"without_{lab}"] = _lam_width(rest, t, {})
        runs.append(row)
        print(seed, {k: round(v["ln_width"], 3) for k, v in row["variants"].items() if v["ln_width"]}, flush=True)
    names = list(runs[0]["variants"])
    return {
        "intervals": "laplace + importance sampling",
        "data_seeds": seeds,
        "runs": runs,
        "median_ln_width": {
            n: float(np.median([r["variants"][n]["ln_width"] for r in runs if r["variants"][n]["ln_width"]]))
            for n in names
        },
    }


def _lam_width(ms: list, t: SeriesTruth, kw: dict) -> dict:
    try:
        r = fit_joint(ms, Tref=t.Tref, seed=0, mcmc=False, **kw)
    except Exception as exc:  # a variant the data cannot support: record why
        return {"status": "error", "error": str(exc), "ln_width": None}
    c = r.record["parameters"]["lam"]["ci95"]
    return {
        "status": r.status,
        "ci95": c,
        "ln_width": float(np.log(c[1] / c[0])),
        "covers": bool(c[0] <= t.lam <= c[1]),
    }


def _engines(obj, emcee_steps: int, hmc_warmup: int, hmc_draws: int, seed: int = 0) -> dict:
    """emcee and HMC on one objective from the same optimum: ESS/s side by side (one repeat)."""
    from gvfit.fitting.diagnostics import ess_bulk
    from gvfit.fitting.joint_engine import fit_least_squares, sample
    from gvfit.fitting.joint_hmc import hmc

    ls = fit_least_squares(obj)
    cov = ls.covariance if ls.covariance is not None else np.diag((1e-2 * (obj.upper - obj.lower)) ** 2)
    post = sample(obj, ls, np.random.default_rng(seed), min_steps=emcee_steps, max_steps=emcee_steps)
    kept = post.chain[emcee_steps // 2 :]
    e_ess = np.array([ess_bulk(kept[:, :, j].T) for j in range(obj.nfree)])
    run = hmc(obj, ls.theta, cov, np.random.default_rng(seed), n_warmup=hmc_warmup, n_draws=hmc_draws)
    h_ess = np.array([ess_bulk(run.chain[:, :, j].T) for j in range(obj.nfree)])
    j_lam = obj.names.index("lam[A]")
    row = {
        "seed": seed,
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


def _repeats_summary(reps: list[dict]) -> dict:
    """Median (and range) over repeats of each engine's min ESS/s and of their ratio."""

    def med(xs: list[float]) -> dict:
        return {"median": float(np.median(xs)), "min": float(np.min(xs)), "max": float(np.max(xs))}

    return {
        "n_parameters": reps[0]["n_parameters"],
        "n_repeats": len(reps),
        "repeats": reps,
        "emcee": {
            "min_ess_per_s": med([r["emcee"]["min_ess_per_s"] for r in reps]),
            "min_ess": med([r["emcee"]["min_ess"] for r in reps]),
            "seconds": med([r["emcee"]["seconds"] for r in reps]),
        },
        "hmc": {
            "min_ess_per_s": med([r["hmc"]["min_ess_per_s"] for r in reps]),
            "min_ess": med([r["hmc"]["min_ess"] for r in reps]),
            "seconds": med([r["hmc"]["seconds"] for r in reps]),
        },
        "hmc_over_emcee_min_ess_per_s": med([r["hmc_over_emcee_min_ess_per_s"] for r in reps]),
    }


def ess_growth(
    sizes: list[int], emcee_steps: int, hmc_warmup: int, hmc_draws: int, out: Path, repeats: int = 1
) -> dict:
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
            runs = []
            for r in range(repeats):  # the same repeats (sampler seeds 0 ..) for both engines
                runs.append(_engines(obj, emcee_steps, hmc_warmup, hmc_draws, seed=r))
                print(n, label, json.dumps(runs[-1]), flush=True)
            row[label] = _repeats_summary(runs) if repeats > 1 else runs[0]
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
        "repeats": repeats,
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


def percase(seed0: int, n: int, single: tuple[str, ...], out: Path | None = None) -> dict:
    """Per-dataset rows of the Laplace + importance-sampling joint fit: where the truth falls.

    For each SYNTHETIC series (data seeds ``seed0`` ..): every shared parameter's and G_c's
    median, intervals, coverage, PIT (fraction of posterior draws below the truth; uniform on
    [0, 1] when the intervals are calibrated) and z = ln(median/truth) / (half ln width of the
    68 % interval); each group's fitted scatter; the least-squares optimum's position in the
    prior (coordinate fraction, 0 or 1 = at an edge); the importance-sampling ESS; and the
    single-file fits (``gvfit.fit``, Laplace) of the files named in ``single`` on the same data.
    """
    import gvfit
    from gvfit.fitting.joint_engine import fit_least_squares
    from gvfit.fitting.joint_groups import make_groups
    from gvfit.fitting.joint_objective import MATERIAL, build_objective

    t = SeriesTruth()
    truth = {"G0": t.G0, "V0": t.V0, "lam": t.lam, "Lam": t.Lam, "C1": t.C1, "C2": t.C2, "G_c": t.G_c}
    rows = []
    for i in range(n):
        ms = temperature_series(t, seed=seed0 + i)
        r = fit_joint(ms, Tref=t.Tref, mcmc=False, seed=i)
        rec = r.record
        ests = {**rec["parameters"], **rec["shift"]["parameters"], "G_c": rec["groups"]["23C"]["derived"]["G_c"]}
        row: dict = {"data_seed": seed0 + i, "status": rec["status"], "ess": rec["diagnostics"]["importance"]["ess"]}
        for k, v in truth.items():
            e = ests[k]
            draws = r.samples["G_c[23C]" if k == "G_c" else k]
            c68, c95 = e["ci68"], e["ci95"]
            row[k] = {
                "median": e["median"],
                "ci68": c68,
                "ci95": c95,
                "covers68": bool(c68[0] <= v <= c68[1]),
                "covers95": bool(c95[0] <= v <= c95[1]),
                "pit": float(np.mean(np.asarray(draws) < v)),
                "z": _z(e["median"], v, c68),
                "ln_width95": float(np.log(c95[1] / c95[0])),
            }
        row["sigma"] = {g: rec["groups"][g]["parameters"]["sigma"]["median"] for g in rec["groups"]}
        obj = build_objective(make_groups(ms), share=MATERIAL, shift="wlf", Tref=t.Tref)
        ls = fit_least_squares(obj)
        row["prior_position"] = {
            nm: float((ls.theta[j] - obj.lower[j]) / (obj.upper[j] - obj.lower[j]))
            for j, nm in enumerate(obj.names)
            if not nm.startswith("sigma[")
        }
        row["single"] = {}
        for m in ms:
            label = f"{m.metadata['temperature'] - 273.15:.0f}C"
            if label not in single:
                continue
            try:
                f = gvfit.fit(m, seed=0, mcmc=False)
            except Exception as exc:  # a file alone may not support the fit: record why
                row["single"][label] = {"status": "error", "error": str(exc)}
                continue
            j = f.to_json()
            gc = (j.get("derived") or {}).get("G_c") or {}
            ok = f.status in ("final", "least-squares-only") and gc.get("ci95") is not None
            row["single"][label] = {
                "status": f.status,
                "scene": ((j.get("selection") or {}).get("scene") or {}).get("scene"),
                "G_c_median": gc.get("median"),
                "covers68": bool(gc["ci68"][0] <= t.G_c <= gc["ci68"][1]) if ok else None,
                "covers95": bool(gc["ci95"][0] <= t.G_c <= gc["ci95"][1]) if ok else None,
                "z": float(np.log(gc["median"] / t.G_c) / (0.5 * np.log(gc["ci68"][1] / gc["ci68"][0])))
                if ok
                else None,
            }
        rows.append(row)
        print(
            f"  {seed0 + i}: G_c z {row['G_c']['z']:+.2f} pit {row['G_c']['pit']:.2f} ess {row['ess']:.0f}", flush=True
        )
        if out is not None and (i % 10 == 9 or i == n - 1):
            out.write_text(json.dumps({"rows": rows, "partial": i < n - 1}, indent=1, default=float) + "\n")
    return {"first_data_seed": seed0, "n_datasets": n, "rows": rows, "summary": _percase_summary(rows)}


def _z(median: float, truth: float, ci68: list[float]) -> float:
    """ln(median/truth) in units of the half ln width of the 68 % interval."""
    return float(np.log(median / truth) / (0.5 * np.log(ci68[1] / ci68[0])))


def _percase_summary(rows: list[dict]) -> dict:
    """Coverage, PIT uniformity (KS against U(0, 1)) and z moments per parameter; the G_c misses;
    the single-file fits' G_c coverage and z on the same datasets; the closest prior edge."""
    from scipy import stats

    def cov(flags: list[bool]) -> dict:
        p = float(np.mean(flags))
        return {"p": p, "se": float(np.sqrt(p * (1 - p) / len(flags)))}

    out: dict = {"n_datasets": len(rows), "parameters": {}, "single": {}}
    for k in ("G0", "V0", "lam", "Lam", "C1", "C2", "G_c"):
        pit = np.array([r[k]["pit"] for r in rows])
        z = np.array([r[k]["z"] for r in rows])
        out["parameters"][k] = {
            "coverage68": cov([r[k]["covers68"] for r in rows]),
            "coverage95": cov([r[k]["covers95"] for r in rows]),
            "z_mean": float(z.mean()),
            "z_sd": float(z.std(ddof=1)),
            "z_sd_se": float(z.std(ddof=1) / np.sqrt(2 * (len(z) - 1))),
            "fraction_abs_z_above_2": float(np.mean(np.abs(z) > 2)),
            "pit_mean": float(pit.mean()),
            "pit_ks_p": float(stats.kstest(pit, "uniform").pvalue),
            "median_ln_width95": float(np.median([r[k]["ln_width95"] for r in rows])),
        }
    out["G_c_misses95"] = [
        {
            "data_seed": r["data_seed"],
            "z": r["G_c"]["z"],
            "pit": r["G_c"]["pit"],
            "single_0C_covers95": (r.get("single", {}).get("0C") or {}).get("covers95"),
        }
        for r in rows
        if not r["G_c"]["covers95"]
    ]
    out["closest_prior_edge"] = float(min(min(v, 1 - v) for r in rows for v in r["prior_position"].values()))
    sig = np.array([list(r["sigma"].values()) for r in rows])
    out["sigma_median_mean"] = float(sig.mean())
    labels = sorted({lab for r in rows for lab in r.get("single", {})})
    for lab in labels:
        s = [r["single"][lab] for r in rows if lab in r.get("single", {})]
        ok = [x for x in s if x.get("covers95") is not None]
        if not ok:
            continue
        z = np.array([x["z"] for x in ok])
        out["single"][lab] = {
            "n": len(s),
            "n_with_interval": len(ok),
            "coverage68": cov([x["covers68"] for x in ok]),
            "coverage95": cov([x["covers95"] for x in ok]),
            "z_mean": float(z.mean()),
            "z_sd": float(z.std(ddof=1)),
        }
        joint_z = [r["G_c"]["z"] for r in rows if (r.get("single", {}).get(lab) or {}).get("z") is not None]
        out["single"][lab]["corr_with_joint_z"] = float(np.corrcoef(joint_z, z)[0, 1])
    return out


def summarise_percase(path: Path) -> dict:
    """Recompute the summary of a ``percase`` JSON (e.g. one cut short) in place."""
    d = json.loads(path.read_text())
    d["summary"] = _percase_summary(d["rows"])
    d["n_datasets"] = len(d["rows"])
    return d


def optimum_check(seed0: int, n: int) -> dict:
    """Is the least-squares optimum the global one, and how far is the truth from it?

    For each SYNTHETIC series: -2 ln p at the default multi-start optimum, at the optimum
    started also from the truth, and at the best point with every shared parameter fixed at
    the truth (the scatters fitted). 2 Delta = the last minus the first is a likelihood-ratio
    statistic of the six shared parameters: ~chi^2 with 6 degrees of freedom when the model is
    the generating one; a negative value, or a better optimum from the truth, would be an
    optimiser that missed the global optimum (and MCMC started there would miss it too).
    """
    from scipy import stats

    from gvfit.fitting.joint_engine import fit_least_squares
    from gvfit.fitting.joint_groups import make_groups
    from gvfit.fitting.joint_objective import MATERIAL, build_objective

    t = SeriesTruth()
    truth = {"G0": t.G0, "V0": t.V0, "lam": t.lam, "Lam": t.Lam, "C1": t.C1, "C2": t.C2}
    rows = []
    for i in range(n):
        groups = make_groups(temperature_series(t, seed=seed0 + i))
        obj = build_objective(groups, share=MATERIAL, shift="wlf", Tref=t.Tref)
        ls = fit_least_squares(obj)
        ls_t = fit_least_squares(obj, extra_starts=[{**truth, "sigma": t.sigma}])
        fixed = build_objective(groups, share=MATERIAL, shift="wlf", Tref=t.Tref, fix=truth)
        ls_f = fit_least_squares(fixed, extra_starts=[{"sigma": t.sigma}])
        d2 = ls_f.cost - ls.cost
        rows.append(
            {
                "data_seed": seed0 + i,
                "cost_default": ls.cost,
                "cost_from_truth_too": ls_t.cost,
                "cost_truth_fixed": ls_f.cost,
                "two_delta": d2,
                "p_chi2_6": float(stats.chi2.sf(max(d2, 0.0), 6)),
                "better_optimum_from_truth": bool(ls_t.cost < ls.cost - 1e-3),
                "n_starts": ls.n_starts,
                "n_reached": ls.n_reached,
            }
        )
        print(f"  {seed0 + i}: 2 Delta {d2:.2f}, from truth {ls_t.cost - ls.cost:+.2e}", flush=True)
    d = np.array([r["two_delta"] for r in rows])
    return {
        "first_data_seed": seed0,
        "n_datasets": n,
        "rows": rows,
        "n_better_optimum_from_truth": int(sum(r["better_optimum_from_truth"] for r in rows)),
        "two_delta_mean": float(d.mean()),
        "fraction_two_delta_above_chi2_6_95": float(np.mean(d > stats.chi2.ppf(0.95, 6))),
        "fraction_two_delta_above_chi2_6_68": float(np.mean(d > stats.chi2.ppf(0.6827, 6))),
        "ks_p_chi2_6": float(stats.kstest(d, stats.chi2(6).cdf).pvalue),
    }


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
    e.add_argument("--repeats", type=int, default=1, help="sampler seeds per engine and size (medians reported)")
    e.add_argument("--out", default=None, help="output JSON (default reports/benchmarks/joint_ess.json)")
    inf = sub.add_parser("information")
    inf.add_argument("--seeds", default="1,2,3", help="comma-separated data seeds")
    inf.add_argument("--out", default=None, help="output JSON (default reports/benchmarks/joint_information.json)")
    ps = sub.add_parser("percase-summary")
    ps.add_argument("--out", required=True, help="a percase JSON: its summary is recomputed in place")
    op = sub.add_parser("optimum")
    op.add_argument("--seed0", type=int, default=5000)
    op.add_argument("--n", type=int, default=60)
    op.add_argument("--out", default=None, help="output JSON (default reports/benchmarks/joint_optimum.json)")
    zs = sub.add_parser("zscores")
    zs.add_argument("--n", type=int, default=200)
    pc = sub.add_parser("percase")
    pc.add_argument("--seed0", type=int, default=5000, help="first data seed (5000: the MCMC study's datasets)")
    pc.add_argument("--n", type=int, default=60)
    pc.add_argument("--single", default="23C,0C", help="files also fitted alone (comma-separated labels)")
    pc.add_argument("--out", default=None, help="output JSON (default reports/benchmarks/joint_percase.json)")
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
    elif args.what == "information":
        res = information([int(x) for x in args.seeds.split(",")])
    elif args.what == "percase-summary":
        d = summarise_percase(Path(args.out))
        Path(args.out).write_text(json.dumps(d, indent=1, default=float) + "\n")
        print(json.dumps(d["summary"]["parameters"]["G_c"]))
        return
    elif args.what == "optimum":
        res = optimum_check(args.seed0, args.n)
    elif args.what == "zscores":
        res = zscores(args.n, 1000)
    elif args.what == "percase":
        res = percase(
            args.seed0,
            args.n,
            tuple(x for x in args.single.split(",") if x),
            Path(args.out or OUT / "joint_percase.json"),
        )
    elif args.what == "moves":
        res = moves_check(args.seed, args.walkers, args.steps)
    else:
        res = ess_growth(
            [int(x) for x in args.sizes.split(",")],
            args.emcee_steps,
            args.hmc_warmup,
            args.hmc_draws,
            Path(args.out or OUT / "joint_ess.json"),
            args.repeats,
        )
    res.update(meta)
    res["wall_seconds"] = time.perf_counter() - t0
    suffix = "_mcmc" if getattr(args, "mcmc", False) else ""
    path = Path(getattr(args, "out", None) or OUT / f"joint_{args.what}{suffix}.json")
    path.write_text(json.dumps(res, indent=1, default=float) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
