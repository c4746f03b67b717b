"""The fused log-posterior (gvfit.fitting.fused) equals the reference definition."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from gvfit.fitting.api import _objective
from gvfit.fitting.inputs import as_fit_data
from gvfit.fitting.synthetic import lab_window_measurement


def _data(with_uncertainty: bool):
    m = lab_window_measurement(5001, "both")
    data = as_fit_data(m, None)
    if with_uncertainty:
        u = np.linspace(0.01, 0.08, data.n)
        data = replace(data, u_lnG=u, has_G_uncertainty=True, u_lnV=u[::-1] / 2)
    return data


def _points(obj, rng: np.random.Generator, n: int) -> np.ndarray:
    """Uniform points of a box 10 % wider than the coordinates' box, plus NaN/inf rows."""
    lo, hi = obj.lower, obj.upper
    pad = 0.1 * (hi - lo)
    x = lo - pad + (hi - lo + 2 * pad) * rng.random((n, obj.nfree))
    x[0, 0] = np.nan
    x[1, 1] = np.inf
    x[2, 2] = -np.inf
    return x


@pytest.mark.parametrize("scene", ["full", "limit"])
@pytest.mark.parametrize("noise", ["lognormal", "student-t", "errors-in-variables"])
@pytest.mark.parametrize("with_uncertainty", [False, True])
def test_fused_log_posterior_equals_the_reference_including_minus_inf(scene, noise, with_uncertainty):
    obj = _objective(_data(with_uncertainty), "zener", noise, {}, {}, {}, 4.0, "data", scene)
    assert obj._fused is not None
    # the noise pair's box is several times its support (errors in variables): more points
    x = _points(obj, np.random.default_rng(7), 3000 if noise != "errors-in-variables" else 15000)
    fused, ref = obj.log_posterior(x), obj.log_posterior_reference(x)
    inside = np.isfinite(ref)
    # the support check of the fused pass is the coordinates' own
    np.testing.assert_array_equal(obj._fused.inside(x), obj.coords.in_support(x))
    # both sides of the support boundary are exercised
    assert 100 < inside.sum() < x.shape[0] - 100
    np.testing.assert_array_equal(np.isfinite(fused), inside)
    assert np.all(fused[~inside] == -np.inf)
    # same arithmetic up to the order of a few operations: rounding only
    tol = 1e-12
    np.testing.assert_allclose(fused[inside], ref[inside], rtol=tol, atol=tol)
    # the numpy version of the fused pass (used without the compiled kernel) as well
    numpy_pass = obj._fused.numpy(x)
    np.testing.assert_array_equal(np.isfinite(numpy_pass), inside)
    np.testing.assert_allclose(numpy_pass[inside], ref[inside], rtol=tol, atol=tol)


def test_fused_log_posterior_with_lam_fixed_equals_the_reference():
    obj = _objective(_data(False), "zener", "lognormal", {"lam": 300.0}, {}, {}, 4.0, "data", "full")
    assert obj._fused is not None and "lam" not in obj.names
    x = _points(obj, np.random.default_rng(8), 2000)
    fused, ref = obj.log_posterior(x), obj.log_posterior_reference(x)
    inside = np.isfinite(ref)
    assert 50 < inside.sum()
    np.testing.assert_array_equal(np.isfinite(fused), inside)
    np.testing.assert_allclose(fused[inside], ref[inside], rtol=1e-12, atol=1e-12)


def test_reference_is_used_where_the_fused_pass_does_not_apply():
    from gvfit.fitting.priors import LogNormal

    data = _data(False)
    # errors in variables with sigma_V fixed: one noise coordinate, not the pair
    eiv = _objective(data, "zener", "errors-in-variables", {"sigma_V": 0.05}, {}, {}, 4.0, "data", "full")
    prior = _objective(data, "zener", "lognormal", {}, {"lam": LogNormal(300.0, 0.2)}, {}, 4.0, "data", "full")
    native = _objective(data, "zener", "lognormal", {}, {}, {}, 4.0, "native", "full")
    for obj in (eiv, prior, native):
        assert obj._fused is None
        x = obj.lower + 0.5 * (obj.upper - obj.lower)
        assert obj.log_posterior(x[None, :])[0] == obj.log_posterior_reference(x[None, :])[0]


def test_fused_log_posterior_is_compiled_when_the_model_kernel_is():
    from gvfit.fitting import fused
    from gvfit.model import _kernel

    assert (fused.compiled() is not None) == (_kernel.get() is not None), fused._state["reason"]
