"""Problems found in input data, and the error that carries all of them.

A loader never stops at the first bad cell: it collects a :class:`Problem` for every rule
broken anywhere in a file and raises one :class:`DataError` holding them all, so a lab
fixes a file in one pass. Each problem names the file, the 1-based line as an editor shows
it (the row number for a spreadsheet; comment and header lines count), the column and the
rule, and renders as ``file:line: column 'G [kJ/m^2]': rule`` so editors can jump to it.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace

from gvfit.errors import GvfitError, Keyword, keywords_of


@dataclass(frozen=True)
class Problem:
    """One rule broken by one place in an input.

    Attributes
    ----------
    file : str
        The file as the user named it.
    line : int or None
        1-based line as an editor shows it (spreadsheet: row number); None when the problem
        concerns the whole file (e.g. an unknown sheet) or a keyword argument.
    column : str or None
        The column header as written (spreadsheet: with its letter); None for problems of
        metadata (the rule then names the key) or of the whole file.
    rule : str
        What is wrong and, where it helps, what to do about it.
    keywords : tuple of Keyword
        The keyword arguments the rule names (``decimal=','``), so that a caller that
        spells options otherwise can say it its own way (see :mod:`gvfit.errors`).
    """

    file: str
    line: int | None
    column: str | None
    rule: str
    keywords: tuple[Keyword, ...] = ()

    def __str__(self) -> str:
        where = self.file if self.line is None else f"{self.file}:{self.line}"
        if self.column is not None:
            where += f": column {self.column!r}"
        return f"{where}: {self.rule}"


class DataError(GvfitError, ValueError):
    """Input data break one or more rules; ``problems`` lists every one found.

    Parameters
    ----------
    problems : iterable of Problem
        At least one.
    keywords : iterable of Keyword, optional
        Keyword arguments the message names besides those its problems name.

    Raises
    ------
    ValueError
        If ``problems`` is empty.
    """

    def __init__(self, problems: Iterable[Problem], keywords: Iterable[Keyword] = ()) -> None:
        self.problems: tuple[Problem, ...] = tuple(problems)
        if not self.problems:
            raise ValueError("DataError needs at least one problem")
        super().__init__(self._message())
        self.keywords = keywords_of(*(p.keywords for p in self.problems), keywords)

    @classmethod
    def single(cls, rule: str, file: str = "(arguments)", keywords: tuple[Keyword, ...] = ()) -> DataError:
        """An error with one problem that belongs to no file line (e.g. a bad option).

        Parameters
        ----------
        rule : str
            The rule broken, as the message states it.
        file : str
            What the problem belongs to (default ``"(arguments)"``: the call's arguments).
        keywords : tuple of Keyword
            The keyword arguments the message names.

        Returns
        -------
        DataError
        """
        return cls([Problem(file, None, None, rule, keywords)])

    def _message(self) -> str:
        n = len(self.problems)
        head = "1 problem" if n == 1 else f"{n} problems"
        return head + ":\n" + "\n".join(f"  {p}" for p in self.problems)


def named_in(rule: str, candidates: Iterable[Keyword]) -> tuple[Keyword, ...]:
    """The ``candidates`` that ``rule`` names (for rules made by functions that return text).

    Parameters
    ----------
    rule : str
        The text of a rule.
    candidates : iterable of Keyword
        Keywords the rule may name.

    Returns
    -------
    tuple of Keyword
        Those whose text occurs in ``rule``.
    """
    return tuple(k for k in candidates if k.text in rule)


class ProblemLog:
    """Collects problems while a file is read; :meth:`raise_if_any` ends the collection.

    Parameters
    ----------
    file : str
        How problems name the file being read (its display name).

    Attributes
    ----------
    file : str
        The ``file`` given.
    problems : list of Problem
        The problems recorded so far, in the order they were found.
    keywords : list of Keyword
        Keywords recorded with :meth:`names`, which rules of this log may name.
    """

    def __init__(self, file: str) -> None:
        self.file = file
        self.problems: list[Problem] = []
        self.keywords: list[Keyword] = []

    def add(
        self,
        line: int | None,
        column: str | None,
        rule: str,
        file: str | None = None,
        keywords: tuple[Keyword, ...] = (),
    ) -> None:
        """Record a problem in this log's file (or in ``file``, e.g. a sidecar).

        ``keywords`` are the keyword arguments ``rule`` names (see :class:`Problem`).

        Parameters
        ----------
        line : int or None
            1-based line of the file, None for the file as a whole.
        column : str or None
            Header of the column, None for the whole row or file.
        rule : str
            The rule broken, as the message states it.
        file : str or None, optional
            The file the problem is in; None: this log's file.
        keywords : tuple of Keyword, optional
            Keyword arguments that ``rule`` names.
        """
        self.problems.append(Problem(file or self.file, line, column, rule, keywords))

    def names(self, keyword: Keyword) -> None:
        """Record a keyword that rules of this log may name.

        E.g. the label of the metadata given as keyword arguments: each problem whose rule
        names it carries it.

        Parameters
        ----------
        keyword : Keyword
            A keyword that rules added later may name.
        """
        if keyword not in self.keywords:
            self.keywords.append(keyword)

    def extend(self, problems: Iterable[Problem]) -> None:
        """Record problems found elsewhere (e.g. in a stress-strain curve file).

        Parameters
        ----------
        problems : iterable of Problem
            Problems (each naming its own file), appended in order.
        """
        self.problems.extend(problems)

    def __bool__(self) -> bool:
        return bool(self.problems)

    def raise_if_any(self) -> None:
        """Raise :class:`DataError` with every problem recorded so far, if there is one.

        Raises
        ------
        DataError
            Listing every problem recorded (this file's first, by line), when there is any.
        """
        if self.problems:
            problems = [
                replace(p, keywords=keywords_of(p.keywords, named_in(p.rule, self.keywords))) for p in self.problems
            ]
            # stable: problems of one line stay in the order they were found
            raise DataError(sorted(problems, key=lambda p: (p.file != self.file, p.line or 0)))
