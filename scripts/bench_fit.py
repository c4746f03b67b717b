"""Speed and calibration benchmarks of gvfit.fit (issue 4, items 8-9).

    python scripts/bench_fit.py speed [--repeats 3]
    python scripts/bench_fit.py calibration [--datasets 200]

speed: on the same 30-point SYNTHETIC dataset, in the same run, effective samples per
second of (a) gvfit.fit — least squares from data starts + vectorised emcee to the
convergence gate, all of it timed — against (b) a straightforward lmfit
``Minimizer.emcee``: a non-vectorised residual (one model call per walker), lmfit's
defaults (100 walkers, stretch move, __lnsigma for the scatter), 4000 steps, burn 500.
ESS is the minimum bulk ESS over the parameters (same estimator for both,
gvfit.fitting.diagnostics.ess_bulk). Prints medians over repeats and their ratio.

calibration: coverage of the 68 % and 95 % intervals of G0, lam, Lam, G_c over many
synthetic datasets (MCMC to the gate); prints coverage with its binomial standard error.
"""

from __future__ import annotations

import argparse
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
    res = lmfit.minimize(residual, first.params, method="emcee", steps=steps, burn=burn,
                         nwalkers=100, is_weighted=False, progress=False, seed=seed)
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
        print(f"repeat {k}: gvfit ESS {e1:.0f} in {s1:.2f} s ({e1 / s1:.0f}/s, status "
              f"{r.status}) | lmfit emcee ESS {e2:.0f} in {s2:.2f} s ({e2 / s2:.1f}/s)")
    a = np.array(rows)
    med = np.median(a, axis=0)
    print(f"\nmedian over {repeats}:   {'gvfit.fit':>14s} {'lmfit emcee':>14s}")
    print(f"min bulk ESS            {med[0]:14.0f} {med[3]:14.0f}")
    print(f"wall time [s]           {med[1]:14.2f} {med[4]:14.2f}")
    print(f"ESS per second          {med[2]:14.1f} {med[5]:14.1f}")
    print(f"ratio (ESS/s)           {np.median(a[:, 2] / a[:, 5]):14.1f}x")


def calibration(n: int) -> None:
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
            hits68[k].append(s.ci68[0] <= truth[k] <= s.ci68[1])
            hits95[k].append(s.ci95[0] <= truth[k] <= s.ci95[1])
    print(f"{n} synthetic datasets ({not_final} not final)")
    for k in names:
        c68, c95 = np.mean(hits68[k]), np.mean(hits95[k])
        print(f"{k:4s} coverage 68 %: {c68:.3f} +- {np.sqrt(c68 * (1 - c68) / n):.3f}   "
              f"95 %: {c95:.3f} +- {np.sqrt(c95 * (1 - c95) / n):.3f}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("what", choices=["speed", "calibration"])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--datasets", type=int, default=200)
    a = ap.parse_args()
    speed(a.repeats) if a.what == "speed" else calibration(a.datasets)
