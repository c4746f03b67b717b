r"""Whether the exact curve describes the lattice it came from, where a fit put the parameters.

The exact relation assumes a lattice spacing a -> 0 (continuum along the crack) and no inertia.
For a rubber, x0 = l sqrt((1 - l/L) mu/(2 E0)) ~ 0.41 l for mu ~ E0/3, so with a = l the
lattice spacing is a/x0 ~ 2.4: near and above the jump the front healing length (-> x0/sqrt(lam))
is far below a. :func:`lattice_check` simulates the lattice at a few applied energies spanning
the data and compares, in ln G at the simulated speed, the exact curve with the lattice:
discrepancy = |ln(w_exact(nu_lattice)/w)|, the error the exact curve makes in ln G at the speed
the lattice actually runs at. The verdict is "within scatter" when every discrepancy is at most
the data's scatter of ln G about the fitted curve.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gvfit.errors import ModelDomainError
from gvfit.model import nu_of_w, w_inf_ratio, w_ratio
from gvfit.simulate.steady import simulate

RUBBER_SPACING = 1.0 / math.sqrt(0.5 / 3.0)
"""a/x0 for a = l, mu = E0/3 and L >> l: x0 = l sqrt(mu/(2 E0)) = 0.408 l, a/x0 = 2.45."""


@dataclass(frozen=True)
class LatticeVerdict:
    """Exact curve against the lattice at the fitted (lam, Lam), across the data's range.

    Attributes
    ----------
    lam : float
        E_inf/E0 simulated (dimensionless).
    Lam : float
        L/l simulated (dimensionless).
    spacing : float
        Lattice spacing a/x0.
    mass : float
        Inertia (V0/c_s)^2 (0: overdamped).
    scatter : float
        The data's scatter of ln G the discrepancies are compared with.
    w_ratio : tuple of float
        The applied energies simulated, w/w0.
    nu_exact : tuple of float
        The exact curve's speed V/V0 at each energy.
    nu_lattice : tuple of float
        The lattice's speed V/V0 at each energy.
    discrepancy : tuple of float
        |ln(w_exact(nu_lattice)/w)|, in ln G; inf where the lattice crack is arrested (trapped
        by the lattice although the exact curve has it running); NaN where no steady state was
        reached.
    all_steady : bool
        Every point was simulated to a steady state (or a clean arrest).
    within_scatter : bool
        True only if every point was simulated to a steady state and every discrepancy is
        <= scatter.
    """

    lam: float
    Lam: float
    spacing: float
    mass: float
    scatter: float
    w_ratio: tuple[float, ...]
    nu_exact: tuple[float, ...]
    nu_lattice: tuple[float, ...]
    discrepancy: tuple[float, ...]
    all_steady: bool
    within_scatter: bool

    @property
    def worst(self) -> float:
        """Largest discrepancy in ln G (NaN if a point did not reach a steady state)."""
        d = np.asarray(self.discrepancy)
        return float(np.nan) if np.isnan(d).any() else float(d.max())

    def sentence(self) -> str:
        """One line for a report."""
        where = f"lattice spacing a = {self.spacing:.3g} x0"
        if self.spacing == RUBBER_SPACING:
            where += " (a = l, mu = E0/3)"
        if self.mass:
            where += f", inertia {self.mass:.3g}"
        if not self.all_steady:
            return f"Lattice check ({where}): the lattice did not reach a steady crack at every point; no verdict."
        verdict = "within" if self.within_scatter else "NOT within"
        return (
            f"Lattice check ({where}): the exact curve is {verdict} the data's scatter "
            f"({self.scatter:.3g} in ln G) of the discrete lattice it describes over the data's range "
            f"(largest discrepancy {self.worst:.3g} in ln G at {len(self.w_ratio)} simulated energies)."
        )


def lattice_check(
    lam: float,
    Lam: float,
    nu_range: tuple[float, float],
    scatter: float,
    *,
    spacing: float = RUBBER_SPACING,
    mass: float = 0.0,
    points: int = 3,
    max_breaks: int = 5_000,
) -> LatticeVerdict:
    """Compare the exact curve with the simulated lattice over a range of measured speeds.

    Parameters
    ----------
    lam, Lam : float
        Fitted E_inf/E0 (> 1, inf for Kelvin-Voigt) and L/l (> 1). Dimensionless.
    nu_range : (float, float)
        Smallest and largest measured V/V0 (> 0).
    scatter : float
        The data's scatter of ln G about the fitted curve (> 0), e.g. the fitted sigma.
    spacing : float
        Lattice spacing a/x0 (default :data:`RUBBER_SPACING`, a = l with mu = E0/3).
    mass : float
        Inertia (V0/c_s)^2 >= 0 (default 0, the overdamped lattice).
    points : int
        Energies simulated, evenly spaced in ln w between the ends of ``nu_range`` (>= 1).
    max_breaks : int
        Break budget of each simulation (a point that spends it has no verdict).

    Returns
    -------
    LatticeVerdict
        The speeds, discrepancies and verdict.

    Raises
    ------
    ModelDomainError
        When ``nu_range``, ``scatter`` or ``points`` is out of its domain (and from the
        simulation, for lam or Lam out of theirs).
    """
    lo, hi = (float(v) for v in nu_range)
    if not (0.0 < lo <= hi and math.isfinite(hi)):
        raise ModelDomainError(f"nu_range must be 0 < low <= high < inf, got {nu_range!r}")
    if not (scatter > 0.0 and math.isfinite(scatter)):
        raise ModelDomainError(f"scatter must be a finite ln-G scatter > 0, got {scatter!r}")
    if points < 1:
        raise ModelDomainError(f"points must be >= 1, got {points!r}")
    w_lo, w_hi = float(w_ratio(lo, lam, Lam)), float(w_ratio(hi, lam, Lam))
    top = float(w_inf_ratio(lam, Lam))
    ws = np.exp(np.linspace(math.log(w_lo), math.log(w_hi), points)) if points > 1 else np.array([w_lo])
    ws = np.minimum(ws, top * (1.0 - 1e-9))
    nus_exact, nus_lat, disc = [], [], []
    steady = True
    for w in ws:
        res = simulate(lam, Lam, float(w), spacing, mass, max_breaks=max_breaks)
        ne = float(nu_of_w(w, lam, Lam))
        nus_exact.append(ne)
        nus_lat.append(res.nu)
        if res.status == "not_steady":
            steady = False
            disc.append(math.nan)
        elif res.status == "arrested":
            disc.append(math.inf)  # lattice trapping: the lattice crack does not run at all
        else:
            disc.append(abs(math.log(float(w_ratio(res.nu, lam, Lam)) / w)))
    within = steady and all(d <= scatter for d in disc)
    return LatticeVerdict(
        lam=float(lam),
        Lam=float(Lam),
        spacing=float(spacing),
        mass=float(mass),
        scatter=float(scatter),
        w_ratio=tuple(float(w) for w in ws),
        nu_exact=tuple(nus_exact),
        nu_lattice=tuple(nus_lat),
        discrepancy=tuple(disc),
        all_steady=steady,
        within_scatter=within,
    )
