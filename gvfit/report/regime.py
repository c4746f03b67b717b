r"""The Psi_soft / Psi_hard regime map around the crack tip (paper Fig. 5b-c), as numbers.

For fitted (lam, Lam) the map evaluates :func:`gvfit.model.tip_fields` on a grid of applied
energy density w/w0 (from just above w0 to just below w_inf, log-spaced) and position
chi = x/x0 from the tip, at the steady velocity nu = :func:`gvfit.model.nu_of_w` of each w.
Regimes (main text, "Physical origin of the velocity jump"): Psi_soft >> 1 soft (rubbery)
elastic, Psi_hard >> 1 hard (glassy) elastic, both <~ 1 viscoelastic; the paper draws the
contours Psi_soft = 100, 3 and Psi_hard = 3, 100.

The *glassy onset* is the lowest w at which the short element at the tip (chi = 0+) has
Psi_hard >= a level (3 and 100): the dynamic glass transition behind the jump. The grid
only brackets the first crossing; the crossing itself is solved for (Brent's method in
ln nu on Psi_hard^short(0+; nu) = level, then w = w_ratio(nu)). For the paper's lam = 1e3,
Lam = 1e9: Psi_hard = 3 at w = 0.7515 w_c and = 100 at w = 1.0923 w_c (60-digit mpmath
values, ``scripts/make_science_cases.py``; ``tests/report/test_regime.py``).

Where the continuum stops: the main text reads l as the length below which the continuum
description is no longer valid. The glassy zone's extent and the front healing length
xi_1 x0 are compared with l through x0/l = sqrt((1 - 1/Lam) mu/(2 E0)); mu/E0 is taken as
1 (the paper: mu scales as E0) unless the caller knows it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from gvfit.model import nu_of_w, tip_fields, w_inf_ratio, w_ratio, xi
from gvfit.report.draws import Array
from gvfit.report.errors import ReportError

LEVELS = (3.0, 100.0)


@dataclass(frozen=True)
class RegimeMap:
    """Psi fields on a (w/w0, chi) grid; arrays (n_w, n_chi), NaN where no element exists.

    Attributes
    ----------
    lam : float
        E_inf/E0 of the map (dimensionless).
    Lam : float
        L/l of the map (dimensionless).
    w_ratio : ndarray
        w/w0, shape (n_w,).
    nu : ndarray
        V/V0 of the steady crack at each w, shape (n_w,).
    chi : ndarray
        x/x0, shape (n_chi,), < 0 behind the tip.
    short_psi_soft, short_psi_hard : ndarray
        Psi_soft and Psi_hard of the short elements (length l), shape (n_w, n_chi).
    long_psi_soft, long_psi_hard : ndarray
        Psi_soft and Psi_hard of the long elements (length (L - l)/2), shape (n_w, n_chi).
    glassy_onset : dict of float to float or None
        Psi_hard level -> lowest w/w0 with Psi_hard^short(chi = 0+) >= level (None: never).
    glassy_extent : ndarray
        Length ahead of the tip (units of x0) where Psi_hard^short >= 3, per w (0: none).
    x0_over_l : float
        x0/l = sqrt((1 - 1/Lam) mu/(2 E0)), to compare lengths with the cutoff l.
    mu_over_E0_assumed : bool
        True when mu/E0 = 1 was assumed for ``x0_over_l``.
    xi1_fast : float
        Front healing length xi_1 at the top of the map (fastest steady crack), units of x0.
    """

    lam: float
    Lam: float
    w_ratio: Array
    nu: Array
    chi: Array
    short_psi_soft: Array
    short_psi_hard: Array
    long_psi_soft: Array
    long_psi_hard: Array
    glassy_onset: dict[float, float | None]
    glassy_extent: Array
    x0_over_l: float = float("nan")
    mu_over_E0_assumed: bool = True
    xi1_fast: float = float("nan")


def chi_grid(n: int = 241, front: float = 10.0, rear: float = 1e5, inner: float = 1e-3) -> Array:
    """Grid of chi from -rear to +front, log-spaced in |chi| on both sides of the tip (plus 0).

    Parameters
    ----------
    n : int
        Number of points: ``n // 2`` on each side plus the tip, so ``2 (n // 2) + 1`` in all.
    front : float
        Largest chi ahead of the tip, in units of x0 (> ``inner``).
    rear : float
        Largest distance behind the tip, in units of x0 (> ``inner``).
    inner : float
        Smallest |chi| on either side, in units of x0 (> 0).

    Returns
    -------
    ndarray
        The increasing grid, dimensionless (x/x0).
    """
    k = n // 2
    side_f = np.geomspace(inner, front, k)
    side_r = -np.geomspace(rear, inner, k)
    return np.concatenate([side_r, [0.0], side_f])


def _psi_hard_tip(nu: float, lam: float, Lam: float) -> float:
    with np.errstate(all="ignore"):
        return float(np.asarray(tip_fields(np.array([0.0]), nu, lam, Lam).short.psi_hard)[0])


def glassy_onset(lam: float, Lam: float, level: float, nu_grid: Array, psi_tip: Array) -> float | None:
    """Lowest w/w0 with Psi_hard^short(chi = 0+) >= level, solved (None: never on the grid).

    Parameters
    ----------
    lam : float
        E_inf/E0, finite and > 1.
    Lam : float
        L/l > 1.
    level : float
        The Psi_hard level (dimensionless; the map uses 3 and 100).
    nu_grid : ndarray
        Increasing steady velocities V/V0.
    psi_tip : ndarray
        Psi_hard of the short element at the tip at each ``nu_grid`` value: it brackets the
        first crossing, which Brent's method then solves to ~1e-14 in ln nu.

    Returns
    -------
    float or None
        w/w0 at the first crossing; w/w0 at the lowest grid velocity when the level is already
        reached there (no crossing bracketed); None when the level is never reached.
    """
    hit = np.nonzero(np.asarray(psi_tip) >= level)[0]
    if not hit.size:
        return None
    i = int(hit[0])
    if i == 0:  # already above the level at the lowest grid velocity: no crossing bracketed
        return float(w_ratio(nu_grid[0], lam, Lam))
    a, b = float(np.log(nu_grid[i - 1])), float(np.log(nu_grid[i]))
    t = brentq(lambda u: _psi_hard_tip(float(np.exp(u)), lam, Lam) - level, a, b, xtol=1e-14, rtol=1e-15)
    return float(w_ratio(float(np.exp(t)), lam, Lam))


def regime_map(
    lam: float, Lam: float, n_w: int = 160, chi: Array | None = None, mu_over_E0: float | None = None
) -> RegimeMap:
    """The regime map for one (lam, Lam); see the module notes.

    Parameters
    ----------
    lam : float
        E_inf/E0, finite and > 1 (a Kelvin-Voigt material has no jump and no hard regime
        in this sense: Psi_hard = 0).
    Lam : float
        L/l > 1.
    n_w : int
        Number of energy levels.
    chi : array, optional
        Positions x/x0 (default :func:`chi_grid`, rear side scaled to the rear healing length).
    mu_over_E0 : float, optional
        Effective shear modulus over E0, for x0/l (default: 1, assumed and so marked).

    Returns
    -------
    RegimeMap
        The Psi fields on the (w/w0, chi) grid, the glassy onsets and extent, and x0/l.

    Raises
    ------
    ReportError
        When lam or Lam is not finite and > 1, or ``mu_over_E0`` is not finite and > 0.
    """
    if not (np.isfinite(lam) and lam > 1):
        raise ReportError(f"regime map needs a finite lam = E_inf/E0 > 1, got {lam!r}", value=lam)
    if not (np.isfinite(Lam) and Lam > 1):
        raise ReportError(f"regime map needs a finite Lam = L/l > 1, got {Lam!r}", value=Lam)
    top = float(w_inf_ratio(lam, Lam))
    w = np.geomspace(1.0 + 1e-3 * (top - 1.0) / top, top * (1 - 1e-4), n_w)
    nu = np.asarray(nu_of_w(w, lam, Lam), dtype=float)
    if chi is None:
        # rear features live on the rear healing lengths, front ones on xi_1 <~ 1
        rear = 10.0 * float(np.sqrt(Lam)) if Lam < 1e12 else 1e7
        chi = chi_grid(rear=min(max(rear, 10.0), 1e7))
    chi = np.asarray(chi, dtype=float)
    with np.errstate(all="ignore"):
        f = tip_fields(chi[None, :], nu[:, None], lam, Lam)
        tip = tip_fields(np.array([0.0]), nu, lam, Lam).short.psi_hard
    onset = {level: glassy_onset(lam, Lam, level, nu, np.asarray(tip)) for level in LEVELS}
    assumed = mu_over_E0 is None
    ratio = 1.0 if mu_over_E0 is None else float(mu_over_E0)
    if not (np.isfinite(ratio) and ratio > 0):
        raise ReportError(f"mu/E0 = {mu_over_E0!r} must be finite and > 0", value=mu_over_E0)
    x0_l = float(np.sqrt((1.0 - 1.0 / Lam) * ratio / 2.0))
    hard = np.asarray(f.short.psi_hard) >= LEVELS[0]
    front = chi >= 0
    extent = np.array([chi[front][row[front]].max() if row[front].any() else 0.0 for row in hard])
    return RegimeMap(
        lam=float(lam),
        Lam=float(Lam),
        w_ratio=w,
        nu=nu,
        chi=chi,
        short_psi_soft=np.asarray(f.short.psi_soft),
        short_psi_hard=np.asarray(f.short.psi_hard),
        long_psi_soft=np.asarray(f.long.psi_soft),
        long_psi_hard=np.asarray(f.long.psi_hard),
        glassy_onset=onset,
        glassy_extent=extent,
        x0_over_l=x0_l,
        mu_over_E0_assumed=assumed,
        xi1_fast=float(xi(nu[-1], lam, 1.0)),
    )


def glassy_statement(m: RegimeMap) -> str:
    """One sentence: where the hard-elastic zone appears, relative to w_c = lam w0.

    Parameters
    ----------
    m : RegimeMap
        The regime map.

    Returns
    -------
    str
        The onsets of Psi_hard >= 3 and >= 100 in units of w_c, the zone's extent, and
        :func:`continuum_statement`.
    """
    on3, on100 = m.glassy_onset.get(3.0), m.glassy_onset.get(100.0)
    if on3 is None:
        return (
            "No hard-elastic (glassy) zone appears at the tip for any steady crack: "
            "Psi_hard of the short element stays below 3."
        )
    parts = [
        f"A hard-elastic (glassy) zone appears at the tip (Ψ_hard of the short element ≥ 3) "
        f"from w ≈ {on3 / m.lam:.2g} w_c"
    ]
    if on100 is not None:
        parts.append(f"and is fully glassy (Ψ_hard ≥ 100) from w ≈ {on100 / m.lam:.3g} w_c")
    ext = float(np.max(m.glassy_extent))
    parts.append(
        f"; it stays confined to χ = x/x0 ≲ {ext:.2g} ahead of the tip — the dynamic glass "
        "transition at the tip behind the velocity jump (paper Figs. 5b, 6b)."
    )
    return " ".join(parts[:2]) + parts[2] + continuum_statement(m)


def continuum_statement(m: RegimeMap) -> str:
    """Where the zone and the front healing length fall below the cutoff l ('' if they do not).

    Parameters
    ----------
    m : RegimeMap
        The regime map (its ``x0_over_l``, glassy extent and fast-branch xi_1).

    Returns
    -------
    str
        A sentence starting with a space, or ``""`` when neither length falls below l or
        x0/l is unknown.
    """
    if not np.isfinite(m.x0_over_l):
        return ""
    how = (
        f"x0/l = √((1−1/Λ)μ/(2E0)) = {m.x0_over_l:.2g}, assuming μ = E0"
        if m.mu_over_E0_assumed
        else f"x0/l = √((1−1/Λ)μ/(2E0)) = {m.x0_over_l:.2g}"
    )
    out = []
    ext_l = float(np.max(m.glassy_extent)) * m.x0_over_l
    if 0 < ext_l < 1:
        out.append(f"the glassy zone ({ext_l:.2g} l)")
    front_l = m.xi1_fast * m.x0_over_l
    if front_l < 1:
        out.append(f"the front healing length ξ1·x0 (down to {front_l:.2g} l on the fast branch)")
    if not out:
        return ""
    return (
        " " + " and ".join(out).capitalize() + " fall below the cutoff l, the length below "
        "which the continuum description is no longer valid (paper, Guiding principles; "
        f"{how}): the fields at the tip are the minimal model's, not a resolved structure."
    )
