"""The lattice's continuum limit is Theorem 1 (solved independently of gvfit.model)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import gvfit.model as m
from gvfit.simulate.continuum import continuum_eps_ratio, profile, travelling_wave

CASES = [(10.0, 1e4), (1e2, 1e6), (1e3, 1e9), (math.inf, 1e4), (math.inf, 1e9), (1.5, 3.0)]
NUS = [0.0, 1e-3, 0.5, 3.0, 100.0, 1e4, 1e6, 1e8]


@pytest.mark.parametrize(("lam", "Lam"), CASES)
def test_continuum_travelling_wave_of_the_lattice_is_theorem_1(lam: float, Lam: float) -> None:
    s = 0.0 if math.isinf(lam) else 1.0 / (lam - 1.0)
    ours = np.array([continuum_eps_ratio(nu, s, Lam) for nu in NUS])
    exact = np.asarray(m.eps_ratio(np.array(NUS), lam, Lam))
    # both are sums of positive terms from well-conditioned roots: rounding only
    # (measured max 8e-16); 1e-11 leaves room for the 3x3 matching solve at Lam = 1e9
    np.testing.assert_allclose(ours, exact, rtol=1e-11)


@pytest.mark.parametrize(("lam", "Lam"), [(10.0, 1e4), (math.inf, 1e4)])
def test_travelling_wave_meets_its_odes_and_matching_conditions(lam: float, Lam: float) -> None:
    """f = E2 solves Eq. eom-Zener-steady on both sides, with f, f', f'' continuous at the tip."""
    s = 0.0 if math.isinf(lam) else 1.0 / (lam - 1.0)
    nu, eps = 2.0, 0.03
    wave = travelling_wave(nu, s, Lam)
    dx = 1e-3
    for side, coef in ((1.0, 1.0), (-1.0, Lam)):
        chi = side * np.array([0.5, 1.0, 2.0])
        x = chi[:, None] + dx * np.arange(-2, 3)[None, :]
        f = eps + profile(x.ravel(), wave, eps)[1].reshape(x.shape)
        d1 = (f[:, 3] - f[:, 1]) / (2 * dx)
        d2 = (f[:, 3] - 2 * f[:, 2] + f[:, 1]) / dx**2
        d3 = (f[:, 4] - 2 * f[:, 3] + 2 * f[:, 1] - f[:, 0]) / (2 * dx**3)
        load = eps if side > 0 else 0.0
        res = (f[:, 2] - load) - (1 + s) * nu * d1 - coef * d2 + s * nu * coef * d3
        scale = np.abs(f[:, 2] - load) + coef * np.abs(d2)
        assert np.all(np.abs(res) <= 1e-4 * scale)  # finite differences at dx = 1e-3: O(dx^2)
    left = eps + profile(np.array([-1e-9]), wave, eps)[1]
    right = eps + profile(np.array([0.0]), wave, eps)[1]
    assert abs(left[0] - right[0]) <= 1e-9 * eps
