r"""The continuum (a -> 0), overdamped travelling wave of the lattice, solved independently.

Used twice: as the warm start of a lattice simulation, and as the check that the lattice
equations of :mod:`gvfit.simulate.lattice` have Theorem 1 as their continuum limit.

Units: strains in eps_c, position chi = x/x0 from the tip (chi < 0 behind it), time in
t0 = eta/E0. In the lattice equations (front rows divided by Lam, see
:mod:`gvfit.simulate.lattice`) replace the second difference by d^2/dchi^2, drop the mass and
put E_2(tau, chi) = f(chi - nu tau). Then E = f - s nu f' (Zener, s = 1/(lam - 1)) and

* front (chi >= 0): 0 = (f - eps) - (1 + s) nu f' - f'' + s nu f''',
* rear (chi < 0):   0 = f - (1 + s) nu f' - Lam f'' + s nu Lam f''',

which is Supplement Eq. eom-Zener-steady. With f(-inf) = 0, f(+inf) = eps and f, f', f''
continuous at the tip, f = eps - C0 exp(-chi/xi_1) ahead and
f = C1 exp(-chi/r1) + C2 exp(-chi/r2) behind, with xi_1 the positive root of
g_1(xi) = xi^3 + (1+s) nu xi^2 - xi - s nu and r1, r2 the negative roots of g_Lam. The
bond-breaking rule E(0) = f_c = (Lam eps - 1)/(Lam - 1) then fixes eps(nu). Here the roots come
from :func:`numpy.roots` (polished by Newton) and the three matching conditions from a 3x3
linear solve, so nothing is shared with :mod:`gvfit.model`; ``tests/simulate`` asserts that
:func:`continuum_eps_ratio` equals :func:`gvfit.model.eps_ratio` to 1e-9 relative, which is
the statement that the continuum limit of the lattice is Theorem 1. At lam = inf
(Kelvin-Voigt) the rear has one mode and only f, f' are matched (Supplement Sec. II).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gvfit._types import Array


@dataclass(frozen=True)
class TravellingWave:
    """Amplitudes of the continuum travelling wave for eps = 1 (everything scales with eps).

    Attributes
    ----------
    nu : float
        Crack velocity V/V0.
    s : float
        E0/E1 = 1/(lam - 1) (0: Kelvin-Voigt).
    Lam : float
        L/l.
    xi1 : float
        Front healing length, units of x0.
    c0 : float
        Amplitude C0 / eps of the front mode.
    rear : tuple of float
        The (negative) rear roots r_i, units of x0 (one for Kelvin-Voigt or nu = 0, else two).
    c_rear : tuple of float
        Their amplitudes C_i / eps.
    """

    nu: float
    s: float
    Lam: float
    xi1: float
    c0: float
    rear: tuple[float, ...]
    c_rear: tuple[float, ...]

    def tip_deficit(self) -> float:
        """1 - E(0)/eps, with E(0) = f(0) - s nu f'(0) at the tip (front side formula)."""
        return self.c0 * (1.0 + self.s * self.nu / self.xi1)


def _real_roots(coef: list[float]) -> Array:
    r = np.roots(coef)
    r = np.sort(r.real[np.abs(r.imag) <= 1e-9 * np.maximum(1.0, np.abs(r))])
    for _ in range(3):  # Newton polish on the full cubic
        p = np.polyval(coef, r)
        dp = np.polyval(np.polyder(coef), r)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(dp != 0, p / dp, 0.0)
        r = r - step
    return np.sort(r)


def _cubic_roots(nu: float, s: float, Lam: float) -> tuple[float, tuple[float, ...]]:
    """Positive root and the negative roots of xi^3 + (1+s) nu xi^2 - Lam xi - s nu Lam."""
    if s == 0.0 or nu == 0.0:
        d = np.sqrt(nu * nu + 4.0 * Lam)
        return 2.0 * Lam / (d + nu), (-0.5 * (d + nu),)  # no cancellation at nu >> sqrt(Lam)
    r = _real_roots([1.0, (1.0 + s) * nu, -Lam, -s * nu * Lam])
    if r.size != 3 or not (r[0] < 0 < r[2] and r[1] < 0):
        raise ArithmeticError(
            f"characteristic cubic at nu={nu!r}, s={s!r}, Lam={Lam!r} lost its sign pattern (Lemma 1): roots {r!r}"
        )
    return float(r[2]), (float(r[0]), float(r[1]))


