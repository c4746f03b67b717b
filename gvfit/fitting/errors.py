"""The errors the fitting layer raises on purpose (all derive from ``GvfitError``)."""

from __future__ import annotations

from gvfit.errors import GvfitError


class FitError(GvfitError, ValueError):
    """A fit cannot be set up or run: bad input data, bad option, impossible start.

    ``value`` carries the offending value when there is one (as emcee's ``AutocorrError.tau``).

    Parameters
    ----------
    message : str
        What is wrong, naming the value and the rule it broke.
    value : object, optional
        The offending value, kept as the attribute ``value``.
    """

    def __init__(self, message: str, value: object = None) -> None:
        super().__init__(message)
        self.value = value


class NotFinalWarning(UserWarning):
    """``gvfit.fit`` returned a result whose status is not "final": its numbers are not results.

    The result's ``diagnostics.reasons`` say why; ``status`` is "not-converged" or
    "least-squares-only".
    """
