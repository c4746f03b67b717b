"""Start-up of the compiled model kernel, this tree against another commit's, side by side.

    python scripts/bench_startup_vs_base.py --base TREE [--repeats 9] [--out reports/benchmarks/startup_vs_base]

``TREE`` is a source tree of the commit to compare with (``git archive BASE | tar -x -C TREE``).
Each command runs in a fresh interpreter with ``PYTHONPATH`` set to one tree, the trees
interleaved and the order alternated every round, so both see the same machine load. Each
tree's numba cache is filled by one untimed run first (as after installation). Recorded per
command and tree: median and minimum of the child's CPU time (user + system, from
``resource``) and the median wall time, the load average before and after, the machine
(:func:`gvfit.bench.machine.describe`) and this command. On a shared machine compare CPU
times: the wall time mostly measures the other processes.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

COMMANDS = {
    "first_w_ratio_call": "import gvfit.model as m; m.w_ratio(1.0, 10.0, 100.0)",
    "kernels_and_fused": (
        "import gvfit.model as m; from gvfit.fitting import fused; m.w_ratio(1.0, 10.0, 100.0); fused.compiled()"
    ),
    "import_numba": "import numba",
}


def run(code: str, tree: str) -> tuple[float, float]:
    """Wall and child CPU seconds of ``python -c code`` with ``PYTHONPATH=tree``."""
    # byte-code caching on, as in an installed gvfit (see scripts/bench_fit_wall.py child_env)
    env = {**{k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}, "PYTHONPATH": tree}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], env=env, check=True, cwd=tree, capture_output=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--base", required=True, help="source tree of the commit to compare with")
    ap.add_argument("--repeats", type=int, default=9)
    ap.add_argument("--out", default=str(ROOT / "reports/benchmarks/startup_vs_base"))
    args = ap.parse_args()
    from gvfit.bench.machine import describe

    trees = {"current": str(ROOT), "base": str(Path(args.base).resolve())}
    for tree in trees.values():
        run(COMMANDS["kernels_and_fused"], tree)  # fills the tree's numba cache, untimed
    load_before = os.getloadavg()
    times: dict[str, dict[str, list[tuple[float, float]]]] = {c: {t: [] for t in trees} for c in COMMANDS}
    for rep in range(args.repeats):
        for name, code in COMMANDS.items():
            order = list(trees) if rep % 2 == 0 else list(trees)[::-1]
            for label in order:
                times[name][label].append(run(code, trees[label]))
    load_after = os.getloadavg()
    rows: dict[str, Any] = {}
    for name, per in times.items():
        rows[name] = {"code": COMMANDS[name]}
        for label, xs in per.items():
            wall, cpu = np.array(xs).T
            rows[name][label] = {
                "cpu_median_s": float(np.median(cpu)),
                "cpu_min_s": float(cpu.min()),
                "wall_median_s": float(np.median(wall)),
                "repeats": len(xs),
            }
        rows[name]["cpu_median_base_minus_current_s"] = (
            rows[name]["base"]["cpu_median_s"] - rows[name]["current"]["cpu_median_s"]
        )
    report = {
        "what": "start-up CPU and wall seconds of fresh interpreters, this tree against --base, interleaved",
        "command": "python scripts/bench_startup_vs_base.py " + " ".join(sys.argv[1:]),
        "machine": describe(),
        "load_average_before": list(load_before),
        "load_average_after": list(load_after),
        "statistic": "median (and minimum) over interleaved repeats of the child's CPU (user + system) seconds",
        "rows": rows,
    }
    out = Path(args.out)
    out.with_suffix(".json").write_text(json.dumps(report, indent=1) + "\n")
    md = [
        "# Start-up of the compiled kernel, this tree against a base tree (side by side)",
        "",
        f"Command: `{report['command']}`; load average {load_before[0]:.1f} before, {load_after[0]:.1f} after (1 min).",
        "",
        "| command | base CPU median, s | current CPU median, s | base CPU min | current CPU min "
        "| base wall | current wall |",
        "|---|---|---|---|---|---|---|",
        *[
            f"| `{r['code']}` | {r['base']['cpu_median_s']:.3f} | {r['current']['cpu_median_s']:.3f} | "
            f"{r['base']['cpu_min_s']:.3f} | {r['current']['cpu_min_s']:.3f} | {r['base']['wall_median_s']:.2f} | "
            f"{r['current']['wall_median_s']:.2f} |"
            for r in rows.values()
        ],
    ]
    out.with_suffix(".md").write_text("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
