"""An errors-in-variables fit, sampled in the noise pair, makes a whole record and its plots."""

from __future__ import annotations

import warnings

import matplotlib
import numpy as np

import gvfit
from gvfit.fitting.draws import draws_for
from gvfit.fitting.result import FitResult
from gvfit.fitting.synthetic import lab_window_measurement

matplotlib.use("Agg")


def test_errors_in_variables_fit_records_native_coordinates_and_plots_the_pair(tmp_path):
    m = lab_window_measurement(10001, "both")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = gvfit.fit(m, seed=1, noise="errors-in-variables")
    assert r.status == "final"
    # the saved chain is in each parameter's own coordinate, whatever the sampler used
    assert tuple(r.chain_names) == ("G0", "V0", "lam", "Lam", "sigma", "sigma_V")
    ls = r.diagnostics["least_squares"]
    assert ls["coordinates"][-2:] == ["log10(sigma)", "log10(sigma_V)"]
    assert ls["sampled_coordinates"][-2:] == ["log10(hypot(sigma,sigma_V))", "log10(sigma_V/sigma)"]
    d = draws_for(r)
    s, sv = np.asarray(d.values["sigma"]), np.asarray(d.values["sigma_V"])
    assert np.all((s >= 1e-4) & (s <= 3.0)) and np.all((sv >= 1e-4) & (sv <= 10.0))
    # the chain's draws are those the record summarises (up to the draws' subsampling)
    assert abs(np.log(np.median(sv) / r.parameters["sigma_V"].median)) < 0.1
    from gvfit.report.plots_mcmc import plot_trace

    fig = plot_trace(r)
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert any("sigma_V/sigma" in lab for lab in labels), labels
    # the round trip through the files keeps the coordinates, and the draws read back
    back = FitResult.load(r.save(tmp_path / "fit"))
    assert tuple(back.chain_names) == tuple(r.chain_names)
    # (the saved chain is thinned: two subsamples of ~2000 draws of a spread of ~30 % have medians
    # ~1 % apart, so 5 %)
    np.testing.assert_allclose(np.median(draws_for(back).values["sigma_V"]), np.median(sv), rtol=0.05)


def test_a_one_branch_window_under_errors_in_variables_is_read_with_the_log_normal_model():
    """The one-branch readings have no errors-in-variables form: such a window gets its
    one-branch scene under the log-normal model, and the record says so (before, it went to
    the full model, which does not resolve it: not final after 30 000 steps)."""
    m = lab_window_measurement(9200, "slow-only")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = gvfit.fit(m, seed=1, noise="errors-in-variables")
    sc = r.selection["scene"]
    assert r.status == "final" and sc["scene"] == "slow-branch"
    assert r.noise["name"] == "lognormal"
    assert "read with the log-normal noise model" in sc["reason"]
    lo = r.derived["G_c"]
    assert lo.median is None and "sigma_V" not in r.parameters


def test_rival_readings_with_a_threshold_reading_are_weighed_under_the_log_normal_model():
    """A fast-branch-only window whose least squares also finds the threshold reading (all
    points below the jump, G_c above them): a one-branch reading is among its rival basins,
    so under the default noise ("auto") every basin is sampled and weighed log-normal, the
    one-branch readings' model, and the record says so."""
    m = lab_window_measurement(9218, "no-slow")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = gvfit.fit(m, seed=9218)
    assert r.noise["name"] == "lognormal" and r.noise["requested"] == "auto"
    assert "read with the log-normal noise model" in r.selection["scene"]["reason"]
    assert len(r.diagnostics["mode_weights"]) == 2 and "sigma_V" not in r.parameters
    assert r.status == "final", r.diagnostics["reasons"]


def test_an_errors_in_variables_polish_along_a_ridge_is_capped():
    """A slow-only window with one G x 3 row: its errors-in-variables likelihood has a ridge to
    the lower bound of sigma, along which the polish crawled to lmfit's cap of 28 000
    evaluations (about a minute). Capped at POLISH_NFEV per coordinate, it stops and says so;
    the fit reads the window as the slow branch under the log-normal model and ends final."""
    from dataclasses import replace

    from gvfit.fitting.api import _ladders, _setup
    from gvfit.fitting.leastsq import POLISH_NFEV

    m = lab_window_measurement(7111, "slow-only")
    G = np.array(m.G, dtype=float)
    G[5] *= 3.0
    m = replace(m, G=G)
    s = _setup(m, None, "zener", "auto", None, None, None, None, 4.0, 0)
    _, blf, lf = _ladders(s)
    assert blf is not None and lf.obj.noise == "errors-in-variables"
    k = lf.obj.nfree
    # a few polishes and the log-normal surrogate runs, each polish within its cap
    assert lf.ls.nfev < 3 * POLISH_NFEV * (k + 1) + 2000
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = gvfit.fit(m, seed=1)
    assert r.status == "final" and r.selection["scene"]["scene"] == "slow-branch"
