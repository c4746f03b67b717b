"""``gvfit report DIR``: remake the report of a saved fit (no refitting).

Exit status (:data:`gvfit.cli.EXIT_CODES`): 0 for a final result, 3 for a result that is not
final (the report is written with its banner), 2 when the saved fit is missing or unreadable.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gvfit.cli.exit_codes import EXIT_NOT_FINAL
from gvfit.cli.options import add_guidance_options, add_load_options, guidance_kwargs
from gvfit.report.errors import ReportError

if TYPE_CHECKING:
    from gvfit.fitting.result import FitResult


def add_parser(sub: Any) -> None:
    """Register ``gvfit report``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The sub-parsers of the top-level ``gvfit`` parser.
    """
    p = sub.add_parser(
        "report",
        help="make the HTML/Markdown/JSON report of a saved fit",
        description="Read DIR/result.json (+ chain.npz) written by 'gvfit fit --out DIR' "
        "and write DIR/report/: report.html (self-contained), figures (PNG, SVG), "
        "summary.md, summary.json. Nothing is refitted.",
    )
    p.add_argument("dir", help="result directory of gvfit fit (or its result.json)")
    p.add_argument("--data", help="the fitted data file, if it moved (checked against the recorded hash)")
    p.add_argument("--formulation", help="formulation of a long-format --data file")
    p.add_argument("--out", help="where report/ goes (default: DIR)")
    add_guidance_options(p)
    # how to read --data, as gvfit fit read it; --E0 is the guidance option above
    add_load_options(p, skip=("formulation", "E0"))


def load_saved_fit(path: str | Path) -> FitResult:
    """The saved fit in folder ``path`` (or the ``result.json`` it names), or a clear error.

    Parameters
    ----------
    path : str or pathlib.Path
        A fit's output folder, or its ``result.json``.

    Returns
    -------
    FitResult
        The loaded fit record.

    Raises
    ------
    ReportError
        If there is no ``result.json``, or it (or its ``chain.npz``) is not a readable fit
        record: the message names the file and what is wrong with it.
    """
    import json
    import zipfile

    from gvfit.errors import GvfitError
    from gvfit.fitting.result import RESULT_FILE, FitResult

    base = Path(path)
    file = base / RESULT_FILE if base.is_dir() else base
    if not file.is_file():
        raise ReportError(
            f"{file}: no saved fit result (expected {RESULT_FILE} written by gvfit fit --out DIR)", value=str(file)
        )
    try:
        return FitResult.load(file)
    except json.JSONDecodeError as exc:
        raise ReportError(
            f"{file}:{exc.lineno}:{exc.colno}: not a readable fit record "
            f"({exc.msg}); the file is damaged or truncated: refit with "
            "gvfit fit --overwrite",
            value=str(file),
        ) from None
    except GvfitError as exc:  # the loader's own message names the file and the rule
        text = str(exc) if str(file) in str(exc) else f"{file}: {exc}"
        raise ReportError(
            f"{text}; the file is damaged or not a fit record: refit with gvfit fit --overwrite", value=str(file)
        ) from None
    except (OSError, ValueError, KeyError, TypeError, AttributeError, zipfile.BadZipFile) as exc:
        raise ReportError(
            f"{file}: not a readable fit record (or its chain file is damaged): "
            f"{type(exc).__name__}: {exc}; refit with gvfit fit --overwrite",
            value=str(file),
        ) from None


def run(args: argparse.Namespace) -> int:
    """Write the report of the saved fit; return 3 when the result is not final.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``gvfit report``: the result folder, the optional moved data
        file and how to read it, the output folder and the guidance options.

    Returns
    -------
    int
        0 for a final result, 3 for one that is not final (its report carries the banner).

    Raises
    ------
    ReportError
        When the saved fit is missing or unreadable, or the data given are not the fitted
        data (printed by :func:`gvfit.cli.main`, exit 2).
    """
    from gvfit.report.tables import status_lines
    from gvfit.report.writer import write_report

    res = load_saved_fit(args.dir)  # before reading --data or writing anything
    guidance = guidance_kwargs(args)
    measurement = None
    if args.data:
        import gvfit.data
        from gvfit.cli.options import load_kwargs, select_formulation
        from gvfit.report.points import pick_formulation

        loaded = gvfit.data.load(args.data, **load_kwargs(args))
        # without --formulation a long-format file is left to the recorded data
        measurement = (
            pick_formulation(loaded, None)
            if args.formulation is None
            else select_formulation(loaded, args.formulation, args.data)
        )
    path = write_report(args.dir, measurement, out_dir=args.out, **guidance)
    head, reasons = status_lines(res)
    if head:
        print("!" * 78 + f"\n!! {head}\n" + "!" * 78)
        for r in reasons:
            print(f"   - {r}")
    print(f"wrote {path}")
    return 0 if res.status == "final" else EXIT_NOT_FINAL
