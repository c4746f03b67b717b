r"""Reading delimited (.csv, .tsv) and whitespace-separated (.txt) text tables.

Lines are counted as an editor counts them (``\n``, ``\r\n`` or ``\r`` ends a line). Lines
starting with ``#`` are comments, kept with their line numbers (``# key: value`` lines may
carry metadata); blank lines hold no numbers and are only recorded. The first other line is
the header. A data row with more or fewer fields than the header is an error, never cut or
padded. Quoted fields may not span lines.
"""

from __future__ import annotations

import csv
import re
from collections import Counter

from gvfit.data.cells import DECIMAL_COMMA
from gvfit.data.problems import ProblemLog, named_in
from gvfit.data.raw import Format, RawRow, RawTable

ENCODINGS: tuple[str, ...] = ("utf-8-sig", "utf-16", "cp1252", "latin-1")
_LINE_BREAK = re.compile(r"\r\n|\r|\n")
_NUMERIC_START = re.compile(r"^\s*[+-]?(?:\d|\.\d)")
_BOMS = (
    (b"\xff\xfe\x00\x00", "utf-32"),
    (b"\x00\x00\xfe\xff", "utf-32"),
    (b"\xff\xfe", "utf-16"),
    (b"\xfe\xff", "utf-16"),
)


def _utf16_without_bom(data: bytes) -> str | None:
    """Guess the encoding of UTF-16 text without a byte-order mark.

    Returns "utf-16-le" or "utf-16-be" when every other byte is NUL (mostly-ASCII text),
    else None.
    """
    if len(data) < 4 or len(data) % 2:
        return None
    even, odd = data[0::2], data[1::2]
    for zeros, enc in ((odd, "utf-16-le"), (even, "utf-16-be")):
        if zeros.count(0) >= 0.9 * len(zeros):
            return enc
    return None


def decode(data: bytes, log: ProblemLog) -> tuple[str, str] | None:
    """Decode a text file; None (with a problem) when it is not text.

    UTF-32/UTF-16 with a byte-order mark, and UTF-16 without one (recognised by its NUL
    bytes), are read as such; else UTF-8 (with or without BOM), Windows-1252, and Latin-1
    for the bytes Windows-1252 leaves undefined. The encoding used is kept in the provenance.

    Parameters
    ----------
    data : bytes
        The file's bytes.
    log : ProblemLog
        Receives a problem when the bytes are not text.

    Returns
    -------
    tuple of (str, str) or None
        The text and the name of the encoding used; None if not text.
    """
    for bom, enc in _BOMS:
        if data.startswith(bom):
            try:
                return data.decode(enc), enc
            except UnicodeDecodeError as exc:
                log.add(
                    None,
                    None,
                    f"starts with a {enc.upper()} byte-order mark but is not "
                    f"valid {enc.upper()} ({exc.reason} at byte {exc.start}): save it as "
                    "UTF-8",
                )
                return None
    if b"\x00" in data:
        enc16 = _utf16_without_bom(data)
        if enc16 is not None:
            try:
                return data.decode(enc16), enc16
            except UnicodeDecodeError:
                pass
        log.add(
            None,
            None,
            "contains NUL bytes: this is a binary file, not a text table (if "
            "it is UTF-16 or UTF-32 text, save it as UTF-8)",
        )
        return None
    for enc in ("utf-8-sig", "cp1252", "latin-1"):
        try:
            return data.decode(enc), enc
        except UnicodeDecodeError:
            continue
    log.add(None, None, f"is not text in any of the encodings {', '.join(ENCODINGS)}")
    return None


def split_lines(text: str) -> list[str]:
    """Lines as an editor shows them (a final line break does not start a new line).

    Parameters
    ----------
    text : str
        Decoded text, with any line breaks.

    Returns
    -------
    list of str
        The lines without their line breaks.
    """
    lines = _LINE_BREAK.split(text)
    if lines and lines[-1] == "":
        lines.pop()
    return lines


def _sniff_delimiter(header: str) -> str:
    counts = {d: header.count(d) for d in (",", ";", "\t")}
    best = max(counts, key=lambda d: counts[d])
    return best if counts[best] else ","


def _split_delimited(line: str, delimiter: str) -> list[str] | None:
    if line.count('"') % 2:
        return None
    return [f.strip() for f in next(csv.reader([line], delimiter=delimiter))]


def _header_candidates(line: str) -> list[list[str]]:
    """Ways to split a whitespace-table header: tabs, runs of 2+ spaces, bracket-aware words."""
    out = []
    if "\t" in line:
        out.append([f.strip() for f in line.split("\t") if f.strip()])
    out.append([f for f in re.split(r"\s{2,}", line.strip()) if f])
    words: list[str] = []
    depth = 0
    current = ""
    for ch in line.strip():
        if ch in "[(":
            depth += 1
        elif ch in "])" and depth:
            depth -= 1
        if ch.isspace() and depth == 0:
            if current:
                words.append(current)
            current = ""
        else:
            current += ch
    if current:
        words.append(current)
    out.append(words)
    return out


