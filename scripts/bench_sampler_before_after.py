"""Same-job ESS/s of gvfit.fit against the hand-written baselines, at whatever tree PYTHONPATH names.

Run once with PYTHONPATH at a checkout of the earlier commit (this file's
gvfit/bench/sampler_baseline.py copied in) and once at the current tree, at the same time, to
compare two sampler implementations under the same load. Usage:
``python scripts/bench_sampler_before_after.py REPEATS``; prints per-repeat lines and a JSON
summary (median ESS per CPU second of each method; the data are SYNTHETIC).
"""

from __future__ import annotations

import json
import sys

import numpy as np

import gvfit
from gvfit.bench import sampler_baseline as sb
from gvfit.fitting.synthetic import synthetic_measurement


def main(repeats: int) -> None:
    """Print ``repeats`` interleaved repeats of gvfit.fit and baselines (b), (c), then the medians."""
    data = synthetic_measurement(seed=0, n_points=30)
    V, lnG = np.asarray(data.V), np.log(np.asarray(data.G))
    lp_b, lp_c = sb.numpy_log_posterior(V, lnG), sb.compiled_log_posterior(V, lnG)
    gvfit.fit(data, seed=99)  # load the kernels outside the timing
    out: dict[str, list[sb.Run]] = {}
    for k in range(repeats):
        g = sb.run_gvfit(data, k)
        sb._print(k, g)
        out.setdefault("gvfit_fit", []).append(g)
        for r in (
            sb.run_handwritten(data, lp_b, g.ess, k, "handwritten_numpy"),
            sb.run_handwritten(data, lp_c, g.ess, k, "handwritten_compiled"),
        ):
            sb._print(k, r)
            out.setdefault(r.method, []).append(r)
    s = sb._summary(out)
    res = {m: s[m]["ess_per_second"] for m in s}
    res["gvfit_over_handwritten_numpy"] = res["gvfit_fit"] / res["handwritten_numpy"]
    res["gvfit_over_handwritten_compiled"] = res["gvfit_fit"] / res["handwritten_compiled"]
    res["gvfit_fit_median_seconds"] = s["gvfit_fit"]["median_seconds"]
    print(json.dumps(res, indent=1))


if __name__ == "__main__":
    main(int(sys.argv[1]))
