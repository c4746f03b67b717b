"""Check the evidence weights of rival readings against long-run importance sampling (SYNTHETIC).

    PYTHONPATH=. python scripts/check_basin_weights.py --scene no-slow --seeds 5000,5004,5009 \
        --out reports/benchmarks/basin_weights

For every set whose least squares finds rival readings in separate basins of G_c, the fit's
basin runs (:mod:`gvfit.fitting.basins`: bridge sampling per slice, standard error from the
spread of the independent ensembles) are compared with an independent estimate of each slice's
mass: importance sampling of the restricted posterior with a mixture proposal (a kernel
density of 400 of the basin's draws, bandwidth 0.3 of their covariance, plus 10 % of a
Student-t with 4 dof on their mean and twice their covariance), N = 200 000 draws per basin,
its standard error from the variance of the importance weights. A basin sampled in pieces
(:func:`gvfit.fitting.basins.pieces_of`) is checked whole: its bridge mass is the sum of its
pieces', its draws their weighted pool. Prints and writes one row per basin: both weights
with their errors and z = difference / combined error.
"""

from __future__ import annotations

import argparse
import json
import time
import warnings

import numpy as np

from gvfit.fitting import api
from gvfit.fitting.basins import BasinPosterior, _Slice
from gvfit.fitting.synthetic import lab_window_measurement

N_IS = 200_000
CHUNK = 10_000
CENTRES = 400
BANDWIDTH = 0.3
DEFENSIVE = 0.1
T_DOF = 4.0


def _ln_t(x: np.ndarray, mean: np.ndarray, chol: np.ndarray, dof: float) -> np.ndarray:
    from scipy.special import gammaln

    k = mean.size
    z = np.linalg.solve(chol, (x - mean).T).T
    m = np.sum(z * z, axis=1)
    return (
        gammaln(0.5 * (dof + k))
        - gammaln(0.5 * dof)
        - 0.5 * k * np.log(dof * np.pi)
        - np.sum(np.log(np.diag(chol)))
        - 0.5 * (dof + k) * np.log1p(m / dof)
    )


def importance_ln_z(sl: _Slice, draws: np.ndarray, rng: np.random.Generator) -> tuple[float, float]:
    """ln of the slice's mass and its standard error by importance sampling (mixture proposal)."""
    k = draws.shape[1]
    mean = draws.mean(axis=0)
    cov = np.cov(draws.T) + 1e-12 * np.eye(k)
    centres = draws[rng.choice(draws.shape[0], CENTRES, replace=False)]
    ch_k = np.linalg.cholesky(BANDWIDTH**2 * cov)
    ch_t = np.linalg.cholesky(2.0 * cov)
    ln_w = []
    for _ in range(N_IS // CHUNK):
        n_t = rng.binomial(CHUNK, DEFENSIVE)
        x_k = centres[rng.integers(0, CENTRES, CHUNK - n_t)] + rng.standard_normal((CHUNK - n_t, k)) @ ch_k.T
        g = rng.standard_normal((n_t, k)) @ ch_t.T
        x_t = mean + g / np.sqrt(rng.chisquare(T_DOF, n_t) / T_DOF)[:, None]
        x = np.concatenate([x_k, x_t])
        z = np.linalg.solve(ch_k, (x[:, None, :] - centres[None]).reshape(-1, k).T).T.reshape(x.shape[0], CENTRES, k)
        ln_kde = (
            np.logaddexp.reduce(-0.5 * np.sum(z * z, axis=2), axis=1)
            - np.log(CENTRES)
            - np.sum(np.log(np.diag(ch_k)))
            - 0.5 * k * np.log(2 * np.pi)
        )
        ln_q = np.logaddexp(np.log1p(-DEFENSIVE) + ln_kde, np.log(DEFENSIVE) + _ln_t(x, mean, ch_t, T_DOF))
        with np.errstate(invalid="ignore"):
            lw = sl.log_posterior(x) - ln_q
        ln_w.append(np.where(np.isnan(lw), -np.inf, lw))
    lw = np.concatenate(ln_w)
    top = float(np.max(lw))
    w = np.exp(lw - top)
    m = float(np.mean(w))
    se_rel = float(np.std(w, ddof=1) / np.sqrt(w.size) / m)
    return top + float(np.log(m)), se_rel


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="no-slow")
    ap.add_argument("--seeds", default="5000,5004,5009")
    ap.add_argument("--out", default=None, help="write OUT.json")
    a = ap.parse_args()
    rows = []
    for seed in (int(x) for x in a.seeds.split(",")):
        warnings.simplefilter("ignore")
        s = api._setup(
            lab_window_measurement(seed, a.scene), None, "zener", "lognormal", None, None, None, None, 4.0, seed
        )  # type: ignore[arg-type]
        lf = api._least_squares_stage(s)
        if lf.chosen != "zener" or api._branch_stage(s, lf) is not None:
            print(seed, "one-branch window or not Zener: no basins")
            continue
        t0 = time.perf_counter()
        post = api._sampling_stage(s, lf, True, None, 600, 20000, None)
        full = post.full
        if not isinstance(full, BasinPosterior):
            print(seed, "one basin: nothing to weigh")
            continue
        rng = np.random.default_rng(seed + 1)
        ln_is = []
        for r in full.runs:
            ln_is.append(importance_ln_z(_Slice(lf.obj, r.basin), r.run.samples, rng))
        lz = np.array([v for v, _ in ln_is])
        se_l = np.array([v for _, v in ln_is])
        w_is = np.exp(lz - np.logaddexp.reduce(lz))
        jac = np.eye(w_is.size) - w_is[None, :]
        se_is = w_is * np.sqrt(np.sum(jac**2 * se_l[None, :] ** 2, axis=1))
        for i, m in enumerate(full.modes):
            z = (m["weight"] - w_is[i]) / np.hypot(m["weight_se"], se_is[i])
            row = {
                "seed": seed,
                "scene": a.scene,
                "G_c_optimum": m["G_c"],
                "threshold_reading": m["threshold_reading"],
                "gate_passed": m["gate_passed"],
                "weight_bridge": m["weight"],
                "weight_bridge_se": m["weight_se"],
                "weight_is": float(w_is[i]),
                "weight_is_se": float(se_is[i]),
                "z": float(z),
                "seconds": time.perf_counter() - t0,
                "tau": full.runs[i].run.gate.tau,
                "acceptance": full.runs[i].run.gate.acceptance,
            }
            rows.append(row)
            print(json.dumps(row), flush=True)
    if a.out:
        with open(a.out + ".json", "w") as f:
            json.dump(
                {
                    "synthetic": True,
                    "command": "python scripts/check_basin_weights.py "
                    + " ".join(f"--{k} {v}" for k, v in vars(a).items() if v),
                    "n_importance": N_IS,
                    "rows": rows,
                },
                f,
                indent=1,
            )


if __name__ == "__main__":
    main()
