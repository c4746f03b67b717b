"""From a Measurement to Zener-model parameters with honest uncertainty.

``gvfit.fit(measurement, ...)`` -> :class:`FitResult`. Imports lmfit and emcee (never
matplotlib); ``import gvfit`` does not import this package.
"""

from gvfit.fitting.derived import KnownPhysical, Summary
from gvfit.fitting.errors import FitError, NotFinalWarning
from gvfit.fitting.front import fit
from gvfit.fitting.priors import LogNormal, LogUniform
from gvfit.fitting.result import FitResult
from gvfit.fitting.sampling import GateCriteria

__all__ = ["FitError", "FitResult", "GateCriteria", "KnownPhysical", "LogNormal",
           "LogUniform", "NotFinalWarning", "Summary", "fit"]
