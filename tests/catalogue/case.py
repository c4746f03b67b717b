"""One kind of bad or tricky input a lab meets, and what gvfit must do with it.

A :class:`Case` writes its files into a fresh folder, runs one ``gvfit`` command there in
process (``gvfit.cli.main``) and states the outcome a user must see: the exit code, words
that must appear on stderr/stdout (regular expressions), and optionally a check of the files
left behind. Every case also forbids a Python traceback (an exception escaping ``main``) and a
"Traceback" on stderr. Case tables live in ``cases_*.py`` modules of this folder, each with a
module-level ``CASES: list[Case]``; ``test_catalogue.py`` runs them all.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path


@dataclass(frozen=True)
class Case:
    """One catalogue entry.

    Parameters
    ----------
    name : str
        Unique, descriptive id (it becomes the pytest id), e.g. ``"G-mislabelled-MJ"``.
    files : dict
        Relative path -> content (``str`` written as UTF-8, ``bytes`` as is).
    argv : list of str
        The command line after ``gvfit`` (paths relative to the case folder).
    exit_code : int
        The documented exit code (0 ok, 2 bad input/usage, 3 not final, 130 interrupted).
    stderr : tuple of str
        Regular expressions that must all be found in stderr.
    stdout : tuple of str
        Regular expressions that must all be found in stdout.
    check : callable, optional
        ``check(folder)`` makes further assertions on the files left behind.
    """

    name: str
    files: dict[str, str | bytes]
    argv: list[str]
    exit_code: int
    stderr: tuple[str, ...] = ()
    stdout: tuple[str, ...] = ()
    check: Callable[[Path], None] | None = field(default=None, compare=False)