def read_text_table(file: str, data: bytes, fmt: Format, delimiter: str | None, log: ProblemLog) -> RawTable | None:
    r"""Read a .csv/.tsv/.txt table; problems go to ``log``; None if there is no table at all.

    Parameters
    ----------
    file : str
        The file's name, for messages and the table's provenance.
    data : bytes
        The file's raw bytes (the encoding is detected).
    fmt : {"csv", "tsv", "txt"}
        The file's format.
    delimiter : str or None
        Field delimiter; None picks ``\t`` for .tsv, whitespace for .txt and, for .csv, the
        most frequent of ``,``, ``;`` and tab in the header line.
    log : ProblemLog
        Collects the problems found (each naming file, line, column and rule).

    Returns
    -------
    RawTable or None
        The table (cells as text), None when there is none.
    """
    decoded = decode(data, log)
    if decoded is None:
        return None
    text, encoding = decoded
    comments: list[tuple[int, str]] = []
    blank: list[int] = []
    body: list[tuple[int, str]] = []
    for i, line in enumerate(split_lines(text), start=1):
        stripped = line.strip()
        if stripped.startswith("#"):
            comments.append((i, stripped[1:].strip()))
        elif not stripped:
            blank.append(i)
        else:
            body.append((i, line))
    if not body:
        log.add(
            None,
            None,
            "is empty: no header line and no data rows"
            if not comments
            else "has only comment lines: no header and no data rows",
        )
        return None
    header_line, header_text = body[0]
    if _NUMERIC_START.match(header_text):
        hint = ""
        if comments and comments[-1][0] < header_line:
            hint = f"; line {comments[-1][0]} '# {comments[-1][1]}' looks like a commented-out header: remove its '#'"
        log.add(
            header_line,
            None,
            "no header line: the first non-comment line starts with a"
            " number; add a header naming the columns, e.g. 'V [mm/s],G [kJ/m^2]'" + hint,
        )
        return None
    if fmt == "tsv" and delimiter is None:
        delimiter = "\t"
    if fmt == "csv" and delimiter is None:
        delimiter = _sniff_delimiter(header_text)

    split_rows: list[tuple[int, list[str]]] = []
    for line_no, line in body[1:]:
        fields = line.split() if delimiter is None else _split_delimited(line, delimiter)
        if fields is None:
            log.add(line_no, None, "unbalanced quote: a quoted field may not span lines")
            continue
        split_rows.append((line_no, fields))

    if delimiter is None:
        n_data = Counter(len(f) for _, f in split_rows).most_common(1)
        want = n_data[0][0] if n_data else None
        candidates = _header_candidates(header_text)
        header = next((c for c in candidates if len(c) == want), candidates[-1])
    else:
        maybe = _split_delimited(header_text, delimiter)
        if maybe is None:
            log.add(header_line, None, "unbalanced quote in the header line")
            return None
        header = maybe
    # trailing empty header fields from a trailing delimiter ("V,G,") are not columns
    while len(header) > 1 and header[-1] == "":
        header.pop()
    n = len(header)
    rows = []
    for line_no, fields in split_rows:
        extra = fields[n:]
        if len(fields) > n and any(extra):
            rule = _count_rule(len(fields), n, delimiter, fields)
            log.add(line_no, None, rule, keywords=named_in(rule, (DECIMAL_COMMA,)))
            continue
        if len(fields) < n:
            rule = _count_rule(len(fields), n, delimiter, fields)
            log.add(line_no, None, rule, keywords=named_in(rule, (DECIMAL_COMMA,)))
            continue
        rows.append(RawRow(line_no, tuple(f if f != "" else None for f in fields[:n])))
    return RawTable(
        file=file,
        format=fmt,
        header=tuple(header),
        header_line=header_line,
        column_refs=tuple(str(i) for i in range(1, n + 1)),
        rows=tuple(rows),
        comments=tuple(comments),
        encoding=encoding,
        delimiter=delimiter,
        blank_lines=tuple(blank),
    )


def _count_rule(got: int, want: int, delimiter: str | None, fields: list[str]) -> str:
    sep = "whitespace" if delimiter is None else repr(delimiter)
    rule = f"row has {got} fields but the header has {want} (separator {sep})"
    if delimiter == "," and got > want and any(f.isdigit() for f in fields):
        rule += f"; if the file uses decimal commas, separate fields with ';' and pass {DECIMAL_COMMA}"
    return rule
