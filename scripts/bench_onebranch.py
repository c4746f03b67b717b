"""One-branch windows (SYNTHETIC): what each reading of the window determines, against the truth.

A slow-branch-only lab window (points at 0.15-0.9 G_c, from
``gvfit.fitting.synthetic.lab_window_measurement(seed, "slow-only")``) is read by evidence as
the slow branch (G_c above every point), the top of the fast branch or the fast branch (G_c
below every point). The fit reports G_c as one interval only when one reading carries 95 % of
the evidence; otherwise per reading, with weights. This benchmark fits each set as
``gvfit.fit(m, seed=seed)`` (the same call as ``scripts/bench_fit.py lab-calibration``) and
checks every reported statement against the truth: the true reading's (slow) 68 % / 95 %
interval of G_c and V1, its one-sided bound G_c >= ..., and the evidence weight the fit puts
on the true reading. Rates carry binomial standard errors.

Usage::

    nice -n 10 python scripts/bench_onebranch.py --seeds 5000-5019 9100-9105 --jobs 2 \
        --out reports/benchmarks/fit_calibration_onebranch_readings
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np


def _one(seed: int) -> dict:
    import warnings

    import gvfit
    from gvfit.fitting.synthetic import lab_window_measurement

    m = lab_window_measurement(seed, "slow-only")
    t = m.truth
    truth = {"G_c": t.G_c, "V_jump_start": float(np.sqrt(t.lam) * t.V0)}
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = gvfit.fit(m, seed=seed)
    sec = time.perf_counter() - t0
    sc = r.selection["scene"]
    rd = {x["reading"]: x for x in sc.get("readings", [])}
    row: dict = {
        "seed": seed,
        "status": r.status,
        "seconds": sec,
        "scene_chosen": sc["scene"],
        "weights": {k: x["weight"] for k, x in rd.items()},
        "decided": r.derived["G_c"].ci95 is not None,
        "truth": truth,
    }
    slow = rd.get("slow", {}).get("determines")
    if slow is not None:
        chk = {}
        for q in ("G_c", "V_jump_start"):
            iv = slow["intervals"][q]
            chk[q] = {
                "median": iv["median"],
                "in68": bool(iv["ci68"][0] <= truth[q] <= iv["ci68"][1]),
                "in95": bool(iv["ci95"][0] <= truth[q] <= iv["ci95"][1]),
                "abs_ln_err": float(abs(np.log(iv["median"] / truth[q]))),
            }
        chk["G_c_lower_bound_holds"] = bool(slow["bounds"]["G_c"]["lower"] <= truth["G_c"])
        chk["V_jump_end_lower_bound_holds"] = bool(
            slow["bounds"]["V_jump_end"]["lower"] <= float(np.sqrt(t.Lam) * t.V0)
        )
        row["slow_reading"] = chk
    return row


def _binom(hits: list[bool]) -> dict:
    n = len(hits)
    if n == 0:
        return {"rate": None, "se": None, "n": 0}
    p = float(np.mean(hits))
    return {"rate": p, "se": float(np.sqrt(p * (1 - p) / n)), "n": n}


def _seeds(specs: list[str]) -> list[int]:
    out: list[int] = []
    for s in specs:
        a, _, b = s.partition("-")
        out.extend(range(int(a), int(b or a) + 1))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", nargs="+", required=True, help="seeds or ranges a-b")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", required=True, help="write OUT.json and OUT.md")
    a = ap.parse_args()
    seeds = _seeds(a.seeds)
    t0 = time.perf_counter()
    with ProcessPoolExecutor(a.jobs) as ex:
        rows = list(ex.map(_one, seeds))
    for x in rows:
        print(
            f"seed {x['seed']}: {x['status']} decided={x['decided']} weights "
            + " ".join(f"{k}={v:.2f}" for k, v in x["weights"].items() if v is not None),
            flush=True,
        )
    und = [x for x in rows if not x["decided"] and "slow_reading" in x]
    dec = [x for x in rows if x["decided"] and "slow_reading" in x]
    summ: dict = {
        "sets": len(rows),
        "final": _binom([x["status"] == "final" for x in rows]),
        "decided_fraction": _binom([x["decided"] for x in rows]),
        "weight_on_true_reading": {
            "median": float(np.median([x["weights"]["slow"] for x in rows])),
            "min": float(np.min([x["weights"]["slow"] for x in rows])),
            "max": float(np.max([x["weights"]["slow"] for x in rows])),
        },
        "seconds_median": float(np.median([x["seconds"] for x in rows])),
        "seconds_p95": float(np.quantile([x["seconds"] for x in rows], 0.95)),
    }
    for name, sel in (("all", dec + und), ("decided", dec), ("undecided", und)):
        summ[name] = {
            q: {
                "in68": _binom([x["slow_reading"][q]["in68"] for x in sel]),
                "in95": _binom([x["slow_reading"][q]["in95"] for x in sel]),
                "median_abs_ln_err": float(np.median([x["slow_reading"][q]["abs_ln_err"] for x in sel]))
                if sel
                else None,
            }
            for q in ("G_c", "V_jump_start")
        }
        summ[name]["G_c_lower_bound_holds"] = _binom([x["slow_reading"]["G_c_lower_bound_holds"] for x in sel])
        summ[name]["V_jump_end_lower_bound_holds"] = _binom(
            [x["slow_reading"]["V_jump_end_lower_bound_holds"] for x in sel]
        )
    cmd = "nice -n 10 python scripts/bench_onebranch.py " + " ".join(sys.argv[1:])
    rec = {
        "command": cmd,
        "synthetic": True,
        "total_seconds": time.perf_counter() - t0,
        "machine": {"python": platform.python_version(), "machine": platform.machine()},
        "summary": summ,
        "rows": rows,
    }
    with open(a.out + ".json", "w") as f:
        json.dump(rec, f, indent=1)

    def b(x: dict) -> str:
        return "—" if x["rate"] is None else f"{x['rate']:.2f} ± {x['se']:.2f} (n {x['n']})"

    lines = [
        "# One-branch (slow-only) windows: every reading's statements against the truth (SYNTHETIC data)",
        "",
        f"Command: `{cmd}`",
        "",
        "Sets from `gvfit.fitting.synthetic.lab_window_measurement(seed, 'slow-only')` (points at 0.15-0.9 G_c); "
        "each fitted as `gvfit.fit(m, seed=seed)`. The true reading is the slow branch. Rates ± one binomial SE.",
        "",
        f"- final: {b(summ['final'])}; decided (one reading with >= 95 % of the evidence, G_c reported as one "
        f"interval): {b(summ['decided_fraction'])}",
        f"- evidence weight on the true (slow) reading: median {summ['weight_on_true_reading']['median']:.2f} "
        f"(range {summ['weight_on_true_reading']['min']:.2f}-{summ['weight_on_true_reading']['max']:.2f})",
        f"- wall per fit: median {summ['seconds_median']:.1f} s, p95 {summ['seconds_p95']:.1f} s "
        "(shared 2-core machine)",
        "",
        "| sets | slow reading's G_c 68 % | G_c 95 % | G_c >= bound holds | V1 68 % | V1 95 % "
        "| V2 > bound holds | median abs ln err G_c / V1 |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name in ("all", "decided", "undecided"):
        s = summ[name]
        e1, e2 = s["G_c"]["median_abs_ln_err"], s["V_jump_start"]["median_abs_ln_err"]
        lines.append(
            f"| {name} | {b(s['G_c']['in68'])} | {b(s['G_c']['in95'])} | {b(s['G_c_lower_bound_holds'])} | "
            f"{b(s['V_jump_start']['in68'])} | {b(s['V_jump_start']['in95'])} | "
            f"{b(s['V_jump_end_lower_bound_holds'])} | " + ("—" if e1 is None else f"{e1:.3f} / {e2:.3f}") + " |"
        )
    lines += ["", "Per-set rows (weights of every reading, checks) in the JSON.", ""]
    with open(a.out + ".md", "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