def travelling_wave(nu: float, s: float, Lam: float) -> TravellingWave:
    """Solve the matching conditions at the tip for the continuum travelling wave at speed nu.

    Parameters
    ----------
    nu : float
        Crack velocity V/V0 >= 0, dimensionless.
    s : float
        E0/E1 = 1/(lam - 1) >= 0 (0: Kelvin-Voigt), dimensionless.
    Lam : float
        L/l > 1, dimensionless.

    Returns
    -------
    TravellingWave
        The roots and amplitudes of the wave for eps = 1.

    Raises
    ------
    ArithmeticError
        When the characteristic cubic does not have the sign pattern of Lemma 1 (one positive,
        two negative real roots) at these values.
    """
    xi1, _ = _cubic_roots(nu, s, 1.0)
    _, rear = _cubic_roots(nu, s, Lam)
    if len(rear) == 1:
        (r,) = rear
        # C1 + C0 = 1 ; -C1/r = C0/xi1
        c0 = 1.0 / (1.0 - r / xi1)
        return TravellingWave(nu, s, Lam, xi1, c0, rear, (1.0 - c0,))
    r1, r2 = rear
    a = np.array([[1.0, 1.0, 1.0], [-1.0 / r1, -1.0 / r2, -1.0 / xi1], [1.0 / r1**2, 1.0 / r2**2, 1.0 / xi1**2]])
    c1, c2, c0 = np.linalg.solve(a, np.array([1.0, 0.0, 0.0]))
    return TravellingWave(nu, s, Lam, xi1, float(c0), rear, (float(c1), float(c2)))


def continuum_eps_ratio(nu: float, s: float, Lam: float) -> float:
    """eps/eps_c at which the continuum travelling wave at speed nu meets E(0) = f_c.

    E(0) = (1 - d) eps with d = :meth:`TravellingWave.tip_deficit`, and
    f_c = (Lam eps - 1)/(Lam - 1), so eps = 1 / (1 + (Lam - 1) d) (written with d, not 1 - d,
    so that nothing cancels when the tip strain is close to eps). Dimensionless.

    Parameters
    ----------
    nu : float
        Crack velocity V/V0 >= 0, dimensionless.
    s : float
        E0/E1 = 1/(lam - 1) >= 0 (0: Kelvin-Voigt), dimensionless.
    Lam : float
        L/l > 1, dimensionless.

    Returns
    -------
    float
        eps/eps_c, dimensionless.
    """
    d = travelling_wave(nu, s, Lam).tip_deficit()
    return 1.0 / (1.0 + (Lam - 1.0) * d)


def profile(chi: Array, wave: TravellingWave, eps: float) -> tuple[Array, Array, Array]:
    """E - eps, E_2 - eps and dE/dtau of the travelling wave at positions chi.

    Deviations from the applied strain eps (computed without cancellation ahead of the tip,
    where they are O(eps/Lam)); strains in eps_c, rate in eps_c / t0. dE/dtau = -nu dE/dchi.

    Parameters
    ----------
    chi : array_like
        Positions x/x0 from the tip (< 0 behind it).
    wave : TravellingWave
        The wave (:func:`travelling_wave`).
    eps : float
        Applied strain, units of eps_c.

    Returns
    -------
    E : ndarray
        E - eps at ``chi``, eps_c.
    E2 : ndarray
        E_2 - eps at ``chi``, eps_c.
    dE_dtau : ndarray
        dE/dtau at ``chi``, eps_c/t0 (t0 = eta/E0).
    """
    chi = np.asarray(chi, dtype=float)
    front = chi >= 0
    cf = np.where(front, chi, 0.0)
    cr = np.where(front, 0.0, chi)
    nu, s = wave.nu, wave.s
    ef = np.exp(-cf / wave.xi1)
    f = np.where(front, -wave.c0 * ef, -1.0)  # f/eps - 1
    df = np.where(front, wave.c0 / wave.xi1 * ef, 0.0)
    d2f = np.where(front, -wave.c0 / wave.xi1**2 * ef, 0.0)
    for r, c in zip(wave.rear, wave.c_rear, strict=True):
        er = np.exp(-cr / r)
        f = f + np.where(front, 0.0, c * er)
        df = df + np.where(front, 0.0, -c / r * er)
        d2f = d2f + np.where(front, 0.0, c / r**2 * er)
    E = f - s * nu * df
    dE_dchi = df - s * nu * d2f
    return eps * E, eps * f, -nu * eps * dE_dchi
