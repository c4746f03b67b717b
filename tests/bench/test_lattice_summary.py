"""The lattice documentation's derived figures (lattice_summary.json) are those of the committed rows."""

from __future__ import annotations

import json
import math

import pytest

from gvfit.bench import claims, lattice_summary

RUNS = [claims.BENCH_DIR / "lattice" / "full", claims.BENCH_DIR / "lattice" / "quick"]


@pytest.mark.parametrize("folder", RUNS, ids=["full", "quick"])
def test_committed_lattice_summary_is_derived_from_the_committed_rows(folder):
    """A rerun of the benchmark that forgot the summary, or an edited summary, fails here."""
    committed = json.loads((folder / "lattice_summary.json").read_text())
    fresh = json.loads(json.dumps(lattice_summary.from_folder(folder)))
    committed.pop("derived_by", None)
    fresh.pop("derived_by", None)
    # the figures recomputed from the rows; exact nu from the model kernel, to rounding
    assert _close(fresh, committed)


def _close(a, b, path="") -> bool:
    """Equal structure and strings; floats equal to 1e-12 relative (model-kernel rounding)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), path
        return all(_close(a[k], b[k], f"{path}.{k}") for k in a)
    if isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        return all(_close(x, y, f"{path}.{i}") for i, (x, y) in enumerate(zip(a, b, strict=True)))
    if isinstance(a, float) and isinstance(b, float):
        assert math.isclose(a, b, rel_tol=1e-12), f"{path}: {a} != {b}"
        return True
    assert a == b, f"{path}: {a!r} != {b!r}"
    return True


def test_growth_exponent_recovers_a_power_law_and_cells_mark_trapped_points():
    x = [100.0, 300.0, 1000.0, 3000.0]
    assert math.isclose(lattice_summary._growth(x, [2.0 * v**1.5 for v in x]), 1.5, rel_tol=1e-12)
    smap = {
        "lam": 10.0,
        "Lam": 1e4,
        "spacings": [0.01, 1.0],
        "w_ratio": [1.05, 3.0, 20.0, 60.0],
        "abs_ln_ratio": [[0.01, 0.02, 0.5, 0.6], [None, 0.2, 2.0, 3.0]],
        "arrested": [[False, False, False, False], [True, False, False, False]],
        "rows": [{"w_ratio": 20.0, "ratio": 0.6}, {"w_ratio": 60.0, "ratio": 1.2}],
    }
    out = lattice_summary.spacing_map(smap)
    assert out["cells"][1][0] == "trap" and out["cells"][0][2] == "0.500"
    assert out["threshold"]["smallest_trapped_spacing"] == 1.0
    assert out["fast_branch"]["points_lattice_slower"] == 1 and out["fast_branch"]["points_above_w_c"] == 2
