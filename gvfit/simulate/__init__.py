"""Direct simulation of the discrete minimal lattice model (Supplement Secs. II-III).

An independent check of the exact relation: the exact w-V curve is the a -> 0, overdamped
limit of this lattice. Pure numpy/scipy; imports :mod:`gvfit.model` only.
"""

from gvfit.simulate.check import RUBBER_SPACING, LatticeVerdict, lattice_check
from gvfit.simulate.continuum import continuum_eps_ratio, travelling_wave
from gvfit.simulate.lattice import SimulationError
from gvfit.simulate.result import STATUSES, LatticeResult, Status
from gvfit.simulate.steady import METHODS, Method, simulate

__all__ = [
    "METHODS",
    "RUBBER_SPACING",
    "STATUSES",
    "LatticeResult",
    "LatticeVerdict",
    "Method",
    "SimulationError",
    "Status",
    "continuum_eps_ratio",
    "lattice_check",
    "simulate",
    "travelling_wave",
]
