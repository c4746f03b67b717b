"""Regenerate the committed example reports in ``reports/`` from ``examples/data/``.

Usage (from the repository root)::

    python scripts/make_reports.py

Writes

* ``reports/sbr_unfilled/``: ``gvfit fit examples/data/sbr_unfilled.csv`` (full MCMC, seed 0)
  with its report (``report/report.html``), asking for a target G_c of 5 kJ/m^2 and a
  service G of 2.5 kJ/m^2;
* ``reports/crosslink_series/``: ``gvfit compare examples/data/sbr_crosslink_series.csv``
  (three formulations, G_c ∝ ⟨M⟩) with each formulation's report under ``fits/``.

The data are SYNTHETIC (labelled so in the files and the reports). Paths are relative to
the repository root so that the reports' provenance and commands are portable.
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    os.chdir(ROOT)
    from gvfit.cli import main as gvfit

    out = Path("reports")
    for sub in ("sbr_unfilled", "crosslink_series"):
        shutil.rmtree(out / sub, ignore_errors=True)
    rc = gvfit(["fit", "examples/data/sbr_unfilled.csv", "--out", "reports/sbr_unfilled", "--seed", "0", "--quiet"])
    if rc not in (0, 3):
        return rc
    rc = gvfit(["report", "reports/sbr_unfilled", "--target-Gc", "5 kJ/m^2", "--service-G", "2.5 kJ/m^2"])
    if rc:
        return rc
    return gvfit(
        [
            "compare",
            "examples/data/sbr_crosslink_series.csv",
            "--out",
            "reports/crosslink_series",
            "--jobs",
            "2",
            "--quiet",
            "--target-Gc",
            "10 kJ/m^2",
        ]
    )


if __name__ == "__main__":
    sys.exit(main())
