"""``gvfit validate FILE...``: check data files; print a summary per file, or every problem.

Exit status 0 when every file is valid, 2 when any has a problem. A valid file that
``gvfit fit`` cannot use whole (too few rows, a formulation with too few rows) gets
``WARNING:`` lines under its summary and keeps exit 0. Metadata flags
(``--sample-height 10mm``, ``--temperature 23degC``, ...) are made from the properties of
``measurement_metadata.schema.json`` and apply to every file named.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from gvfit.cli.options import add_load_options, load_kwargs
from gvfit.data.options import read_options


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``gvfit validate``.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The sub-parsers of the top-level ``gvfit`` parser.

    Returns
    -------
    argparse.ArgumentParser
        The ``validate`` sub-parser.
    """
    p = subparsers.add_parser(
        "validate",
        help="check G-V data files and summarise them",
        description="Check fixed-grip G-V data files (.csv .tsv .txt .xlsx .json), their "
        "sidecar metadata and stress-strain curves. Prints a summary per file (exit 0) or "
        "every problem found with file, line, column and rule (exit 2). The reading options "
        "and metadata flags are the same for gvfit fit, batch, compare and report.",
    )
    p.add_argument("files", nargs="+", metavar="FILE")
    add_load_options(p)
    return p


def run(args: argparse.Namespace) -> int:
    """Validate each file; print summaries (with warnings) to stdout, problems to stderr.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options: the files and the reading and metadata options.

    Returns
    -------
    int
        0 when every file is valid, 2 when any has a problem.
    """
    from gvfit.cli.messages import for_command_line, say
    from gvfit.data.metadata import KEYWORD_ARGUMENTS
    from gvfit.data.problems import DataError
    from gvfit.data.readiness import fit_warnings
    from gvfit.data.summary import validate
    from gvfit.fitting.inputs import MIN_POINTS

    options, metadata = read_options(load_kwargs(args))
    status = 0
    for f in args.files:
        try:
            summary = validate(f, options=options, metadata=metadata)
        except DataError as exc:
            status = 2
            print(f"{f}: INVALID, {for_command_line(exc)}", file=sys.stderr)
            continue
        print(say(str(summary), (KEYWORD_ARGUMENTS,)))  # the flags' metadata: "command line"
        for warning in fit_warnings(summary, MIN_POINTS):
            print(f"  WARNING: {warning}")
    return status
