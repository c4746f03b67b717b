"""From a Measurement to Zener-model parameters with honest uncertainty (issue 4).

``gvfit.fit(measurement, ...)`` -> :class:`FitResult`. Imports lmfit and emcee (never
matplotlib); ``import gvfit`` does not import this package.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

# name -> defining module. Lazy (PEP 562): importing one light module of this package (the
# errors, the option choices) does not import lmfit and emcee.
_EXPORTS: dict[str, str] = {
    "fit": "gvfit.fitting.front",
    "KnownPhysical": "gvfit.fitting.derived",
    "Estimate": "gvfit.fitting.derived",
    "FitError": "gvfit.fitting.errors",
    "NotFinalWarning": "gvfit.fitting.errors",
    "LogNormal": "gvfit.fitting.priors",
    "LogUniform": "gvfit.fitting.priors",
    "FitResult": "gvfit.fitting.result",
    "GateCriteria": "gvfit.fitting.sampling",
}

if TYPE_CHECKING:
    from gvfit.fitting.derived import Estimate, KnownPhysical
    from gvfit.fitting.errors import FitError, NotFinalWarning
    from gvfit.fitting.front import fit
    from gvfit.fitting.priors import LogNormal, LogUniform
    from gvfit.fitting.result import FitResult
    from gvfit.fitting.sampling import GateCriteria

__all__ = [
    "FitError",
    "FitResult",
    "GateCriteria",
    "KnownPhysical",
    "LogNormal",
    "LogUniform",
    "NotFinalWarning",
    "Estimate",
    "fit",
]


def __getattr__(name: str) -> Any:
    if name == "Summary":  # the former name of Estimate
        import warnings

        warnings.warn(
            "gvfit.fitting.Summary is deprecated: use gvfit.fitting.Estimate (the same class)",
            DeprecationWarning,
            stacklevel=2,
        )
        from gvfit.fitting.derived import Estimate

        return Estimate
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'gvfit.fitting' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_EXPORTS})
