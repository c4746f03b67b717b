"""gvfit.lmfit_model(): the exact relation as an lmfit.Model, checked against gvfit.fit."""

from __future__ import annotations

import numpy as np
import pytest

import gvfit
from gvfit.fitting.errors import FitError
from gvfit.fitting.predict import best_fit
from gvfit.model import w_ratio


def test_lmfit_model_finds_gvfits_least_squares_optimum(synthetic, quick_fit):
    model = gvfit.lmfit_model()
    y = np.log(synthetic.G)
    out = model.fit(y, model.guess(y, V=synthetic.V), V=synthetic.V)
    assert out.success
    p = out.params.valuesdict()
    ref = best_fit(quick_fit)
    # both minimise sum (ln G - ln model)^2 (gvfit's prior adds only ln(lam/(lam - 1)) ~ 1/lam):
    # the curve at the data agrees to 1e-5 in ln G, G_c to 1e-4
    curve = np.log(p["G0"] * w_ratio(synthetic.V / p["V0"], p["lam"], p["Lam"]))
    ref_curve = np.log(ref["G0"] * w_ratio(synthetic.V / ref["V0"], ref["lam"], ref["Lam"]))
    np.testing.assert_allclose(curve, ref_curve, atol=1e-5)
    assert p["lam"] * p["G0"] == pytest.approx(ref["lam"] * ref["G0"], rel=1e-4)
    np.testing.assert_allclose(model.eval(out.params, V=synthetic.V), curve, rtol=1e-14)
    band = out.eval_uncertainty(V=synthetic.V[:5], sigma=2)
    assert band.shape == (5,) and np.all(band > 0)
    assert "[[Variables]]" in out.fit_report() and "lam:" in out.fit_report()


def test_linear_and_kelvin_voigt_variants(synthetic):
    lin = gvfit.lmfit_model(log=False)
    params = lin.make_params(G0=50.0, V0=1e-5, lam=100.0, Lam=1e6)
    np.testing.assert_allclose(
        lin.eval(params, V=synthetic.V), 50.0 * w_ratio(synthetic.V / 1e-5, 100.0, 1e6), rtol=1e-14
    )
    kv = gvfit.lmfit_model("kelvin-voigt")
    assert set(kv.param_names) == {"G0", "V0", "Lam"}
    with pytest.raises(FitError, match="must be one of"):
        gvfit.lmfit_model("maxwell")


def test_lmfit_band_matches_gvfits_posterior_band_over_the_data(synthetic, mcmc_fit):
    """lmfit's 1-sigma band of ln G (linearised covariance at the optimum, scaled by the
    reduced chi^2) against half the log-width of gvfit's 68 % posterior band of the curve, at
    the measured velocities. They estimate the same spread by different means: the Laplace
    band is Gaussian and local, the posterior's is the 16-84 % quantile range with the prior
    and the model's curvature included (the audit measured 0-12 % apart on sbr_unfilled).
    The 4000 draws give each quantile a Monte Carlo error of ~2 %, so 25 % allows the
    approximation's known difference plus the sampling noise, and still fails for a band
    off by a factor (e.g. sigma=2 for sigma=1, or a band in G instead of ln G)."""
    model = gvfit.lmfit_model()
    y = np.log(synthetic.G)
    out = model.fit(y, model.guess(y, V=synthetic.V), V=synthetic.V)
    V = np.sort(synthetic.V)
    lm = out.eval_uncertainty(V=V, sigma=1)
    lo, hi = mcmc_fit.predict(V, n_draws=4000).curve_ci68
    gv = (np.log(hi) - np.log(lo)) / 2.0
    ratio = lm / gv
    assert np.all(np.abs(ratio - 1.0) < 0.25), np.round(ratio, 3)
