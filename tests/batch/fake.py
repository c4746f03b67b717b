"""A stand-in for the fit of one batch task (``gvfit.batch.task.fit_into``): writes a small
``result.json`` at once, or, for files whose name contains ``slow``, sleeps first, so that
interrupt tests can stop the batch while a fit is running. It is plain test scaffolding:
no model is fitted."""

from __future__ import annotations

import json
import time
from pathlib import Path

SLOW_SECONDS = 60.0
CALLS = Path("fake_calls.txt")


def fake_fit_into(task, settings, folder: Path):
    with CALLS.open("a") as fh:  # relative to the test's current folder
        fh.write(f"{task.file}\n")
    if "slow" in Path(task.file).name:
        (folder / "partial.txt").write_text("half-written\n")
        time.sleep(SLOW_SECONDS)
    (folder / "result.json").write_text(json.dumps({"status": "final", "derived": {}}))
    return "final", None


def write_data(folder: Path, *names: str) -> list[Path]:
    """Small valid G-V files (G rising with V, plausible magnitudes)."""
    out = []
    for name in names:
        p = folder / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text("V [mm/s],G [kJ/m^2]\n" + "".join(f"{10.0 ** (i - 3):g},{1 + i}\n" for i in range(6)))
        out.append(p)
    return out
