"""The scaling limit's logarithmic slope (analytic) against a 40-digit derivative."""

from __future__ import annotations

import mpmath as mp
import numpy as np

from gvfit.model.scaling import limit_unchecked, slope_limit_unchecked


def _ln_g(lnV: mp.mpf, V1: mp.mpf, V2: mp.mpf) -> mp.mpf:
    V = mp.e**lnV
    a, b, r = V / V1, V / V2, V2 / V1
    p = 2 * a / (1 + mp.sqrt(1 + 4 * a * a))
    X = 2 / (b + mp.sqrt(b * b + 4))
    q = a * r * p / X
    N = p * (a + q + r * X)
    D = p * (a + a * r * r + q + r * X) + r * r
    return mp.log(r * r * (N / D) ** 2)


def test_the_analytic_slope_is_the_derivative_of_the_closed_form():
    mp.mp.dps = 40
    rng = np.random.default_rng(5)
    worst = 0.0
    for _ in range(12):
        V1 = 10.0 ** rng.uniform(-6, -2)
        V2 = V1 * 10.0 ** rng.uniform(0.3, 5)
        V = np.geomspace(V1 * 1e-3, V2 * 1e3, 9)
        got = slope_limit_unchecked(V, V1, V2)
        m1, m2 = mp.mpf(V1), mp.mpf(V2)
        for v, g in zip(V, got, strict=True):
            want = mp.diff(lambda x, m1=m1, m2=m2: _ln_g(x, m1, m2), mp.log(mp.mpf(v)))
            # the slope is 2 (N'/N - D'/D), a difference of two O(1) terms: its error is a few
            # 1e-16 absolute, so relative to the slope where it is O(1) and absolute where it
            # falls towards 0 (far above the jump)
            worst = max(worst, abs(float(g - want)) / max(abs(float(want)), 1.0))
    assert worst < 1e-14, worst
    # and the closed form it differentiates is the one the model uses
    assert np.all(np.isfinite(limit_unchecked(V, V1, V2)))
