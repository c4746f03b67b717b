"""The library's messages, addressed to a command-line user.

The library names options as Python keyword arguments (``accept_range={'G'}``,
``decimal=','``) and records each such place as a :class:`gvfit.errors.Keyword` on the error
(or on each :class:`gvfit.data.problems.Problem`). Here each is said as the flag that sets it
(``--accept-range G``, ``--decimal-comma``): :func:`for_command_line` is what every command
prints for a gvfit error.
"""

from __future__ import annotations

import shlex
from collections.abc import Iterable, Mapping
from typing import Any

from gvfit.errors import Keyword

# keyword of gvfit.load / gvfit.fit / run_batch -> its flag, where the flag is not the keyword
# with dashes (the metadata flags are those of gvfit.cli.options.metadata_flags)
_FLAGS = {
    "units": "--unit",
    "columns": "--column",
    "accept_range": "--accept-range",
    "decimal": "--decimal-comma",
    "mcmc": "--no-mcmc",
}


def _flag(name: str) -> str:
    if name in _FLAGS:
        return _FLAGS[name]
    from gvfit.cli.options import metadata_flags

    return metadata_flags().get(name, "--" + name.replace("_", "-"))


def _pairs(flag: str, value: Mapping[Any, Any]) -> str:
    return " ".join(f"{flag} {shlex.quote(f'{k}={v}')}" for k, v in value.items())


def flag_text(kw: Keyword) -> str:
    """How a command line says keyword ``kw``: ``accept_range={'G'}`` -> ``--accept-range G``.

    Parameters
    ----------
    kw : Keyword
        A keyword a library message names.

    Returns
    -------
    str
        The flag, with its value when the keyword has one.
    """
    name, value = kw.name, kw.value
    if name == "metadata":  # the metadata the flags gave, as a whole
        return "command line"
    if name == "decimal":
        return "without --decimal-comma" if value == "." else "--decimal-comma"
    if name == "mcmc":
        return "without --no-mcmc" if value is True else "--no-mcmc"
    flag = _flag(name)
    if value is None:
        return flag
    if isinstance(value, Mapping):
        return _pairs(flag, value)
    if isinstance(value, set | frozenset | tuple | list):
        if name == "accept_range":  # one flag per name
            return " ".join(f"{flag} {shlex.quote(str(v))}" for v in sorted(value, key=str))
        return f"{flag} {shlex.quote(','.join(map(str, value)))}"
    return f"{flag} {shlex.quote(str(value))}"


def say(text: str, keywords: Iterable[Keyword]) -> str:
    """``text`` with each keyword it names said as its flag (:func:`flag_text`).

    Parameters
    ----------
    text : str
        A library message.
    keywords : iterable of Keyword
        The keywords the message names (longest text replaced first).

    Returns
    -------
    str
        The message as the command line says it.
    """
    # longest first: a keyword's text never replaces part of a longer one's
    for kw in sorted(set(keywords), key=lambda k: -len(k.text)):
        if kw.text:
            text = text.replace(kw.text, flag_text(kw))
    return text


def for_command_line(exc: BaseException) -> str:
    """The message of ``exc`` with the keywords it names said as flags.

    Parameters
    ----------
    exc : BaseException
        An error; its ``keywords`` attribute (when present) lists the keywords it names.

    Returns
    -------
    str
        The message for a command-line user.
    """
    return say(str(exc), getattr(exc, "keywords", ()))
