"""Roots of the characteristic cubic: accuracy, algebraic contracts, and where methods fail."""

from __future__ import annotations

import numpy as np
import pytest

from gvfit.errors import ModelDomainError
from gvfit.model import ROOT_METHODS, roots, xi

# Closed-form accuracy target of the issue: 1e-13 relative against the 60-digit reference.
RTOL = 1e-13


def test_stable_positive_root_matches_mpmath_everywhere(reference):
    got = xi(reference["nu"], reference["lam"], reference["Lam"])
    err = np.abs(got / reference["xi_pos"] - 1)
    assert err.max() <= RTOL, err.max()


def test_stable_xi1_is_xi_at_Lam_one(reference):
    got = xi(reference["nu"], reference["lam"], 1.0)
    assert np.abs(got / reference["xi1"] - 1).max() <= RTOL


def test_negative_roots_match_mpmath(reference):
    r = roots(reference["nu"], reference["lam"], reference["Lam"])
    for name in ("neg1", "neg2"):
        ref = reference[f"xi_{name}"]
        got = getattr(r, name)
        zero = ref == 0.0  # nu = 0 or Kelvin-Voigt: an exact zero root
        assert np.all(got[zero] == 0.0)
        err = np.abs(got[~zero] / ref[~zero] - 1)
        assert err.max() <= RTOL, (name, err.max())


@pytest.mark.parametrize("method", ["stable", "trig", "cardano"])
def test_roots_satisfy_cubic_and_vieta(method):
    rng = np.random.default_rng(1)
    # a domain where all methods are accurate to ~1e-12 (see the pinned failures below)
    nu = 10 ** rng.uniform(-3, 3, 500)
    lam = 10 ** rng.uniform(0.5, 4, 500)
    Lam = 10 ** rng.uniform(0, 8, 500)
    s = 1 / (lam - 1)
    r = roots(nu, lam, Lam, method=method)
    a, c, d = (1 + s) * nu, -Lam, -s * nu * Lam
    for x in r:
        resid = x**3 + a * x**2 + c * x + d
        scale = np.abs(x) ** 3 + a * x**2 + np.abs(c * x) + np.abs(d)
        # closed forms lose ~eps a^2 with a = (1+s) nu/sqrt(Lam) <= 1.6e3 here
        tol = 1e-15 if method == "stable" else 1e-8
        assert np.all(np.abs(resid) <= tol * scale)
    assert np.all((r.neg1 < r.neg2) & (r.neg2 < 0) & (r.pos > 0))  # Lemma 1
    # Vieta: sum = -(1+s) nu, pairwise = -Lam, product = s nu Lam
    # (mixed signs: each identity is checked relative to the sum of its terms' magnitudes)
    tol = 1e-14 if method == "stable" else 1e-8
    n1, n2, p = r
    assert np.all(np.abs(n1 + n2 + p + a) <= tol * (np.abs(n1) + np.abs(n2) + p + a))
    pair = n1 * n2 + n1 * p + n2 * p
    assert np.all(np.abs(pair - c) <= tol * (n1 * n2 + np.abs(n1 * p) + np.abs(n2 * p) + Lam))
    np.testing.assert_allclose(n1 * n2 * p, -d, rtol=tol)


def test_lemma1_bracket_holds():
    rng = np.random.default_rng(2)
    nu = 10 ** rng.uniform(-10, 16, 2000)
    lam = 1 + 10 ** rng.uniform(-6, 12, 2000)
    Lam = 10 ** rng.uniform(0, 14, 2000)
    x = xi(nu, lam, Lam)
    assert np.all(x <= np.sqrt(Lam)) and np.all(x >= np.sqrt(Lam / lam) * (1 - 1e-15))


def test_zero_velocity_and_infinite_velocity_limits():
    assert xi(0.0, 1e3, 1e9) == np.sqrt(1e9)
    np.testing.assert_allclose(xi(np.inf, 1e3, 1e9), np.sqrt(1e9 / 1e3), rtol=1e-15)
    assert xi(np.inf, np.inf, 1e4) == 0.0


def test_kelvin_voigt_roots_are_the_quadratic_ones():
    nu = np.logspace(-5, 10, 40)
    Lam = 1e6
    r = roots(nu, np.inf, Lam)
    d = np.sqrt(nu**2 + 4 * Lam)
    # (sqrt(nu^2 + 4 Lam) - nu)/2 written without cancellation
    np.testing.assert_allclose(r.pos, 2 * Lam / (d + nu), rtol=4e-16)
    np.testing.assert_allclose(r.neg1, -(d + nu) / 2, rtol=4e-16)
    assert np.all(r.neg2 == 0.0)


