"""Shared fixtures for the model tests: the committed mpmath reference table."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

CASES = Path(__file__).resolve().parents[1] / "cases" / "model_reference.json"


@pytest.fixture(scope="session")
def reference() -> dict[str, np.ndarray]:
    """Columns of tests/cases/model_reference.json (made by generate_model_cases.py)."""
    rows = json.loads(CASES.read_text())["rows"]
    cols = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    return cols
