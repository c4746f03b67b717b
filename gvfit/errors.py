"""The exception types gvfit raises on purpose, and how their messages name options.

Every error caused by user input or by a result that must not be trusted derives from
:class:`GvfitError`, so lab scripts can catch exactly gvfit's own failures. Errors carry
their data as attributes (as emcee's ``AutocorrError.tau`` does), not only in the message.

The library speaks Python: a message that blames or suggests an option names the keyword
argument (``accept_range={'G'}``, ``sheet='NAME'``), never a command-line flag. Each such
place is a :class:`Keyword` in the error's ``keywords``, so a caller with another way of
spelling options (the command line: ``--accept-range G``) can say it its own way.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any, TypeVar

__all__ = ["GvfitError", "Keyword", "ModelDomainError", "caused_by_interrupt", "keyword"]


@dataclass(frozen=True)
class Keyword:
    """One place where a message names a keyword argument.

    Attributes
    ----------
    name : str
        The keyword, e.g. ``"accept_range"`` (of :func:`gvfit.load`), ``"mcmc"`` (of
        :func:`gvfit.fit`), or a metadata key such as ``"sample_height"``. ``"metadata"``
        marks the metadata given as keyword arguments as a whole (the text then is
        ``"keyword argument"``).
    value : object
        The value the message suggests or blames, in its Python form (``{"G"}``, ``","``,
        ``{"V": "mm/s"}``, ``False``); None when the message names the keyword alone.
    text : str
        Exactly how the message spells it, e.g. ``"accept_range={'G'}"``.
    """

    name: str
    value: Any = field(default=None, compare=False)
    text: str = ""

    def __str__(self) -> str:
        return self.text


def _python(value: Any) -> str:
    if isinstance(value, set | frozenset):  # sorted: the same text on every run
        return "{" + ", ".join(repr(v) for v in sorted(value, key=str)) + "}"
    return repr(value)


def keyword(name: str, value: Any = None) -> Keyword:
    """The keyword ``name`` as a message spells it: ``name=`` or ``name=<value>``.

    ``keyword("accept_range", {"G"})`` is ``accept_range={'G'}``; ``keyword("sheet")`` is
    ``sheet=``.

    Parameters
    ----------
    name : str
        The keyword argument (or metadata key) the message names, e.g. ``"accept_range"``.
    value : object, optional
        The value the message suggests or blames, in its Python form; None (default) names the
        keyword alone.

    Returns
    -------
    Keyword
        The keyword with its message text (``name=`` or ``name=<value>``; sets are written sorted).
    """
    return Keyword(name, value, f"{name}=" if value is None else f"{name}={_python(value)}")


E = TypeVar("E", bound="GvfitError")


class GvfitError(Exception):
    """Base class of every error gvfit raises on purpose.

    Attributes
    ----------
    keywords : tuple of Keyword
        Every keyword argument the message names (see the module notes); empty when it
        names none.
    """

    keywords: tuple[Keyword, ...] = ()

    def naming(self: E, *keywords: Keyword) -> E:
        """Record the keywords the message names; returns the error (``raise E(...).naming(k)``).

        Parameters
        ----------
        *keywords : Keyword
            Added after those already recorded.

        Returns
        -------
        GvfitError
            This error (of its own class), for ``raise``.
        """
        self.keywords = (*self.keywords, *keywords)
        return self

    @property
    def option(self) -> str | None:
        """The first keyword the message names (e.g. ``"accept_range"``), or None."""
        return self.keywords[0].name if self.keywords else None


def keywords_of(*groups: Iterable[Keyword]) -> tuple[Keyword, ...]:
    """The keywords of several groups (problems, errors), each once, in order.

    Parameters
    ----------
    *groups : iterable of Keyword
        Groups of keywords (e.g. the ``keywords`` of several problems or errors).

    Returns
    -------
    tuple of Keyword
        Every distinct keyword, in order of first appearance.
    """
    return tuple(dict.fromkeys(k for g in groups for k in g))


class ModelDomainError(GvfitError, ValueError):
    """A model input lies outside the model's domain (e.g. lambda <= 1, Lambda < 1, nu < 0).

    Subclasses ``ValueError`` so that numpy-style callers catching ``ValueError`` keep working.
    """


def caused_by_interrupt(exc: BaseException) -> bool:
    """True when a KeyboardInterrupt is in ``exc``'s chain of causes.

    An extension module interrupted while it initialises (pybind11 modules of scipy and
    matplotlib, for instance) raises ``ImportError("initialization failed")`` from the
    KeyboardInterrupt: that is the user's Ctrl-C, not a failure to fall back from or a bug.

    Parameters
    ----------
    exc : BaseException
        The exception caught.

    Returns
    -------
    bool
        Whether ``exc`` or one of its ``__cause__`` / ``__context__`` is a KeyboardInterrupt.
    """
    seen: set[int] = set()
    e: BaseException | None = exc
    while e is not None and id(e) not in seen:
        if isinstance(e, KeyboardInterrupt):
            return True
        seen.add(id(e))
        e = e.__cause__ or e.__context__
    return False
