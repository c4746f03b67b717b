"""Direct simulation of the discrete minimal lattice model (Supplement Secs. II-III).

An independent check of the exact relation: the exact w-V curve is the a -> 0, overdamped
limit of this lattice. Pure numpy/scipy; imports :mod:`gvfit.model` only.

The names are loaded lazily (PEP 562), so that building the ``gvfit simulate`` parser imports
no numpy.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

_EXPORTS: dict[str, str] = {
    "RUBBER_SPACING": "gvfit.simulate.check",
    "LatticeVerdict": "gvfit.simulate.check",
    "lattice_check": "gvfit.simulate.check",
    "continuum_eps_ratio": "gvfit.simulate.continuum",
    "travelling_wave": "gvfit.simulate.continuum",
    "SimulationError": "gvfit.simulate.lattice",
    "STATUSES": "gvfit.simulate.result",
    "LatticeResult": "gvfit.simulate.result",
    "Status": "gvfit.simulate.result",
    "METHODS": "gvfit.simulate.choices",
    "Method": "gvfit.simulate.choices",
    "simulate": "gvfit.simulate.steady",
}

if TYPE_CHECKING:
    from gvfit.simulate.check import RUBBER_SPACING, LatticeVerdict, lattice_check
    from gvfit.simulate.choices import METHODS, Method
    from gvfit.simulate.continuum import continuum_eps_ratio, travelling_wave
    from gvfit.simulate.lattice import SimulationError
    from gvfit.simulate.result import STATUSES, LatticeResult, Status
    from gvfit.simulate.steady import simulate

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


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'gvfit.simulate' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
