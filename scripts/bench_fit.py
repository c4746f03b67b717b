"""Speed and calibration benchmarks of gvfit.fit (issue 4, items 8-9).

    python scripts/bench_fit.py speed [--repeats 3]
    python scripts/bench_fit.py calibration [--datasets 200]
    python scripts/bench_fit.py lab-calibration [--sets 10] [--out reports/benchmarks/fit_calibration_lab]

speed: on the same 30-point SYNTHETIC dataset, in the same run, effective samples per
second of (a) gvfit.fit — least squares from data starts + vectorised emcee to the
convergence gate, all of it timed — against (b) a straightforward lmfit
``Minimizer.emcee``: a non-vectorised residual (one model call per walker), lmfit's
defaults (100 walkers, stretch move, __lnsigma for the scatter), 4000 steps, burn 500.
ESS is the minimum bulk ESS over the parameters (same estimator for both,
gvfit.fitting.diagnostics.ess_bulk). Prints medians over repeats and their ratio.

calibration: coverage of the 68 % and 95 % intervals of G0, lam, Lam, G_c over many
synthetic datasets (MCMC to the gate); prints coverage with its binomial standard error.

lab-calibration: SYNTHETIC lab-window sets (gvfit.fitting.synthetic.lab_window_measurement:
no point within 3x of G0, slow branch 0.15-0.9 G_c, fast branch 1.1-30 G_c, 3-10 % scatter in
G and 2-10 % in V), with both branches, slow branch only and no slow branch (and the control
"threshold": slow branch from 1.05 G0, where lam is identified): fraction final, coverage of
the 68 % / 95 % intervals of G_c, V1 and V2 with binomial standard errors, median
|ln(est/true)|, mean signed ln(est/true) per scene chosen (the choice's bias), wall time per
fit (start-up of the fit included), scene chosen. ``--jobs N`` fits N sets at a time;
``--noise`` picks the fit's noise model (default the fit's default, "auto");
``--no-velocity-scatter`` fits the same sets with V left on the curve (a diagnostic of what the
velocity scatter does to the intervals). Each row also
keeps the fitted scatter against the generator's s_G and s_V and the full model's own posterior
of G_c, V1, V2 (its chain), so the record shows how the one log-normal scatter absorbs the
velocity scatter and what the scene choice changes (the markdown's diagnostics section).

    nice -n 10 python scripts/bench_fit.py lab-calibration --sets 40 --scenes both --jobs 2 --out OUT
"""

from __future__ import annotations

import argparse
import os
import shlex
import time

import numpy as np

import gvfit
from gvfit.fitting.diagnostics import ess_bulk
from gvfit.fitting.synthetic import synthetic_measurement
from gvfit.model import w_ratio


def _baseline(m, steps: int = 4000, burn: int = 500, seed: int = 0) -> tuple[float, float]:
    import lmfit

    lnV_data, lnG = np.log(m.V), np.log(m.G)
    V = m.V

    def residual(p):
        G0, V0 = 10 ** p["lg_G0"].value, 10 ** p["lg_V0"].value
        lam, Lam = 1 + 10 ** p["lg_lam_m1"].value, 10 ** p["lg_Lam"].value
        return lnG - np.log(G0 * w_ratio(V / V0, lam, Lam))

    del lnV_data
    pars = lmfit.Parameters()
    pars.add("lg_G0", value=1.7, min=-3, max=6)
    pars.add("lg_V0", value=-5.0, min=-12, max=3)
    pars.add("lg_lam_m1", value=2.0, min=-2, max=8)
    pars.add("lg_Lam", value=6.0, min=0, max=14)
    # start from the least-squares optimum, as a user following the lmfit docs would
    first = lmfit.minimize(residual, pars, method="least_squares")
    t0 = time.perf_counter()
    res = lmfit.minimize(
        residual,
        first.params,
        method="emcee",
        steps=steps,
        burn=burn,
        nwalkers=100,
        is_weighted=False,
        progress=False,
        seed=seed,
    )
    sec = time.perf_counter() - t0
    chain = res.chain  # (steps - burn, walkers, k)
    ess = min(ess_bulk(chain[:, :, j].T) for j in range(chain.shape[2]))
    return ess, sec


