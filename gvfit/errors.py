"""The exception types gvfit raises on purpose.

Every error caused by user input or by a result that must not be trusted derives from
:class:`GvfitError`, so lab scripts can catch exactly gvfit's own failures. Errors carry
their data as attributes (as emcee's ``AutocorrError.tau`` does), not only in the message.
"""

from __future__ import annotations


class GvfitError(Exception):
    """Base class of every error gvfit raises on purpose."""


class ModelDomainError(GvfitError, ValueError):
    """A model input lies outside the model's domain (e.g. lambda <= 1, Lambda < 1, nu < 0).

    Subclasses ``ValueError`` so that numpy-style callers catching ``ValueError`` keep working.
    """
