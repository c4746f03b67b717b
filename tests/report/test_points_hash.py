"""A report never shows points that are not the fitted data."""

from __future__ import annotations

from pathlib import Path

import pytest

import gvfit
from gvfit.report.errors import ReportError
from gvfit.report.points import resolve_points

DATA = Path(__file__).parents[2] / "examples" / "data"


def test_other_data_than_the_fitted_are_refused():
    with pytest.warns(gvfit.NotFinalWarning):
        result = gvfit.fit(gvfit.load(DATA / "sbr_unfilled.csv"), mcmc=False)
    same = resolve_points(result, None, gvfit.load(DATA / "sbr_unfilled.csv"))
    assert same.V.size == result.data["n_points"]
    with pytest.raises(ReportError, match="not the data of this fit"):
        resolve_points(result, None, gvfit.load(DATA / "sbr_unfilled.txt"))
