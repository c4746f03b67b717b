"""The errors the batch runner raises on purpose."""

from __future__ import annotations

from typing import TYPE_CHECKING

from gvfit.errors import GvfitError

if TYPE_CHECKING:
    from gvfit.batch.summary import BatchSummary


class BatchError(GvfitError, ValueError):
    """A batch cannot start: output folders that collide, a bad option.

    ``value`` carries the offending value when there is one.

    Parameters
    ----------
    message : str
        What is wrong and the rule it broke.
    value : object, optional
        The offending value (kept as the attribute ``value``); None when there is none.
    """

    def __init__(self, message: str, value: object = None) -> None:
        super().__init__(message)
        self.value = value


class BatchInterrupted(KeyboardInterrupt):
    """The batch was interrupted (Ctrl-C); ``summary`` holds what finished.

    A ``KeyboardInterrupt``, so code that does not know the batch still sees an interrupt.
    The summary files are written before it is raised.

    Parameters
    ----------
    summary : BatchSummary
        The outcomes of the datasets that finished (kept as the attribute ``summary``).
    """

    def __init__(self, summary: BatchSummary) -> None:
        super().__init__("interrupted")
        self.summary = summary