def _ours(m, seed: int = 0) -> tuple[float, float, object]:
    t0 = time.perf_counter()
    r = gvfit.fit(m, seed=seed)
    sec = time.perf_counter() - t0
    return min(r.diagnostics["gate"]["ess"].values()), sec, r


def speed(repeats: int) -> None:
    m = synthetic_measurement(seed=0, n_points=30)
    rows = []
    for k in range(repeats):
        e1, s1, r = _ours(m, seed=k)
        e2, s2 = _baseline(m, seed=k)
        rows.append((e1, s1, e1 / s1, e2, s2, e2 / s2))
        print(
            f"repeat {k}: gvfit ESS {e1:.0f} in {s1:.2f} s ({e1 / s1:.0f}/s, status "
            f"{r.status}) | lmfit emcee ESS {e2:.0f} in {s2:.2f} s ({e2 / s2:.1f}/s)"
        )
    a = np.array(rows)
    med = np.median(a, axis=0)
    print(f"\nmedian over {repeats}:   {'gvfit.fit':>14s} {'lmfit emcee':>14s}")
    print(f"min bulk ESS            {med[0]:14.0f} {med[3]:14.0f}")
    print(f"wall time [s]           {med[1]:14.2f} {med[4]:14.2f}")
    print(f"ESS per second          {med[2]:14.1f} {med[5]:14.1f}")
    print(f"ratio (ESS/s)           {np.median(a[:, 2] / a[:, 5]):14.1f}x")


def calibration(n: int) -> None:
    """The original calibration: full-range sets (slow branch from the threshold up)."""
    names = ("G0", "lam", "Lam", "G_c")
    hits68 = {k: [] for k in names}
    hits95 = {k: [] for k in names}
    not_final = 0
    for seed in range(1000, 1000 + n):
        m = synthetic_measurement(seed=seed)
        t = m.truth
        r = gvfit.fit(m, seed=seed)
        not_final += r.status != "final"
        truth = {"G0": t.G0, "lam": t.lam, "Lam": t.Lam, "G_c": t.G_c}
        for k in names:
            s = r.derived[k] if k == "G_c" else r.parameters[k]
            if s.ci68 is None:
                continue
            hits68[k].append(s.ci68[0] <= truth[k] <= s.ci68[1])
            hits95[k].append(s.ci95[0] <= truth[k] <= s.ci95[1])
    print(f"{n} synthetic datasets ({not_final} not final)")
    for k in names:
        m_ = max(len(hits68[k]), 1)
        c68, c95 = np.mean(hits68[k] or [np.nan]), np.mean(hits95[k] or [np.nan])
        print(
            f"{k:4s} coverage 68 %: {c68:.3f} +- {np.sqrt(c68 * (1 - c68) / m_):.3f}   "
            f"95 %: {c95:.3f} +- {np.sqrt(c95 * (1 - c95) / m_):.3f}  (of {m_})"
        )


def _binom(hits: list[bool]) -> dict[str, float | int | None]:
    n = len(hits)
    if n == 0:
        return {"rate": None, "se": None, "n": 0}
    p = float(np.mean(hits))
    return {"rate": p, "se": float(np.sqrt(p * (1 - p) / n)), "n": n}


LAB_QUANTITIES = (("G_c", "G_c"), ("V1", "V_jump_start"), ("V2", "V_jump_end"))


def _full_model_summary(r, truth: dict[str, float]) -> dict | None:
    """Median and signed ln error of G_c, V1, V2 under the full model's own posterior (its chain).

    Whatever scene is reported, the chain is the full (finite lam) model's: this is what the
    full model alone would have said, for the bias of the scene choice.
    """
    try:
        d = r.draws("G_c", "V_jump_start", "V_jump_end")
    except Exception:  # noqa: BLE001 (no chain: nothing to compare)
        return None
    out = {}
    for q, key in LAB_QUANTITIES:
        x = np.asarray(d[key], float)
        lo95, lo68, med, hi68, hi95 = np.quantile(x, [0.025, 0.16, 0.5, 0.84, 0.975])
        out[q] = {
            "median": float(med),
            "signed_ln_err": float(np.log(med / truth[q])),
            "in68": bool(lo68 <= truth[q] <= hi68),
            "in95": bool(lo95 <= truth[q] <= hi95),
        }
    return out


