"""Ranking, pairwise probabilities and the scaling exponent, against hand computations."""

from __future__ import annotations

import numpy as np
import pytest

from gvfit.fitting.compare import prob_greater, ranking
from gvfit.fitting.errors import FitError
from gvfit.fitting.scaling import scaling_fit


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
    d = {
        "A": rng.lognormal(np.log(1000), 0.05, 5000),
        "B": rng.lognormal(np.log(3000), 0.05, 4000),
        "C": rng.lognormal(np.log(2900), 0.05, 3000),
    }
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
    G = {
        "a": rng.lognormal(np.log(100), 0.01, 3000),
        "b": rng.lognormal(np.log(400), 0.01, 3000),
        "c": rng.lognormal(np.log(420), 0.01, 3000),
    }
    fit = scaling_fit(G, x, "M", "kg/mol")
    assert fit.inflated and "does not describe" in fit.statement


def test_scaling_needs_two_formulations_and_distinct_x():
    with pytest.raises(FitError, match="needs >= 2"):
        scaling_fit({"a": np.ones(10)}, {"a": 1.0}, "M", "kg/mol")
    with pytest.raises(FitError, match="same M"):
        scaling_fit({"a": np.ones(10), "b": np.ones(10)}, {"a": 1.0, "b": 1.0}, "M", "kg/mol")


def _series(rng, n_form=4, b=1.0, sd=0.3, corr=0.95, n_draws=2000, spread=1.0):
    """SYNTHETIC posteriors of (ln l, ln G_c) per formulation: true points on ln G_c = 8 + b ln l,
    each observed with a correlated error of covariance S, posterior draws ~ N(observed, S)."""
    lnl = np.linspace(-18.0, -18.0 + spread * (n_form - 1), n_form)
    S = sd**2 * np.array([[1.0, corr], [corr, 1.0]])
    G, ls = {}, {}
    for i, x in enumerate(lnl):
        centre = np.array([x, 8.0 + b * x]) + rng.multivariate_normal([0, 0], S)
        d = rng.multivariate_normal(centre, S, size=n_draws)
        ls[f"f{i}"], G[f"f{i}"] = np.exp(d[:, 0]), np.exp(d[:, 1])
    return G, ls


def test_scaling_uses_paired_draws_and_is_narrow_where_broken_pairs_are_not():
    # regression: G_c and l resampled independently lost their correlation and gave an
    # exponent far off with a wide interval; paired draws keep it
    rng = np.random.default_rng(11)
    G, ls = _series(rng, sd=0.5, corr=0.99)
    paired = scaling_fit(G, ls, "l", "m", expected=1.0)
    broken = scaling_fit(G, {k: rng.permutation(v) for k, v in ls.items()}, "l", "m", expected=1.0)
    lo, hi = paired.exponent.ci95
    blo, bhi = broken.exponent.ci95
    assert lo < 1.0 < hi
    assert (hi - lo) < 0.5 * (bhi - blo)


def test_scaling_interval_covers_the_true_exponent_at_its_nominal_rate():
    # 200 SYNTHETIC series with true b = 1; binomial sd of a 95 % coverage over 200: 0.0154
    rng = np.random.default_rng(12)
    hits = 0
    n = 200
    for _ in range(n):
        G, ls = _series(rng, sd=0.3, corr=0.9, n_draws=500)
        lo, hi = scaling_fit(G, ls, "l", "m").exponent.ci95
        hits += lo <= 1.0 <= hi
    assert 0.95 - 3 * 0.0154 <= hits / n <= 0.95 + 3 * 0.0154, hits / n


def test_scaling_against_M_asserts_no_exponent_unless_the_user_states_one():
    rng = np.random.default_rng(13)
    x = {"a": 3.0, "b": 6.0, "c": 12.0}
    G = {k: rng.lognormal(np.log(500.0 * v**0.5), 0.03, 4000) for k, v in x.items()}
    silent = scaling_fit(G, x, "⟨M⟩", "kg/mol")
    assert silent.expected is None and "no exponent is asserted" in silent.statement
    stated = scaling_fit(G, x, "⟨M⟩", "kg/mol", expected=0.5, assumption="l ∝ ⟨M⟩^½ (Gaussian strands)")
    assert "Gaussian strands) predicts b = 0.5: consistent" in stated.statement


def test_scaling_says_b_is_undetermined_when_x_is_too_uncertain():
    # regression: with x barely differing across formulations compared with its uncertainty,
    # chi²(b) has no interior minimum and the bracketing optimiser raised
    rng = np.random.default_rng(14)
    G, ls = _series(rng, sd=0.8, corr=0.2, spread=0.05)
    fit = scaling_fit(G, ls, "l", "m", expected=1.0)
    lo, hi = fit.exponent.ci95
    assert not (np.isfinite(lo) and np.isfinite(hi))
    assert "do not determine b" in fit.statement and "consistent" not in fit.statement
