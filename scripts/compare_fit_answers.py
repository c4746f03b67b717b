"""Print the answers of gvfit.fit on SYNTHETIC lab-window sets, one JSON line per set.

    PYTHONPATH=TREE python scripts/compare_fit_answers.py > answers.jsonl

Run it with PYTHONPATH pointing at two trees (e.g. ``git archive BASE | tar -x -C /tmp/base``)
to compare the fits' status, scene, G_c median and 95 % interval and the in-process CPU
seconds of a speed change against its base: the gate and the statistics are unchanged when
the statuses and scenes agree and the G_c figures differ by Monte-Carlo error only.
Sets: gvfit.fitting.synthetic.lab_window_measurement(seed, "both"), seeds 5000-5007, seed=1.
"""

from __future__ import annotations

import json
import time
import warnings

import gvfit
from gvfit.fitting.synthetic import lab_window_measurement

warnings.simplefilter("ignore")
for s in range(5000, 5008):
    m = lab_window_measurement(s, "both")
    c = time.process_time()
    r = gvfit.fit(m, seed=1)
    d = r.derived["G_c"]
    scene = r.selection.get("scene")
    print(
        json.dumps(
            {
                "seed": s,
                "status": r.status,
                "G_c": d.median,
                "ci95": d.ci95,
                "truth": m.truth.G_c,
                "cpu": time.process_time() - c,
                "steps": r.diagnostics["gate"]["n_steps"],
                "scene": scene.get("scene") if isinstance(scene, dict) else None,
            }
        ),
        flush=True,
    )
