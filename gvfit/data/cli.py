"""``gvfit validate FILE...``: check data files; print a summary per file, or every problem.

Exit status 0 when every file is valid, 2 when any has a problem. Metadata flags
(``--sample-height 10mm``, ``--temperature 23degC``, ...) are made from the properties of
``measurement_metadata.schema.json`` and apply to every file named.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from gvfit.data.names import metadata_keys
from gvfit.data.options import ReadOptions
from gvfit.data.problems import DataError
from gvfit.data.summary import validate

_CLI_TYPES = ("string", "boolean", "integer")


def _metadata_flags() -> dict[str, str]:
    """Metadata key -> flag, for every key a command line can give as text."""
    out = {}
    for key, spec in metadata_keys().items():
        if spec.schema.get("$ref") == "#/$defs/quantity" or spec.schema.get("type") in _CLI_TYPES:
            out[key] = "--" + key.replace("_", "-").lower()
    return out


def _pairs(values: list[str] | None, what: str) -> dict[str, str]:
    out = {}
    for v in values or []:
        key, sep, val = v.partition("=")
        if not sep or not key.strip() or not val.strip():
            raise DataError.single(f"--{what} {v!r}: write {what.upper()}=VALUE, e.g. "
                                   + ("V=mm/s" if what == "unit" else "'v_crack [mm/s]=V'"))
        out[key.strip()] = val.strip()
    return out


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``gvfit validate``."""
    p = subparsers.add_parser(
        "validate", help="check G-V data files and summarise them",
        description="Check fixed-grip G-V data files (.csv .tsv .txt .xlsx .json), their "
        "sidecar metadata and stress-strain curves. Prints a summary per file (exit 0) or "
        "every problem found with file, line, column and rule (exit 2).",
    )
    p.add_argument("files", nargs="+", metavar="FILE")
    p.add_argument("--sheet", help="sheet of an .xlsx workbook")
    p.add_argument("--decimal-comma", action="store_true",
                   help="numbers use a decimal comma (0,52); fields are then ';'-separated")
    p.add_argument("--delimiter", help="field delimiter of a text table (default: detected)")
    p.add_argument("--unit", action="append", metavar="COLUMN=UNIT",
                   help="unit of a column whose header has none, by role or header "
                   "(repeatable), e.g. --unit V=mm/s")
    p.add_argument("--column", action="append", metavar="HEADER=ROLE",
                   help="role of a column with an unrecognised name (repeatable)")
    meta = p.add_argument_group("metadata (measurement_metadata.schema.json)")
    for key, flag in _metadata_flags().items():
        desc = str(metadata_keys()[key].schema.get("description", ""))
        meta.add_argument(flag, dest=f"meta_{key}", metavar="VALUE",
                          help=desc.replace("%", "%%"))
    return p


def run(args: argparse.Namespace) -> int:
    """Validate each file; print summaries to stdout and problems to stderr."""
    options = ReadOptions(sheet=args.sheet, decimal="," if args.decimal_comma else ".",
                          delimiter=args.delimiter, units=_pairs(args.unit, "unit"),
                          columns=_pairs(args.column, "column"))
    metadata = {k: getattr(args, f"meta_{k}") for k in _metadata_flags()
                if getattr(args, f"meta_{k}", None) is not None}
    status = 0
    for f in args.files:
        try:
            summary = validate(f, options=options, metadata=metadata, cli=True)
        except DataError as exc:
            status = 2
            print(f"{f}: INVALID, {exc}", file=sys.stderr)
            continue
        print(summary)
    return status
