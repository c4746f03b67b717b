"""The Zener element's E*(omega) and the shift factors against independent references."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from gvfit.errors import ModelDomainError
from gvfit.model.shift import (
    GAS_CONSTANT,
    log10_shift_arrhenius,
    log10_shift_wlf,
    velocity_scale,
    zener_modulus,
    zener_storage_loss,
    zener_times,
)


@pytest.mark.parametrize("omega_tf", [0.03, 1.0 / np.sqrt(50.0), 2.0])
def test_modulus_matches_the_time_domain_stress_strain_ode(omega_tf: float) -> None:
    # (1 + t_fast d/dt) sigma = (1 + t_slow d/dt) E0 eps with eps = sin(omega t): after the
    # transient (t >> t_fast) sigma = E' sin + E'' cos.
    E0, lam, tf = 2.0e6, 50.0, 1.0e-3
    ts = lam * tf
    om = omega_tf / tf

    def rhs(t: float, s: np.ndarray) -> np.ndarray:
        return (E0 * np.sin(om * t) + E0 * ts * om * np.cos(om * t) - s) / tf

    t_end = 40 * tf + 6 * np.pi / om
    t = np.linspace(t_end - 4 * np.pi / om, t_end, 801)
    sol = solve_ivp(rhs, (0, t_end), [0.0], t_eval=t, rtol=1e-11, atol=1e-6, method="LSODA")
    A = np.stack([np.sin(om * t), np.cos(om * t)], axis=1)
    (Es, El), *_ = np.linalg.lstsq(A, sol.y[0], rcond=None)
    E = zener_modulus(om, E0, lam, tf)
    assert Es == pytest.approx(E.real, rel=1e-6)
    assert El == pytest.approx(E.imag, rel=1e-6)


def test_limits_and_loss_peak() -> None:
    E0, lam, tf = 1e6, 1000.0, 1e-6
    lo, hi = zener_modulus(np.array([1e-12, 1e18]), E0, lam, tf)
    assert lo.real == pytest.approx(E0, rel=1e-12)
    assert hi.real == pytest.approx(lam * E0, rel=1e-12)
    y = np.geomspace(1e-4, 1e2, 200001)
    Es, El = zener_storage_loss(y / tf, E0, lam, tf)
    peak = y[np.argmax(El / Es)]
    assert peak == pytest.approx(1 / np.sqrt(lam), rel=1e-4)  # grid step 7e-5 in ln y
    E = zener_modulus(y / tf, E0, lam, tf)
    np.testing.assert_allclose(Es, E.real, rtol=1e-13)
    np.testing.assert_allclose(El, E.imag, rtol=1e-13)


def test_times_ratio_is_lam_exactly_and_velocity_scale() -> None:
    E0, Einf, eta = 1e6, 7.5e8, 3.0
    tf, ts = zener_times(E0, Einf, eta)
    assert ts / tf == pytest.approx(Einf / E0, rel=1e-14)
    assert ts - tf == pytest.approx(eta / E0, rel=1e-13)  # t0 = eta/E0
    x0 = 2e-9
    assert velocity_scale(x0, Einf / E0, tf) == pytest.approx(x0 / (eta / E0), rel=1e-13)
    with pytest.raises(ModelDomainError, match="must exceed E0"):
        zener_times(E0, E0, eta)


def test_wlf_and_arrhenius_closed_forms() -> None:
    assert log10_shift_wlf(296.15, 296.15, 8.86, 101.6) == 0.0
    assert log10_shift_wlf(353.15, 296.15, 8.86, 101.6) == pytest.approx(-8.86 * 57 / 158.6, rel=1e-14)
    assert log10_shift_wlf(253.15, 296.15, 8.86, 101.6) > 0  # colder: slower
    with pytest.raises(ModelDomainError, match="C2 \\+ T - Tref > 0"):
        log10_shift_wlf(190.0, 296.15, 8.86, 101.6)
    Ea = 80e3
    got = log10_shift_arrhenius(350.0, 300.0, Ea)
    assert got == pytest.approx(Ea / GAS_CONSTANT * (1 / 350 - 1 / 300) / np.log(10), rel=1e-14)
    assert got < 0
    with pytest.raises(ModelDomainError, match="> 0 K"):
        log10_shift_arrhenius(-1.0, 300.0, Ea)
