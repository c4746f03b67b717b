"""Print a digest of the whole fit record of gvfit.fit on SYNTHETIC lab-window sets, one line per set.

    PYTHONPATH=TREE python scripts/compare_fit_records.py [--seeds 5000-5009] > records.txt

Run it with PYTHONPATH pointing at two trees (e.g. ``git archive BASE | tar -x -C /tmp/base``)
and ``diff`` the outputs: for a change meant to leave every answer as it was (a speed change
that does the same arithmetic), the digests must agree bit for bit. The digest is the sha256
of the record (``FitResult.to_json()``, keys sorted) without its creation time, command and
the gate's timing. Sets: gvfit.fitting.synthetic.lab_window_measurement(seed, "both"),
default seed of gvfit.fit, MCMC to the gate.
"""

from __future__ import annotations

import argparse
import hashlib
import json

from gvfit.fitting.api import fit
from gvfit.fitting.synthetic import lab_window_measurement


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", default="5000-5009", help="first-last seed of the sets")
    ap.add_argument("--kind", default="both", help="which branches the window holds (as lab_window_measurement)")
    args = ap.parse_args()
    first, last = (int(x) for x in args.seeds.split("-"))
    for seed in range(first, last + 1):
        record = fit(lab_window_measurement(seed, args.kind)).to_json()
        for key in ("created", "command"):
            record.pop(key, None)
        for gate in ("gate", "gate_limit"):
            if isinstance(record.get("diagnostics", {}).get(gate), dict):
                record["diagnostics"][gate].pop("seconds", None)
        g_c = (record["derived"].get("G_c") or {}).get("median")
        digest = hashlib.sha256(json.dumps(record, sort_keys=True).encode()).hexdigest()[:16]
        print(seed, record.get("status"), g_c, digest, flush=True)


if __name__ == "__main__":
    main()
