"""The exactly solvable Zener crack model (numpy, with a compiled kernel; no I/O, fitting or plotting).

Sakumichi & Okumura, "Exactly solvable model for a velocity jump observed in crack
propagation in viscoelastic solids" (``shared/paper``). Scaled variables throughout:
nu = V/V0, w/w0 = G/G0, lam = E_inf/E0 (inf: Kelvin-Voigt), Lam = L/l.

The roots, ``w_ratio``, ``log_gradient`` and ``nu_of_w`` run in a compiled kernel (numba,
loaded on first call, machine code cached on disk) with the pure-numpy code as the reference
(``backend="numpy"``); :func:`kernel_status` says which one is in use.
"""

from gvfit.model._kernel import BACKENDS, Backend
from gvfit.model._kernel import status as kernel_status
from gvfit.model.fields import ElementField, TipFields, tip_fields
from gvfit.model.gradient import LogGradient, dlogw_dlognu, log_gradient, w_ratio_and_slope
from gvfit.model.inverse import nu_of_w
from gvfit.model.limits import (
    Scales,
    eps_ratio_high_velocity,
    eps_ratio_low_velocity,
    high_velocity_onset,
    jump_criterion,
    kelvin_voigt_eps_ratio,
    kelvin_voigt_nu,
    scales,
    w_ratio_high_velocity,
    w_ratio_low_velocity,
    w_ratio_plateau,
    xi_high_velocity,
    xi_low_velocity,
)
from gvfit.model.physical import (
    PhysicalParameters,
    ScaledParameters,
    physical_from_scaled,
    scaled_from_physical,
    transition_energy_density,
)
from gvfit.model.relation import eps_ratio, log_w_ratio_rows, w_inf_ratio, w_ratio
from gvfit.model.roots import ROOT_METHODS, CubicRoots, RootMethod, roots, xi

__all__ = [
    "BACKENDS",
    "Backend",
    "kernel_status",
    "log_w_ratio_rows",
    "ElementField",
    "LogGradient",
    "PhysicalParameters",
    "ScaledParameters",
    "TipFields",
    "physical_from_scaled",
    "scaled_from_physical",
    "tip_fields",
    "transition_energy_density",
    "ROOT_METHODS",
    "CubicRoots",
    "RootMethod",
    "Scales",
    "dlogw_dlognu",
    "w_ratio_and_slope",
    "eps_ratio",
    "eps_ratio_high_velocity",
    "eps_ratio_low_velocity",
    "high_velocity_onset",
    "jump_criterion",
    "kelvin_voigt_eps_ratio",
    "kelvin_voigt_nu",
    "log_gradient",
    "nu_of_w",
    "roots",
    "scales",
    "w_inf_ratio",
    "w_ratio",
    "w_ratio_high_velocity",
    "w_ratio_low_velocity",
    "w_ratio_plateau",
    "xi",
    "xi_high_velocity",
    "xi_low_velocity",
]
