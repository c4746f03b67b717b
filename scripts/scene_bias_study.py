"""Scene-choice bias study of gvfit.fit on SYNTHETIC lab-window sets.

Two steps:

rows: reads the committed per-set rows of ``reports/benchmarks/fit_calibration_lab.json``
(both-branch sets, seeds 8000-8119) and asks whether the mean signed ln(est/true) of G_c,
V1, V2 differs between the sets that choose the full model and those that choose the
scaling limit, whether it follows lam_true, s_V/s_G or the ln Bayes factor, and how large
the bias of the whole procedure is against the errors and the interval widths.

refit: refits the same sets (same truth, same G levels, same ln G scatter: the generator's
random stream is replayed draw for draw) with the ln V scatter multiplied by ``--v-scale``
(0: velocities exact), to tell a selection effect from a bias of the lognormal noise model
(which puts all scatter on ln G) under velocity errors.

Every dataset here is SYNTHETIC (gvfit.fitting.synthetic.lab_window_measurement, fixed seeds).

Commands::

    python scripts/scene_bias_study.py refit --v-scale 0 --jobs 2 --out /tmp/sv0.jsonl
    python scripts/scene_bias_study.py report --refit /tmp/sv0.jsonl \
        --out reports/benchmarks/scene_bias_study
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import warnings
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
from scipy.stats import spearmanr

LAB_JSON = Path(__file__).resolve().parents[1] / "reports" / "benchmarks" / "fit_calibration_lab.json"
QUANTITIES = ("G_c", "V1", "V2")


def _mean_se(x: np.ndarray) -> dict:
    """Mean, standard error and count of a sample."""
    n = int(x.size)
    return {
        "mean": float(x.mean()) if n else None,
        "se": float(x.std(ddof=1) / np.sqrt(n)) if n > 1 else None,
        "n": n,
    }


def _replayed_measurement(seed: int, v_scale: float):  # noqa: ANN202 - a SyntheticMeasurement
    """lab_window_measurement(seed, "both") with the ln V scatter multiplied by v_scale.

    The random stream is consumed exactly as the generator does, so the truth, the G levels
    and the ln G scatter are those of the committed set; only the velocity error changes.
    """
    from gvfit.fitting.synthetic import SyntheticMeasurement, SyntheticTruth
    from gvfit.model import nu_of_w, w_inf_ratio

    n_points = 30
    rng = np.random.default_rng(seed)
    lam = 10.0 ** rng.uniform(2.0, 4.0)
    t = SyntheticTruth(
        G0=10.0 ** rng.uniform(-1.0, 2.0),
        V0=10.0 ** rng.uniform(-8.0, -4.0),
        lam=lam,
        Lam=lam * 10.0 ** rng.uniform(2.5, 5.0),
        sigma=rng.uniform(0.03, 0.10),
    )
    s_V = rng.uniform(0.02, 0.10)
    top = float(w_inf_ratio(t.lam, t.Lam))
    slow = (0.15 * lam, 0.9 * lam)
    fast = (1.1 * lam, min(30.0 * lam, 0.9 * top))
    r = np.concatenate(
        [np.geomspace(slow[0], slow[1], n_points // 2), np.geomspace(fast[0], fast[1], n_points - n_points // 2)]
    )
    nu = np.asarray(nu_of_w(r, t.lam, t.Lam))
    V = t.V0 * nu * np.exp(v_scale * s_V * rng.standard_normal(r.size))
    G = t.G0 * r * np.exp(t.sigma * rng.standard_normal(r.size))
    order = np.argsort(V)
    return SyntheticMeasurement(
        V=V[order],
        G=G[order],
        sample_height=t.sample_height,
        truth=t,
        seed=seed,
        metadata={"synthetic": True, "sample_height": t.sample_height, "scene": "both", "sigma_lnV": v_scale * s_V},
    )


def _refit_one(args: tuple[int, float, str, tuple[float, float] | None]) -> dict:
    """Fit one replayed set and compare G_c, V1, V2 (reported) with the truth.

    ``args``: seed, v_scale, noise model, lam bounds (None: the default prior range).
    """
    import gvfit

    seed, v_scale, noise, lam_bounds = args
    m = _replayed_measurement(seed, v_scale)
    t = m.truth
    truth = {"G_c": t.G_c, "V1": np.sqrt(t.lam) * t.V0, "V2": np.sqrt(t.Lam) * t.V0}
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = gvfit.fit(
            m,
            seed=seed,
            noise=noise,  # type: ignore[arg-type]
            bounds=None if lam_bounds is None else {"lam": lam_bounds},
        )
    sc = r.selection.get("scene") or {"scene": "none", "ln_bayes_factor_full_vs_limit": None}
    row: dict = {
        "seed": seed,
        "v_scale": v_scale,
        "noise": noise,
        "lam_bounds": None if lam_bounds is None else list(lam_bounds),
        "status": r.status,
        "seconds": time.perf_counter() - t0,
        "scene_chosen": sc["scene"],
        "ln_bayes_factor": sc["ln_bayes_factor_full_vs_limit"],
        "lam_true": t.lam,
        "sigma_true": t.sigma,
        "sigma_lnV_true": m.metadata["sigma_lnV"],
        "sigma_est": r.parameters["sigma"].median,
    }
    for q, key in (("G_c", "G_c"), ("V1", "V_jump_start"), ("V2", "V_jump_end")):
        s = r.derived[key]
        row[q] = (
            None
            if s.ci95 is None
            else {
                "median": s.median,
                "ci68": list(s.ci68),
                "ci95": list(s.ci95),
                "true": truth[q],
                "signed_ln_err": float(np.log(s.median / truth[q])),
                "in68": bool(s.ci68[0] <= truth[q] <= s.ci68[1]),
                "in95": bool(s.ci95[0] <= truth[q] <= s.ci95[1]),
            }
        )
    return row


def refit(
    v_scale: float, jobs: int, out: str, seeds: list[int], noise: str, lam_bounds: tuple[float, float] | None
) -> None:
    """Refit the given seeds, writing one JSON row per line as each fit ends."""
    with ProcessPoolExecutor(jobs) as ex, open(out, "a") as f:
        for row in ex.map(_refit_one, [(s, v_scale, noise, lam_bounds) for s in seeds]):
            f.write(json.dumps(row) + "\n")
            f.flush()
            print(row["seed"], row["status"], row["scene_chosen"], f"{row['seconds']:.1f}s", flush=True)


def _err(rows: list[dict], q: str) -> np.ndarray:
    """Signed ln(est/true) of quantity q over rows."""
    return np.array([np.log(r[q]["median"] / r[q]["true"]) for r in rows])


def _pct(x: np.ndarray) -> list[float] | None:
    """Quartiles of a sample, None when it is empty."""
    return np.percentile(x, [25, 50, 75]).tolist() if x.size else None


def _rho(x: np.ndarray, y: np.ndarray) -> list[float] | None:
    """Spearman rho and p-value, None when x is constant or too short."""
    ok = np.isfinite(x) & np.isfinite(y)
    if ok.sum() < 3 or np.ptp(x[ok]) == 0:
        return None
    res = spearmanr(x[ok], y[ok])
    return [float(res[0]), float(res[1])]


def analyse_rows(rows: list[dict]) -> dict:
    """Selection, correlation and size of the bias in a set of per-set rows."""
    full = np.array([r["scene_chosen"] == "full" for r in rows])
    lam = np.array([r["lam_true"] for r in rows])
    bf = np.array([np.nan if r["ln_bayes_factor"] is None else r["ln_bayes_factor"] for r in rows])
    s_ratio = np.array([r["sigma_lnV_true"] / r["sigma_true"] for r in rows])
    out: dict = {"n": len(rows), "n_full": int(full.sum()), "n_not_final": sum(r["status"] != "final" for r in rows)}
    out["who_chooses_full"] = {
        "log10_lam_true_quartiles": {
            "full": _pct(np.log10(lam[full])),
            "limit": _pct(np.log10(lam[~full])),
        },
        "s_V_over_s_G_median": {
            "full": float(np.median(s_ratio[full])) if full.any() else None,
            "limit": float(np.median(s_ratio[~full])) if (~full).any() else None,
        },
        "fraction_full_by_log10_lam": {
            f"{lo}-{lo + 0.5}": {
                "n": int(m.sum()),
                "fraction_full": float(full[m].mean()) if m.any() else None,
            }
            for lo in (2.0, 2.5, 3.0, 3.5)
            for m in [(np.log10(lam) >= lo) & (np.log10(lam) < lo + 0.5)]
        },
        "ln_bayes_factor_range": {
            "full": [float(np.nanmin(bf[full])), float(np.nanmax(bf[full]))] if full.any() else None,
            "limit": [float(np.nanmin(bf[~full])), float(np.nanmax(bf[~full]))] if (~full).any() else None,
            "missing": int(np.isnan(bf).sum()),
        },
    }
    per_q: dict = {}
    for q in QUANTITIES:
        e = _err(rows, q)
        half95 = np.array([np.log(r[q]["ci95"][1] / r[q]["ci95"][0]) / 2 for r in rows])
        half68 = np.array([np.log(r[q]["ci68"][1] / r[q]["ci68"][0]) / 2 for r in rows])
        per_q[q] = {
            "all": _mean_se(e),
            "scene_full": _mean_se(e[full]),
            "scene_limit": _mean_se(e[~full]),
            "median_abs_ln_err": float(np.median(np.abs(e))),
            "median_half_width_95": float(np.median(half95)),
            "median_half_width_68": float(np.median(half68)),
            "bias_over_median_half_width_68": float(e.mean() / np.median(half68)),
            "mean_z": float(np.mean(e / (half95 / 1.96))),
            "spearman_vs_log_lam_true": _rho(np.log(lam), e),
            "spearman_vs_sV_over_sG": _rho(s_ratio, e),
            "spearman_vs_ln_bayes_factor": _rho(bf, e),
            "by_log10_lam": {
                f"{lo}-{lo + 1.0}": _mean_se(e[(np.log10(lam) >= lo) & (np.log10(lam) < lo + 1.0)]) for lo in (2.0, 3.0)
            },
            "by_sV_over_sG": {
                name: _mean_se(e[m])
                for name, m in (
                    ("low <0.7", s_ratio < 0.7),
                    ("mid", (s_ratio >= 0.7) & (s_ratio < 1.4)),
                    ("high >=1.4", s_ratio >= 1.4),
                )
            },
        }
    out["signed_ln_err"] = per_q
    return out


def _paired(base: list[dict], new: list[dict]) -> dict:
    """Per-quantity paired comparison (same seeds) of the committed and the refitted errors."""
    by_seed = {r["seed"]: r for r in base}
    pairs = [(by_seed[r["seed"]], r) for r in new if r["seed"] in by_seed]
    out: dict = {"n": len(pairs)}
    full_base = np.array([b["scene_chosen"] == "full" for b, _ in pairs])
    out["scene_transitions"] = {
        f"{a}->{b}": sum(1 for x, y in pairs if x["scene_chosen"] == a and y["scene_chosen"] == b)
        for a in ("full", "limit")
        for b in ("full", "limit")
    }
    for q in QUANTITIES:
        eb = _err([b for b, _ in pairs], q)
        en = _err([n for _, n in pairs], q)
        out[q] = {
            "committed_all": _mean_se(eb),
            "refit_all": _mean_se(en),
            "difference_all": _mean_se(en - eb),
            "committed_on_sets_committed_full": _mean_se(eb[full_base]),
            "refit_on_sets_committed_full": _mean_se(en[full_base]),
            "committed_on_sets_committed_limit": _mean_se(eb[~full_base]),
            "refit_on_sets_committed_limit": _mean_se(en[~full_base]),
        }
    return out


def _fmt(d: dict | None) -> str:
    """Mean ± se (n) as text."""
    if d is None or d["mean"] is None:
        return "—"
    se = "" if d["se"] is None else f" ± {d['se']:.3f}"
    return f"{d['mean']:+.3f}{se} (n {d['n']})"


def _fmt_rho(r: list[float] | None) -> str:
    """Spearman rho (p) as text."""
    return "—" if r is None else f"{r[0]:+.2f} (p {r[1]:.3f})"


def report(refit_paths: list[str], out: str, command: str, note: str | None = None) -> None:
    """Write the study JSON and a short Markdown summary."""
    lab = json.loads(LAB_JSON.read_text())
    base = [r for r in lab["rows"] if r["scene_data"] == "both"]
    res: dict = {
        "synthetic": True,
        "command": command,
        "source_rows": "reports/benchmarks/fit_calibration_lab.json (scene_data both, seeds 8000-8119)",
        "note": note,
        "committed": analyse_rows(base),
        "refits": {},
    }
    for p in refit_paths:
        rows = [json.loads(line) for line in Path(p).read_text().splitlines() if line.strip()]
        r0 = rows[0]
        name = f"v_scale={r0['v_scale']:g}, noise={r0.get('noise', 'lognormal')}"
        if r0.get("lam_bounds"):
            name += f", lam bounds {r0['lam_bounds'][0]:g}-{r0['lam_bounds'][1]:g} (diagnosis only)"
        res["refits"][name] = {
            "analysis": analyse_rows(rows),
            "paired_with_committed": _paired(base, rows),
            "rows": rows,
        }
    Path(out + ".json").write_text(json.dumps(res, indent=1) + "\n")
    c = res["committed"]
    lines = [
        "# Scene-choice bias study (SYNTHETIC data)",
        "",
        f"Command: `{command}`",
        "",
        "Sets: `gvfit.fitting.synthetic.lab_window_measurement(seed, 'both')`, seeds 8000-8119 "
        "(committed rows of fit_calibration_lab.json); refits replay the same random stream with "
        "the ln V scatter scaled. Signed error = ln(estimate/truth), mean ± standard error (n).",
        "",
        f"## Committed rows ({c['n']} sets, {c['n_full']} choose the full model)",
        "",
        "| quantity | all | scene full | scene limit | median abs err | median 68 % half-width | "
        "Spearman vs ln lam_true | vs s_V/s_G | vs ln BF |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for q in QUANTITIES:
        s = c["signed_ln_err"][q]
        lines.append(
            f"| {q} | {_fmt(s['all'])} | {_fmt(s['scene_full'])} | {_fmt(s['scene_limit'])} | "
            f"{s['median_abs_ln_err']:.3f} | {s['median_half_width_68']:.3f} | "
            f"{_fmt_rho(s['spearman_vs_log_lam_true'])} | {_fmt_rho(s['spearman_vs_sV_over_sG'])} | "
            f"{_fmt_rho(s['spearman_vs_ln_bayes_factor'])} |"
        )
    lines += [
        "",
        "Size of the whole procedure's bias (all sets): "
        + "; ".join(
            f"{q} mean/median 68 % half-width {c['signed_ln_err'][q]['bias_over_median_half_width_68']:+.2f}, "
            f"mean z {c['signed_ln_err'][q]['mean_z']:+.2f}"
            for q in QUANTITIES
        ),
    ]
    w = c["who_chooses_full"]
    lines += [
        "",
        f"Who chooses the full model: log10 lam_true quartiles full {w['log10_lam_true_quartiles']['full']}, "
        f"limit {w['log10_lam_true_quartiles']['limit']}; median s_V/s_G full "
        f"{w['s_V_over_s_G_median']['full']:.2f}, limit {w['s_V_over_s_G_median']['limit']:.2f}; "
        f"fraction full by log10 lam: "
        + ", ".join(f"{k}: {v['fraction_full']:.2f} (n {v['n']})" for k, v in w["fraction_full_by_log10_lam"].items())
        + f"; ln Bayes factor full/limit range: {w['ln_bayes_factor_range']}",
        "",
        "By s_V/s_G: "
        + "; ".join(
            f"{q} " + ", ".join(f"{k} {_fmt(v)}" for k, v in c["signed_ln_err"][q]["by_sV_over_sG"].items())
            for q in QUANTITIES
        ),
        "",
    ]
    for name, rf in res["refits"].items():
        pa = rf["paired_with_committed"]
        a = rf["analysis"]
        lines += [
            f"## Refit, {name} ({pa['n']} sets; {a['n_full']} choose full; {a['n_not_final']} not final)",
            "",
            f"Scene transitions committed->refit: {pa['scene_transitions']}",
            "",
            "| quantity | committed (same sets) | refit | paired difference | committed on sets "
            "that chose full | refit on those sets | refit, scene full | refit, scene limit |",
            "|---|---|---|---|---|---|---|---|",
        ]
        for q in QUANTITIES:
            p = pa[q]
            s = a["signed_ln_err"][q]
            lines.append(
                f"| {q} | {_fmt(p['committed_all'])} | {_fmt(p['refit_all'])} | {_fmt(p['difference_all'])} | "
                f"{_fmt(p['committed_on_sets_committed_full'])} | {_fmt(p['refit_on_sets_committed_full'])} | "
                f"{_fmt(s['scene_full'])} | {_fmt(s['scene_limit'])} |"
            )
        lines.append("")
    if note:
        lines += ["## Reading", "", note, ""]
    Path(out + ".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


def main(argv: list[str] | None = None) -> None:
    """Command line: refit or report."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    a = sub.add_parser("refit")
    a.add_argument("--v-scale", type=float, default=0.0)
    a.add_argument("--jobs", type=int, default=2)
    a.add_argument("--out", required=True)
    a.add_argument("--seeds", default="committed-full-first")
    a.add_argument("--noise", default="lognormal")
    a.add_argument("--lam-bounds", type=float, nargs=2, default=None)
    b = sub.add_parser("report")
    b.add_argument("--refit", action="append", default=[])
    b.add_argument("--out", required=True)
    b.add_argument("--command", default=" ".join(["python", *sys.argv]))
    b.add_argument("--note", default=None)
    ns = ap.parse_args(argv)
    if ns.cmd == "refit":
        if ns.seeds == "committed-full-first":
            lab = json.loads(LAB_JSON.read_text())
            base = [r for r in lab["rows"] if r["scene_data"] == "both"]
            seeds = [r["seed"] for r in base if r["scene_chosen"] == "full"]
            seeds += [r["seed"] for r in base if r["scene_chosen"] != "full"]
        else:
            lo, hi = map(int, ns.seeds.split("-"))
            seeds = list(range(lo, hi + 1))
        bounds = None if ns.lam_bounds is None else (ns.lam_bounds[0], ns.lam_bounds[1])
        refit(ns.v_scale, ns.jobs, ns.out, seeds, ns.noise, bounds)
    else:
        report(ns.refit, ns.out, ns.command, ns.note)


if __name__ == "__main__":
    main()
