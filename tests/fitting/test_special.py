"""gvfit's special functions (gvfit.fitting.special) against scipy's."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import fft, special

from gvfit.fitting.special import chi2_isf, logsumexp, ndtri, next_fast_len


def test_ndtri_matches_scipy_to_a_few_ulp():
    """AS 241 is accurate to ~1e-16 relative: over the central and both tail regions
    (down to 1e-300) within 2e-15 of scipy's (Cephes) values; 0, 1 and outside [0, 1] alike."""
    p = np.concatenate(
        [
            np.linspace(0.0, 1.0, 20001),
            10.0 ** -np.arange(1.0, 300.0),
            1 - 10.0 ** -np.arange(1.0, 16.0),
            [0.075, 0.925],
        ]
    )
    got, ref = ndtri(p), special.ndtri(p)
    fin = np.isfinite(ref)
    assert np.max(np.abs(got[fin] - ref[fin]) / np.maximum(np.abs(ref[fin]), 1e-300)) < 2e-15
    np.testing.assert_array_equal(got[~fin], ref[~fin])
    assert np.isnan(ndtri(np.array([-0.1, 1.1, np.nan]))).all()
    assert ndtri(np.array([[0.5]])).shape == (1, 1)


@pytest.mark.parametrize("k", [1, 2, 3, 4, 5, 6, 7, 9, 12, 30, 2.5])
@pytest.mark.parametrize("p", [1e-12, 1e-4, 0.01, 0.5, 0.99])
def test_chi2_quantile_matches_scipy(k, p):
    """Bisection on the regularised gamma function: to 1e-13 relative (its series and
    continued fraction are accurate to ~1e-15)."""
    assert chi2_isf(p, k) == pytest.approx(special.chdtri(k, p), rel=1e-13)


def test_chi2_quantile_rejects_what_has_none():
    for p, k in ((0.0, 3), (1.0, 3), (0.5, 0)):
        with pytest.raises(ValueError, match="chi2_isf needs"):
            chi2_isf(p, k)


def test_logsumexp_matches_scipy_with_infinite_entries():
    a = np.random.default_rng(0).normal(size=(3, 4, 5)) * 300
    a[0, 0, :] = -np.inf
    a[1] = -np.inf
    for axis in (None, 0, 1, (1, 2), (0, 1)):
        np.testing.assert_allclose(logsumexp(a, axis=axis), special.logsumexp(a, axis=axis), rtol=1e-14)
    assert logsumexp(np.full(3, -np.inf)) == -np.inf


def test_next_fast_len_is_scipys_for_real_transforms():
    assert [next_fast_len(n) for n in range(1, 3000)] == [fft.next_fast_len(n, real=True) for n in range(1, 3000)]
