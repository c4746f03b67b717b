"""The record a lattice simulation returns."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np
from numpy.typing import NDArray

Status = Literal["steady", "arrested", "not_steady"]
STATUSES: tuple[str, ...] = get_args(Status)


@dataclass(frozen=True)
class LatticeResult:
    """Crack velocity of the discrete minimal model at one applied energy density.

    Velocities are nu = V/V0 (V0 = x0/t0); spacing in x0; mass as defined in
    :func:`gvfit.simulate.simulate`.

    Attributes
    ----------
    lam : float
        E_inf/E0 simulated (dimensionless).
    Lam : float
        L/l simulated (dimensionless).
    w_ratio : float
        Applied energy density w/w0.
    spacing : float
        Lattice spacing a/x0.
    mass : float
        Dimensionless inertia (V0/c_s)^2.
    status : {"steady", "arrested", "not_steady"}
        ``"steady"`` only when ``nu_err <= rtol * nu`` was reached; ``"arrested"`` when the
        tip bond stopped approaching the breaking strain (nu = 0, below threshold);
        ``"not_steady"`` when the break budget ran out first (then ``nu`` is the last window's
        mean and must not be used as a result).
    nu : float
        The mean over the steady window of (spacing / time between two bond breaks).
    nu_err : float
        Its uncertainty: the larger of the drift between the last two windows, its geometric
        (Aitken) tail and the standard error of the window mean.
    breaks : int
        Bonds broken in the simulation.
    steps : int
        Time steps taken.
    nodes : int
        Nodes of the mesh.
    seconds : float
        Wall time of the simulation, s.
    nu_trace : ndarray
        nu of every bond-breaking interval, in order (the transient and the steady window).
    """

    lam: float
    Lam: float
    w_ratio: float
    spacing: float
    mass: float
    status: Status
    nu: float
    nu_err: float
    breaks: int
    steps: int
    nodes: int
    seconds: float
    nu_trace: NDArray[np.float64]

    @property
    def steady(self) -> bool:
        """True when a steady velocity (or a clean arrest) was found."""
        return self.status in ("steady", "arrested")

    def __repr__(self) -> str:
        return (
            f"LatticeResult(lam={self.lam:g}, Lam={self.Lam:g}, w/w0={self.w_ratio:g}, a/x0={self.spacing:g}, "
            f"mass={self.mass:g}: {self.status}, nu={self.nu:.8g} +- {self.nu_err:.2g}, "
            f"{self.breaks} breaks, {self.nodes} nodes, {self.seconds:.3g} s)"
        )
