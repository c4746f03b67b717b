"""Start-up time of the command line, side by side with a bare interpreter.

Runs each command line as a fresh process, interleaved (so machine load hits all alike),
``--repeats`` times, and prints and writes the median, minimum and maximum wall time of each.
The baseline is ``python -c pass``: no command line can start faster than the interpreter.
Byte-code caching is switched on for the children (as in an installed gvfit; a
``PYTHONDONTWRITEBYTECODE`` environment would recompile every module on every start) and one
warm-up run of each case writes the caches before the timed runs.

    python scripts/bench_cli_startup.py --repeats 21 --out reports/benchmarks/cli_startup.json
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

CASES: dict[str, list[str]] = {
    "python -c pass": ["-c", "pass"],
    "gvfit --help": ["-m", "gvfit.cli", "--help"],
    "gvfit fit --help": ["-m", "gvfit.cli", "fit", "--help"],
    "gvfit validate --help": ["-m", "gvfit.cli", "validate", "--help"],
    "gvfit batch --help": ["-m", "gvfit.cli", "batch", "--help"],
    "python -c 'import numpy'": ["-c", "import numpy"],
}


def _cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def measure(repeats: int) -> tuple[dict[str, list[float]], dict[str, list[float]]]:
    """Wall and CPU (user + system) seconds of every case, ``repeats`` times each, interleaved."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    wall: dict[str, list[float]] = {name: [] for name in CASES}
    cpu: dict[str, list[float]] = {name: [] for name in CASES}
    for warm_up in [True] + [False] * repeats:
        for name, args in CASES.items():
            c0, t0 = _cpu(), time.perf_counter()
            subprocess.run([sys.executable, *args], stdout=subprocess.DEVNULL, check=True, env=env)
            if not warm_up:
                wall[name].append(time.perf_counter() - t0)
                cpu[name].append(_cpu() - c0)
    return wall, cpu


def main() -> int:
    """Measure, print the table and write the JSON."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=21)
    parser.add_argument("--out", type=Path, default=None, help="JSON file to write")
    args = parser.parse_args()
    wall, cpu = measure(args.repeats)
    rows = {
        name: {
            "median_s": statistics.median(t),
            "min_s": min(t),
            "max_s": max(t),
            "cpu_median_s": statistics.median(cpu[name]),
            "repeats": len(t),
        }
        for name, t in wall.items()
    }
    base = rows["python -c pass"]["median_s"]
    load = os.getloadavg()[0]
    print(f"wall seconds per process, {args.repeats} interleaved repeats, load average {load:.1f}")
    print(f"{'command':<28} {'median':>8} {'min':>8} {'max':>8} {'cpu med':>8}  median - python -c pass")
    for name, r in rows.items():
        print(
            f"{name:<28} {r['median_s']:8.3f} {r['min_s']:8.3f} {r['max_s']:8.3f} "
            f"{r['cpu_median_s']:8.3f}  {r['median_s'] - base:+.3f} s"
        )
    if args.out is not None:
        record = {
            "command": "python " + " ".join(sys.argv),
            "python": sys.version.split()[0],
            "machine": platform.platform(),
            "cpus": os.cpu_count(),
            "load_average": load,
            "statistic": "wall (and user+system CPU) seconds per process",
            "rows": rows,
        }
        args.out.write_text(json.dumps(record, indent=1) + "\n")
        print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
