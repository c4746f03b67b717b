"""Analytic log-gradient of w/w0 against central differences."""

from __future__ import annotations

import numpy as np

from gvfit.model import log_gradient, w_inf_ratio, w_ratio


def _sample(n: int, seed: int):
    rng = np.random.default_rng(seed)
    nu = 10 ** rng.uniform(-6, 10, n)
    lam = 1 + 10 ** rng.uniform(-3, 8, n)
    Lam = 10 ** rng.uniform(0.5, 12, n)
    return nu, lam, Lam


def _lnw(nu, lam, Lam):
    return np.log(w_ratio(nu, lam, Lam))


def test_gradient_matches_central_differences():
    nu, lam, Lam = _sample(400, 5)
    h = 1e-5  # step in log coordinates: truncation ~h^2, round-off ~eps/h ~ 2e-11 absolute
    g = log_gradient(nu, lam, Lam)
    e = np.exp(h)
    fd_nu = (_lnw(nu * e, lam, Lam) - _lnw(nu / e, lam, Lam)) / (2 * h)
    fd_lam = (_lnw(nu, 1 + (lam - 1) * e, Lam) - _lnw(nu, 1 + (lam - 1) / e, Lam)) / (2 * h)
    Lp, Lm = Lam * e, Lam / e
    fd_Lam = (_lnw(nu, lam, Lp) - _lnw(nu, lam, Lm)) / (2 * h)
    for an, fd in ((g.d_ln_nu, fd_nu), (g.d_ln_lam_minus_1, fd_lam), (g.d_ln_Lam, fd_Lam)):
        assert np.all(np.abs(an - fd) <= 1e-7 * np.abs(an) + 1e-9)


def test_gradient_in_the_limits():
    g = log_gradient(0.0, 1e3, 1e9)
    assert g == (0.0, 0.0, 0.0)
    kv = log_gradient(np.array([1.0, 100.0]), np.inf, 1e6)
    assert np.all(kv.d_ln_lam_minus_1 == 0.0) and np.all(kv.d_ln_nu > 0)
    # nu = inf: the gradient of ln(w_inf/w0), checked by differences of w_inf_ratio
    lam, Lam, h = 1e3, 1e9, 1e-6
    gi = log_gradient(np.inf, lam, Lam)
    e = np.exp(h)
    fd_lam = (np.log(w_inf_ratio(1 + (lam - 1) * e, Lam)) - np.log(w_inf_ratio(1 + (lam - 1) / e, Lam))) / (2 * h)
    fd_Lam = (np.log(w_inf_ratio(lam, Lam * e)) - np.log(w_inf_ratio(lam, Lam / e))) / (2 * h)
    np.testing.assert_allclose([gi.d_ln_lam_minus_1, gi.d_ln_Lam], [fd_lam, fd_Lam], rtol=1e-7)
    assert gi.d_ln_nu == 0.0
