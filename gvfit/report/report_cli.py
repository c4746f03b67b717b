"""``gvfit report DIR``: remake the report of a saved fit (no refitting)."""

from __future__ import annotations

import argparse
from typing import Any

from gvfit.data.cli_options import add_load_options
from gvfit.report.options import add_guidance_options, guidance_kwargs


def add_parser(sub: Any) -> None:
    p = sub.add_parser("report", help="make the HTML/Markdown/JSON report of a saved fit",
                       description="Read DIR/result.json (+ chain.npz) written by 'gvfit fit --out DIR' "
                       "and write DIR/report/: report.html (self-contained), figures (PNG, SVG), "
                       "summary.md, summary.json. Nothing is refitted.")
    p.add_argument("dir", help="result directory of gvfit fit (or its result.json)")
    p.add_argument("--data", help="the fitted data file, if it moved (checked against the recorded hash)")
    p.add_argument("--formulation", help="formulation of a long-format --data file")
    p.add_argument("--out", help="where report/ goes (default: DIR)")
    add_guidance_options(p)
    # how to read --data, as gvfit fit read it; --E0 is the guidance option above
    add_load_options(p, skip=("formulation", "E0"))


def run(args: argparse.Namespace) -> int:
    from gvfit.fitting.result import FitResult
    from gvfit.report.tables import status_lines
    from gvfit.report.writer import write_report

    measurement = None
    if args.data:
        import gvfit.data
        from gvfit.data.cli_options import load_kwargs, select_formulation
        from gvfit.report.points import pick_formulation

        loaded = gvfit.data.load(args.data, **load_kwargs(args))
        # without --formulation a long-format file is left to the recorded data
        measurement = (pick_formulation(loaded, None) if args.formulation is None
                       else select_formulation(loaded, args.formulation, args.data))
    path = write_report(args.dir, measurement, out_dir=args.out, **guidance_kwargs(args))
    res = FitResult.load(args.dir)
    head, reasons = status_lines(res)
    if head:
        print("!" * 78 + f"\n!! {head}\n" + "!" * 78)
        for r in reasons:
            print(f"   - {r}")
    print(f"wrote {path}")
    return 0
