"""Shared fits for the report tests (session scope; the whole suite must stay well < 3 min)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

import gvfit
from gvfit.fitting.synthetic import synthetic_measurement

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "data"


@pytest.fixture(scope="session")
def synthetic():
    """30 points, both branches, truth G_c = 5000 J/m^2, L = 10 mm."""
    return synthetic_measurement(seed=0)


@pytest.fixture(scope="session")
def final_fit(synthetic):
    """A full MCMC fit whose gate passes (~6 s)."""
    r = gvfit.fit(synthetic, seed=1)
    assert r.status == "final"
    return r


@pytest.fixture(scope="session")
def failed_gate_fit(synthetic):
    """A 200-step chain: the convergence gate fails, status 'not-converged'."""
    with pytest.warns(gvfit.NotFinalWarning):
        r = gvfit.fit(synthetic, seed=1, min_steps=200, max_steps=200)
    assert r.status == "not-converged"
    return r


@pytest.fixture(scope="session")
def ls_fit(synthetic):
    with pytest.warns(gvfit.NotFinalWarning):  # least squares only: not final, and says so
        return gvfit.fit(synthetic, mcmc=False)


@pytest.fixture()
def saved(tmp_path):
    """Save a result into a fresh directory and return it."""

    def _save(result, name="fit"):
        d = tmp_path / name
        result.save(d)
        return d

    return _save


@pytest.fixture()
def example_copy(tmp_path):
    """Copy an example data file into tmp_path (so tests can modify it)."""

    def _copy(name: str) -> Path:
        dst = tmp_path / "data" / name
        dst.parent.mkdir(exist_ok=True)
        shutil.copy(EXAMPLES / name, dst)
        return dst

    return _copy


@pytest.fixture(scope="session")
def limit_fit():
    """The bundled example (a lab window: no point near the threshold G0), fitted as the README
    does: the scaling-limit scene is chosen (lam, Lam not determined; ~15 s)."""
    r = gvfit.fit(gvfit.load(EXAMPLES / "sbr_unfilled.csv"), seed=0)
    assert r.selection["scene"]["scene"] == "limit", r.selection["scene"]
    return r