def _lab_one(args: tuple[int, str, str, bool]) -> dict:
    """One lab-window set: fit it and compare with its truth."""
    import warnings

    from gvfit.fitting.synthetic import lab_window_measurement

    seed, scene, noise, v_scatter = args
    m = lab_window_measurement(seed, scene, velocity_scatter=v_scatter)  # type: ignore[arg-type]
    t = m.truth
    truth = {"G_c": t.G_c, "V1": np.sqrt(t.lam) * t.V0, "V2": np.sqrt(t.Lam) * t.V0}
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = gvfit.fit(m, seed=seed, noise=noise)  # type: ignore[arg-type]
    sec = time.perf_counter() - t0
    sc = r.selection["scene"]
    row = {
        "scene_data": scene,
        "seed": seed,
        "status": r.status,
        "seconds": sec,
        "scene_chosen": sc["scene"],
        "ln_bayes_factor": sc["ln_bayes_factor_full_vs_limit"],
        "readings": [{k: x.get(k) for k in ("reading", "weight")} for x in sc.get("readings", [])],
        "n_steps": r.diagnostics["gate"].get("n_steps"),
        "lam_true": t.lam,
        "G_max_over_G_c": float(np.max(m.G) / t.G_c),
        "G_min_over_G_c": float(np.min(m.G) / t.G_c),
        "G_c_note": r.derived["G_c"].note,
        "lam_note": r.parameters["lam"].note,
        "reasons": r.diagnostics["reasons"][:4],
        "noise": noise,
        "sigma_true": t.sigma,
        "sigma_lnV_true": m.metadata.get("sigma_lnV"),
        "sigma_est": r.parameters["sigma"].median,
        "sigma_V_est": r.parameters["sigma_V"].median if "sigma_V" in r.parameters else None,
        "full_model": _full_model_summary(r, truth),
    }
    for q, key in LAB_QUANTITIES:
        s = r.derived[key]
        row[q] = (
            None
            if s.ci95 is None
            else {
                "median": s.median,
                "ci68": list(s.ci68),
                "ci95": list(s.ci95),
                "true": truth[q],
                "in68": bool(s.ci68[0] <= truth[q] <= s.ci68[1]),
                "in95": bool(s.ci95[0] <= truth[q] <= s.ci95[1]),
                "abs_ln_err": float(abs(np.log(s.median / truth[q]))),
            }
        )
    return row


def lab_calibration(
    n_sets: int,
    first_seed: int,
    out: str | None,
    scenes: list[str],
    jobs: int,
    noise: str = "auto",
    v_scatter: bool = True,
) -> None:
    """Lab-window calibration (SYNTHETIC): both branches, slow-only, no-slow, n_sets each.

    The record is rewritten after every set (``complete`` false until the last one)."""
    from concurrent.futures import ProcessPoolExecutor

    tasks = [(seed, scene, noise, v_scatter) for seed in range(first_seed, first_seed + n_sets) for scene in scenes]
    rows = []
    t_all = time.perf_counter()

    def report(row: dict) -> None:
        rows.append(row)
        print(
            f"{row['scene_data']:9s} seed {row['seed']}: {row['status']:13s} {row['seconds']:6.1f} s "
            f"scene={row['scene_chosen']:11s} "
            + " ".join(
                f"{q} {row[q]['median'] / row[q]['true']:.3f}{'' if row[q]['in95'] else '(miss95)'}"
                for q, _ in LAB_QUANTITIES
                if row[q]
            ),
            flush=True,
        )
        _lab_write(rows, t_all, out, done=False)

    if jobs <= 1:
        for task in tasks:  # seed-major: partial runs cover every scene
            report(_lab_one(task))
    else:
        with ProcessPoolExecutor(jobs) as ex:
            for row in ex.map(_lab_one, tasks):
                report(row)
    _lab_write(rows, t_all, out, done=True)


