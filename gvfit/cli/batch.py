"""``gvfit batch FILE... --out DIR``: fit many datasets in parallel (see :mod:`gvfit.batch`).

Exit status (:data:`gvfit.cli.EXIT_CODES`): 4 when any dataset failed, else 3 when any
result (fitted now or up to date) is not final, else 0; 2 on bad options, 130 interrupted.
"""

from __future__ import annotations

import argparse
from typing import Any

from gvfit.cli.exit_codes import EXIT_INTERRUPTED
from gvfit.cli.options import add_batch_options, add_guidance_options, settings_from
from gvfit.cli.output import batch_exit_code, print_batch_interrupted, print_batch_summary


def add_parser(sub: Any) -> None:
    """Register ``gvfit batch``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The sub-parsers of the top-level ``gvfit`` parser.
    """
    p = sub.add_parser(
        "batch",
        help="fit many G-V files in parallel (skips up-to-date results)",
        description="Fit every dataset (file, or formulation of a long-format file) "
        "into DIR/<name>/ with its report; one failing dataset is reported and does "
        "not stop the batch; results are written atomically; a re-run skips datasets "
        "whose result is up to date (data hash + settings + gvfit version). Writes "
        "DIR/batch_summary.json and .csv. Exit 4 if any dataset failed.",
    )
    p.add_argument("files", nargs="+", help="data files")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--no-report", action="store_true", help="results only, no HTML reports")
    add_batch_options(p)
    add_guidance_options(p, E0=False)


def run(args: argparse.Namespace) -> int:
    """Fit every dataset; print the summary; return :func:`gvfit.cli.output.batch_exit_code` (130 interrupted).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``gvfit batch``.

    Returns
    -------
    int
        The exit status: 0, 3 (a result not final), 4 (a dataset failed) or 130 (interrupted).

    Raises
    ------
    BatchError
        Before anything is fitted: bad ``--jobs``, colliding output folders (printed by
        :func:`gvfit.cli.main`, exit 2).
    """
    from gvfit.batch import BatchInterrupted, run_batch

    try:
        summary = run_batch(
            args.files,
            args.out,
            settings_from(args, report=not args.no_report),
            jobs=args.jobs,
            executor=args.executor,
            progress=not args.quiet,
            force=args.force,
        )
    except BatchInterrupted as exc:
        print_batch_interrupted(exc.summary)
        return EXIT_INTERRUPTED
    except KeyboardInterrupt:  # while the files were being read: nothing was written
        import sys

        print("gvfit batch: interrupted before any fit; nothing written", file=sys.stderr)
        return EXIT_INTERRUPTED
    print_batch_summary(summary)
    return batch_exit_code(summary)
