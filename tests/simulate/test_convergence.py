"""nu_sim -> nu_exact as a -> 0 (overdamped), at a measured order: a check of Theorem 1 itself.

The discrepancy is measured in ln w at the simulated speed, delta(a) = ln(w_exact(nu_sim)/w):
on the plateaus of the curve (near w0, w_c, w_inf) nu is ill-conditioned in w and its error is
amplified by dln nu/dln w, while delta stays the size of the lattice effect. With three
spacings a, a/2, a/4 the test asserts that |delta| halves-ish each time (observed order
p = log2(delta(a)/delta(a/2)) between 0.8 and 1.9: first order for Zener, ~1.2-1.5 for
Kelvin-Voigt at these spacings) and that Richardson extrapolation to a = 0 lands within
0.3 |delta(a/4)| of zero. If the exact relation were off by eta in ln w, delta would tend to
-eta instead: the order estimate would fall towards 0 and the extrapolation would miss zero,
which the last test demonstrates with a relation whose rear decay has the wrong sign.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import gvfit.model as m
from gvfit.model.roots import roots
from gvfit.simulate import simulate

SPACINGS = (0.05, 0.025, 0.0125)
CASES = [(10.0, 1e4), (1e2, 1e6), (1e3, 1e9), (math.inf, 1e4)]
# w/w0 = (w_inf/w0)^q: q = 0.05 just above w0, q = 0.97 near w_inf (0.66 w_inf at lam = 1e3)
POINTS = [(lam, Lam, q) for lam, Lam in CASES for q in (0.05, 0.97)]

_cache: dict[tuple[float, float, float], tuple[float, np.ndarray]] = {}


def _simulated(lam: float, Lam: float, q: float) -> tuple[float, np.ndarray]:
    key = (lam, Lam, q)
    if key not in _cache:
        w = math.exp(q * math.log(float(m.w_inf_ratio(lam, Lam))))
        nus = []
        for a in SPACINGS:
            res = simulate(lam, Lam, w, a)
            assert res.status == "steady", res
            nus.append(res.nu)
        _cache[key] = (w, np.array(nus))
    return _cache[key]


def _order_and_extrapolation(delta: np.ndarray) -> tuple[float, float, float]:
    p1 = math.log2(delta[0] / delta[1])
    p2 = math.log2(delta[1] / delta[2])
    extrapolated = delta[2] + (delta[2] - delta[1]) / (2.0**p2 - 1.0)
    return p1, p2, extrapolated


@pytest.mark.parametrize(("lam", "Lam", "q"), POINTS)
def test_lattice_converges_to_the_exact_relation_at_first_order(lam: float, Lam: float, q: float) -> None:
    w, nus = _simulated(lam, Lam, q)
    delta = np.log(np.asarray(m.w_ratio(nus, lam, Lam)) / w)
    assert np.all(np.abs(np.diff(np.abs(delta))) > 0) and np.all(np.diff(np.abs(delta)) < 0), delta
    assert np.all(np.sign(delta) == np.sign(delta[0])), delta
    p1, p2, extrapolated = _order_and_extrapolation(delta)
    assert 0.8 <= p2 <= 1.9, (p1, p2, delta)
    assert abs(extrapolated) <= 0.3 * abs(delta[2]), (extrapolated, delta)
    # the speed itself converges too (its error is the ln-w error times dln nu/dln w)
    nu_exact = float(m.nu_of_w(w, lam, Lam))
    assert abs(nus[2] / nu_exact - 1) < abs(nus[0] / nu_exact - 1)


def _wrong_sign_w_ratio(nu: np.ndarray, lam: float, Lam: float) -> np.ndarray:
    """Theorem 1 with the rear healing length taken from the wrong (negative) root's magnitude."""
    s = 1.0 / (lam - 1.0)
    xi1 = np.asarray(roots(nu, lam, 1.0).pos)
    xiL = np.abs(np.asarray(roots(nu, lam, Lam).neg2))
    sLP = s * Lam / (xi1 * xiL)
    e = (nu * (1 + s + sLP) + xi1 + xiL) / (nu * (1 + s * Lam + sLP) + Lam * xi1 + xiL)
    return Lam * e * e


def test_a_relation_with_a_wrong_sign_in_the_rear_solution_fails_the_convergence_check() -> None:
    lam, Lam, q = 10.0, 1e4, 0.05
    w, nus = _simulated(lam, Lam, q)
    delta = np.log(_wrong_sign_w_ratio(nus, lam, Lam) / w)
    p1, p2, extrapolated = _order_and_extrapolation(delta)
    passes = (0.8 <= p2 <= 1.9) and abs(extrapolated) <= 0.3 * abs(delta[2])
    assert not passes, (p2, extrapolated, delta)
