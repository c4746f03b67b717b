"""The errors the report layer raises on purpose (all derive from ``GvfitError``)."""

from __future__ import annotations

from gvfit.errors import GvfitError


class ReportError(GvfitError, ValueError):
    """A report, comparison or batch cannot be made: missing result, bad option, bad value.

    ``value`` carries the offending value when there is one.

    Parameters
    ----------
    message : str
        What went wrong and the rule it broke.
    value : object, optional
        The offending value (kept as the attribute ``value``); None when there is none.
    """

    def __init__(self, message: str, value: object = None) -> None:
        super().__init__(message)
        self.value = value
