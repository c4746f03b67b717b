"""The exact relation w/w0(nu) (Theorem 1): accuracy, Kelvin-Voigt limit, shape, interface."""

from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest

from gvfit.model import (
    dlogw_dlognu,
    eps_ratio,
    kelvin_voigt_eps_ratio,
    kelvin_voigt_nu,
    nu_of_w,
    w_inf_ratio,
    w_ratio,
    xi,
)

RTOL = 1e-13  # the target for closed forms against the 60-digit reference


def test_w_ratio_matches_mpmath_everywhere(reference):
    got = w_ratio(reference["nu"], reference["lam"], reference["Lam"])
    err = np.abs(got / reference["w_ratio"] - 1)
    assert err.max() <= RTOL, err.max()


def test_main_text_form_as_printed_agrees():
    """Main-text Eq. Result-Zener (written with 1/(lam-1)) is the same function."""
    rng = np.random.default_rng(3)
    nu = 10 ** rng.uniform(-4, 8, 300)
    lam = 1 + 10 ** rng.uniform(-2, 6, 300)
    Lam = 10 ** rng.uniform(0, 12, 300)
    x1, xL = xi(nu, lam, 1.0), xi(nu, lam, Lam)
    q = Lam / (x1 * xL)
    num = (q + lam) * nu / (lam - 1) + x1 + xL
    den = (Lam + q + lam - 1) * nu / (lam - 1) + Lam * x1 + xL
    np.testing.assert_allclose(w_ratio(nu, lam, Lam), Lam * (num / den) ** 2, rtol=1e-14)


def _kv_eps_closed_form(nu: float, Lam: float) -> float:
    """Supplement Eq. epsilonnu_for_KV, evaluated at 50 digits (it cancels in doubles)."""
    with mp.workdps(50):
        nu_m, L = mp.mpf(nu), mp.mpf(Lam)
        a, b = mp.sqrt(nu_m**2 + 4 * L), mp.sqrt(nu_m**2 + 4)
        return float((a + b) / (a + L * b - (L - 1) * nu_m))


@pytest.mark.parametrize("Lam", [1.0, 10.0, 1e4, 1e9, 1e14])
def test_kelvin_voigt_eps_of_nu_closed_form(Lam):
    nu = np.logspace(-10, 16, 53)
    ref = np.array([_kv_eps_closed_form(v, Lam) for v in nu])
    np.testing.assert_allclose(eps_ratio(nu, np.inf, Lam), ref, rtol=RTOL)
    np.testing.assert_allclose(kelvin_voigt_eps_ratio(nu, Lam), ref, rtol=RTOL)
    np.testing.assert_allclose(w_ratio(nu, np.inf, Lam), Lam * ref**2, rtol=RTOL)


@pytest.mark.parametrize("Lam", [10.0, 1e4, 1e9])
def test_kelvin_voigt_nu_of_eps_closed_form(Lam):
    """Supplement Eq. nuepsilon_for_KV through the inverse. The main-text Eq. Result-Voigt
    prints an extra factor Lam under the square root: a typo (off by sqrt(Lam))."""
    e = np.linspace(1 / np.sqrt(Lam), 1, 42)[1:-1]
    r = Lam * e**2
    with mp.workdps(40):
        supp = np.array(
            [
                float((Lam * mp.mpf(x) ** 2 - 1) / mp.sqrt(mp.mpf(x) * (1 - mp.mpf(x)) * (Lam * mp.mpf(x) - 1)))
                for x in e
            ]
        )
    np.testing.assert_allclose(kelvin_voigt_nu(e, Lam), supp, rtol=1e-13)
    got = nu_of_w(r, np.inf, Lam)
    # the inverse's relative error in nu is that of w (a few ulp) over the slope dlnw/dlnnu
    slope = dlogw_dlognu(got, np.inf, Lam)
    tol = 1e-13 * np.maximum(1.0, 1.0 / slope)
    assert np.all(np.abs(got / supp - 1) <= tol)
    main_text = supp / np.sqrt(Lam)
    assert np.all(np.abs(got / main_text - 1) > 0.5)


