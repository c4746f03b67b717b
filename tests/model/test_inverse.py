"""The inverse nu(w/w0): round trips (also on the plateaus), edges, interface."""

from __future__ import annotations

import numpy as np
import pytest

from gvfit.errors import ModelDomainError
from gvfit.model import dlogw_dlognu, nu_of_w, w_inf_ratio, w_ratio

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


@pytest.mark.parametrize("backend", ["compiled", "numpy"])
def test_inverse_recovers_the_mpmath_cases(reference, backend):
    """On the 60-digit table: w(nu_of_w(w_ref)) = w_ref, and nu_ref itself where w fixes it.

    w_ref is the nearest double to the exact w(nu_ref), so a solution good to a few ulp in w
    has |nu/nu_ref - 1| <~ 1e-15 / (d ln w / d ln nu): <= 1e-13 where the slope is >= 0.1.
    """
    nu, lam, Lam, w = reference["nu"], reference["lam"], reference["Lam"], reference["w_ratio"]
    inside = (w > 1) & (w < w_inf_ratio(lam, Lam))
    got = nu_of_w(w[inside], lam[inside], Lam[inside], backend=backend)
    assert np.all(np.abs(w_ratio(got, lam[inside], Lam[inside], backend="numpy") / w[inside] - 1) <= 1e-13)
    good = dlogw_dlognu(nu[inside], lam[inside], Lam[inside]) >= 0.1
    assert good.sum() > 300
    assert np.all(np.abs(got[good] / nu[inside][good] - 1) <= 1e-13)


@pytest.mark.parametrize(
    ("lam", "Lam"), [(1e3, 1e9), (1 + 1e-6, 1e12), (np.inf, 1e12), (1e8, 1e13), (10.0, 1.5), (1e12, 1e14)]
)
def test_inverse_near_threshold_jump_and_top(lam, Lam):
    """Targets a few ulp to 1e-3 away from w0, from the jump level lam w0 and from w_inf,
    where one of the roots sits at the end of its interval: the round trip holds there too."""
    top = float(w_inf_ratio(lam, Lam))
    rel = np.array([4e-16, 1e-14, 1e-12, 1e-9, 1e-6, 1e-3])
    jump = min(lam, top)
    r = np.concatenate([1 + rel, top * (1 - rel), jump * (1 - rel), jump * (1 + rel)])
    r = r[(r > 1) & (r < top)]
    for backend in ("compiled", "numpy"):
        nu = nu_of_w(r, lam, Lam, backend=backend)
        assert np.all(np.isfinite(nu) & (nu > 0)), backend
        assert np.all(np.abs(w_ratio(nu, lam, Lam) / r - 1) <= 1e-12), backend
