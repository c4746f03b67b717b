"""Regenerate the golden files of tests/api (run from the repository root, on purpose only):

    python tests/api/cases/make_cases.py

* ``record.json``: the record of a least-squares fit of the SYNTHETIC example
  ``examples/data/sbr_unfilled.csv`` (seed 0), fixed so that the golden strings below do not
  move with the fitting numerics;
* ``repr.txt`` / ``repr.html``: ``repr`` and ``_repr_html_`` of ``FitResult.from_json(record)``.
"""

from __future__ import annotations

import json
from pathlib import Path

HERE = Path(__file__).parent


def main() -> None:
    import gvfit
    from gvfit.fitting.api import fit
    from gvfit.fitting.result import FitResult

    r = fit(gvfit.load("examples/data/sbr_unfilled.csv"), mcmc=False, seed=0)
    record = r.to_json()
    record["created"] = "2026-01-01T00:00:00+00:00"
    record["command"] = "tests/api/cases/make_cases.py"
    (HERE / "record.json").write_text(json.dumps(record, indent=1, ensure_ascii=False) + "\n")
    again = FitResult.from_json(record)
    (HERE / "repr.txt").write_text(repr(again) + "\n")
    (HERE / "repr.html").write_text(again._repr_html_() + "\n")


if __name__ == "__main__":
    main()