def test_large_lambda_approaches_kelvin_voigt_at_rate_one_over_lambda():
    nu = np.logspace(-3, 3, 30)  # s nu << 1 for both: the first-order regime in s
    kv = w_ratio(nu, np.inf, 1e6)
    d9 = np.abs(w_ratio(nu, 1e9, 1e6) / kv - 1)
    d12 = np.abs(w_ratio(nu, 1e12, 1e6) / kv - 1)
    big = d9 > 1e-9  # where the lam = 1e9 curve differs visibly
    assert big.sum() >= 10
    # s = 1/(lam-1) enters linearly: 1000x larger lam, ~1000x closer (to 10 %)
    np.testing.assert_allclose(d12[big] / d9[big], 1e-3, rtol=0.1)


def test_zero_velocity_and_small_velocity():
    assert w_ratio(0.0, 1e3, 1e9) == 1.0
    assert w_ratio(0.0, np.inf, 1e9) == 1.0
    # first order in nu (Theorem 2): w/w0 = 1 + (sqrt(Lam)-1)/sqrt(Lam) nu + O(nu^2)
    nu, Lam = 1e-8, 1e6
    slope = (np.sqrt(Lam) - 1) / np.sqrt(Lam)
    assert abs((w_ratio(nu, 1e3, Lam) - 1) / (slope * nu) - 1) < 1e-6


def test_infinite_velocity_gives_w_inf():
    for lam, Lam in [(1e3, 1e9), (2.0, 10.0), (np.inf, 1e6)]:
        top = w_inf_ratio(lam, Lam)
        assert w_ratio(np.inf, lam, Lam) == top
        np.testing.assert_allclose(w_ratio(1e40, lam, Lam), top, rtol=1e-15)
    assert w_inf_ratio(np.inf, 1e6) == 1e6
    np.testing.assert_allclose(w_inf_ratio(1e3, 1e9), 1e6 * 1e9 / (np.sqrt(1e9) + 999) ** 2, rtol=1e-15)


@pytest.mark.parametrize(("lam", "Lam"), [(1e3, 1e9), (1 + 1e-6, 1e3), (10.0, 1.5), (np.inf, 1e8), (1e12, 1e14)])
def test_monotone_increasing(lam, Lam):
    nu = np.logspace(-10, 16, 20001)
    w = w_ratio(nu, lam, Lam)
    # non-decreasing up to rounding (a few ulp of w where the curve is flat)
    assert np.all(np.diff(w) >= -8 * np.finfo(float).eps * w[1:])
    assert np.all(w >= 1) and np.all(w <= w_inf_ratio(lam, Lam) * (1 + 1e-15))


def test_log_slope_matches_a_central_difference():
    rng = np.random.default_rng(4)
    nu = 10 ** rng.uniform(-6, 10, 400)
    lam = np.where(rng.uniform(size=400) < 0.1, np.inf, 1 + 10 ** rng.uniform(-3, 6, 400))
    Lam = 10 ** rng.uniform(0.5, 12, 400)
    h = 1e-5  # step in ln(nu): truncation ~h^2 ~ 1e-10 relative, round-off ~eps/h ~ 2e-11 absolute
    fd = (np.log(w_ratio(nu * np.exp(h), lam, Lam)) - np.log(w_ratio(nu * np.exp(-h), lam, Lam))) / (2 * h)
    an = dlogw_dlognu(nu, lam, Lam)
    assert np.all(np.abs(an - fd) <= 1e-8 * np.abs(an) + 2e-10)
    assert np.all(an >= 0)
    assert dlogw_dlognu(0.0, 1e3, 1e9) == 0.0


def test_broadcasting_and_nan():
    out = w_ratio(np.array([[1.0], [np.nan]]), np.array([10.0, np.inf]), np.array([1e4, 1e6]))
    assert out.shape == (2, 2) and np.all(np.isnan(out[1])) and np.all(out[0] > 1)
    assert isinstance(w_ratio(1, 10, 100), float)
    assert w_ratio(np.array([]), 10.0, 100.0).shape == (0,)
