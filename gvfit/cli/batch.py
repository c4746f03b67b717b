"""``gvfit batch FILE... --out DIR``: fit many datasets in parallel (see :mod:`gvfit.batch`).

Exit status (:data:`gvfit.cli.EXIT_CODES`): 4 when any dataset failed, else 3 when any
result (fitted now or up to date) is not final, else 0; 2 on bad options, 130 interrupted.
"""

from __future__ import annotations

import argparse
from typing import Any

from gvfit.cli.exit_codes import EXIT_INTERRUPTED, EXIT_NOT_FINAL, EXIT_SOME_FAILED
from gvfit.cli.options import (
    add_fit_settings,
    add_guidance_options,
    add_load_options,
    guidance_kwargs,
    load_kwargs,
)

# a batch fits every formulation of a long-format file: --formulation labels nothing here
BATCH_SKIPS_METADATA = ("formulation",)


def add_fit_options(p: Any) -> None:
    """Fit settings (as ``gvfit fit`` spells them) and the loader's options.

    Adds the fit settings, ``--jobs``, ``--executor``, ``--force`` and the reading and metadata
    options (applied to every file; no ``--formulation``: a batch fits every formulation).

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    """
    add_fit_settings(p)
    p.add_argument("--jobs", type=int, default=1, help="local worker processes (default 1)")
    p.add_argument(
        "--executor", metavar="dask://HOST:PORT", help="run on a Dask distributed scheduler instead of local processes"
    )
    p.add_argument("--force", action="store_true", help="refit even datasets that are up to date")
    # applies to every file; --E0 also serves the guidance's strain check
    add_load_options(p, skip=BATCH_SKIPS_METADATA)


def settings_from(args: argparse.Namespace, report: bool = True) -> Any:
    """The batch runner's ``FitSettings`` from the options (checked before any fit).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``gvfit batch`` or ``gvfit compare``.
    report : bool
        Write each dataset's HTML report.

    Returns
    -------
    FitSettings
        The settings every dataset is fitted with (``min_steps`` is 1500, or ``max_steps``
        when that is smaller).

    Raises
    ------
    OptionError
        When a guidance option is malformed (e.g. a quantity without a valid unit).
    DataError
        When a ``--unit`` or ``--column`` value is not ``NAME=VALUE``.
    """
    from gvfit.batch import FitSettings

    return FitSettings(
        mcmc=not args.no_mcmc,
        seed=args.seed,
        model=args.model,
        noise=args.noise,
        max_steps=args.max_steps,
        min_steps=min(1500, args.max_steps),
        report=report,
        guidance=guidance_kwargs(args),
        load=load_kwargs(args),
    )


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
    add_fit_options(p)
    add_guidance_options(p, E0=False)


def print_summary(summary: Any) -> None:
    """Print one line of counts, then each dataset that is not data, not final or failed.

    Parameters
    ----------
    summary : BatchSummary
        The batch's outcomes; failures are printed with their keywords said as flags.
    """
    other = f", {len(summary.not_data)} not G-V data" if summary.not_data else ""
    print(
        f"gvfit batch: {summary.count('fitted')} fitted, {summary.count('skipped')} up to date "
        f"(skipped), {summary.count('failed')} failed{other} -> "
        f"{summary.out_root}/batch_summary.csv"
    )
    for o in summary.not_data:
        print(f"  {o.file}: {o.note}")
    for o in summary.outcomes:
        if o.outcome in ("fitted", "skipped") and o.status not in (None, "final"):
            print(f"  NOT FINAL ({o.status}): {o.file}" + (f" [{o.formulation}]" if o.formulation else ""))
    from gvfit.cli.messages import say

    for o in summary.failed:
        print(
            f"  FAILED: {o.file}"
            + (f" [{o.formulation}]" if o.formulation else "")
            + f": {say(o.error or '', o.keywords)}"
        )


def exit_code(summary: Any) -> int:
    """4 when a dataset failed, else 3 when a result is not final, else 0.

    Parameters
    ----------
    summary : BatchSummary
        The batch's outcomes (fitted now or up to date).

    Returns
    -------
    int
        :data:`gvfit.cli.exit_codes.EXIT_SOME_FAILED`, ``EXIT_NOT_FINAL`` or 0.
    """
    if summary.failed:
        return EXIT_SOME_FAILED
    results = [o for o in summary.outcomes if o.outcome in ("fitted", "skipped")]
    return EXIT_NOT_FINAL if any(o.status != "final" for o in results) else 0


def print_interrupted(summary: Any) -> None:
    """The one line an interrupted batch prints (stderr).

    Parameters
    ----------
    summary : BatchSummary
        What finished before the interrupt.
    """
    import sys

    print(
        f"gvfit batch: interrupted: {summary.count('fitted')} fitted, "
        f"{summary.count('skipped')} up to date, {summary.count('failed')} failed, "
        f"{summary.count('interrupted')} not finished -> {summary.out_root}/batch_summary.csv",
        file=sys.stderr,
    )


def run(args: argparse.Namespace) -> int:
    """Fit every dataset; print the summary; return :func:`exit_code` (130 interrupted).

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
        print_interrupted(exc.summary)
        return EXIT_INTERRUPTED
    except KeyboardInterrupt:  # while the files were being read: nothing was written
        import sys

        print("gvfit batch: interrupted before any fit; nothing written", file=sys.stderr)
        return EXIT_INTERRUPTED
    print_summary(summary)
    return exit_code(summary)
