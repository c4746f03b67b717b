"""The scaling-limit closed form against the exact relation (Theorem 1) and high precision."""

from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest

from gvfit.model import w_ratio
from gvfit.model.scaling import g_ratio_fast, g_ratio_limit, g_ratio_slow

V1, V2 = 1.0, 100.0
# velocities where lam a^2 >> 1 for the lam used below (a = V/V1 >= 0.1)
V = np.geomspace(0.1, 1e4, 13)


def _exact_over_Gc(lam: float) -> np.ndarray:
    Lam = lam * (V2 / V1) ** 2
    V0 = V1 / np.sqrt(lam)
    return np.asarray(w_ratio(V / V0, lam, Lam)) / lam


def test_exact_relation_approaches_the_limit_like_one_over_lam():
    lim = g_ratio_limit(V, V1, V2)
    d7 = _exact_over_Gc(1e7) / lim - 1.0
    d8 = _exact_over_Gc(1e8) / lim - 1.0
    # leading correction O(1/lam): ten times closer at ten times lam (next order 1e-7 rel.)
    np.testing.assert_allclose(d7 / d8, 10.0, rtol=1e-2)
    # Richardson: with the O(1/lam) term removed what is left is O(1/(lam a^2)^2), <= 1e-6
    # relative at a = V/V1 >= 0.1 (measured 1.7e-7 there), ~1e-10 around the plateau
    extrap = (10.0 * _exact_over_Gc(1e8) - _exact_over_Gc(1e7)) / 9.0
    np.testing.assert_allclose(extrap, lim, rtol=1e-6)
    mid = (V >= 3.0) & (V <= 300.0)  # around the plateau, between the two ends
    np.testing.assert_allclose(extrap[mid], lim[mid], rtol=1e-9)


def _theorem1_mp(Vm: float, lam: mp.mpf, r: float) -> mp.mpf:
    """G/G_c from Theorem 1 at huge lam, 80 digits (roots by polyroots)."""
    with mp.workdps(80):
        s = 1 / (lam - 1)
        Lam = lam * mp.mpf(r) ** 2
        nu = mp.mpf(Vm) * mp.sqrt(lam) / V1

        def root(L):
            rts = mp.polyroots([-s * nu * L, -L, (1 + s) * nu, 1], maxsteps=400, extraprec=400, asc=True)
            return max(mp.re(x) for x in rts)

        x1, xL = root(1), root(Lam)
        sLP = s * Lam / (x1 * xL)
        num = nu * (1 + s + sLP) + x1 + xL
        den = nu * (1 + s * Lam + sLP) + Lam * x1 + xL
        return Lam * (num / den) ** 2 / lam


@pytest.mark.parametrize("Vm", [0.3, 1.0, 7.0, 60.0, 3000.0])
def test_limit_matches_theorem1_at_lam_1e40(Vm):
    ref = float(_theorem1_mp(Vm, mp.mpf(10) ** 40, V2 / V1))
    assert g_ratio_limit(Vm, V1, V2) == pytest.approx(ref, rel=1e-13)


def test_one_branch_scenes_are_the_limits_ends():
    a = np.geomspace(1e-2, 1e3, 11)
    # slow branch: V2 -> inf at fixed V1 (relative correction ~ V/V2)
    np.testing.assert_allclose(g_ratio_limit(a, 1.0, 1e12), g_ratio_slow(a, 1.0), rtol=1e-8)
    # fast branch: V1 -> 0 at fixed V2 (relative correction ~ V1/V)
    np.testing.assert_allclose(g_ratio_limit(a, 1e-14, 1.0), g_ratio_fast(a, 1.0), rtol=1e-8)
    # plateau and ends: slow -> 1, fast -> 1 at its start, limit -> r^2 at V -> inf
    assert g_ratio_slow(1e9, 1.0) == pytest.approx(1.0, rel=1e-8)
    assert g_ratio_fast(1e-9, 1.0) == pytest.approx(1.0, rel=1e-8)
    assert g_ratio_limit(1e12, 1.0, 100.0) == pytest.approx(1e4, rel=1e-6)
