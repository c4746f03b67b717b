"""Physical <-> scaled parameters: both directions, the toughness principle, errors."""

from __future__ import annotations

import numpy as np
import pytest

from gvfit.errors import ModelDomainError
from gvfit.model import (
    PhysicalParameters,
    physical_from_scaled,
    scaled_from_physical,
    transition_energy_density,
)

SBR = PhysicalParameters(E0=1.0e6, E_inf=1.0e9, eta=2.0e4, l=1.0e-8, eps_c=3.0, mu=5.0e5, L=0.01)


def test_scaled_from_physical_formulas():
    p = scaled_from_physical(SBR)
    Lam = 0.01 / 1e-8
    assert p.Lam == pytest.approx(Lam, rel=1e-15) and p.lam == 1e3
    assert p.w0 == pytest.approx(1e6 * 9 / (2 * Lam), rel=1e-15)
    assert p.G0 == pytest.approx(p.w0 * 0.01, rel=1e-15)
    assert p.t0 == pytest.approx(2e4 / 1e6, rel=1e-15)
    V0 = 1e-8 / 2e4 * np.sqrt(0.5 * (1 - 1 / Lam) * 1e6 * 5e5)  # main-text V0
    assert p.V0 == pytest.approx(V0, rel=1e-15)
    assert p.x0 / p.t0 == pytest.approx(p.V0, rel=1e-15)
    # w_c = lam w0 = l E_inf eps_c^2 / (2 L): main-text Eq. TransitionEnergy
    assert p.w_c == pytest.approx(transition_energy_density(1e9, 3.0, 1e-8, 0.01), rel=1e-15)
    assert p.G_c == pytest.approx(p.w_c * 0.01, rel=1e-15)


@pytest.mark.parametrize("anchor", ["E0", "E_inf", "eps_c"])
@pytest.mark.parametrize("visc", ["mu", "eta"])
def test_round_trip_with_one_anchor_each(anchor, visc):
    p = scaled_from_physical(SBR)
    back = physical_from_scaled(
        p.G0, p.V0, p.lam, p.Lam, SBR.L, **{anchor: getattr(SBR, anchor), visc: getattr(SBR, visc)}
    )
    for name in ("E0", "E_inf", "eta", "l", "eps_c", "mu", "L"):
        assert getattr(back, name) == pytest.approx(getattr(SBR, name), rel=1e-13), name


def test_without_anchors_only_l_is_known():
    p = scaled_from_physical(SBR)
    back = physical_from_scaled(p.G0, p.V0, p.lam, p.Lam, SBR.L)
    assert back.l == pytest.approx(1e-8, rel=1e-15)
    assert back.E0 is None and back.eps_c is None and back.eta is None and back.mu is None


def test_arrays_broadcast_for_posterior_samples():
    G0 = np.array([0.04, 0.05])
    back = physical_from_scaled(G0, 1e-6, 1e3, 1e6, 0.01, E0=1e6)
    assert back.eps_c.shape == (2,)
    np.testing.assert_allclose(back.eps_c, np.sqrt(2 * 1e6 * G0 / 0.01 / 1e6), rtol=1e-15)


def test_overdetermined_or_invalid_inputs():
    with pytest.raises(ModelDomainError, match="at most one of E0, E_inf, eps_c"):
        physical_from_scaled(0.04, 1e-6, 1e3, 1e6, 0.01, E0=1e6, E_inf=1e9)
    with pytest.raises(ModelDomainError, match="at most one of mu, eta"):
        physical_from_scaled(0.04, 1e-6, 1e3, 1e6, 0.01, mu=1e6, eta=1.0)
    with pytest.raises(ModelDomainError, match="G0 must be > 0"):
        physical_from_scaled(-1.0, 1e-6, 1e3, 1e6, 0.01)
    with pytest.raises(ModelDomainError, match="lam = E_inf/E0 > 1"):
        scaled_from_physical(PhysicalParameters(E0=1e6, E_inf=1e5, eta=1.0, l=1e-8, eps_c=1.0, mu=1e6, L=0.01))
    with pytest.raises(ModelDomainError, match="missing"):
        scaled_from_physical(PhysicalParameters(E0=1e6))
