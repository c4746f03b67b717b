"""``gvfit batch FILE... --out DIR``: fit many datasets in parallel (see :mod:`gvfit.report.batch`)."""

from __future__ import annotations

import argparse
from typing import Any

from gvfit.report.options import add_guidance_options, guidance_kwargs

EXIT_SOME_FAILED = 4


def add_fit_options(p: Any) -> None:
    p.add_argument("--no-mcmc", action="store_true", help="least squares + Laplace only (fast)")
    p.add_argument("--seed", type=int, default=0, help="random seed of every fit (default 0)")
    p.add_argument("--model", choices=["zener", "kelvin-voigt", "auto"], default="zener")
    p.add_argument("--noise", choices=["lognormal", "errors-in-variables", "student-t"],
                   default="lognormal")
    p.add_argument("--max-steps", type=int, default=30000, help="cap on MCMC steps")
    p.add_argument("--jobs", type=int, default=1, help="local worker processes (default 1)")
    p.add_argument("--executor", metavar="dask://HOST:PORT",
                   help="run on a Dask distributed scheduler instead of local processes")
    p.add_argument("--force", action="store_true", help="refit even datasets that are up to date")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def settings_from(args: argparse.Namespace, report: bool = True):
    from gvfit.report.batch import FitSettings

    return FitSettings(mcmc=not args.no_mcmc, seed=args.seed, model=args.model, noise=args.noise,
                       max_steps=args.max_steps, min_steps=min(1500, args.max_steps),
                       report=report, guidance=guidance_kwargs(args))


def add_parser(sub: Any) -> None:
    p = sub.add_parser("batch", help="fit many G-V files in parallel (skips up-to-date results)",
                       description="Fit every dataset (file, or formulation of a long-format file) "
                       "into DIR/<name>/ with its report; one failing dataset is reported and does "
                       "not stop the batch; results are written atomically; a re-run skips datasets "
                       "whose result is up to date (data hash + settings + gvfit version). Writes "
                       "DIR/batch_summary.json and .csv. Exit 4 if any dataset failed.")
    p.add_argument("files", nargs="+", help="data files")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--no-report", action="store_true", help="results only, no HTML reports")
    add_fit_options(p)
    add_guidance_options(p)


def print_summary(summary) -> None:
    print(f"gvfit batch: {summary.count('fitted')} fitted, {summary.count('skipped')} up to date "
          f"(skipped), {summary.count('failed')} failed -> {summary.out_root}/batch_summary.csv")
    for o in summary.outcomes:
        if o.outcome != "failed" and o.status not in (None, "final"):
            print(f"  NOT FINAL ({o.status}): {o.file}" + (f" [{o.formulation}]" if o.formulation else ""))
    for o in summary.failed:
        print(f"  FAILED: {o.file}" + (f" [{o.formulation}]" if o.formulation else "") + f": {o.error}")


def run(args: argparse.Namespace) -> int:
    from gvfit.report.batch import run_batch

    summary = run_batch(args.files, args.out, settings_from(args, report=not args.no_report),
                        jobs=args.jobs, executor=args.executor, progress=not args.quiet,
                        force=args.force)
    print_summary(summary)
    return EXIT_SOME_FAILED if summary.failed else 0
