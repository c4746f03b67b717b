r"""Time-temperature shift factors and the Zener element's dynamic modulus (pure numpy).

Shift factors a_T (dimensionless; every relaxation time scales as t(T) = a_T t(Tref), so a
velocity scale as V0(T) = V0(Tref)/a_T):

=============  ==========================================================  ==================
WLF            log10 a_T = -C1 (T - Tref) / (C2 + T - Tref)                C1 [1], C2 [K]
Arrhenius      log10 a_T = Ea / (R ln 10) (1/T - 1/Tref)                   Ea [J/mol]
=============  ==========================================================  ==================

(Williams, Landel & Ferry 1955; Ferry, *Viscoelastic Properties of Polymers*, ch. 11.) Both
vanish at T = Tref and decrease with T (C1, C2, Ea > 0). WLF is singular at
T = Tref - C2: temperatures at or below it are outside its domain and raise.

The Zener element (main text, Eq. stress-strain and Fig. 3b): a spring E0 in parallel with a
Maxwell arm (spring E1, dashpot eta), E_inf = E0 + E1,

.. math::  E^*(\omega) = E_0 \frac{1 + i\omega t_{slow}}{1 + i\omega t_{fast}},\quad
           t_{fast} = \eta/E_1,\quad t_{slow} = \eta/E_0 + \eta/E_1 .

The main text writes t_fast ~ eta/E_inf and t_slow ~ eta/E0 (lam >> 1); the exact definitions
above give t_slow/t_fast = 1 + E1/E0 = lam *exactly*, so E*(inf) = E_inf for every lam, and
t0 = eta/E0 = t_slow - t_fast = (lam - 1) t_fast. Hence, with V0 = x0/t0 (Supplement, def:V0),

.. math::  V_0 = \frac{x_0}{(\lambda - 1)\, t_{fast}},\quad
           x_0 = l\sqrt{(1 - 1/\Lambda)\,\mu/(2E_0)} .

Verified in ``tests/joint/test_shift.py``: E* against the time-domain ODE integrated
numerically under a sinusoidal strain, the limits E*(0) = E0 and E*(inf) = lam E0, the
tan-delta peak at omega t_fast = 1/sqrt(lam), and the shift factors against their closed
forms and the identity a_T(Tref) = 1.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gvfit._types import Array
from gvfit.errors import ModelDomainError

GAS_CONSTANT = 8.314462618
"""Molar gas constant R, J/(mol K) (CODATA 2018, exact)."""


def _arr(x: ArrayLike) -> Array:
    return np.asarray(x, dtype=float)


def log10_shift_wlf(T: ArrayLike, Tref: ArrayLike, C1: ArrayLike, C2: ArrayLike) -> Array:  # noqa: N803
    """WLF shift factor, log10 a_T (dimensionless).

    Parameters
    ----------
    T, Tref : array_like
        Temperature and reference temperature, K (differences only enter).
    C1 : array_like
        Dimensionless WLF constant (about 17.4 for the "universal" values at Tg).
    C2 : array_like
        WLF constant, K (about 51.6 K at Tg).

    Returns
    -------
    numpy.ndarray
        log10 a_T, dimensionless, broadcast shape of the inputs (0 at T = Tref, > 0 below it).

    Raises
    ------
    ModelDomainError
        Where C2 + T - Tref <= 0 (the WLF form diverges there).
    """
    dT = _arr(T) - _arr(Tref)
    den = _arr(C2) + dT
    if np.any(~(den > 0)):
        raise ModelDomainError(f"WLF needs C2 + T - Tref > 0 (T - Tref = {dT!r} K, C2 = {C2!r} K)")
    return -_arr(C1) * dT / den


def log10_shift_arrhenius(T: ArrayLike, Tref: ArrayLike, Ea: ArrayLike) -> Array:  # noqa: N803
    """Arrhenius shift factor, log10 a_T = Ea/(R ln 10) (1/T - 1/Tref) (dimensionless).

    Parameters
    ----------
    T, Tref : array_like
        Absolute temperatures, K, > 0.
    Ea : array_like
        Activation energy, J/mol.

    Returns
    -------
    numpy.ndarray
        log10 a_T, dimensionless, broadcast shape of the inputs (0 at T = Tref).

    Raises
    ------
    ModelDomainError
        Where T or Tref is not > 0 K.
    """
    T, Tref = _arr(T), _arr(Tref)
    if np.any(~(T > 0)) or np.any(~(Tref > 0)):
        raise ModelDomainError(f"absolute temperatures must be > 0 K (T = {T!r}, Tref = {Tref!r})")
    return _arr(Ea) / (GAS_CONSTANT * np.log(10.0)) * (1.0 / T - 1.0 / Tref)


def zener_modulus(omega: ArrayLike, E0: ArrayLike, lam: ArrayLike, t_fast: ArrayLike) -> NDArray[np.complex128]:  # noqa: N803
    r"""Complex dynamic modulus E*(omega) = E0 (1 + i omega lam t_fast)/(1 + i omega t_fast), Pa.

    Parameters
    ----------
    omega : array_like
        Angular frequency, rad/s (2 pi times the frequency in Hz), >= 0.
    E0 : array_like
        Rubbery (relaxed) modulus, Pa, > 0.
    lam : array_like
        E_inf/E0 = t_slow/t_fast, > 1.
    t_fast : array_like
        eta/E1, s, > 0 (the glassy relaxation time).

    Returns
    -------
    numpy.ndarray of complex
        E*, Pa, broadcast shape of the inputs.

    Notes
    -----
    Real part (storage) E0 (1 + lam y^2)/(1 + y^2), imaginary part (loss)
    E0 (lam - 1) y/(1 + y^2), y = omega t_fast; both are written so in
    :func:`zener_storage_loss` without complex arithmetic.
    """
    om, E0a, la, tf = _arr(omega), _arr(E0), _arr(lam), _arr(t_fast)
    return E0a * (1.0 + 1j * om * la * tf) / (1.0 + 1j * om * tf)


def zener_storage_loss(omega: ArrayLike, E0: ArrayLike, lam: ArrayLike, t_fast: ArrayLike) -> tuple[Array, Array]:  # noqa: N803
    """(E', E'') of the Zener element, Pa: the real and imaginary parts of :func:`zener_modulus`.

    Both are sums of positive terms (no cancellation) for lam > 1, so ln E' and ln E'' are
    accurate to ~1e-15 relative over any range of omega.

    Parameters
    ----------
    omega : array_like
        Angular frequency, rad/s, >= 0.
    E0 : array_like
        Rubbery (relaxed) modulus, Pa, > 0.
    lam : array_like
        E_inf/E0 = t_slow/t_fast, dimensionless, > 1.
    t_fast : array_like
        Glassy relaxation time eta/E1, s, > 0.

    Returns
    -------
    storage : numpy.ndarray
        E', Pa, broadcast shape of the inputs.
    loss : numpy.ndarray
        E'', Pa, broadcast shape of the inputs.
    """
    y = _arr(omega) * _arr(t_fast)
    la, E0a = _arr(lam), _arr(E0)
    den = 1.0 + y * y
    return E0a * (1.0 + la * y * y) / den, E0a * (la - 1.0) * y / den


def zener_times(E0: ArrayLike, E_inf: ArrayLike, eta: ArrayLike) -> tuple[Array, Array]:  # noqa: N803
    """(t_fast, t_slow) = (eta/E1, eta/E0 + eta/E1), s, from E0, E_inf = E0 + E1 [Pa], eta [Pa s].

    Parameters
    ----------
    E0 : array_like
        Rubbery (relaxed) modulus, Pa, > 0.
    E_inf : array_like
        Glassy (unrelaxed) modulus E0 + E1, Pa, > E0.
    eta : array_like
        Dashpot viscosity, Pa s, > 0.

    Returns
    -------
    t_fast : numpy.ndarray
        eta/E1, s.
    t_slow : numpy.ndarray
        eta/E0 + eta/E1 = lam t_fast, s.

    Raises
    ------
    ModelDomainError
        If any ``E_inf`` does not exceed ``E0``.
    """
    E0a, Ei, et = _arr(E0), _arr(E_inf), _arr(eta)
    if np.any(~(Ei > E0a)):
        raise ModelDomainError(f"E_inf {E_inf!r} must exceed E0 {E0!r}")
    E1 = Ei - E0a
    return et / E1, et / E0a + et / E1


def velocity_scale(x0: ArrayLike, lam: ArrayLike, t_fast: ArrayLike) -> Array:
    """V0 = x0 / ((lam - 1) t_fast), m/s: the crack model's velocity scale from the Zener times.

    ``x0`` in m (= l sqrt((1 - 1/Lam) mu/(2 E0)), see :mod:`gvfit.model.physical`).

    Parameters
    ----------
    x0 : array_like
        Length scale of the crack-tip lattice model, m, > 0.
    lam : array_like
        E_inf/E0, dimensionless, > 1.
    t_fast : array_like
        Glassy relaxation time eta/E1, s, > 0.

    Returns
    -------
    numpy.ndarray
        V0, m/s, broadcast shape of the inputs.
    """
    return _arr(x0) / ((_arr(lam) - 1.0) * _arr(t_fast))
