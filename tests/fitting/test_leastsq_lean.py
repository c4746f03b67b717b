"""The lean least-squares residuals (gvfit.fitting.leastsq_lean) equal the reference definition."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from gvfit.fitting.api import _objective
from gvfit.fitting.inputs import as_fit_data
from gvfit.fitting.leastsq import least_squares
from gvfit.fitting.leastsq_lean import lean_for
from gvfit.fitting.synthetic import lab_window_measurement


def _data(with_uncertainty: bool):
    data = as_fit_data(lab_window_measurement(5001, "both"), None)
    if with_uncertainty:
        data = replace(data, u_lnG=np.linspace(0.01, 0.08, data.n), has_G_uncertainty=True)
    return data


def _box_points(obj, rng: np.random.Generator, n: int) -> np.ndarray:
    """Uniform points of a box 10 % wider than the coordinates' box, plus NaN/inf rows."""
    lo, hi = obj.lower, obj.upper
    pad = 0.1 * (hi - lo)
    x = lo - pad + (hi - lo + 2 * pad) * rng.random((n, obj.nfree))
    x[0, 0] = np.nan
    x[1, 1] = np.inf
    return x


def _obj(scene: str, with_uncertainty: bool):
    if scene == "kelvin-voigt":
        return _objective(_data(with_uncertainty), "kelvin-voigt", "lognormal", {}, {}, {}, 4.0, "native")
    return _objective(_data(with_uncertainty), "zener", "lognormal", {}, {}, {}, 4.0, "data", scene)


@pytest.mark.parametrize("scene", ["full", "limit", "kelvin-voigt"])
@pytest.mark.parametrize("with_uncertainty", [False, True])
def test_lean_residuals_equal_the_reference_inside_and_outside_the_support(scene, with_uncertainty):
    obj = _obj(scene, with_uncertainty)
    lean = lean_for(obj)
    assert lean is not None
    x = _box_points(obj, np.random.default_rng(3), 600)
    inside = obj.in_bounds(x)
    assert 20 < inside.sum() < x.shape[0] - 20  # both sides of the support boundary
    for row, ok in zip(x, inside, strict=True):
        assert (lean._inside(row) if scene != "limit" else bool(lean._limit_inside(row[None, :])[0][0])) == bool(ok)
        if not np.all(np.isfinite(row)):
            continue
        try:
            ref = obj.residuals(row)
        except Exception:  # noqa: BLE001 - no point of the support nearby: the reference raises too
            with pytest.raises(Exception):  # noqa: B017
                lean.residuals(row)
            continue
        # the same operations in the same order on the same values: rounding at most
        np.testing.assert_allclose(lean.residuals(row), ref, rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize("scene", ["full", "limit", "kelvin-voigt"])
@pytest.mark.parametrize("with_uncertainty", [False, True])
def test_lean_jacobian_equals_the_analytic_one_and_central_differences(scene, with_uncertainty):
    obj = _obj(scene, with_uncertainty)
    lean = lean_for(obj)
    assert lean is not None
    fit = least_squares(obj)
    rng = np.random.default_rng(11)
    chol = np.linalg.cholesky(fit.covariance)
    pts = fit.theta + 3.0 * rng.standard_normal((60, obj.nfree)) @ chol.T
    pts = np.vstack([fit.theta, pts[obj.in_bounds(pts)]])
    assert pts.shape[0] > 30
    for x in pts:
        J = lean.jacobian(x)
        if scene != "limit":  # the same formulas as Objective.analytic_jacobian
            np.testing.assert_allclose(J, obj.analytic_jacobian(x), rtol=1e-13, atol=1e-13)
        # central differences with a 1e-5 step: truncation and round-off ~1e-8 relative
        cd = obj.jacobian(x)
        assert np.max(np.abs(J - cd)) <= 1e-6 * np.max(np.abs(cd))


def test_lean_pass_applies_only_where_its_formulas_hold():
    data = _data(False)
    assert lean_for(_objective(data, "kelvin-voigt", "lognormal", {"Lam": 1e4}, {}, {}, 4.0, "native")) is None
    assert lean_for(_objective(data, "zener", "student-t", {}, {}, {}, 4.0, "data")) is None
    assert lean_for(_objective(data, "zener", "lognormal", {}, {}, {}, 4.0, "native")) is None
    assert lean_for(_objective(data, "zener", "lognormal", {"lam": 300.0}, {}, {}, 4.0, "data")) is None


def test_errors_in_variables_least_squares_via_the_log_normal_surrogate_finds_the_direct_optimum(monkeypatch):
    """Each start converges under the log-normal model first and is polished under errors in
    variables: the optimum must be the one the direct multistart finds (same cost; the curve
    coordinates G_c, V1, V2 the same to the optimiser's tolerance; lam and V_share may lie on
    flat ridges, where any point is the optimum, so they are not compared)."""
    from gvfit.fitting import leastsq

    for seed, scene in ((10001, "limit"), (10004, "full")):
        data = as_fit_data(lab_window_measurement(seed, "both"), None)
        obj = _objective(data, "zener", "errors-in-variables", {}, {}, {}, 4.0, "data", scene)
        via = leastsq.least_squares(obj)
        with monkeypatch.context() as m:
            m.setattr(leastsq, "_lognormal_surrogate", lambda o: None)
            direct = leastsq.least_squares(obj)
        assert via.cost == pytest.approx(direct.cost, rel=1e-6, abs=1e-6)
        np.testing.assert_allclose(via.theta[:3], direct.theta[:3], atol=2e-3)
