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


def test_errors_in_variables_norm_survives_variance_ratios_beyond_the_double_range():
    """The compiled pass multiplies NORM_CHUNK variance ratios before one logarithm; a chunk
    whose product would overflow (bounds far wider than the defaults) takes its logarithms one
    by one: the log-posterior is the sum of ln(var/var_min) either way."""
    pytest.importorskip("numba")
    from gvfit.fitting._fused_numba import NORM_CHUNK, _eiv_lp

    rng = np.random.default_rng(3)
    n = 3 * NORM_CHUNK + 5
    V = np.geomspace(1e-6, 1e-1, n)
    lnG = np.log(1e3) + 0.01 * rng.standard_normal(n)
    u2, uV2 = np.zeros(n), np.zeros(n)
    V1, V2 = 1e-4, 1e-2
    args = (0.0, 0.0, 0.0, 0.0, V1, V2, V2 / V1, np.log(1e3), 0.04**2, 0.09**2, 0.0)
    for var_min in (np.full(n, 1e-8), np.full(n, 1e-60)):  # products of 8 ratios: ~1e70 and ~1e480
        lp, status = _eiv_lp(False, V, lnG, u2, False, uV2, var_min, *args, np.empty(3 * n))
        # the reference: the closed form and its slope, one logarithm per point
        from gvfit.model.scaling import g_ratio_limit, slope_limit_unchecked

        k = slope_limit_unchecked(V, V1, V2)
        var = 0.04**2 + k**2 * 0.09**2
        e = lnG - np.log(1e3) - np.log(g_ratio_limit(V, V1, V2))
        ref = -0.5 * (np.sum(e * e / var) + max(np.sum(np.log(var / var_min)), 0.0))
        assert status == 0 and np.isfinite(lp)
        assert lp == pytest.approx(ref, rel=1e-12)
