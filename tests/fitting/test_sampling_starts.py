"""Starts and least squares on many points: the thinned stages find the full data's optimum."""

from __future__ import annotations

import numpy as np

from gvfit.fitting import leastsq
from gvfit.fitting.api import _objective
from gvfit.fitting.inputs import as_fit_data
from gvfit.fitting.start import GRID_POINTS, _grid_points
from gvfit.fitting.synthetic import lab_window_measurement


def test_grid_points_are_at_most_grid_points_and_span_the_velocities():
    rng = np.random.default_rng(2)
    V = rng.permutation(np.geomspace(1e-6, 1.0, 5000))
    lnG = np.log(V) * 0.3
    Vg, lnGg = _grid_points(V, lnG)
    assert Vg.size == GRID_POINTS
    assert Vg.min() == V.min() and Vg.max() == V.max()
    np.testing.assert_array_equal(lnGg, np.log(Vg) * 0.3)  # pairs kept together
    small_V, small_lnG = _grid_points(V[:100], lnG[:100])  # fewer points: all of them
    np.testing.assert_array_equal(small_V, V[:100])
    np.testing.assert_array_equal(small_lnG, lnG[:100])


def test_thinned_least_squares_reaches_the_optimum_of_all_points(monkeypatch):
    data = as_fit_data(lab_window_measurement(5001, "both", n_points=3000), None)
    obj = _objective(data, "zener", "lognormal", {}, {}, {}, 4.0, "data", "full")
    assert data.n > leastsq.THIN_POINTS
    thin = leastsq.least_squares(obj)
    monkeypatch.setattr(leastsq, "THIN_POINTS", 10**9)
    full = leastsq.least_squares(obj)
    # the same optimum: the polish on all points converges to it from the thinned one
    assert abs(thin.cost - full.cost) <= 1e-6 * full.cost
    np.testing.assert_allclose(thin.theta, full.theta, atol=1e-3)
    assert thin.n_reached >= 1 and thin.success
