r"""Where the model stops: inertia, the cutoff length l, and the implied critical strain.

Pure numbers and sentences for the guidance caveats (:mod:`gvfit.report.guidance`).

* **Inertia.** Eq. EoM2 drops m d^2u/dt^2 (the overdamped limit, main text): valid for
  V << the shear-wave speed. The speed assumed is, in this order: the one the user gives;
  sqrt(mu_s/rho) with the rubbery shear modulus mu_s = E0/3 of an incompressible solid
  (E0 known) and rho the user's density or :data:`DEFAULT_DENSITY`; else that of a typical
  unfilled rubber, E0 = :data:`TYPICAL_E0`, rho = :data:`DEFAULT_DENSITY` (about 18 m/s). The
  neglected inertial terms are of relative order (V/c)^2, so velocities above
  :data:`INERTIA_FRACTION` c (corrections >~ 1 %) are flagged, measured or extrapolated.
* **Cutoff.** The main text reads l as the length below which the continuum description is
  no longer valid. The front healing length is xi_1 x0 with x0 = l sqrt((1 - 1/Lam) mu/(2 E0))
  (Supplement Eq. def:V0); on the fast branch xi_1 -> 1/sqrt(lam) (Lemma 2), so
  xi_1 x0 / l -> sqrt((1 - 1/Lam) mu/(2 E0 lam)), well below 1 for lam >> 1: the front field
  of a fast crack is structured below l. mu/E0 = 1 (the paper: mu scales as E0) unless known.
* **Critical strain.** w0 = E0 eps_c^2/(2 Lam) (main text) and G0 = w0 L give
  eps_c = sqrt(2 Lam G0/(E0 L)) = sqrt(2 G0/(E0 l)) (the same as
  :func:`gvfit.model.physical_from_scaled`). The model is linear: eps_c above 1 is beyond its
  small-strain premise, above :data:`EPS_C_UNPHYSICAL` beyond what a polymer strand can
  stretch (its full extension is a strain of a few to ~10).
"""

from __future__ import annotations

import numpy as np

from gvfit.report.draws import Array
from gvfit.report.errors import ReportError

DEFAULT_DENSITY = 1000.0
"""kg/m^3: an unfilled elastomer (natural rubber 920, SBR 940, filled compounds ~1100)."""
TYPICAL_E0 = 1e6
"""Pa: rubbery Young's modulus of a typical unfilled elastomer (used only without E0)."""
INERTIA_FRACTION = 0.1
"""V/c above which the neglected inertial terms, of relative order (V/c)^2, exceed ~1 %."""
EPS_C_UNPHYSICAL = 10.0
"""Critical strain above which no polymer strand stretches (full extension: a few to ~10)."""


def shear_wave_speed(
    E0: float | None = None, density: float | None = None, wave_speed: float | None = None
) -> tuple[float, str]:
    """(c in m/s, how it was obtained) for the inertia check; see the module notes.

    Parameters
    ----------
    E0 : float, optional
        Rubbery Young's modulus, Pa.
    density : float, optional
        Mass density, kg/m^3 (default :data:`DEFAULT_DENSITY`).
    wave_speed : float, optional
        Shear-wave speed, m/s: used as given.

    Returns
    -------
    c : float
        The shear-wave speed, m/s: as given, else sqrt(E0/(3 rho)), else that of a typical
        unfilled rubber (:data:`TYPICAL_E0`).
    how : str
        How ``c`` was obtained (given, from E0, or ASSUMED), for the message.

    Raises
    ------
    ReportError
        When a value given is not finite and > 0.
    """
    for name, v in (("wave speed", wave_speed), ("density", density), ("E0", E0)):
        if v is not None and not (np.isfinite(v) and v > 0):
            raise ReportError(f"{name} = {v!r} must be finite and > 0", value=v)
    if wave_speed is not None:
        return float(wave_speed), f"shear-wave speed c = {wave_speed:.3g} m/s (given)"
    rho = DEFAULT_DENSITY if density is None else float(density)
    rho_txt = f"ρ = {rho:.4g} kg/m^3" + (" (given)" if density is not None else " (assumed)")
    if E0 is not None:
        c = float(np.sqrt(E0 / (3.0 * rho)))
        return c, (
            f"shear-wave speed c = √(E0/(3ρ)) = {c:.3g} m/s (rubbery shear modulus E0/3, E0 = {E0:.3g} Pa, {rho_txt})"
        )
    c = float(np.sqrt(TYPICAL_E0 / (3.0 * rho)))
    return c, (
        f"shear-wave speed c ≈ {c:.3g} m/s ASSUMED (a typical unfilled rubber: E0 = "
        f"{TYPICAL_E0:.0e} Pa, {rho_txt}); give the wave speed, or E0 and the density"
    )


