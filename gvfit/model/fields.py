r"""Strain and stress fields around the moving crack tip, and the regime maps Psi_soft/Psi_hard.

Units: strains in units of eps_c, stresses in units of E0 eps_c, time in t0 = eta/E0, and
position chi = x/x0 measured from the tip (chi > 0 ahead of it, chi < 0 behind it, on the
crack side). Every rate is d/dtau at a fixed material point; in the travelling wave
d/dtau = -nu d/dchi.

The fields follow from the travelling-wave solution of the Supplement's Theorem 1 proof
for the dashpot strain f = E_2 (Eqs. eom-Zener-steady, bc-Zener-steady), with
E = f - s nu f' (Eq. EE2dotE2), sigma = E + dE_2/dtau (the Zener element, Eq.
stress-strain) and, for a short element, the geometric constraint
L eps = (L - l) E + l E^(l) (Eq. epsilonepsilonepsilon) applied to total and dashpot
strains alike:

* front (chi >= 0): f = eps - C0 exp(-chi/xi_1) with C0 (1 + s nu/xi_1) = (eps_c - eps)/(Lam - 1);
* rear (chi < 0): f = C0 sum_i D_i exp(-chi/xi_{Lam,i}), i = 1, 2, over the negative roots.

Psi_soft = E / (t_slow dE/dt) = ((lam-1)/lam) E/|dE/dtau| and
Psi_hard = t_fast dsigma/dt / sigma = |dsigma/dtau| / ((lam-1) sigma) (main text, above
Fig. 5), taken as magnitudes as the paper's Eq. Psi-LongRear does. Psi_soft >> 1: soft
(rubbery) elastic; Psi_hard >> 1: hard (glassy) elastic; both <~ 1: viscoelastic.

Verified in ``tests/model/test_fields.py``: the Psi computed from these fields equals the
paper's closed forms Eq. Psi-Short and Eq. Psi-LongFront (as printed, no typo found) and the
definitions Eq. Psi-LongRear with Eq. solutions-long-rear; the rear and front fields match
in value and slope at the tip; each side satisfies its ODE; far behind the tip (chi = -1e4)
Psi keeps its finite limit (60-digit mpmath values, ``scripts/make_science_cases.py``).

The Kelvin-Voigt limit (lam = inf) is the same code with s = 0 (see :func:`_long_rear` for
a sign typo in the Supplement's Sec. II text about its rear field).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

import numpy as np
from numpy.typing import ArrayLike

from gvfit.errors import ModelDomainError
from gvfit.model._domain import Array, as_float, check_Lam, check_lam, check_nu, s_of_lam
from gvfit.model.relation import eps_ratio
from gvfit.model.roots import roots

_Four = tuple[Array, Array, Array, Array]  # strain, strain rate, stress, stress rate
_Two = tuple[Array, Array]  # Psi_soft, Psi_hard


@dataclass(frozen=True)
class ElementField:
    """Strain, stress, their rates and the regime parameters of one kind of element.

    Arrays share the broadcast shape of (chi, nu, lam, Lam). Where the element does not
    exist (short elements behind the tip, chi < 0) every field is NaN.

    Attributes
    ----------
    strain : Array
        Strain eps/eps_c of the element (units of eps_c).
    strain_rate : Array
        d(strain)/dtau at a fixed material point (units of eps_c/t0).
    stress : Array
        Stress sigma/(E0 eps_c) (units of E0 eps_c).
    stress_rate : Array
        d(stress)/dtau at a fixed material point (units of E0 eps_c/t0).
    psi_soft : Array
        Psi_soft = ((lam-1)/lam) E/abs(dE/dtau), dimensionless; >> 1 where the element is soft (rubbery) elastic.
    psi_hard : Array
        Psi_hard = abs(dsigma/dtau)/((lam-1) sigma), dimensionless; >> 1 where the element is hard (glassy) elastic (0
        for Kelvin-Voigt, lam = inf).
    """

    strain: Array
    strain_rate: Array
    stress: Array
    stress_rate: Array
    psi_soft: Array
    psi_hard: Array


@dataclass(frozen=True)
class TipFields:
    """Fields of the short (length l) and long (length (L-l)/2) Zener elements.

    ``eps_ratio`` is eps/eps_c of the applied strain; ``xi1`` the front healing length
    (units of x0: the front fields relax as exp(-chi/xi_1)); ``xi_Lam`` the positive root of
    the cubic g_Lam, which enters Theorem 1 but is not a decay length of these fields: the
    rear fields decay on the two rear lengths |xi_{Lam,1}| > |xi_{Lam,2}| (the negative roots).

    Attributes
    ----------
    chi : Array
        Position x/x0 from the tip (dimensionless; > 0 ahead of it, < 0 behind it), broadcast.
    nu : Array
        Crack velocity V/V0 (dimensionless), broadcast.
    eps_ratio : Array
        Applied strain eps/eps_c (dimensionless).
    xi1 : Array
        Front healing length, the positive root of g_1 (units of x0).
    xi_Lam : Array
        Positive root of the cubic g_Lam (units of x0); enters Theorem 1, not a decay length of these fields.
    short : ElementField
        Fields of a short element (length l); NaN behind the tip (chi < 0).
    long : ElementField
        Fields of a long element (length (L-l)/2).
    """

    chi: Array
    nu: Array
    eps_ratio: Array
    xi1: Array
    xi_Lam: Array
    short: ElementField
    long: ElementField


def _regimes(strain: Array, rate: Array, stress: Array, srate: Array, s: Array) -> tuple[Array, Array]:
    with np.errstate(divide="ignore", invalid="ignore"):
        psi_soft = np.abs(strain / rate) / (1.0 + s)
        psi_hard = s * np.abs(srate / stress)
    return psi_soft, psi_hard


def tip_fields(chi: ArrayLike, nu: ArrayLike, lam: ArrayLike, Lam: ArrayLike) -> TipFields:
    """Fields of short and long Zener elements at distance chi = x/x0 from the tip.

    Parameters
    ----------
    chi : array_like
        Position from the tip in units of x0 (dimensionless); < 0 behind the tip.
    nu : array_like
        Crack velocity V/V0, > 0 (at nu = 0 the rates vanish and Psi_soft is infinite).
    lam : array_like
        E_inf/E0 > 1 (inf: Kelvin-Voigt, where Psi_hard = 0).
    Lam : array_like
        L/l > 1 (at Lam = 1 there are no long elements).

    Returns
    -------
    TipFields

    Raises
    ------
    ModelDomainError
        For Lam <= 1 (no long elements) or an input outside its domain (nu < 0, lam <= 1).
    """
    chi_a = as_float(chi, "chi")
    nu_a, lam_a, Lam_a = check_nu(nu), check_lam(lam), check_Lam(Lam)
    if np.any(Lam_a <= 1):
        raise ModelDomainError("tip fields need Lam = L/l > 1 (long elements of length (L-l)/2 > 0)")
    chi_a, nu_a, lam_a, Lam_a = np.broadcast_arrays(chi_a, nu_a, lam_a, Lam_a)
    s = s_of_lam(lam_a)
    e = np.asarray(eps_ratio(nu_a, lam_a, Lam_a))
    xi1 = np.asarray(roots(nu_a, lam_a, 1.0).pos)
    rL = roots(nu_a, lam_a, Lam_a)
    d = 1.0 - e
    front = chi_a >= 0
    with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
        E = np.exp(-np.where(front, chi_a, 0.0) / xi1)
        R = (xi1 + (1.0 + s) * nu_a) / (xi1 + s * nu_a)  # ((lam-1)xi1 + lam nu)/((lam-1)xi1 + nu)
        k = nu_a / xi1
        # short element (front side only)
        sh_strain = e + d * E
        sh_rate = k * d * E
        sh_stress = e + d * R * E
        sh_srate = k * d * R * E
        # long element, front
        lf_strain = e - d / (Lam_a - 1.0) * E
        lf_rate = -k * d / (Lam_a - 1.0) * E
        lf_stress = e - d * R / (Lam_a - 1.0) * E
        lf_srate = -k * d * R / (Lam_a - 1.0) * E
        lr, log_scale = _long_rear(np.where(front, -1.0, chi_a), nu_a, s, Lam_a, e, xi1, rL.neg1, rL.neg2)
        rear_factor = np.exp(log_scale)
    nan = np.full(chi_a.shape, np.nan)
    sh = cast(_Four, tuple(np.where(front, v, nan) for v in (sh_strain, sh_rate, sh_stress, sh_srate)))
    lf = (lf_strain, lf_rate, lf_stress, lf_srate)
    # Psi are ratios: formed from the rear fields divided by their slowest exponential, so
    # that far behind the tip (where every field underflows) they keep their finite limit
    lg_scaled = cast(_Four, tuple(np.where(front, f, r) for f, r in zip(lf, lr, strict=True)))
    with np.errstate(under="ignore", invalid="ignore"):
        lg = cast(_Four, tuple(np.where(front, f, r * rear_factor) for f, r in zip(lf, lr, strict=True)))
    sh_psi = _regimes(*sh, s)
    lg_psi = _regimes(*lg_scaled, s)
    return TipFields(
        chi=chi_a,
        nu=nu_a,
        eps_ratio=e,
        xi1=xi1,
        xi_Lam=np.asarray(rL.pos),
        short=ElementField(*sh, *cast(_Two, tuple(np.where(front, p, nan) for p in sh_psi))),
        long=ElementField(*lg, *lg_psi),
    )


def _long_rear(
    chi: Array, nu: Array, s: Array, Lam: Array, e: Array, xi1: Array, n1: Array, n2: Array
) -> tuple[tuple[Array, Array, Array, Array], Array]:
    """Methods Eq. solutions-long-rear: sums over the two negative roots (chi < 0).

    Returns the four fields divided by the slowest exponential exp(chi/|xi_{Lam,1}|)
    (|xi_{Lam,1}| > |xi_{Lam,2}|, so every scaled term is at most its amplitude) and that
    exponent, chi/|xi_{Lam,1}|: field = scaled * exp(exponent). At chi = -1e4 the
    exponentials themselves underflow to 0 and a ratio of them would be 0/0.

    At lam = inf the root xi_{Lam,2} is 0: its D_2 vanishes and D_1 = 1/gamma_1. These are
    the Kelvin-Voigt rear fields: a single exponential f = f(0) exp(+chi/|xi|), decaying
    into chi < 0 as the Supplement's display equation (below Eq. epsilonnu_for_KV) has it;
    the sentence before Eq. BCofVoigt in Supplement Sec. II prints f(0) exp(-chi/|xi|),
    a sign typo (it would grow without bound behind the tip).
    """
    c0 = _front_amplitude(e, Lam) * xi1 / (xi1 + s * nu)
    kv = n2 == 0.0
    g1 = -xi1 / n1
    g2 = np.where(kv, 1.0, -xi1 / np.where(kv, -1.0, n2))
    D1 = np.where(kv, 1.0 / g1, (g2 + 1.0) / (g1 * (g2 - g1)))
    D2 = np.where(kv, 0.0, -(g1 + 1.0) / (g2 * (g2 - g1)))
    slowest = -chi / n1
    out = [np.zeros(chi.shape) for _ in range(4)]
    for D, xi_i in ((D1, n1), (D2, np.where(kv, -1.0, n2))):
        ex = np.exp(-chi / xi_i - slowest)
        a_strain = 1.0 + s * nu / xi_i
        a_stress = 1.0 + (1.0 + s) * nu / xi_i
        rate = nu / xi_i
        terms = (a_strain, a_strain * rate, a_stress, a_stress * rate)
        for j, t in enumerate(terms):
            out[j] = out[j] + c0 * D * t * ex
    return (out[0], out[1], out[2], out[3]), slowest


def _front_amplitude(e: Array, Lam: Array) -> Array:
    """(1 - eps/eps_c)/(Lam - 1): the front-side amplitude C0 (1 + s nu / xi_1), units eps_c."""
    return (1.0 - e) / (Lam - 1.0)
