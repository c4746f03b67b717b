"""Threaded against serial DE block: the same fits, alternating, in one process (SYNTHETIC data).

    python scripts/bench_threads.py [--repeats 5] [--sizes 1000,3000] [--out reports/benchmarks/threads.json]

From :data:`gvfit.fitting.sampling.THREADS_MIN_POINTS` data points on, the compiled block runs
each half-step's walkers in numba threads (the same chain, ``tests/fitting/test_sampling_block.py``).
Here each lab-window file (:func:`gvfit.fitting.synthetic.lab_window_measurement`, scene
"both", seed 5000) is fitted by ``gvfit.fit(m, seed=0)`` with the threaded block and with the
serial one (``THREADS_MIN_POINTS`` raised above the file's size), alternating which goes first,
after one warm-up fit of each (compiles and caches). Recorded per size and mode: the median
and range of the whole fit's wall time and of the sampler's own seconds
(``diagnostics.gate.seconds``), the CPU time of the process over the fit, and that both modes
gave the same record (same G_c interval, same steps).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
import warnings

import numpy as np


def _fit(m, threads: bool) -> tuple[float, float, float, dict]:
    import gvfit
    from gvfit.fitting import sampling

    sampling.THREADS_MIN_POINTS = 400 if threads else 10**12
    t0, c0 = time.perf_counter(), time.process_time()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = gvfit.fit(m, seed=0)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    rec = r.to_json()
    key = {"status": r.status, "G_c": rec["derived"]["G_c"]["ci95"], "n_steps": rec["diagnostics"]["gate"]["n_steps"]}
    return wall, cpu, float(rec["diagnostics"]["gate"]["seconds"]), key


def _stats(a: np.ndarray) -> dict[str, float]:
    return {"median": float(np.median(a)), "min": float(a.min()), "max": float(a.max())}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--sizes", default="1000,3000")
    ap.add_argument("--out", default="reports/benchmarks/threads.json")
    args = ap.parse_args()
    from gvfit.fitting.synthetic import lab_window_measurement

    out: dict = {
        "what": "gvfit.fit of SYNTHETIC lab-window files with the threaded and the serial compiled DE block, "
        "alternating in one process",
        "command": f"python scripts/bench_threads.py --repeats {args.repeats} --sizes {args.sizes} --out {args.out}",
        "machine": {"cpu_count": os.cpu_count(), "platform": platform.platform(), "python": platform.python_version()},
        "load_average_before": list(os.getloadavg()),
        "sizes": [],
    }
    for n in (int(s) for s in args.sizes.split(",")):
        m = lab_window_measurement(5000, "both", n_points=n)
        keys = {mode: _fit(m, mode == "threads")[3] for mode in ("threads", "serial")}  # warm-up
        rows: dict[str, list[tuple[float, float, float]]] = {"threads": [], "serial": []}
        for k in range(args.repeats):
            for mode in ("threads", "serial") if k % 2 == 0 else ("serial", "threads"):
                wall, cpu, samp, key = _fit(m, mode == "threads")
                assert key == keys[mode], (key, keys[mode])
                rows[mode].append((wall, cpu, samp))
                print(f"{n} points {mode:7s} repeat {k}: fit {wall:.2f} s wall, {cpu:.2f} s CPU, sampler {samp:.2f} s")
        entry: dict = {"points": n, "same_record": keys["threads"] == keys["serial"]}
        for mode, r in rows.items():
            a = np.array(r)
            entry[mode] = {
                "fit_wall_s": _stats(a[:, 0]),
                "fit_cpu_s": _stats(a[:, 1]),
                "sampler_s": _stats(a[:, 2]),
            }
        entry["ratio_serial_over_threads"] = {
            "fit_wall": entry["serial"]["fit_wall_s"]["median"] / entry["threads"]["fit_wall_s"]["median"],
            "sampler": entry["serial"]["sampler_s"]["median"] / entry["threads"]["sampler_s"]["median"],
        }
        out["sizes"].append(entry)
        print(json.dumps({k: v for k, v in entry.items() if k != "points"}), flush=True)
    out["load_average_after"] = list(os.getloadavg())
    with open(args.out, "w") as f:
        json.dump(out, f, indent=1)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