def inertia_message(
    c: float, how: str, V_measured_max: float | None, V_extrapolated: dict[str, float]
) -> tuple[str, str] | None:
    """(severity, message) when measured or model velocities reach INERTIA_FRACTION c.

    Parameters
    ----------
    c : float
        Shear-wave speed, m/s (:func:`shear_wave_speed`).
    how : str
        How ``c`` was obtained, quoted in the message.
    V_measured_max : float or None
        Fastest measured crack velocity, m/s (None: no points).
    V_extrapolated : dict of str to float
        Model velocities (e.g. the jump velocities), m/s, by name; non-finite ones are ignored.

    Returns
    -------
    tuple of (str, str) or None
        ``("warning", message)`` when a measured velocity reaches the limit, ``("limit",
        message)`` when only model velocities do, None when none does.
    """
    lim = INERTIA_FRACTION * c
    parts = []
    if V_measured_max is not None and V_measured_max >= lim:
        parts.append(f"measured cracks reach V = {V_measured_max:.3g} m/s = {V_measured_max / c:.2g} c")
    far = {k: v for k, v in V_extrapolated.items() if np.isfinite(v) and v >= lim}
    parts += [f"the model's {k} is at {v:.3g} m/s = {v / c:.2g} c" for k, v in far.items()]
    if not parts:
        return None
    severity = "warning" if V_measured_max is not None and V_measured_max >= lim else "limit"
    return severity, (
        "Inertia: the model is overdamped (valid for V ≪ c); "
        + "; ".join(parts)
        + f" — inertial terms of relative order (V/c)² ≥ {INERTIA_FRACTION**2:.0%} are "
        f"neglected there, so those velocities are outside the model ({how})."
    )


def cutoff_message(
    lam: float, Lam: float, mu_over_E0: float | None, lam_is_bound: bool = False
) -> tuple[str, str] | None:
    """(severity, message) when the fast-branch front healing length xi_1 x0 falls below l.

    Parameters
    ----------
    lam : float
        E_inf/E0 (> 1), or its lower bound when ``lam_is_bound``.
    Lam : float
        L/l (> 1; inf allowed when ``lam_is_bound``).
    mu_over_E0 : float or None
        Effective shear modulus over E0 (None: 1 is assumed and the message says so).
    lam_is_bound : bool
        ``lam`` is a lower bound only (scaling-limit scene, ``Lam`` = inf), so the fast-branch
        length is stated as an upper bound.

    Returns
    -------
    tuple of (str, str) or None
        ``("limit", message)`` when the fast-branch length falls below l; None otherwise or
        when lam, Lam do not allow the check.
    """
    if not (np.isfinite(lam) and lam > 1 and Lam > 1) or not (np.isfinite(Lam) or lam_is_bound):
        return None
    ratio = 1.0 if mu_over_E0 is None else float(mu_over_E0)
    x0_l = float(np.sqrt((1.0 - 1.0 / Lam) * ratio / 2.0))
    fast = x0_l / float(np.sqrt(lam))
    if fast >= 1.0:
        return None
    assumed = ", assuming μ = E0 (the paper: μ scales as E0)" if mu_over_E0 is None else ""
    falls = (
        f"falls below {fast:.2g} l on the fast branch (ξ1 → 1/√λ with λ ≥ {lam:.3g}, the bound the "
        f"data give; x0/l = √(μ/(2E0)) = {x0_l:.2g} as Λ → ∞{assumed})"
        if lam_is_bound
        else f"falls to {fast:.2g} l on the fast branch (ξ1 → 1/√λ; x0/l = √((1−1/Λ)μ/(2E0)) = {x0_l:.2g}{assumed})"
    )
    return "limit", (
        f"Below the cutoff l: the front healing length ξ1·x0 is {x0_l:.2g} l for slow cracks "
        f"and {falls}. l is the length below which the "
        "continuum description is no longer valid: the fields at the tip of a fast crack, "
        "and its glassy zone, are the minimal model's, not resolved structure; G(V) itself "
        "is the model's exact relation."
    )


def critical_strain(G_c: Array, lam: Array, E0: Array, l: Array) -> Array:  # noqa: E741
    """eps_c = sqrt(2 G0/(E0 l)) with G0 = G_c/lam, per draw (dimensionless).

    Parameters
    ----------
    G_c : ndarray
        Transition fracture energy G_c per draw, J/m^2.
    lam : ndarray
        E_inf/E0 per draw (dimensionless).
    E0 : ndarray
        Rubbery Young's modulus E0, Pa (per draw or a constant).
    l : ndarray
        Cutoff length l = L/Lam per draw, m.

    Returns
    -------
    ndarray
        The implied critical strain per draw (dimensionless).
    """
    return np.sqrt(2.0 * (G_c / lam) / (E0 * l))


def critical_strain_message(median: float, limit: bool = False) -> tuple[str, str] | None:
    """(severity, message) when the implied critical strain is beyond the model or physics.

    Parameters
    ----------
    median : float
        Posterior median of the implied critical strain eps_c (dimensionless).
    limit : bool
        Scaling-limit scene, where eps_c = (V2/V1) sqrt(2 G_c/(E0 L)) (lam cancels).

    Returns
    -------
    tuple of (str, str) or None
        ``("warning", message)`` above :data:`EPS_C_UNPHYSICAL`, ``("info", message)`` above
        1, None otherwise (or when ``median`` is not finite).
    """
    if not np.isfinite(median) or median <= 1.0:
        return None
    if median > EPS_C_UNPHYSICAL:
        why = (
            "With this E0 the width of the jump sets it (ε_c = (V2/V1)·√(2G_c/(E0·L)) in the "
            "scaling limit, λ cancels): either E0 is not the modulus of the strands that break, "
            "or one cutoff length does not describe this material."
            if limit
            else "With this E0 the fitted l = L/Λ is too small to be the structural cutoff, or E0 is "
            "not the modulus of the strands that break."
        )
        return "warning", (
            f"The implied critical strain ε_c = √(2G0/(E0·l)) = {median:.3g} is unphysical: "
            f"no polymer strand stretches by more than ~{EPS_C_UNPHYSICAL:g}× (full "
            f"extension), and the model is linear. {why}"
        )
    return "info", (
        f"The implied critical strain ε_c = √(2G0/(E0·l)) = {median:.3g} exceeds 1: beyond "
        "the small-strain (linear) premise of the model, read it as an effective value."
    )
