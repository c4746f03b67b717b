"""From a Measurement to Zener-model parameters with honest uncertainty (issue 4).

``gvfit.fit(measurement, ...)`` -> :class:`gvfit.fitting.result.FitResult`. Imports lmfit
and emcee (never matplotlib); ``import gvfit`` does not import this package.
"""

from gvfit.fitting.errors import FitError

__all__ = ["FitError"]
