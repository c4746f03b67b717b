"""Problems found in input data, and the error that carries all of them.

A loader never stops at the first bad cell: it collects a :class:`Problem` for every rule
broken anywhere in a file and raises one :class:`DataError` holding them all, so a lab
fixes a file in one pass. Each problem names the file, the 1-based line as an editor shows
it (the row number for a spreadsheet; comment and header lines count), the column and the
rule, and renders as ``file:line: column 'G [kJ/m^2]': rule`` so editors can jump to it.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from gvfit.errors import GvfitError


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
    """

    file: str
    line: int | None
    column: str | None
    rule: str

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
    """

    def __init__(self, problems: Iterable[Problem]) -> None:
        self.problems: tuple[Problem, ...] = tuple(problems)
        if not self.problems:
            raise ValueError("DataError needs at least one problem")
        super().__init__(self._message())

    @classmethod
    def single(cls, rule: str, file: str = "(arguments)") -> DataError:
        """An error with one problem that belongs to no file line (e.g. a bad option)."""
        return cls([Problem(file, None, None, rule)])

    def _message(self) -> str:
        n = len(self.problems)
        head = "1 problem" if n == 1 else f"{n} problems"
        return head + ":\n" + "\n".join(f"  {p}" for p in self.problems)


class ProblemLog:
    """Collects problems while a file is read; :meth:`raise_if_any` ends the collection."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.problems: list[Problem] = []

    def add(self, line: int | None, column: str | None, rule: str,
            file: str | None = None) -> None:
        """Record a problem in this log's file (or in ``file``, e.g. a sidecar)."""
        self.problems.append(Problem(file or self.file, line, column, rule))

    def extend(self, problems: Iterable[Problem]) -> None:
        """Record problems found elsewhere (e.g. in a stress-strain curve file)."""
        self.problems.extend(problems)

    def __bool__(self) -> bool:
        return bool(self.problems)

    def raise_if_any(self) -> None:
        """Raise :class:`DataError` with every problem recorded so far, if there is one."""
        if self.problems:
            # stable: problems of one line stay in the order they were found
            raise DataError(sorted(self.problems, key=lambda p: (p.file != self.file,
                                                                 p.line or 0)))
