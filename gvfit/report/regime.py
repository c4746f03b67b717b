r"""The Psi_soft / Psi_hard regime map around the crack tip (paper Fig. 5b-c), as numbers.

For fitted (lam, Lam) the map evaluates :func:`gvfit.model.tip_fields` on a grid of applied
energy density w/w0 (from just above w0 to just below w_inf, log-spaced) and position
chi = x/x0 from the tip, at the steady velocity nu = :func:`gvfit.model.nu_of_w` of each w.
Regimes (main text, "Physical origin of the velocity jump"): Psi_soft >> 1 soft (rubbery)
elastic, Psi_hard >> 1 hard (glassy) elastic, both <~ 1 viscoelastic; the paper draws the
contours Psi_soft = 100, 3 and Psi_hard = 3, 100.

The *glassy onset* is the lowest w at which the short element at the tip (chi = 0+) has
Psi_hard >= a level (3 and 100): the dynamic glass transition behind the jump. For the
paper's lam = 1e3, Lam = 1e9 it brackets w_c = lam w0 (Psi_hard = 3 at w ~ 0.8 w_c,
= 100 just above w_c; ``tests/report/test_regime.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gvfit.model import nu_of_w, tip_fields, w_inf_ratio
from gvfit.report.draws import Array
from gvfit.report.errors import ReportError

LEVELS = (3.0, 100.0)


@dataclass(frozen=True)
class RegimeMap:
    """Psi fields on a (w/w0, chi) grid; arrays (n_w, n_chi), NaN where no element exists."""

    lam: float
    Lam: float
    w_ratio: Array
    """w/w0, shape (n_w,)."""
    nu: Array
    """V/V0 of the steady crack at each w, shape (n_w,)."""
    chi: Array
    """x/x0, shape (n_chi,), < 0 behind the tip."""
    short_psi_soft: Array
    short_psi_hard: Array
    long_psi_soft: Array
    long_psi_hard: Array
    glassy_onset: dict[float, float | None]
    """Psi_hard level -> lowest w/w0 with Psi_hard^short(chi = 0+) >= level (None: never)."""
    glassy_extent: Array
    """Length ahead of the tip (units of x0) where Psi_hard^short >= 3, per w (0: none)."""


def chi_grid(n: int = 241, front: float = 10.0, rear: float = 1e5, inner: float = 1e-3) -> Array:
    """chi from -rear to +front, log-spaced in |chi| on both sides of the tip (plus 0)."""
    k = n // 2
    side_f = np.geomspace(inner, front, k)
    side_r = -np.geomspace(rear, inner, k)
    return np.concatenate([side_r, [0.0], side_f])


def regime_map(lam: float, Lam: float, n_w: int = 160, chi: Array | None = None) -> RegimeMap:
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
    onset: dict[float, float | None] = {}
    for level in LEVELS:
        hit = np.nonzero(np.asarray(tip) >= level)[0]
        onset[level] = float(w[hit[0]]) if hit.size else None
    hard = np.asarray(f.short.psi_hard) >= LEVELS[0]
    front = chi >= 0
    extent = np.array([chi[front][row[front]].max() if row[front].any() else 0.0 for row in hard])
    return RegimeMap(lam=float(lam), Lam=float(Lam), w_ratio=w, nu=nu, chi=chi,
                     short_psi_soft=np.asarray(f.short.psi_soft),
                     short_psi_hard=np.asarray(f.short.psi_hard),
                     long_psi_soft=np.asarray(f.long.psi_soft),
                     long_psi_hard=np.asarray(f.long.psi_hard),
                     glassy_onset=onset, glassy_extent=extent)


def glassy_statement(m: RegimeMap) -> str:
    """One sentence: where the hard-elastic zone appears, relative to w_c = lam w0."""
    on3, on100 = m.glassy_onset.get(3.0), m.glassy_onset.get(100.0)
    if on3 is None:
        return ("No hard-elastic (glassy) zone appears at the tip for any steady crack: "
                "Psi_hard of the short element stays below 3.")
    parts = [f"A hard-elastic (glassy) zone appears at the tip (Ψ_hard of the short element ≥ 3) "
             f"from w ≈ {on3 / m.lam:.2g} w_c"]
    if on100 is not None:
        parts.append(f"and is fully glassy (Ψ_hard ≥ 100) from w ≈ {on100 / m.lam:.3g} w_c")
    ext = float(np.max(m.glassy_extent))
    parts.append(f"; it stays confined to χ = x/x0 ≲ {ext:.2g} ahead of the tip — the dynamic glass "
                 "transition at the tip behind the velocity jump (paper Figs. 5b, 6b).")
    return " ".join(parts[:2]) + parts[2]
