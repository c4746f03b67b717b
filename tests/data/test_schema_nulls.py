"""Fit-result schema: null estimates are allowed only with a note saying why."""

from __future__ import annotations

import copy

import pytest

import gvfit
from gvfit.data import DataError, validate_record
from gvfit.fitting.errors import NotFinalWarning
from gvfit.fitting.synthetic import SyntheticTruth, synthetic_measurement


@pytest.fixture(scope="module")
def kv_record():
    d = synthetic_measurement(SyntheticTruth(lam=1e12, Lam=1e6), n_points=20, seed=1, branches=("slow",))
    with pytest.warns(NotFinalWarning):  # least squares only: not final, and it says so
        return gvfit.fit(d, model="kelvin-voigt", mcmc=False).to_json()


def test_kelvin_voigt_record_with_null_lambda_validates(kv_record):
    assert kv_record["parameters"]["lam"]["median"] is None and kv_record["parameters"]["lam"]["note"]
    validate_record("fit_result", kv_record)


def test_null_estimate_without_a_note_is_rejected(kv_record):
    rec = copy.deepcopy(kv_record)
    del rec["parameters"]["lam"]["note"]
    with pytest.raises(DataError, match="note"):
        validate_record("fit_result", rec)


def test_null_median_with_a_numeric_interval_is_rejected(kv_record):
    rec = copy.deepcopy(kv_record)
    rec["parameters"]["lam"]["ci95"] = [1.0, 2.0]
    with pytest.raises(DataError):
        validate_record("fit_result", rec)
