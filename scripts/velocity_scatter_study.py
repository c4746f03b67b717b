"""What the velocity scatter does to the intervals: lab-calibration runs on the same seeds, paired.

    python scripts/velocity_scatter_study.py --out reports/benchmarks/fit_calibration_vscatter.json \
        default=reports/benchmarks/fit_calibration_large.json \
        no_v_scatter=reports/benchmarks/fit_calibration_no_v_scatter.json \
        errors_in_variables=reports/benchmarks/fit_calibration_eiv.json

Each NAME=PATH is a record of ``scripts/bench_fit.py lab-calibration`` (SYNTHETIC sets). Over
the seeds every record holds, per quantity (G_c, V1, V2) and record: the 68 % and 95 % coverage
with binomial standard errors, the rms of z = ln(median/true) over the 68 % half-width in ln
(1 when the intervals describe the errors) and the median ratio of the 68 % width in ln to the
first record's; per record the fraction of fits final; and ``slope_k``: the median over the
common seeds' truths of k = d ln G / d ln V (:func:`gvfit.model.dlogw_dlognu`) at the
generator's end levels of each branch (0.15 and 0.9 G_c on the slow branch, 1.1 G_c and the top
level on the fast), the factor by which a point's ln V error moves its ln G. Writes the JSON and
prints it.
"""

from __future__ import annotations

import argparse
import json
import math
from statistics import median

QUANTITIES = ("G_c", "V1", "V2")


def _rows(path: str) -> dict[int, dict]:
    with open(path) as f:
        return {r["seed"]: r for r in json.load(f)["rows"] if r["scene_data"] == "both"}


def _rate(hits: list[bool]) -> dict[str, float]:
    n = len(hits)
    p = sum(hits) / n
    return {"rate": p, "se": math.sqrt(p * (1 - p) / n), "n": n}


def _half(e: dict) -> float:
    lo, hi = e["ci68"]
    return 0.5 * math.log(hi / lo)


def study(runs: dict[str, str]) -> dict:
    """The paired summary of the runs (name -> record path) over their common seeds."""
    rows = {name: _rows(path) for name, path in runs.items()}
    seeds = sorted(set.intersection(*(set(r) for r in rows.values())))
    first = next(iter(rows))
    out: dict = {"synthetic": True, "records": runs, "seeds": [seeds[0], seeds[-1]], "n_common": len(seeds)}
    for name, r in rows.items():
        entry: dict = {"final": _rate([r[s]["status"] == "final" for s in seeds])}
        for q in QUANTITIES:
            z = [math.log(r[s][q]["median"] / r[s][q]["true"]) / _half(r[s][q]) for s in seeds]
            entry[q] = {
                "coverage68": _rate([r[s][q]["in68"] for s in seeds]),
                "coverage95": _rate([r[s][q]["in95"] for s in seeds]),
                "rms_z68": math.sqrt(sum(v * v for v in z) / len(z)),
                "width68_over_first_median": median([_half(r[s][q]) / _half(rows[first][s][q]) for s in seeds]),
            }
        out[name] = entry
    out["slope_k"] = _slopes(seeds)
    return out


def _slopes(seeds: list[int]) -> dict[str, float]:
    """Median k = d ln G / d ln V at the generator's branch-end levels, over the seeds' truths."""
    import numpy as np

    from gvfit.fitting.synthetic import lab_window_measurement
    from gvfit.model import dlogw_dlognu, nu_of_w, w_inf_ratio

    at: dict[str, list[float]] = {"slow_0.15": [], "slow_0.9": [], "fast_1.1": [], "fast_top": []}
    for seed in seeds:
        t = lab_window_measurement(seed, "both").truth
        top = min(30.0, 0.9 * float(w_inf_ratio(t.lam, t.Lam)) / t.lam)
        for key, level in zip(at, (0.15, 0.9, 1.1, top), strict=True):
            nu = nu_of_w(level * t.lam, t.lam, t.Lam)
            at[key].append(float(dlogw_dlognu(nu, t.lam, t.Lam)))
    return {key: float(np.median(v)) for key, v in at.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="NAME=PATH of lab-calibration records; the first is the reference")
    ap.add_argument("--out", help="write the JSON here")
    a = ap.parse_args()
    runs = dict(item.split("=", 1) for item in a.runs)
    res = study(runs)
    res["command"] = (
        "python scripts/velocity_scatter_study.py " + " ".join(a.runs) + (f" --out {a.out}" if a.out else "")
    )
    text = json.dumps(res, indent=1)
    print(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
