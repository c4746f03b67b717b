"""The numpy ports of scipy's optimisers (gvfit.fitting.optimizers) take scipy's steps."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import least_squares, minimize

from gvfit.fitting.api import _objective
from gvfit.fitting.inputs import as_fit_data
from gvfit.fitting.leastsq import _functions, _residual_checked
from gvfit.fitting.optimizers import least_squares_trf, nelder_mead, nelder_mead_many
from gvfit.fitting.start import data_start, grid_starts
from gvfit.fitting.synthetic import lab_window_measurement

CASES = [
    ("zener", "lognormal", "data", "full"),
    ("zener", "lognormal", "data", "limit"),
    ("kelvin-voigt", "lognormal", "native", "full"),
    ("zener", "errors-in-variables", "data", "full"),
    ("zener", "student-t", "data", "full"),
]


@pytest.mark.parametrize(("model", "noise", "system", "scene"), CASES)
@pytest.mark.parametrize("seed", [5001, 9203])
def test_trust_region_reflective_takes_scipys_steps(model, noise, system, scene, seed):
    """From every start of a fit, against scipy's least_squares with the same settings.

    With an analytic Jacobian (log-normal noise, scenes full and Kelvin-Voigt) the two runs
    take the same steps: scipy's evaluation count, status and message, and its optimum to
    the rounding by which two SVD libraries differ. With central differences (the scaling
    limit, the noise pair, Student-t) that rounding, divided by the difference step, can send
    the two runs along different paths: both then end on the same optimum. Each stops when
    a step gains less than ftol = 1e-8 of the cost, so along a flat ridge (the noise pair of a
    slow-only window) the two end points lie a few such steps apart: costs within 1e-7.
    """
    data = as_fit_data(lab_window_measurement(seed, "both" if seed == 5001 else "slow-only"), None)
    obj = _objective(data, model, noise, {}, {}, {}, 4.0, system, scene)
    fun, jac = _functions(obj)
    analytic = noise == "lognormal" and scene == "full"
    lo, hi = obj.lower, obj.upper
    starts = [data_start(obj), *grid_starts(obj)]
    assert len(starts) >= 3
    for s in starts:
        x0 = np.clip(s, lo, hi)
        f = lambda x: _residual_checked(fun, obj, x)  # noqa: E731
        ref = least_squares(
            f, x0, jac=jac, bounds=(lo, hi), method="trf", ftol=1e-8, xtol=1e-8, gtol=1e-8, x_scale="jac", max_nfev=2000
        )
        got = least_squares_trf(f, jac, x0, lo, hi, max_nfev=2000)
        assert got.success == ref.success
        if analytic:
            assert (got.nfev, got.status, got.message) == (ref.nfev, ref.status, ref.message)
            np.testing.assert_allclose(got.x, ref.x, rtol=0, atol=1e-9 * (hi - lo).max())
            assert got.cost == pytest.approx(ref.cost, rel=1e-13)
        else:
            assert got.cost == pytest.approx(ref.cost, rel=1e-7)
            np.testing.assert_allclose(got.x, ref.x, rtol=0, atol=1e-3 * (hi - lo).max())


def test_trust_region_reflective_on_a_bounded_textbook_problem():
    """Rosenbrock's residuals with the optimum outside the box (the reflected and gradient
    steps at the bounds): scipy's iterates to rounding, the optimum on the box's edge."""

    def fun(x):
        return np.array([10 * (x[1] - x[0] ** 2), 1 - x[0]])

    def jac(x):
        return np.array([[-20 * x[0], 10.0], [-1.0, 0.0]])

    lo, hi = np.array([-2.0, -1.0]), np.array([0.8, 0.5])
    for x0 in ([-1.2, 0.4], [0.0, 0.0], [0.79, -0.99]):
        ref = least_squares(fun, x0, jac=jac, bounds=(lo, hi), x_scale="jac", ftol=1e-12, xtol=1e-12, gtol=1e-12)
        got = least_squares_trf(fun, jac, np.array(x0), lo, hi, ftol=1e-12, xtol=1e-12, gtol=1e-12)
        assert (got.nfev, got.status) == (ref.nfev, ref.status)
        np.testing.assert_allclose(got.x, ref.x, rtol=1e-12, atol=1e-14)
        assert got.x[1] == pytest.approx(hi[1], abs=1e-6)  # the valley runs out of the box at the top
    with pytest.raises(ValueError, match="outside"):
        least_squares_trf(fun, jac, np.array([1.0, 0.0]), lo, hi)


def test_nelder_mead_is_scipys():
    """The same vertices, so the same minimum and evaluation count, on a curved valley and a
    function with an infinite region (as the screen's side constraints)."""
    rng = np.random.default_rng(0)

    def valley(x):
        return float((1 - x[0]) ** 2 + 100 * (x[1] - x[0] ** 2) ** 2 + (x[2] - 0.5) ** 2)

    def walled(x):
        return float(np.inf if x[0] < -0.3 else (x[0] - 1.0) ** 2 + 3.0 * (x[1] + x[0]) ** 2)

    for func, k in ((valley, 3), (walled, 2)):
        for _ in range(4):
            x0 = rng.normal(size=k)
            x0[0] = abs(x0[0])
            ref = minimize(func, x0, method="Nelder-Mead", options={"xatol": 1e-4, "fatol": 1e-4})
            got = nelder_mead(func, x0, xatol=1e-4, fatol=1e-4)
            assert got.nfev == ref.nfev
            assert got.fun == ref.fun
            np.testing.assert_array_equal(got.x, ref.x)


def test_batched_searches_take_each_searchs_own_steps():
    """nelder_mead_many: each start's result is nelder_mead's (the same vertices), while the
    row function is called once per round, as often as the longest search needs."""
    calls = []

    def rows(X):
        calls.append(X.shape[0])
        return np.array([(1 - x[0]) ** 2 + 100 * (x[1] - x[0] ** 2) ** 2 for x in X])

    starts = np.array([[-1.2, 1.0], [0.5, 0.5], [2.0, -1.0], [1.0, 1.0]])
    got = nelder_mead_many(rows, starts)
    for x0, r in zip(starts, got, strict=True):
        ref = nelder_mead(lambda x: float(rows(x[None, :])[0]), x0)
        assert (r.nfev, r.fun) == (ref.nfev, ref.fun)
        np.testing.assert_array_equal(r.x, ref.x)
    n_batched = len(calls) - sum(r.nfev for r in got)  # the reference runs above: one row per call
    assert n_batched == max(r.nfev for r in got)
    assert n_batched < sum(r.nfev for r in got)
