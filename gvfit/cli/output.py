"""Output folders whose contents come from one run.

A command checks its output folder before any work (:func:`check_output_folder`), writes
everything into a hidden temporary folder beside it, and swaps that in with renames
(:func:`write_folder`, with the batch's :mod:`gvfit.batch.folders`): a reader, or a re-run
after an interruption, sees the earlier folder or the new one, whole, and never a temporary
folder left behind.

The batch commands (``batch``, ``compare``) print their summary and take their exit status
here too (:func:`print_batch_summary`, :func:`batch_exit_code`).
"""

from __future__ import annotations

import argparse
import os
import shlex
import sys
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gvfit.cli.exit_codes import EXIT_NOT_FINAL, EXIT_SOME_FAILED
from gvfit.cli.options import OptionError

if TYPE_CHECKING:
    from gvfit.fitting.result import FitResult

RESULT_FILE = "result.json"
"""The file that marks a folder as holding a fit."""


def command_line(args: argparse.Namespace) -> str:
    """The command line that ran (``gvfit fit a.csv --seed 1``), for a record's provenance.

    :func:`gvfit.cli.main` stores it on ``args``; a namespace built elsewhere falls back to
    ``sys.argv``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.

    Returns
    -------
    str
        The command line, shell-quoted.
    """
    given = getattr(args, "command_line", None)
    return str(given) if given else "gvfit " + shlex.join(sys.argv[1:])


def stamp_command(result: FitResult, args: argparse.Namespace) -> FitResult:
    """``result`` with the command line that made it as its ``command``.

    The library records the calling program; which command line made a record is the
    command line's to say.

    Parameters
    ----------
    result : FitResult
        The fit record.
    args : argparse.Namespace
        The parsed options (see :func:`command_line`).

    Returns
    -------
    FitResult
        A copy of ``result`` with ``command`` set.
    """
    return replace(result, command=command_line(args))


def check_output_folder(out: Path, *, overwrite: bool, option: str = "--out") -> None:
    """Refuse, before any fitting, an output folder that cannot take this run's output whole.

    Parameters
    ----------
    out : pathlib.Path
        The output folder asked for.
    overwrite : bool
        An earlier fit in ``out`` may be replaced.
    option : str
        The flag that named the folder, for the message.

    Raises
    ------
    OptionError
        If ``out`` (or a parent) is an existing file, if it is a folder holding anything but
        an earlier fit, if it holds an earlier fit and ``overwrite`` is false, or if its
        parent folder is not writable.
    """
    for parent in (out, *out.parents):
        if parent.exists() and not parent.is_dir():
            raise OptionError(
                f"{option} {out}: {parent} is an existing file, not a folder; name a new folder", value=str(out)
            )
    if out.is_dir():
        entries = sorted(p.name for p in out.iterdir())
        if entries and RESULT_FILE not in entries:
            listed = ", ".join(entries[:5]) + (", ..." if len(entries) > 5 else "")
            raise OptionError(
                f"{option} {out}: the folder holds files that are not a gvfit fit "
                f"({listed}); name a new or empty folder",
                value=str(out),
            )
        if entries and not overwrite:
            raise OptionError(
                f"{option} {out} holds an earlier fit ({RESULT_FILE}): add --overwrite "
                "to replace it (all of it), or name another folder",
                value=str(out),
            )
    existing = next(p for p in (out.parent, *out.parent.parents) if p.exists())
    if not os.access(existing, os.W_OK | os.X_OK):
        raise OptionError(f"{option} {out}: cannot write into {existing} (permission denied)", value=str(out))


def write_folder(out: Path, write: Callable[[Path], object]) -> None:
    """Call ``write(tmp)`` on a new temporary folder, then swap it in as ``out``.

    On any failure or interruption (even a Ctrl-C that Python swallowed, see
    :mod:`gvfit.cli.interrupt`) the temporary folder is removed and ``out`` keeps its
    earlier contents: a folder's contents always come from one run.

    Parameters
    ----------
    out : pathlib.Path
        The output folder (parents created).
    write : callable
        ``write(tmp)`` writes the whole output into the folder ``tmp``; its return value is
        ignored.

    Raises
    ------
    Exception
        Whatever ``write`` raises, after the temporary folder is removed.
    """
    import shutil

    from gvfit.batch.folders import swap_in, temporary_folder
    from gvfit.cli.interrupt import check

    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = temporary_folder(out)
    tmp.mkdir()
    try:
        write(tmp)
        check()  # an interrupt Python swallowed during the fit or the writing: keep ``out``
        swap_in(tmp, out)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


# -- batch summaries (batch, compare) ---------------------------------------------------------
def print_batch_summary(summary: Any) -> None:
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


def batch_exit_code(summary: Any) -> int:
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


def print_batch_interrupted(summary: Any) -> None:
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
