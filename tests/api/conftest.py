"""Fits shared by the API tests (module-scoped: each is made once per test module)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from gvfit.fitting.api import fit as pipeline_fit
from gvfit.fitting.synthetic import synthetic_measurement

ROOT = Path(__file__).parents[2]
EXAMPLES = ROOT / "examples" / "data"


@pytest.fixture(scope="session")
def synthetic():
    """SYNTHETIC data with known truth (gvfit.fitting.synthetic, seed 1)."""
    return synthetic_measurement(seed=1)


@pytest.fixture(scope="session")
def mcmc_fit(synthetic):
    """A final MCMC fit (default gate) of the synthetic data, sample height 10 mm.

    Log-normal noise: the tests compare it with lmfit's least squares on ln G, which is that model.
    """
    r = pipeline_fit(synthetic, sample_height="10 mm", seed=1, noise="lognormal")
    assert r.final, r.diagnostics.reasons
    return r


@pytest.fixture(scope="session")
def quick_fit(synthetic):
    """A least-squares-only fit (mcmc=False) of the same data, log-normal noise as ``mcmc_fit``."""
    return pipeline_fit(synthetic, sample_height=0.01, mcmc=False, seed=1, noise="lognormal")


@pytest.fixture
def example_copy(tmp_path):
    """Copy an example file (and its sidecar) into tmp_path; return the copy's path."""

    def _copy(name: str) -> Path:
        src = EXAMPLES / name
        shutil.copy(src, tmp_path / name)
        side = src.with_suffix(".json")
        if side.is_file() and side != src:
            shutil.copy(side, tmp_path / side.name)
        return tmp_path / name

    return _copy
