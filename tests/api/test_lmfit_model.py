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
