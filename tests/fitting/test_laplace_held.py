"""Laplace intervals when a coordinate is unconstrained or pressed against a prior bound."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import gvfit
from gvfit.fitting.synthetic import synthetic_measurement


def test_scatter_in_v_at_its_bound_is_held_and_the_fit_stays_usable():
    """Errors-in-variables on data with no excess V scatter: sigma_V sits at its lower
    bound, where a truncated Gaussian has (almost) no mass; it is held there, G_c keeps a
    finite interval that covers the truth, and the reason is recorded."""
    d = synthetic_measurement(n_points=30, seed=101)
    r = gvfit.fit(d, mcmc=False, noise="errors-in-variables")
    assert r.status == "least-squares-only"
    lo, hi = r.derived["G_c"].ci95
    assert lo < hi and lo <= d.truth.G_c <= hi
    assert any("sigma_V" in why for why in r.diagnostics["reasons"])


def test_unconstrained_model_parameter_makes_a_laplace_fit_not_final():
    """A cutoff incompatible with the data (20 nm: Lam fixed 2000x below the truth of the
    example) leaves G0 and lam undetermined; their Laplace intervals would be fake
    zero-width ones, so the result must not be final."""
    d = gvfit.load(Path(__file__).parents[2] / "examples" / "data" / "sbr_unfilled.csv")
    r = gvfit.fit(d, mcmc=False, cutoff_length=20e-9)
    assert r.status == "not-converged" and not r.final
    assert any("Laplace approximation invalid" in why for why in r.diagnostics["reasons"])
    assert np.isfinite(r.derived["G_c"].median)
