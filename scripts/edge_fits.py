"""Single-file fits of the SYNTHETIC temperature series' edge files (issue 9): why they end NOT FINAL.

    PYTHONPATH=. python scripts/edge_fits.py --seeds 1-6 --files=-20C,40C --out reports/benchmarks/edge_fits.json

Each file of ``gvfit.fitting.joint_synthetic.temperature_series(SeriesTruth(), seed)`` is fitted
alone with ``gvfit.fit(m, seed=0)`` (MCMC to the gate, defaults), as ``scripts/bench_joint.py
narrowing --mcmc`` does. Per fit: status, scene and its reason, the gate's reasons, whether the
95 % intervals of G_c, V_jump_start and V_jump_end hold the truth, lam's summary, and what the
walkers did: log10 G_c of every walker (median over the second half of the chain), split at the
widest gap between walkers when it exceeds 1 decade (two readings of the window), the walkers
of each ensemble on each side and how often any walker crossed the split. The JSON is written
after every fit, so a run cut short keeps what it measured.
"""

from __future__ import annotations

import argparse
import json
import time
import warnings
from pathlib import Path

import numpy as np

import gvfit
from gvfit.fitting.joint_synthetic import SeriesTruth, temperature_series

SPLIT_DECADES = 1.0


def _walkers(f: gvfit.FitResult) -> dict:
    c, names = f.chain, f.chain_names
    if c is None or "G0" not in names:
        return {}
    n, nw, _ = c.shape
    n_ens = int(f.diagnostics["gate"]["n_ensembles"])
    t = c[..., names.index("lam")]
    lg = c[..., names.index("G0")] + np.logaddexp(0.0, t * np.log(10.0)) / np.log(10.0)
    kept = lg[n // 2 :]
    med = np.median(kept, axis=0)
    s = np.sort(med)
    i = int(np.argmax(np.diff(s)))
    gap = float(s[i + 1] - s[i])
    out: dict = {"walker_log10_G_c_range": [float(s[0]), float(s[-1])], "widest_gap_decades": gap}
    if gap > SPLIT_DECADES:
        cut = 0.5 * (s[i] + s[i + 1])
        up = kept > cut
        out.update(
            split_log10_G_c=float(cut),
            G_c_below=float(10.0 ** np.median(kept[~up])) if (~up).any() else None,
            G_c_above=float(10.0 ** np.median(kept[up])) if up.any() else None,
            walkers_above_per_ensemble=[
                int(np.sum(med[e * (nw // n_ens) : (e + 1) * (nw // n_ens)] > cut)) for e in range(n_ens)
            ],
            crossings=int(np.sum(up[1:] != up[:-1])),
            walker_steps=int(up.size),
        )
    return out


def one(seed: int, label: str) -> dict:
    t = SeriesTruth()
    m = next(m for m in temperature_series(t, seed=seed) if f"{m.metadata['temperature'] - 273.15:.0f}C" == label)
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        f = gvfit.fit(m, seed=0)
    sec = time.perf_counter() - t0
    j = f.to_json()
    sc = j["selection"].get("scene") or {}
    truth = {"G_c": t.G_c, "V_jump_start": np.sqrt(t.lam) * t.V0, "V_jump_end": np.sqrt(t.Lam) * t.V0}
    covers = {}
    for k, v in truth.items():
        # the file's velocities are at its temperature: shift the truth by a_T
        v_T = v if k == "G_c" else v / 10.0 ** t.log10_aT(m.metadata["temperature"])
        ci = j["derived"].get(k, {}).get("ci95")
        covers[k] = None if ci is None else bool(ci[0] <= v_T <= ci[1])
    gate = j["diagnostics"].get("gate") or {}
    return {
        "data_seed": seed,
        "file": label,
        "G_range_over_G_c": [float(m.G.min() / t.G_c), float(m.G.max() / t.G_c)],
        "status": f.status,
        "scene": sc.get("scene"),
        "ln_bayes_factor_full_vs_limit": sc.get("ln_bayes_factor_full_vs_limit"),
        "scene_reason": sc.get("reason"),
        "reasons": j["diagnostics"].get("reasons", []),
        "n_steps": gate.get("n_steps"),
        "rhat": gate.get("rhat"),
        "ess": gate.get("ess"),
        "G_c": j["derived"].get("G_c"),
        "covers_truth_95": covers,
        "lam": j["parameters"].get("lam"),
        "rival_optima": j["diagnostics"].get("rival_optima"),
        "mode_weights": j["diagnostics"].get("mode_weights"),
        "walkers": _walkers(f),
        "seconds": sec,
    }


class _Slice:
    """The full objective restricted to log10 G_c < ``hi`` (no fused constants: numpy sampler)."""

    def __init__(self, obj: object, hi: float) -> None:
        self.obj, self.hi = obj, hi

    def __getattr__(self, name: str) -> object:
        if name == "_fused":
            raise AttributeError(name)
        return getattr(self.obj, name)

    def log_posterior(self, x: np.ndarray) -> np.ndarray:
        x = np.atleast_2d(x)
        return np.where(x[:, 0] < self.hi, self.obj.log_posterior(x), -np.inf)  # type: ignore[attr-defined]


def floor_reading(seed: int, steps: int) -> dict:
    """The -20 C file's floor reading alone (log10 G_c < 4): its shape in (t, log10 V1).

    The sampler of gvfit (numpy loop) on the full posterior restricted to that reading, started
    from the least-squares rival and the scaling limit's optimum as gvfit.fit would; the kept
    chain binned in t = log10(lam - 1), with the spread of log10 V1 and the best ln p per bin.
    """
    from gvfit.fitting import api
    from gvfit.fitting.sampling import sample
    from gvfit.fitting.start import posterior_draws

    t = SeriesTruth()
    m = next(m for m in temperature_series(t, seed=seed) if f"{m.metadata['temperature'] - 273.15:.0f}C" == "-20C")
    s = api._setup(m, None, "zener", "lognormal", None, None, None, None, 4.0, 0)
    lf = api._least_squares_stage(s)
    assert lf.limit_ls is not None
    sl = _Slice(lf.obj, 4.0)
    anchors = [
        (th, lf.ls.covariance, False) for th, (g, _) in zip(lf.ls.rival_thetas, lf.ls.rivals, strict=True) if g < 1e4
    ]
    anchors.append((lf.limit_ls.theta, lf.limit_ls.covariance, True))
    rng = np.random.default_rng(0)
    p = sample(sl, posterior_draws(sl, anchors, 48, rng), rng, 4, 600, steps)  # type: ignore[arg-type]
    x, lp = p.samples, p.samples_log_prob
    names = lf.obj.names
    tt, v1 = x[:, names.index("lam")], x[:, names.index("V1")]
    bins = []
    for a, b in ((2.5, 2.7), (2.7, 2.8), (2.8, 2.9), (2.9, 3.1), (3.1, 3.5), (3.5, 4.0), (4.0, 5.0), (5.0, 6.5)):
        k = (tt >= a) & (tt < b)
        if k.any():
            q = np.quantile(v1[k], [0.05, 0.5, 0.95])
            bins.append(
                {
                    "t": [a, b],
                    "share": float(k.mean()),
                    "log10_V1_q05_50_95": q.tolist(),
                    "max_ln_p": float(lp[k].max()),
                }
            )
    g = p.gate
    return {
        "data_seed": seed,
        "steps": steps,
        "gate": {
            "passed": g.passed,
            "tau": g.tau,
            "ess": g.ess,
            "acceptance": g.acceptance,
            "reasons": list(g.reasons),
        },
        "t_quantiles_2.5_50_97.5": np.quantile(tt, [0.025, 0.5, 0.975]).tolist(),
        "bins": bins,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", default="1-6")
    ap.add_argument("--files", default="-20C,40C")
    ap.add_argument("--out", default=str(Path(__file__).resolve().parents[1] / "reports/benchmarks/edge_fits.json"))
    ap.add_argument("--floor-reading", type=int, default=None, help="seed: sample the -20 C file's floor reading alone")
    ap.add_argument("--steps", type=int, default=8000)
    a = ap.parse_args()
    if a.floor_reading is not None:
        res = {
            "command": f"python scripts/edge_fits.py --floor-reading {a.floor_reading} --steps {a.steps} --out {a.out}"
        }
        res.update(synthetic=True, **floor_reading(a.floor_reading, a.steps))
        Path(a.out).write_text(json.dumps(res, indent=1, default=float) + "\n")
        print(json.dumps(res, indent=1, default=float))
        return
    lo, hi = (int(x) for x in a.seeds.split("-"))
    rows = []
    for seed in range(lo, hi + 1):
        for label in a.files.split(","):
            rows.append(one(seed, label))
            r = rows[-1]
            print(
                seed,
                label,
                r["status"],
                r["scene"],
                r["ln_bayes_factor_full_vs_limit"],
                r["walkers"].get("walkers_above_per_ensemble"),
                f"{r['seconds']:.0f} s",
                flush=True,
            )
            Path(a.out).write_text(
                json.dumps(
                    {
                        "command": f"python scripts/edge_fits.py --seeds {a.seeds} --files={a.files}",
                        "synthetic": True,
                        "rows": rows,
                    },
                    indent=1,
                    default=float,
                )
                + "\n"
            )


if __name__ == "__main__":
    main()
