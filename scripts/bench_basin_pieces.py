"""Gate figures of every basin run (and piece) of gvfit.fit on the bimodal no-slow sets (SYNTHETIC).

    PYTHONPATH=BEFORE_TREE python scripts/bench_basin_pieces.py --tag before --out reports/benchmarks/basin_pieces.json
    PYTHONPATH=.           python scripts/bench_basin_pieces.py --tag after --out reports/benchmarks/basin_pieces.json

For each set ``gvfit.fitting.synthetic.lab_window_measurement(seed, "no-slow")`` (default
seeds 5000, 5004, 5009: the windows whose least squares finds rival basins of G_c), runs
``gvfit.fit(m, seed=seed)`` with :func:`gvfit.fitting.basins.run_basin` wrapped so that each
run's gate (pass, steps, DE acceptance, largest tau, smallest bulk and tail ESS, largest
R-hat, seconds, ln evidence) is kept, and writes them under ``--tag`` in ``--out`` (other
tags' rows are kept, so two trees can be run into one file). Walls are of whatever machine
load there was: compare the two tags run back to back, not against other benchmarks.
"""

from __future__ import annotations

import argparse
import json
import time
import warnings
from pathlib import Path
from typing import Any

import gvfit
from gvfit.fitting import basins
from gvfit.fitting.synthetic import lab_window_measurement


def _row(r: Any) -> dict[str, Any]:
    g = r.run.gate
    return {
        "label": basins._label(r.basin),
        "passed": bool(g.passed),
        "n_steps": int(g.n_steps),
        "acceptance": float(g.acceptance),
        "tau_max": float(max(g.tau.values())),
        "tau": {k: float(v) for k, v in g.tau.items()},
        "ess_bulk_min": float(min(g.ess.values())) if g.ess else None,
        "ess_tail_min": float(min(g.ess_tail.values())) if g.ess_tail else None,
        "rhat_max": float(max(g.rhat.values())) if g.rhat else None,
        "seconds": float(r.run.seconds),
        "ln_z": float(r.ln_z),
        "ln_z_se": float(r.ln_z_se),
        "reasons": list(g.reasons),
    }


def measure(seed: int) -> dict[str, Any]:
    """Fit one set and return its status, wall and every basin run's gate figures.

    Parameters
    ----------
    seed : int
        Seed of the synthetic no-slow set (and of the fit).

    Returns
    -------
    dict
        seed, wall (s), status, reasons and one entry per basin with its runs (pieces).
    """
    rows: list[dict[str, Any]] = []
    orig = basins.run_basin

    def wrapped(*a: Any, **k: Any) -> Any:
        t0 = time.perf_counter()
        r = orig(*a, **k)
        parts = getattr(r.run, "runs", None)
        runs = [_row(p) for p in parts] if parts else [_row(r)]
        rows.append({"basin": basins._label(r.basin), "wall": time.perf_counter() - t0, "runs": runs})
        return r

    basins.run_basin = wrapped  # type: ignore[assignment]
    try:
        m = lab_window_measurement(seed, "no-slow")
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = gvfit.fit(m, seed=seed)
        wall = time.perf_counter() - t0
    finally:
        basins.run_basin = orig  # type: ignore[assignment]
    return summarise(
        {"seed": seed, "wall": wall, "status": res.status, "reasons": list(res.diagnostics["reasons"]), "basins": rows}
    )


def summarise(row: dict[str, Any]) -> dict[str, Any]:
    """Add the set's totals over its runs: number, passed, largest tau, smallest ESS, steps, seconds.

    Parameters
    ----------
    row : dict
        One set's entry of :func:`measure`.

    Returns
    -------
    dict
        The same entry with ``summary`` added.
    """
    runs = [p for b in row["basins"] for p in b["runs"]]
    row["summary"] = {
        "runs": len(runs),
        "runs_passed": sum(p["passed"] for p in runs),
        "tau_max": max(p["tau_max"] for p in runs),
        "ess_bulk_min": min(p["ess_bulk_min"] for p in runs if p["ess_bulk_min"] is not None),
        "ess_tail_min": min(p["ess_tail_min"] for p in runs if p["ess_tail_min"] is not None),
        "steps": sum(p["n_steps"] for p in runs),
        "sampler_seconds": sum(p["seconds"] for p in runs),
        "final": row["status"] == "final",
    }
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", default="5000,5004,5009")
    ap.add_argument("--tag", required=True, help="name of this tree's rows (e.g. before, after)")
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args()
    data = json.loads(args.out.read_text()) if args.out.exists() else {}
    rows = []
    for s in (int(x) for x in args.seeds.split(",")):
        r = measure(s)
        rows.append(r)
        print(s, args.tag, f"wall {r['wall']:.1f} s", r["status"], flush=True)
        for b in r["basins"]:
            for p in b["runs"]:
                print(
                    f"    {p['label']}: passed {p['passed']}, {p['n_steps']} steps, acceptance {p['acceptance']:.3f}, "
                    f"tau {p['tau_max']:.0f}, ESS bulk {p['ess_bulk_min']}, tail {p['ess_tail_min']}, "
                    f"{p['seconds']:.1f} s",
                    flush=True,
                )
    data[args.tag] = {"command": f"scripts/bench_basin_pieces.py --tag {args.tag} --seeds {args.seeds}", "sets": rows}
    args.out.write_text(json.dumps(data, indent=1) + "\n")


if __name__ == "__main__":
    main()
