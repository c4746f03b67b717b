"""``gvfit compare FILE...``: fit each formulation and compare them (G_c ranking, scaling)."""

from __future__ import annotations

import argparse
from typing import Any

from gvfit.cli.options import add_batch_options, add_guidance_options, settings_from
from gvfit.cli.output import batch_exit_code, print_batch_summary


def add_parser(sub: Any) -> None:
    """Register ``gvfit compare``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The sub-parsers of the top-level ``gvfit`` parser.
    """
    p = sub.add_parser(
        "compare",
        help="fit and compare formulations (G_c ranking, G_c ∝ l)",
        description="Fit every formulation (files, or one long-format file) and write "
        "OUT/compare.html: forest plot of G_c, ranking with pairwise P(G_c,A > G_c,B), "
        "overlay of fitted curves, and the exponent of G_c ∝ x^b against a structural "
        "variable (default: the cross-link molar mass ⟨M⟩ when the files give it, else "
        "the fitted l). Per-formulation results and reports go to OUT/fits/.",
    )
    p.add_argument("files", nargs="+", help="data files (or one long-format file)")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument(
        "--structural",
        default="crosslink_molar_mass",
        help="metadata key of the structural variable (default crosslink_molar_mass)",
    )
    add_batch_options(p)
    add_guidance_options(p, E0=False)


def run(args: argparse.Namespace) -> int:
    """Fit and compare; print the summary and the scaling statement; see :func:`gvfit.cli.output.batch_exit_code`.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``gvfit compare``.

    Returns
    -------
    int
        The exit status of the formulations' fits (:func:`gvfit.cli.output.batch_exit_code`).

    Raises
    ------
    BatchError
        When no formulation could be fitted (printed by :func:`gvfit.cli.main`, exit 2).
    """
    import json
    from pathlib import Path

    from gvfit.batch import BatchSummary, Outcome, compare_formulations

    path = compare_formulations(
        args.files,
        args.out,
        settings_from(args),
        jobs=args.jobs,
        executor=args.executor,
        structural=args.structural,
        progress=not args.quiet,
        force=args.force,
    )
    rows = json.loads((Path(args.out) / "fits" / "batch_summary.json").read_text())
    summary = BatchSummary(tuple(Outcome(**r) for r in rows), str(Path(args.out) / "fits"))
    print_batch_summary(summary)
    rec = json.loads((Path(args.out) / "compare.json").read_text())
    if rec.get("scaling"):
        print(rec["scaling"]["statement"])
    for note in rec.get("notes", []):
        print(f"note: {note}")
    print(f"wrote {path}")
    return batch_exit_code(summary)