def _lab_markdown(cmd: str, summary: dict, rows: list[dict], done: bool) -> str:
    """The record as a markdown page: per scene, fraction final and coverage with standard errors."""
    out = [
        "# Lab-window calibration of gvfit.fit (SYNTHETIC data)",
        "",
        f"Command: `{cmd}`" + ("" if done else " (partial: still running)"),
        "",
        "Sets from `gvfit.fitting.synthetic.lab_window_measurement(seed, scene)`; every fit to the gate "
        "with the default settings. Rates are fractions of sets, ± one binomial standard error.",
        "",
        "| data | sets | final | scenes chosen | wall s (median / p95) | quantity | 68 % coverage | "
        "95 % coverage | median abs ln err |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for scene, e in summary.items():
        f = e["final"]
        first = True
        for q, _ in LAB_QUANTITIES:
            c = e[q]
            if c["coverage95"]["n"] == 0:
                cov68 = cov95 = "— (not reported)"
                err = "—"
            else:
                cov68 = f"{c['coverage68']['rate']:.2f} ± {c['coverage68']['se']:.2f} (n {c['coverage68']['n']})"
                cov95 = f"{c['coverage95']['rate']:.2f} ± {c['coverage95']['se']:.2f}"
                err = f"{c['median_abs_ln_err']:.3f}"
            head = (
                f"| {scene} | {e['n_sets']} | {f['rate']:.2f} ± {f['se']:.2f} | {e['scenes_chosen']} | "
                f"{e['seconds_median']:.1f} / {e['seconds_p95']:.1f} "
                if first
                else "| | | | | "
            )
            out.append(head + f"| {q} | {cov68} | {cov95} | {err} |")
            first = False
    out += ["", "Bias of the scene choice: mean signed ln(estimate/truth) per scene chosen (± standard error):", ""]
    for scene, e in summary.items():
        for q, _ in LAB_QUANTITIES:
            for c, b in e[q]["by_scene"].items():
                se = "" if b["se"] is None else f" ± {b['se']:.3f}"
                out.append(f"- {scene}, {q}, scene {c}: {b['mean_signed_ln_err']:+.3f}{se} (n {b['n']})")
    out += _diagnostics_markdown(_lab_diagnostics(rows))
    out += [
        "",
        f"{len(rows)} fits; per-set rows (truth, estimate, intervals, scene, readings, reasons) in the JSON.",
        "",
    ]
    return "\n".join(out)


V_SHARES = (("low", 0.0, 0.7), ("mid", 0.7, 1.4), ("high", 1.4, np.inf))
"""Bins of the generator's s_V / s_G (below 0.7, 0.7-1.4, above 1.4) for the interval sharpness."""


def _mean_se(x: np.ndarray) -> dict:
    return {
        "n": int(x.size),
        "mean": float(x.mean()),
        "se": float(x.std(ddof=1) / np.sqrt(x.size)) if x.size > 1 else None,
    }


def _lab_diagnostics(rows: list[dict]) -> dict:
    """The noise model's fitted scatter against the truth, and interval sharpness by V scatter.

    z = ln(est/true) / s with s the 95 % half-width / 1.96 (an interval that describes the error
    has rms z = 1). Sets are split by the generator's s_V / s_G: the default log-normal noise
    model has one scatter for ln G, which absorbs the velocity scatter at every point alike.
    Rows without the generator's s_V (older records) are left out.
    """
    out: dict[str, dict] = {}
    have = [x for x in rows if x.get("sigma_est") is not None and x.get("sigma_lnV_true") is not None]
    for scene in ("both", "slow-only", "no-slow", "threshold"):
        sel = [x for x in have if x["scene_data"] == scene]
        if not sel:
            continue
        s_g = np.array([x["sigma_true"] for x in sel])
        s_v = np.array([x["sigma_lnV_true"] for x in sel])
        est = np.array([x["sigma_est"] for x in sel])
        entry: dict[str, object] = {
            "n": len(sel),
            "sigma_est_over_s_G_median": float(np.median(est / s_g)),
            "sigma_est_over_hypot_s_G_s_V_median": float(np.median(est / np.hypot(s_g, s_v))),
        }
        ratio = s_v / s_g
        for q, _ in LAB_QUANTITIES:
            z = np.array(
                [
                    np.log(x[q]["median"] / x[q]["true"]) / (np.log(x[q]["ci95"][1] / x[q]["ci95"][0]) / 3.92)
                    if x[q] is not None
                    else np.nan
                    for x in sel
                ]
            )
            by = {}
            for name, lo, hi in V_SHARES:
                zz = z[(ratio >= lo) & (ratio < hi) & np.isfinite(z)]
                if zz.size:
                    by[name] = {"n": int(zz.size), "rms_z": float(np.sqrt(np.mean(zz**2)))}
            entry[f"{q}_rms_z_by_sV_over_sG"] = by
        full = [x for x in sel if x.get("full_model") and x["scene_chosen"] == "limit"]
        if len(full) > 1:
            entry["limit_scene"] = {
                q: {
                    "reported": _mean_se(np.array([np.log(x[q]["median"] / x[q]["true"]) for x in full])),
                    "full_model_own": _mean_se(np.array([x["full_model"][q]["signed_ln_err"] for x in full])),
                }
                for q, _ in LAB_QUANTITIES
            }
        out[scene] = entry
    return out


def _diagnostics_markdown(diag: dict) -> list[str]:
    if not diag:
        return []
    out = [
        "",
        "Scatter and interval sharpness (z = ln(est/true) over the 95 % half-width / 1.96; rms z = 1 "
        "when the intervals describe the errors):",
        "",
    ]
    for scene, e in diag.items():
        out.append(
            f"- {scene}: fitted sigma / true s_G median {e['sigma_est_over_s_G_median']:.2f}; fitted sigma / "
            f"sqrt(s_G^2 + s_V^2) median {e['sigma_est_over_hypot_s_G_s_V_median']:.2f} (n {e['n']})"
        )
        for q, _ in LAB_QUANTITIES:
            by = e[f"{q}_rms_z_by_sV_over_sG"]
            if by:
                out.append(
                    f"  - {q} rms z by s_V/s_G (low < 0.7 <= mid < 1.4 <= high): "
                    + "; ".join(f"{k}: {v['rms_z']:.2f} (n {v['n']})" for k, v in by.items())
                )
        for q, b in e.get("limit_scene", {}).items():
            r, f = b["reported"], b["full_model_own"]
            out.append(
                f"  - limit-scene sets, {q}: mean ln(est/true) reported {r['mean']:+.4f} ± {r['se']:.4f}, "
                f"the full model's own posterior {f['mean']:+.4f} ± {f['se']:.4f} (n {r['n']})"
            )
    return out


def lab_merge(parts: list[str], out: str, note: str | None = None) -> None:
    """One record from the rows of several lab-calibration runs (e.g. run per scene in parallel)."""
    import json

    rows, cmds, secs = [], [], 0.0
    for p in parts:
        with open(p) as fh:
            rec = json.load(fh)
        rows += rec["rows"]
        cmds.append(rec["command"])
        secs += rec["total_seconds"]
    _lab_write(rows, time.perf_counter() - secs, out, done=True, commands=cmds, note=note)


def _lab_write(
    rows: list[dict],
    t_all: float,
    out: str | None,
    done: bool,
    commands: list[str] | None = None,
    note: str | None = None,
) -> None:
    import json
    import platform
    import sys

    summary: dict[str, object] = {}
    for scene in ("both", "slow-only", "no-slow", "threshold"):
        sel = [x for x in rows if x["scene_data"] == scene]
        if not sel:
            continue
        entry: dict[str, object] = {
            "n_sets": len(sel),
            "final": _binom([x["status"] == "final" for x in sel]),
            "scene_limit_chosen": _binom([x["scene_chosen"] == "limit" for x in sel]),
            "seconds_median": float(np.median([x["seconds"] for x in sel])),
            "seconds_p95": float(np.quantile([x["seconds"] for x in sel], 0.95)),
        }
        entry["scenes_chosen"] = {
            c: sum(x["scene_chosen"] == c for x in sel) for c in sorted({x["scene_chosen"] for x in sel})
        }
        for q, _ in LAB_QUANTITIES:
            have = [x[q] for x in sel if x[q] is not None]
            entry[q] = {
                "coverage68": _binom([h["in68"] for h in have]),
                "coverage95": _binom([h["in95"] for h in have]),
                "median_abs_ln_err": float(np.median([h["abs_ln_err"] for h in have])) if have else None,
            }
            # bias by scene chosen: mean signed ln(est/true) with its standard error
            by = {}
            for c in [*entry["scenes_chosen"], "any"]:  # "any": every set, whatever its scene
                e = [
                    float(np.log(x[q]["median"] / x[q]["true"]))
                    for x in sel
                    if x[q] is not None and c in (x["scene_chosen"], "any")
                ]
                if e:
                    by[c] = {
                        "n": len(e),
                        "mean_signed_ln_err": float(np.mean(e)),
                        "se": float(np.std(e, ddof=1) / np.sqrt(len(e))) if len(e) > 1 else None,
                    }
            entry[q]["by_scene"] = by
        summary[scene] = entry
    niceness = os.nice(0)  # the command as it was run, with its real niceness
    cmd = (f"nice -n {niceness} " if niceness else "") + "python scripts/bench_fit.py " + shlex.join(sys.argv[1:])
    if commands:
        cmd = " ; ".join(commands) + " ; " + cmd
    record = {
        "command": cmd,
        "synthetic": True,
        "complete": done,
        "total_seconds": time.perf_counter() - t_all,
        "machine": {"python": platform.python_version(), "processor": platform.processor()},
        "gvfit": gvfit.__version__ if hasattr(gvfit, "__version__") else None,
        "note": note,
        "summary": summary,
        "diagnostics": _lab_diagnostics(rows),
        "rows": rows,
    }
    lines = [f"{cmd}   (SYNTHETIC lab-window sets, gvfit.fit to the gate; binomial standard errors)"]
    for scene, e in summary.items():
        f = e["final"]
        lines.append(
            f"{scene:9s}: {e['n_sets']} sets, final {f['rate']:.2f} +- {f['se']:.2f}, scenes chosen "
            f"{e['scenes_chosen']}, wall median {e['seconds_median']:.1f} s "
            f"(p95 {e['seconds_p95']:.1f} s)"
        )
        for q, _ in LAB_QUANTITIES:
            c = e[q]
            if c["coverage95"]["n"] == 0:
                continue
            lines.append(
                f"    {q:3s} 68 %: {c['coverage68']['rate']:.2f} +- {c['coverage68']['se']:.2f}   "
                f"95 %: {c['coverage95']['rate']:.2f} +- {c['coverage95']['se']:.2f}   "
                f"median |ln err| {c['median_abs_ln_err']:.3f}   (of {c['coverage95']['n']})"
            )
            for sc_name, b in c["by_scene"].items():
                se = "" if b["se"] is None else f" +- {b['se']:.3f}"
                lines.append(
                    f"        scene {sc_name}: mean ln(est/true) {b['mean_signed_ln_err']:+.3f}{se} (n {b['n']})"
                )
    text = "\n".join(lines)
    if done:
        print(text)
    if out:
        with open(out + ".json", "w") as fh:
            json.dump(record, fh, indent=1, allow_nan=False, default=float)
        with open(out + ".txt", "w") as fh:
            fh.write(text + "\n")
        with open(out + ".md", "w") as fh:
            fh.write(_lab_markdown(cmd, summary, rows, done) + (f"\n{note}\n" if note else ""))


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("what", choices=["speed", "calibration", "lab-calibration", "lab-merge"])
    ap.add_argument("parts", nargs="*", help="lab-merge: the OUT.json files of lab-calibration runs")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--datasets", type=int, default=200)
    ap.add_argument("--sets", type=int, default=10, help="lab-calibration: sets per scene")
    ap.add_argument("--first-seed", type=int, default=5000)
    ap.add_argument("--out", default=None, help="lab-calibration: write OUT.json and OUT.txt")
    ap.add_argument("--scenes", default="both,slow-only,no-slow", help="lab-calibration: comma-separated")
    ap.add_argument("--jobs", type=int, default=1, help="lab-calibration: parallel fits (processes)")
    ap.add_argument("--noise", default="auto", help="lab-calibration: the fit's noise model")
    ap.add_argument(
        "--no-velocity-scatter",
        action="store_true",
        help="lab-calibration: a diagnostic, the same sets with V on the curve (no ln V scatter)",
    )
    ap.add_argument("--note", default=None, help="lab-merge: a note kept in the record (code versions, load)")
    a = ap.parse_args()
    if a.what == "speed":
        speed(a.repeats)
    elif a.what == "calibration":
        calibration(a.datasets)
    elif a.what == "lab-merge":
        lab_merge(a.parts, a.out, a.note)
    else:
        lab_calibration(a.sets, a.first_seed, a.out, a.scenes.split(","), a.jobs, a.noise, not a.no_velocity_scatter)
