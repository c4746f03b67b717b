"""The inverse nu(w/w0): round trips (also on the plateaus), edges, interface."""

from __future__ import annotations

import numpy as np
import pytest

from gvfit.errors import ModelDomainError
from gvfit.model import nu_of_w, w_inf_ratio, w_ratio

CASES = [(1e3, 1e9), (1 + 1e-6, 1e3), (10.0, 1.5), (np.inf, 1e8), (1e12, 1e14), (2.0, 1e14), (1e6, 10.0)]


@pytest.mark.parametrize(("lam", "Lam"), CASES)
def test_round_trip_in_w_over_the_whole_range(lam, Lam):
    nu = np.logspace(-10, 16, 400)
    r = w_ratio(nu, lam, Lam)
    inside = (r > 1) & (r < w_inf_ratio(lam, Lam))
    back = w_ratio(nu_of_w(r[inside], lam, Lam), lam, Lam)
    assert np.all(np.abs(back / r[inside] - 1) <= 1e-12)


@pytest.mark.parametrize(("lam", "Lam"), CASES)
def test_round_trip_from_w_levels_including_plateaus(lam, Lam):
    """Targets spaced evenly in log w between the ends, so the near-flat plateaus at 1,
    lam and the top get as many targets as the steep parts."""
    top = w_inf_ratio(lam, Lam)
    r = np.exp(np.linspace(0, np.log(top), 302)[1:-1])
    nu = nu_of_w(r, lam, Lam)
    assert np.all(np.isfinite(nu) & (nu > 0))
    assert np.all(np.abs(w_ratio(nu, lam, Lam) / r - 1) <= 1e-12)
    assert np.all(np.diff(nu) > 0)  # monotone inverse


def test_nu_recovered_where_well_conditioned():
    nu = np.logspace(-3, 8, 50)
    r = w_ratio(nu, 1e3, 1e9)
    np.testing.assert_allclose(nu_of_w(r, 1e3, 1e9), nu, rtol=1e-9)


def test_outside_the_propagation_range():
    lam, Lam = 1e3, 1e9
    top = w_inf_ratio(lam, Lam)
    out = nu_of_w(np.array([0.5, 1.0, top, 2 * top, np.nan]), lam, Lam)
    assert out[0] == 0.0 and out[1] == 0.0  # arrested crack: V = 0 at w <= w0
    assert np.isinf(out[2]) and np.isinf(out[3])  # no steady solution at w >= w_inf
    assert np.isnan(out[4])
    assert nu_of_w(2.0, 10.0, 1.0) == np.inf  # Lam = 1: w0 = w_inf, nothing in between
    with pytest.raises(ModelDomainError, match="w/w0 must be > 0"):
        nu_of_w(-1.0, 10.0, 10.0)
    with pytest.raises(ModelDomainError, match="lam"):
        nu_of_w(2.0, 1.0, 10.0)


def test_broadcasting_and_scalars():
    out = nu_of_w(np.array([[2.0], [5.0]]), np.array([10.0, 1e3]), 1e9)
    assert out.shape == (2, 2)
    assert isinstance(nu_of_w(2.0, 10.0, 1e4), float)
