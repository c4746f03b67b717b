r"""Physical parameters <-> the scaled parameters that G-V data determine.

Physical (SI): E0 [Pa] rubbery modulus, E_inf = E0 + E1 [Pa] glassy modulus, eta [Pa s]
dashpot viscosity, l [m] cutoff (lattice) length, eps_c [1] critical strain of a short
element, mu [Pa] effective shear modulus, L [m] unstrained sample height.

Scaled (what a fit of G(V) = G0 w_ratio(V/V0; lam, Lam) determines):

=========  ==========================================  ==================================
G0         w0 L                                        J/m^2, threshold fracture energy
V0         x0/t0 = (l/eta) sqrt((1 - 1/Lam) E0 mu/2)   m/s (Supplement Eq. def:V0)
lam        E_inf/E0                                    1
Lam        L/l                                         1
w0         E0 eps_c^2 / (2 Lam)                        J/m^3 (Supplement Eq. w-epsilon)
t0         eta/E0                                      s
x0         l sqrt((1 - 1/Lam) mu / (2 E0))             m
=========  ==========================================  ==================================

and the transition energy density w_c = lam w0 = l E_inf eps_c^2/(2 L) (main-text Eq.
TransitionEnergy), G_c = w_c L. The main text writes V0 with (1 - 1/N); the Supplement's
(1 - l/L) is the same since N = Lam = L/l.

Going back, the data fix only combinations: E0 eps_c^2 = 2 Lam w0 and
eta V0 = l sqrt((1 - 1/Lam) E0 mu / 2). So one of (E0, E_inf, eps_c) and one of (mu, eta)
must come from elsewhere (a tensile test for E0, DMA for E_inf, ...) to recover the rest:
:func:`physical_from_scaled`.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike

from gvfit.errors import ModelDomainError

Number = float | np.ndarray


@dataclass(frozen=True)
class PhysicalParameters:
    """Material and geometry in SI units; ``None`` where the data cannot determine it.

    Attributes
    ----------
    E0 : Number | None
        Rubbery (relaxed) Young's modulus, Pa.
    E_inf : Number | None
        Glassy (instantaneous) modulus E0 + E1, Pa.
    eta : Number | None
        Dashpot viscosity, Pa s.
    l : Number | None
        Cutoff length below which the continuum description fails, m.
    eps_c : Number | None
        Critical strain of a short element (bond breaking), dimensionless.
    mu : Number | None
        Effective shear modulus of the minimal model, Pa.
    L : Number | None
        Unstrained sample height, m.
    """

    E0: Number | None = None
    E_inf: Number | None = None
    eta: Number | None = None
    l: Number | None = None  # noqa: E741 - the paper's symbol
    eps_c: Number | None = None
    mu: Number | None = None
    L: Number | None = None


@dataclass(frozen=True)
class ScaledParameters:
    """The model's scaled parameters and reference scales (SI units where dimensional).

    Attributes
    ----------
    G0 : Number
        Threshold fracture energy w0 L, J/m^2.
    V0 : Number
        Reference velocity x0/t0, m/s.
    lam : Number
        E_inf/E0, dimensionless.
    Lam : Number
        L/l, dimensionless.
    w0 : Number
        Threshold energy density E0 eps_c^2/(2 Lam), J/m^3.
    t0 : Number
        Relaxation time eta/E0, s.
    x0 : Number
        Reference length l sqrt((1 - 1/Lam) mu/(2 E0)), m.
    """

    G0: Number
    V0: Number
    lam: Number
    Lam: Number
    w0: Number
    t0: Number
    x0: Number

    @property
    def w_c(self) -> Number:
        """Transition energy density lam w0, J/m^3."""
        return self.lam * self.w0

    @property
    def G_c(self) -> Number:
        """Transition fracture energy lam G0, J/m^2."""
        return self.lam * self.G0


def _positive(name: str, value: ArrayLike | None) -> Number | None:
    if value is None:
        return None
    arr = np.asarray(value, dtype=float)
    if np.any(~(arr > 0)):
        raise ModelDomainError(f"{name} must be > 0, got {value!r}")
    return arr[()] if arr.ndim == 0 else arr


def scaled_from_physical(p: PhysicalParameters) -> ScaledParameters:
    """Scaled parameters from a complete set of physical ones (all seven needed).

    Parameters
    ----------
    p : PhysicalParameters
        E0, E_inf (Pa), eta (Pa s), l (m), eps_c, mu (Pa) and L (m), none of them None.

    Returns
    -------
    ScaledParameters
        lam = E_inf/E0, Lam = L/l, w0 = E0 eps_c^2 / (2 Lam) (J/m^3), G0 = w0 L (J/m^2),
        t0 = eta/E0 (s), x0 = l sqrt((1 - 1/Lam) mu / (2 E0)) (m) and V0 = x0/t0 (m/s).

    Raises
    ------
    ModelDomainError
        A parameter missing or not > 0, E_inf <= E0, or l > L.
    """
    missing = [f.name for f in fields(p) if getattr(p, f.name) is None]
    if missing:
        raise ModelDomainError(f"scaled_from_physical needs every physical parameter; missing: {missing}")
    # none of them is None (checked above)
    E0 = cast(Number, _positive("E0", p.E0))
    E_inf = cast(Number, _positive("E_inf", p.E_inf))
    eta = cast(Number, _positive("eta", p.eta))
    l = cast(Number, _positive("l", p.l))  # noqa: E741
    eps_c = cast(Number, _positive("eps_c", p.eps_c))
    mu = cast(Number, _positive("mu", p.mu))
    L = cast(Number, _positive("L", p.L))
    lam = E_inf / E0
    Lam = L / l
    if np.any(lam <= 1):
        raise ModelDomainError(f"E_inf must exceed E0 (lam = E_inf/E0 > 1), got lam = {lam!r}")
    if np.any(Lam < 1):
        raise ModelDomainError(f"l must not exceed L (Lam = L/l >= 1), got Lam = {Lam!r}")
    w0 = E0 * eps_c**2 / (2.0 * Lam)
    t0 = eta / E0
    x0 = l * np.sqrt((1.0 - 1.0 / Lam) * mu / (2.0 * E0))
    return ScaledParameters(G0=w0 * L, V0=x0 / t0, lam=lam, Lam=Lam, w0=w0, t0=t0, x0=x0)


def physical_from_scaled(
    G0: ArrayLike,
    V0: ArrayLike,
    lam: ArrayLike,
    Lam: ArrayLike,
    L: ArrayLike,
    *,
    E0: ArrayLike | None = None,
    E_inf: ArrayLike | None = None,
    eps_c: ArrayLike | None = None,
    mu: ArrayLike | None = None,
    eta: ArrayLike | None = None,
) -> PhysicalParameters:
    """Recover what the scaled parameters and the known physical ones determine.

    Parameters
    ----------
    G0, V0, lam, Lam : array_like
        Fitted scaled parameters (J/m^2, m/s, 1, 1); arrays (e.g. posterior samples)
        broadcast.
    L : array_like
        Sample height, m (always known).
    E0, E_inf, eps_c : array_like, optional
        At most one: the anchor that splits E0 eps_c^2 = 2 Lam G0 / L. (Knowing both E0
        and E_inf means lam is known: fix lam in the fit instead of passing both.)
    mu, eta : array_like, optional
        At most one: the anchor that splits eta V0 = l sqrt((1 - 1/Lam) E0 mu/2).

    Returns
    -------
    PhysicalParameters
        l = L/Lam always; the others where the anchors allow, else None.

    Raises
    ------
    ModelDomainError
        For a scaled parameter not > 0, more than one of E0, E_inf, eps_c, or both mu and eta.
    """
    G0, V0, lam, Lam, L = (
        np.asarray(_positive(n, v)) for n, v in (("G0", G0), ("V0", V0), ("lam", lam), ("Lam", Lam), ("L", L))
    )
    anchors = {k: v for k, v in (("E0", E0), ("E_inf", E_inf), ("eps_c", eps_c)) if v is not None}
    if len(anchors) > 1:
        raise ModelDomainError(
            f"give at most one of E0, E_inf, eps_c (got {sorted(anchors)}): the data fix only "
            "E0*eps_c^2; if E0 and E_inf are both known, fix lam = E_inf/E0 in the fit"
        )
    if mu is not None and eta is not None:
        raise ModelDomainError("give at most one of mu, eta: the data fix only eta*V0/sqrt(mu)")
    l = L / Lam  # noqa: E741
    w0 = G0 / L
    E0_v = _positive("E0", E0)
    if E_inf is not None:
        E0_v = _positive("E_inf", E_inf) / lam
    eps_v = _positive("eps_c", eps_c)
    if E0_v is not None:
        eps_v = np.sqrt(2.0 * Lam * w0 / E0_v)
    elif eps_v is not None:
        E0_v = 2.0 * Lam * w0 / eps_v**2
    E_inf_v = None if E0_v is None else lam * E0_v
    mu_v, eta_v = _positive("mu", mu), _positive("eta", eta)
    if E0_v is not None:
        k = (1.0 - 1.0 / Lam) * E0_v / 2.0  # eta V0 = l sqrt(k mu)
        if mu_v is not None:
            eta_v = l * np.sqrt(k * mu_v) / V0
        elif eta_v is not None:
            mu_v = (eta_v * V0 / l) ** 2 / k

    def _s(x: Number | None) -> Number | None:
        return None if x is None else (cast(Any, x)[()] if np.ndim(x) == 0 else x)  # a numpy scalar when 0-d

    return PhysicalParameters(
        E0=_s(E0_v), E_inf=_s(E_inf_v), eta=_s(eta_v), l=_s(l), eps_c=_s(eps_v), mu=_s(mu_v), L=_s(L)
    )


def transition_energy_density(E_inf: ArrayLike, eps_c: ArrayLike, l: ArrayLike, L: ArrayLike) -> Number:  # noqa: E741
    """Transition energy density w_c = l E_inf eps_c^2 / (2 L), J/m^3 (Eq. TransitionEnergy).

    The toughness principle: raise E_inf and/or the cutoff l; E0 does not enter.

    Parameters
    ----------
    E_inf : array_like
        Glassy modulus, Pa.
    eps_c : array_like
        Critical strain, dimensionless.
    l : array_like
        Cutoff length, m.
    L : array_like
        Sample height, m.

    Returns
    -------
    float or ndarray
        w_c, J/m^3 (a float for scalar inputs).
    """
    out = np.asarray(l) * np.asarray(E_inf) * np.asarray(eps_c) ** 2 / (2.0 * np.asarray(L))
    return out[()] if out.ndim == 0 else out
