"""Reading a JSON table (``table.schema.json``) with the line of every row.

The document is ``{"metadata": {...}, "comments": [...], "columns": ["V [mm/s]", ...],
"rows": [[...], ...]}``. The standard ``json`` module gives no positions, so the top-level
object and the ``rows`` array are scanned here value by value with
:meth:`json.JSONDecoder.raw_decode`, which records where each row starts; everything else is
decoded by ``json`` itself. Duplicate keys are an error, not last-one-wins.
"""

from __future__ import annotations

import json
from typing import Any

from gvfit.data.problems import ProblemLog
from gvfit.data.raw import RawRow, RawTable
from gvfit.data.schemas import validator
from gvfit.data.text_table import decode

_WS = " \t\n\r"


class _ScanError(Exception):
    def __init__(self, pos: int, msg: str) -> None:
        self.pos, self.msg = pos, msg


def _line_of(text: str, pos: int) -> int:
    return text.count("\n", 0, pos) + 1


def _skip(text: str, i: int) -> int:
    while i < len(text) and text[i] in _WS:
        i += 1
    return i


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    seen: dict[str, Any] = {}
    for k, v in pairs:
        if k in seen:
            raise ValueError(f"duplicate key {k!r}")
        seen[k] = v
    return seen


def _scan(text: str) -> tuple[dict[str, Any], dict[str, int], list[int]]:
    """Top-level object, the line where each key's value starts, and each row's line."""
    dec = json.JSONDecoder(object_pairs_hook=_no_duplicates)
    i = _skip(text, 0)
    if i >= len(text) or text[i] != "{":
        raise _ScanError(i, 'a JSON table is an object {"columns": [...], "rows": [...]}')
    out: dict[str, Any] = {}
    key_lines: dict[str, int] = {}
    row_lines: list[int] = []
    i = _skip(text, i + 1)
    if i < len(text) and text[i] == "}":
        return out, key_lines, row_lines
    while True:
        if i >= len(text) or text[i] != '"':
            raise _ScanError(i, "expected a key in double quotes")
        key, i = dec.raw_decode(text, i)
        i = _skip(text, i)
        if i >= len(text) or text[i] != ":":
            raise _ScanError(i, "expected ':' after a key")
        i = _skip(text, i + 1)
        if key in out:
            raise _ScanError(i, f"duplicate key {key!r}")
        key_lines[key] = _line_of(text, i)
        if key == "rows" and i < len(text) and text[i] == "[":
            rows: list[Any] = []
            i = _skip(text, i + 1)
            if i < len(text) and text[i] == "]":
                i += 1
            else:
                while True:
                    row_lines.append(_line_of(text, i))
                    value, i = dec.raw_decode(text, i)
                    rows.append(value)
                    i = _skip(text, i)
                    if i < len(text) and text[i] == ",":
                        i = _skip(text, i + 1)
                        continue
                    if i < len(text) and text[i] == "]":
                        i += 1
                        break
                    raise _ScanError(i, "expected ',' or ']' in 'rows'")
            out[key] = rows
        else:
            out[key], i = dec.raw_decode(text, i)
        i = _skip(text, i)
        if i < len(text) and text[i] == ",":
            i = _skip(text, i + 1)
            continue
        if i < len(text) and text[i] == "}":
            break
        raise _ScanError(i, "expected ',' or '}'")
    if _skip(text, i + 1) != len(text):
        raise _ScanError(_skip(text, i + 1), "extra data after the JSON object")
    return out, key_lines, row_lines


def read_json_document(
    file: str, data: bytes, log: ProblemLog
) -> tuple[dict[str, Any], dict[str, int], list[int]] | None:
    """Decode a JSON file's top-level object with key and row lines; None (and problems) if not.

    Parameters
    ----------
    file : str
        How messages name the file.
    data : bytes
        The file's bytes.
    log : ProblemLog
        Receives the decoding or syntax problem, with its line.

    Returns
    -------
    tuple or None
        The top-level object, the line of each top-level key, and the line of each row of
        ``rows``; None if the bytes are not a JSON object.
    """
    decoded = decode(data, log)
    if decoded is None:
        return None
    text = decoded[0]
    try:
        return _scan(text)
    except _ScanError as exc:
        log.add(_line_of(text, exc.pos), None, f"invalid JSON: {exc.msg}")
    except json.JSONDecodeError as exc:
        log.add(exc.lineno, None, f"invalid JSON: {exc.msg} (character {exc.colno})")
    except (ValueError, RecursionError) as exc:
        log.add(None, None, f"invalid JSON: {exc}")
    return None


def read_json_table(file: str, data: bytes, log: ProblemLog) -> RawTable | None:
    """Read a JSON table; problems (including schema violations) go to ``log``.

    Parameters
    ----------
    file : str
        How messages and the table name the file.
    data : bytes
        The file's bytes.
    log : ProblemLog
        Receives every problem (syntax, schema, row length), with its line.

    Returns
    -------
    RawTable or None
        The table, None if it breaks any rule (a row of the wrong length is reported and left out
        of the table, so the log then fails the load).
    """
    doc = read_json_document(file, data, log)
    if doc is None:
        return None
    obj, key_lines, row_lines = doc
    if "columns" not in obj and "rows" not in obj:
        log.add(
            None,
            None,
            "has no 'columns' and no 'rows': not a JSON table "
            "(table.schema.json). If it is the metadata sidecar of a data file, load "
            "the data file instead",
        )
        return None
    before = len(log.problems)
    for err in validator("table").iter_errors(obj):
        path = list(err.path)
        if path and path[0] == "metadata":
            continue  # checked, with the other metadata sources, by gvfit.data.metadata
        line = None
        if path and path[0] == "rows" and len(path) > 1 and isinstance(path[1], int) and path[1] < len(row_lines):
            line = row_lines[path[1]]
        elif path and isinstance(path[0], str):
            line = key_lines.get(path[0])
        where = "".join(f"[{p!r}]" if isinstance(p, str) else f"[{p}]" for p in path)
        log.add(line, None, f"{where or '(top level)'}: {err.message} (table.schema.json)")
    if len(log.problems) > before:
        return None
    header = [c.strip() for c in obj["columns"]]
    n = len(header)
    rows = []
    for line, row in zip(row_lines, obj["rows"], strict=True):
        if len(row) != n:
            log.add(line, None, f"row has {len(row)} values but 'columns' has {n}")
            continue
        rows.append(RawRow(line, tuple(row)))
    comments = tuple((key_lines["comments"], c) for c in obj.get("comments", []))
    return RawTable(
        file=file,
        format="json",
        header=tuple(header),
        header_line=key_lines["columns"],
        column_refs=tuple(str(i) for i in range(1, n + 1)),
        rows=tuple(rows),
        comments=comments,
        metadata=obj.get("metadata"),
        metadata_line=key_lines.get("metadata"),
        encoding="utf-8",
    )
