"""Whole-command wall time of ``gvfit fit FILE --out DIR``, start-up included.

    python scripts/bench_fit_wall.py [--files 12] [--repeats 2] [--out reports/benchmarks/fit_wall]

Every figure is the wall time of one ``python -m gvfit.cli fit FILE --out DIR --overwrite``
subprocess (interpreter start, imports, loading the file, least squares, sampling to the
gate, scene choice, record, writing the folder), measured with ``time.perf_counter`` around
``subprocess.run``; the CPU time of the child (user + system, from ``resource``) is recorded
beside it, because on a shared machine the wall time mostly measures the other processes.

Data (all SYNTHETIC, written to CSV by this script, fixed seeds):

* ``--files`` lab-window files of 30 points (:func:`gvfit.fitting.synthetic.lab_window_measurement`,
  scene "both", seeds 5000, 5001, ...), each fitted ``--repeats`` times;
* files of 1 000, 3 000, 10 000 and 30 000 points (seed 5000) fitted with ``--no-mcmc``, and
  of 1 000 and 3 000 points with MCMC, for the cost growth in the number of points
  (exponent: least-squares slope of ln t against ln n over the sizes >= 1000).

The tree measured is the one this script lives in (``PYTHONPATH`` set to it for every fit).
``--base TREE`` (a source tree of another commit, e.g. ``git archive BASE | tar -x -C TREE``)
runs the same 30-point fits with ``PYTHONPATH=TREE`` as well, interleaved with the current
tree's (alternating which goes first), so both are timed under the same load; each larger
file is fitted by both trees one after the other.

Recorded: median, 95th percentile (linear interpolation), min/max and the interquartile
range of the 30-point fits; the exit codes (0 final, 3 not final); machine
(:func:`gvfit.bench.machine.describe`); the load average before and after; the command.
Targets (shown next to the figures, not asserted): a 30-point fit <= 3 s median and
<= 10 s at the 95th percentile on 2 cores, <= 1.5 s median; 30 000 points without MCMC
<= 5 s; 3 000 points with MCMC <= 4 s; exponent <= 1.1.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def write_csv(m: Any, path: Path, seed: int, n: int) -> None:
    """A labelled SYNTHETIC CSV of a measurement (V in m/s, G in J/m^2)."""
    lines = [
        f"# SYNTHETIC data, not a measurement: gvfit.fitting.synthetic.lab_window_measurement(seed={seed}, "
        f"scene='both', n_points={n}) written by scripts/bench_fit_wall.py",
        "# synthetic: true",
        "# sample_height: 10 mm",
        "V [m/s],G [J/m^2]",
    ]
    lines += [f"{v:.10g},{g:.10g}" for v, g in zip(m.V, m.G, strict=True)]
    path.write_text("\n".join(lines) + "\n")


def child_env(tree: str) -> dict[str, str]:
    """The fit's environment: ``PYTHONPATH=tree`` and byte-code caching on.

    An installed gvfit has its modules' byte code on disk (pip compiles it at install; an
    editable checkout writes it on first import), so ``PYTHONDONTWRITEBYTECODE`` (set in
    some shells and CI images) is dropped: with it, every fit would compile the sources of
    the ~90 modules that have no cached byte code, ~0.3 s of start-up no user pays. The
    untimed warm-up fit of each tree writes the caches, as it fills numba's.
    """
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONPATH"] = tree
    return env


def run_fit(file: Path, out: Path, extra: list[str], tree: str | None = None) -> dict[str, Any]:
    """Run one ``gvfit fit`` subprocess; wall and child CPU seconds, exit code.

    ``tree``: the source tree imported (None: this script's own tree, not whichever gvfit the
    environment would import -- an editable install of another checkout, say).
    """
    cmd = [sys.executable, "-m", "gvfit.cli", "fit", str(file), "--out", str(out), "--overwrite", *extra]
    env = child_env(str(ROOT) if tree is None else tree)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env, check=False, cwd=tree)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if proc.returncode not in (0, 3):
        raise RuntimeError(f"{' '.join(cmd)} exited {proc.returncode}:\n{proc.stderr[-2000:]}")
    return {"wall_s": wall, "cpu_s": cpu, "exit": proc.returncode}


def _git_commit() -> str | None:
    """The commit of the tree measured (with ``+dirty`` when it has uncommitted changes)."""
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True, check=True)
        dirty = subprocess.run(["git", "status", "--porcelain", "gvfit"], cwd=ROOT, capture_output=True, text=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    return head.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")


def stats(x: list[float]) -> dict[str, float]:
    a = np.asarray(x, dtype=float)
    q25, q50, q75, q95 = np.quantile(a, [0.25, 0.5, 0.75, 0.95])
    return {
        "median": float(q50),
        "p95": float(q95),
        "min": float(a.min()),
        "max": float(a.max()),
        "iqr": float(q75 - q25),
        "n": int(a.size),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--files", type=int, default=12)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--sizes", default="1000,3000,10000,30000", help="point counts fitted with --no-mcmc")
    ap.add_argument("--mcmc-sizes", default="1000,3000", help="point counts fitted with MCMC")
    ap.add_argument("--out", default=str(ROOT / "reports/benchmarks/fit_wall"))
    ap.add_argument("--base", default=None, help="source tree of the commit to compare with (30-point fits)")
    args = ap.parse_args()

    from gvfit.bench.machine import describe
    from gvfit.fitting.synthetic import lab_window_measurement

    commit = _git_commit()  # the tree measured: taken before the first fit
    load_before = os.getloadavg()
    rows: list[dict[str, Any]] = []
    with tempfile.TemporaryDirectory(prefix="gvfit-wall-") as tmp:
        d = Path(tmp)
        files = []
        for i in range(args.files):
            seed = 5000 + i
            f = d / f"lab_{seed}.csv"
            write_csv(lab_window_measurement(seed, "both"), f, seed, 30)
            files.append((seed, f))
        # one untimed fit first: numba's on-disk cache is filled (as after installation)
        run_fit(files[0][1], d / "warm", [])
        trees: list[tuple[str, str | None]] = [("current", None)]
        if args.base:
            run_fit(files[0][1], d / "warm_base", [], args.base)
            trees.append(("base", args.base))
        for rep in range(args.repeats):
            for i, (seed, f) in enumerate(files):
                for label, tree in trees if (i + rep) % 2 == 0 else trees[::-1]:
                    r = run_fit(f, d / f"out_{seed}_{label}", [], tree)
                    rows.append({"points": 30, "seed": seed, "repeat": rep, "mcmc": True, "tree": label, **r})
                    print(
                        f"{label} 30 points seed {seed} repeat {rep}: {r['wall_s']:.2f} s wall, "
                        f"{r['cpu_s']:.2f} s cpu, exit {r['exit']}",
                        flush=True,
                    )
        sizes = [(int(n), False) for n in args.sizes.split(",") if n] + [
            (int(n), True) for n in args.mcmc_sizes.split(",") if n
        ]
        big: list[dict[str, Any]] = []
        big_base: list[dict[str, Any]] = []
        for n, mcmc in sizes:
            f = d / f"lab_5000_{n}.csv"
            if not f.exists():
                write_csv(lab_window_measurement(5000, "both", n_points=n), f, 5000, n)
            for label, tree in trees:
                r = run_fit(f, d / f"out_{n}_{mcmc}_{label}", [] if mcmc else ["--no-mcmc"], tree)
                (big if label == "current" else big_base).append({"points": n, "seed": 5000, "mcmc": mcmc, **r})
                print(
                    f"{label} {n} points {'MCMC' if mcmc else 'no MCMC'}: {r['wall_s']:.2f} s wall, "
                    f"{r['cpu_s']:.2f} s cpu, exit {r['exit']}",
                    flush=True,
                )
    load_after = os.getloadavg()

    def exponent(mcmc: bool, key: str) -> float | None:
        pts = [(b["points"], b[key]) for b in big if b["mcmc"] == mcmc and b["points"] >= 1000]
        if len(pts) < 2:
            return None
        x, t = np.array(pts, dtype=float).T
        return float(np.polyfit(np.log(x), np.log(t), 1)[0])

    small = [r for r in rows if r["points"] == 30 and r["tree"] == "current"]
    base_rows = [r for r in rows if r["tree"] == "base"]
    report = {
        "what": "wall time of the whole `gvfit fit FILE --out DIR` subprocess (start-up included) on SYNTHETIC "
        "lab-window files; cpu_s is the child's user+system time",
        "command": "python scripts/bench_fit_wall.py " + " ".join(sys.argv[1:]),
        "fit_command": "python -m gvfit.cli fit FILE --out DIR --overwrite [--no-mcmc]",
        "bytecode": "cached (PYTHONDONTWRITEBYTECODE dropped for the fits; the warm-up fit writes it)",
        "git_commit": commit,
        "tree": str(ROOT),
        "machine": describe(),
        "load_average_before": list(load_before),
        "load_average_after": list(load_after),
        "thirty_points": {
            "wall_s": stats([r["wall_s"] for r in small]),
            "cpu_s": stats([r["cpu_s"] for r in small]),
            "final": sum(r["exit"] == 0 for r in small),
            "runs": len(small),
        },
        "base": None
        if not base_rows
        else {
            "tree": args.base,
            "wall_s": stats([r["wall_s"] for r in base_rows]),
            "cpu_s": stats([r["cpu_s"] for r in base_rows]),
            "final": sum(r["exit"] == 0 for r in base_rows),
            "runs": len(base_rows),
            "median_ratio_wall_base_over_current": float(
                np.median([b["wall_s"] / c["wall_s"] for b, c in zip(base_rows, small, strict=False)])
            ),
            "median_ratio_cpu_base_over_current": float(
                np.median([b["cpu_s"] / c["cpu_s"] for b, c in zip(base_rows, small, strict=False)])
            ),
            "sizes": big_base,
        },
        "sizes": big,
        "exponent_no_mcmc_wall": exponent(False, "wall_s"),
        "exponent_no_mcmc_cpu": exponent(False, "cpu_s"),
        "targets": {
            "thirty_points_median_s": [3.0, 1.5],
            "thirty_points_p95_s": 10.0,
            "no_mcmc_30000_s": 5.0,
            "mcmc_3000_s": 4.0,
            "exponent": 1.1,
        },
        "runs": rows,
    }
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(report, indent=1) + "\n")
    w, c = report["thirty_points"]["wall_s"], report["thirty_points"]["cpu_s"]
    md = [
        "# `gvfit fit` wall time, start-up included (SYNTHETIC lab-window files)",
        "",
        f"Command: `{report['command']}` (each fit: `{report['fit_command']}`).",
        f"Machine: {report['machine'].get('cpu')}, {report['machine'].get('cores')} cores; load average "
        f"{load_before[0]:.1f} before, {load_after[0]:.1f} after (1 min).",
        "",
        "| 30-point fits | median | p95 | min | max | IQR | n |",
        "|---|---|---|---|---|---|---|",
        *[
            f"| {label} | "
            + " | ".join(f"{v[q]:.2f}" for q in ("median", "p95", "min", "max", "iqr"))
            + f" | {v['n']} |"
            for label, v in (("wall, s", w), ("child CPU, s", c))
        ],
        "",
        f"Final (exit 0): {report['thirty_points']['final']} of {report['thirty_points']['runs']}.",
        *(
            []
            if report["base"] is None
            else [
                "",
                f"Same files, same run, base tree `{args.base}`: "
                f"wall median {report['base']['wall_s']['median']:.2f} s "
                f"(p95 {report['base']['wall_s']['p95']:.2f}), CPU median {report['base']['cpu_s']['median']:.2f} s; "
                f"median ratio base/current: wall {report['base']['median_ratio_wall_base_over_current']:.2f}, "
                f"CPU {report['base']['median_ratio_cpu_base_over_current']:.2f}; final "
                f"{report['base']['final']} of {report['base']['runs']}.",
            ]
        ),
        "",
        "| points | MCMC | wall, s | CPU, s | exit |" + (" base wall, s | base CPU, s |" if big_base else ""),
        "|---|---|---|---|---|" + ("---|---|" if big_base else ""),
        *[
            f"| {b['points']} | {'yes' if b['mcmc'] else 'no'} | {b['wall_s']:.2f} | {b['cpu_s']:.2f} | {b['exit']} |"
            + (f" {big_base[i]['wall_s']:.2f} | {big_base[i]['cpu_s']:.2f} |" if big_base else "")
            for i, b in enumerate(big)
        ],
        "",
        f"Cost-growth exponent without MCMC (>= 1000 points): wall {report['exponent_no_mcmc_wall']}, "
        f"CPU {report['exponent_no_mcmc_cpu']}.",
        "",
        "Targets: 30 points <= 3 s wall median and <= 10 s p95 on 2 cores (<= 1.5 s median); 30 000 points "
        "without MCMC <= 5 s; 3 000 points with MCMC <= 4 s; exponent <= 1.1. On a shared machine the wall "
        "time is the CPU time stretched by the other processes: compare the CPU column with the targets too.",
    ]
    out.with_suffix(".md").write_text("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
