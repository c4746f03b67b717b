"""Reading a file's bytes and dispatching to the reader for its format."""

from __future__ import annotations

from pathlib import Path

from gvfit.data.digest import sha256_bytes
from gvfit.data.json_table import read_json_table
from gvfit.data.options import ReadOptions
from gvfit.data.problems import ProblemLog
from gvfit.data.raw import Format, RawTable
from gvfit.data.text_table import read_text_table
from gvfit.errors import keyword

SUFFIXES: dict[str, Format] = {
    ".csv": "csv",
    ".tsv": "tsv",
    ".tab": "tsv",
    ".txt": "txt",
    ".dat": "txt",
    ".xlsx": "xlsx",
    ".xlsm": "xlsx",
    ".json": "json",
}


def format_of(path: Path) -> Format | None:
    """The table format a file name says, or None.

    Parameters
    ----------
    path : pathlib.Path
        A file path.

    Returns
    -------
    {"csv", "tsv", "txt", "json", "xlsx"} or None
        The format its suffix (case-insensitive) names, None for any other suffix.
    """
    return SUFFIXES.get(path.suffix.lower())


def read_bytes(path: Path, log: ProblemLog) -> bytes | None:
    """The file's bytes, or None (with a problem) if it cannot be read.

    Parameters
    ----------
    path : pathlib.Path
        The file.
    log : ProblemLog
        Receives a problem when the file is missing, a directory or unreadable.

    Returns
    -------
    bytes or None
        The file's contents, None if it cannot be read.
    """
    try:
        return path.read_bytes()
    except FileNotFoundError:
        log.add(None, None, "no such file")
    except IsADirectoryError:
        log.add(None, None, "is a directory, not a data file")
    except OSError as exc:
        log.add(None, None, f"cannot be read ({exc.strerror or exc})")
    return None


def read_raw(path: Path, options: ReadOptions, log: ProblemLog) -> tuple[RawTable | None, str | None]:
    """Read any supported table file; return the raw table (or None) and the file's hash.

    Parameters
    ----------
    path : pathlib.Path
        The table file; its suffix says the format.
    options : ReadOptions
        Sheet, decimal separator and delimiter (the options that do not apply to the format are
        reported).
    log : ProblemLog
        Receives every problem.

    Returns
    -------
    raw : RawTable or None
        The table, None if it cannot be read.
    digest : str or None
        Hex SHA-256 of the file's bytes, None if they could not be read.
    """
    fmt = format_of(path)
    if path.is_dir():
        log.add(None, None, f"is a directory, not a data file (name the files in it, e.g. {path / '*.csv'})")
        return None, None
    if fmt is None:
        log.add(None, None, f"unsupported file type {path.suffix!r}; gvfit reads {', '.join(sorted(SUFFIXES))}")
        return None, None
    data = read_bytes(path, log)
    if data is None:
        return None, None
    digest = sha256_bytes(data)
    if not data.strip():
        log.add(None, None, "is empty")
        return None, digest
    if fmt == "xlsx":
        if options.decimal != "." or options.delimiter is not None:
            kws = (keyword("decimal"), keyword("delimiter"))
            log.add(None, None, f"{kws[0]} and {kws[1]} apply to text files, not to .xlsx", keywords=kws)
        from gvfit.data.xlsx_table import read_xlsx_table  # openpyxl (~0.3 s) for .xlsx only

        return read_xlsx_table(log.file, data, options.sheet, log), digest
    if options.sheet is not None:
        kw = keyword("sheet", options.sheet)
        log.add(None, None, f"{kw} given, but a {fmt} file has no sheets", keywords=(kw,))
    if fmt == "json":
        return read_json_table(log.file, data, log), digest
    return read_text_table(log.file, data, fmt, options.delimiter, log), digest
