"""Shared fits (session scope: each MCMC fit costs ~3 s, the suite must stay fast)."""

from __future__ import annotations

import pytest

import gvfit
from gvfit.fitting.synthetic import SyntheticMeasurement, synthetic_measurement


@pytest.fixture(scope="session")
def synthetic() -> SyntheticMeasurement:
    """30 points, slow + fast branch, 5 % scatter; truth G_c = 5000 J/m^2, L = 10 mm."""
    return synthetic_measurement(seed=0)


@pytest.fixture(scope="session")
def zener_fit(synthetic):
    return gvfit.fit(synthetic, seed=1)
