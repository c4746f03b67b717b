"""Write a labelled SYNTHETIC G-V file for the examples when no data file is given."""

from __future__ import annotations

import tempfile
from pathlib import Path

from gvfit.fitting.synthetic import synthetic_measurement


def synthetic_csv(seed: int = 0, outliers: int = 0) -> Path:
    m = synthetic_measurement(seed=seed, outliers=outliers)
    path = Path(tempfile.mkdtemp(prefix="gvfit-example-")) / "synthetic_specimen.csv"
    rows = "".join(f"{v:.10g},{g:.10g}\n" for v, g in zip(m.V, m.G, strict=True))
    path.write_text("# SYNTHETIC data (gvfit.fitting.synthetic), not a measurement\nV [m/s],G [J/m^2]\n" + rows)
    return path
