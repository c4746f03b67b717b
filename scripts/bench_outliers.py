"""The outlier screen (SYNTHETIC): false flags on clean lab windows, detection of one gross outlier.

For each seed and scene, ``gvfit.fitting.synthetic.lab_window_measurement(seed, scene)`` (30
points, 3-10 % scatter in G and 2-10 % in V) is fitted as ``gvfit.fit`` fits it up to least
squares (``_setup`` and ``_ladders`` of :mod:`gvfit.fitting.api`, default options;
``--noise`` another noise model)
and screened with :func:`gvfit.fitting.outliers.screen` at the optimum. The screen reads the
least-squares optimum only, so these figures are those of full MCMC fits too (the sampler
never changes the optimum). Per data set the script keeps the largest |z|, so the false-flag
rate at any threshold can be read off; the rate at the committed
:data:`gvfit.fitting.outliers.THRESHOLD` is reported with its binomial standard error.

Detection: the same data set with one row, drawn from the seed, multiplied by 3 (odd seeds)
or divided by 3 (even seeds), refitted and screened: detected when that row is flagged,
with any other row flagged counted separately.

Usage::

    nice -n 5 python scripts/bench_outliers.py --seeds 7100-7249 --out reports/benchmarks/outliers
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import time

import numpy as np

SCENES = ("both", "slow-only", "no-slow", "threshold")


def _screen(m, noise):
    from gvfit.fitting.api import _ladders, _setup
    from gvfit.fitting.outliers import screen

    s = _setup(m, None, "zener", noise, None, None, None, None, 4.0, 0)
    lf = _ladders(s)[2]  # as gvfit.fit: under errors in variables started from the log-normal ladder
    from gvfit.fitting.outliers import standardised

    out = screen(lf.obj, lf.ls.theta)
    z = standardised(lf.obj, lf.ls.theta)[0]  # every point's z, the same the screen flags by
    phys = lf.obj.physical(lf.ls.theta[None, :])
    return out, z, float(phys["sigma"][0])


def _one(seed: int, scene: str, noise: str = "auto") -> dict:
    from dataclasses import replace

    from gvfit.fitting.synthetic import lab_window_measurement

    m = lab_window_measurement(seed, scene)
    t0 = time.perf_counter()
    clean, z, sigma = _screen(m, noise)
    rng = np.random.default_rng([seed, SCENES.index(scene)])
    j = int(rng.integers(m.G.size))
    factor = 3.0 if seed % 2 else 1.0 / 3.0
    G = np.array(m.G, dtype=float)
    G[j] *= factor
    bad, zb, sigma_b = _screen(replace(m, G=G), noise)
    others = [p["index"] for p in bad["flagged"] if p["index"] != j]
    return {
        "seed": seed,
        "scene": scene,
        "true_sigma": m.truth.sigma,
        "clean": {
            "max_abs_z": float(np.max(np.abs(z))),
            "n_flagged": len(clean["flagged"]),
            "scale": clean["scale"],
            "fitted_sigma": sigma,
        },
        "outlier": {
            "row": j,
            "factor": factor,
            "z_row": float(zb[j]),
            "detected": any(p["index"] == j for p in bad["flagged"]),
            "others_flagged": others,
            "max_abs_z_others": float(np.max(np.abs(np.delete(zb, j)))),
            "scale": bad["scale"],
            "fitted_sigma": sigma_b,
        },
        "seconds": time.perf_counter() - t0,
    }


def _rate(k: int, n: int) -> dict:
    p = k / n if n else float("nan")
    return {"k": k, "n": n, "rate": p, "se": float(np.sqrt(max(p * (1 - p), 0.0) / n)) if n else None}


def _seeds(specs: list[str]) -> list[int]:
    out: list[int] = []
    for s in specs:
        a, _, b = s.partition("-")
        out += list(range(int(a), int(b or a) + 1))
    return out


def main(argv: list[str] | None = None) -> int:
    from gvfit.fitting.outliers import THRESHOLD

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", nargs="+", default=["7100-7249"])
    ap.add_argument("--scenes", nargs="+", default=list(SCENES))
    ap.add_argument("--out", default="reports/benchmarks/outliers")
    ap.add_argument("--noise", default="auto", help="the fit's noise model (default: the fit's default, auto)")
    a = ap.parse_args(argv)
    seeds = _seeds(a.seeds)
    rows = []
    t0 = time.perf_counter()
    for scene in a.scenes:
        for seed in seeds:
            rows.append(_one(seed, scene, a.noise))
        print(f"{scene}: {len(seeds)} seeds, {time.perf_counter() - t0:.0f} s", file=sys.stderr)

    def summary(sel: list[dict]) -> dict:
        n = len(sel)
        maxz = np.array([r["clean"]["max_abs_z"] for r in sel])
        return {
            "n_datasets": n,
            "false_flag": _rate(int(np.sum(maxz > THRESHOLD)), n),
            "false_flag_at": {f"{t:g}": _rate(int(np.sum(maxz > t)), n) for t in (3.5, 4.0, 4.5, 5.0, 5.5, 6.0)},
            "max_abs_z_quantiles": {f"{q:g}": float(np.quantile(maxz, q)) for q in (0.5, 0.9, 0.99)},
            "detection": _rate(sum(r["outlier"]["detected"] for r in sel), n),
            "detection_x3": _rate(
                sum(r["outlier"]["detected"] for r in sel if r["outlier"]["factor"] > 1),
                sum(r["outlier"]["factor"] > 1 for r in sel),
            ),
            "detection_div3": _rate(
                sum(r["outlier"]["detected"] for r in sel if r["outlier"]["factor"] < 1),
                sum(r["outlier"]["factor"] < 1 for r in sel),
            ),
            "other_rows_flagged_with_outlier": _rate(sum(bool(r["outlier"]["others_flagged"]) for r in sel), n),
            "fitted_over_true_sigma_median": {
                "clean": float(np.median([r["clean"]["fitted_sigma"] / r["true_sigma"] for r in sel])),
                "outlier": float(np.median([r["outlier"]["fitted_sigma"] / r["true_sigma"] for r in sel])),
            },
        }

    doc = {
        "synthetic": True,
        "what": "outlier screen (gvfit.fitting.outliers) on clean 30-point lab windows and with one row x3 or /3",
        "command": "nice -n 5 python scripts/bench_outliers.py " + " ".join(sys.argv[1:] if argv is None else argv),
        "threshold": THRESHOLD,
        "noise": a.noise,
        "seeds": a.seeds,
        "scenes": a.scenes,
        "n_points": 30,
        "all": summary(rows),
        "by_scene": {sc: summary([r for r in rows if r["scene"] == sc]) for sc in a.scenes},
        "seconds": time.perf_counter() - t0,
        "python": platform.python_version(),
    }
    with open(a.out + ".json", "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    with open(a.out + "_rows.json", "w") as f:
        json.dump(rows, f, indent=0)
        f.write("\n")
    print(json.dumps({k: doc["all"][k] for k in ("false_flag", "detection", "max_abs_z_quantiles")}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
