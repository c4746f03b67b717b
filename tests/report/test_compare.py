"""Ranking, pairwise probabilities and the scaling exponent, against hand computations."""

from __future__ import annotations

import numpy as np
import pytest

from gvfit.report.compare import prob_greater, ranking, scaling_fit
from gvfit.report.errors import ReportError


def test_prob_greater_equals_all_pairs_count_with_ties():
    rng = np.random.default_rng(3)
    a = rng.integers(0, 20, 300).astype(float)  # many ties on purpose
    b = rng.integers(3, 25, 200).astype(float)
    brute = np.mean(a[:, None] > b[None, :]) + 0.5 * np.mean(a[:, None] == b[None, :])
    assert prob_greater(a, b) == pytest.approx(brute, abs=1e-12)
    assert prob_greater(a, b) + prob_greater(b, a) == pytest.approx(1.0, abs=1e-12)


def test_prob_greater_of_two_normals_matches_closed_form():
    rng = np.random.default_rng(4)
    a, b = rng.normal(1.0, 1.0, 40000), rng.normal(0.0, 1.0, 40000)
    # P(A > B) = Phi(1/sqrt(2)) = 0.76025; MC error ~ 0.003
    assert prob_greater(a, b) == pytest.approx(0.76025, abs=0.01)


def test_ranking_orders_by_median_and_p_best_sums_to_one():
    rng = np.random.default_rng(5)
    d = {"A": rng.lognormal(np.log(1000), 0.05, 5000), "B": rng.lognormal(np.log(3000), 0.05, 4000),
         "C": rng.lognormal(np.log(2900), 0.05, 3000)}
    r = ranking(d)
    assert [x.name for x in r] == ["B", "C", "A"]
    assert sum(x.p_best for x in r) == pytest.approx(1.0)
    assert r[0].p_best == pytest.approx(prob_greater(d["B"], d["C"]), abs=0.02)  # A never wins


def test_scaling_exponent_recovered_from_synthetic_chains():
    rng = np.random.default_rng(6)
    x = {"a": 3.0, "b": 6.0, "c": 12.0, "d": 24.0}
    G = {k: rng.lognormal(np.log(500.0 * v**0.7), 0.03, 4000) for k, v in x.items()}
    fit = scaling_fit(G, x, "M", "kg/mol", expected=0.7)
    lo, hi = fit.exponent.ci95
    assert lo < 0.7 < hi and hi - lo < 0.1
    assert "consistent" in fit.statement and fit.p_value is not None


def test_scaling_flags_a_power_law_that_does_not_fit():
    rng = np.random.default_rng(7)
    x = {"a": 1.0, "b": 2.0, "c": 4.0}
    G = {"a": rng.lognormal(np.log(100), 0.01, 3000), "b": rng.lognormal(np.log(400), 0.01, 3000),
         "c": rng.lognormal(np.log(420), 0.01, 3000)}
    fit = scaling_fit(G, x, "M", "kg/mol")
    assert fit.inflated and "does not describe" in fit.statement


def test_scaling_needs_two_formulations_and_distinct_x():
    with pytest.raises(ReportError, match="needs >= 2"):
        scaling_fit({"a": np.ones(10)}, {"a": 1.0}, "M", "kg/mol")
    with pytest.raises(ReportError, match="same M"):
        scaling_fit({"a": np.ones(10), "b": np.ones(10)}, {"a": 1.0, "b": 1.0}, "M", "kg/mol")