def test_numpy_method_agrees_with_stable_where_well_conditioned():
    nu = np.logspace(-2, 4, 25)
    a = xi(nu, 1e3, 1e6, method="numpy")
    b = xi(nu, 1e3, 1e6)
    np.testing.assert_allclose(a, b, rtol=1e-10)


# -- pinned weaknesses of the closed forms (stability map, issue 6) -----------------------


def test_paper_cardano_form_loses_digits_for_fast_cracks(reference):
    """Supplement Eq. thm:xiLambda as printed cancels when nu >> sqrt(Lam) and as lam -> 1.

    Measured (this test's inputs): ~2e-8 at lam = 1+1e-6, Lam = 1e3, nu = 1e4; ~5e-3 in
    the Kelvin-Voigt limit at Lam = 1e6, nu = 1e10; ~2 (no digit right) at lam = 1+1e-6,
    nu = 1e12. The stable default stays at the rounding level at the same points.
    """
    from gvfit.bench.reference import cubic_roots

    cases = [((1e4, 1 + 1e-6, 1e3), 1e-9), ((1e10, np.inf, 1e6), 1e-4), ((1e12, 1 + 1e-6, 1e3), 0.5)]
    for (nu, lam, Lam), at_least in cases:
        exact = float(cubic_roots(nu, lam, Lam)[2])
        with np.errstate(all="ignore"):
            bad = abs(xi(nu, lam, Lam, method="cardano") / exact - 1)
        good = abs(xi(nu, lam, Lam) / exact - 1)
        assert bad >= at_least, (nu, lam, Lam, bad)
        assert good <= 4.5e-16, (nu, lam, Lam, good)


def test_trig_form_fails_where_the_shift_cancels(reference):
    """The trigonometric form's -a/3 shift cancels at a = (1+s) nu/sqrt(Lam) >> 1: error
    ~ eps a^2 (measured 1e-3 at lam=1e3, Lam=1e9, nu=1e10; no digit right by nu=1e12)."""
    with np.errstate(all="ignore"):
        got = xi(reference["nu"], reference["lam"], reference["Lam"], method="trig")
    a = reference["nu"] / np.sqrt(reference["Lam"]) * (1 + 1 / (reference["lam"] - 1))
    err = np.abs(got / reference["xi_pos"] - 1)
    assert np.all(err[a < 1e-2] <= 1e-13)
    assert np.nanmax(err[a > 1e6]) > 1e-3


# -- interface ---------------------------------------------------------------------------


def test_method_is_matched_exactly():
    with pytest.raises(ValueError, match="method must be one of"):
        xi(1.0, 10.0, 10.0, method="Stable")  # type: ignore[arg-type]
    assert set(ROOT_METHODS) == {"stable", "cardano", "trig", "numpy"}


@pytest.mark.parametrize(
    ("args", "match"),
    [
        ((-1.0, 10.0, 10.0), "nu = V/V0 must be >= 0"),
        ((1.0, 1.0, 10.0), r"lam = E_inf/E0 must be > 1"),
        ((1.0, 0.5, 10.0), r"lam = E_inf/E0 must be > 1"),
        ((1.0, 10.0, 0.99), r"Lam = L/l must be finite and >= 1"),
        ((1.0, 10.0, np.inf), r"Lam = L/l must be finite and >= 1"),
    ],
)
def test_domain_errors_name_the_rule(args, match):
    with pytest.raises(ModelDomainError, match=match):
        xi(*args)


def test_broadcasting_dtype_and_nan():
    nu = np.array([[0.1], [1.0], [np.nan]])
    out = xi(nu, np.array([10.0, 100.0]), 1e4)
    assert out.shape == (3, 2) and out.dtype == np.float64
    assert np.all(np.isnan(out[2])) and np.all(np.isfinite(out[:2]))
    assert isinstance(xi(1.0, 10.0, 10.0), float)  # 0-d in, numpy scalar out
    np.testing.assert_array_equal(xi(np.float32(1.0), 10, 100), xi(1.0, 10.0, 100.0))
    with pytest.raises(TypeError, match="must be real"):
        xi(1.0 + 1j, 10.0, 10.0)
