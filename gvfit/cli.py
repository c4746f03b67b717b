"""Command line: ``gvfit <command> ...``.

Thin by design: each command lives in its own module, which provides
``add_parser(subparsers)`` and ``run(args) -> int``; this file only dispatches.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence

from gvfit._version import __version__
from gvfit.errors import GvfitError

# command name -> module providing add_parser/run. A command's module is imported only
# when that command runs (or asks for its own --help): ``gvfit --help`` stays fast.
COMMANDS: dict[str, str] = {
    "curve": "gvfit.report.curve_cli",
    "bench": "gvfit.bench.cli",
    "validate": "gvfit.data.cli",
    "fit": "gvfit.fitting.cli",
    "report": "gvfit.report.report_cli",
    "compare": "gvfit.report.compare_cli",
    "batch": "gvfit.report.batch_cli",
}

# one-line help for the top-level listing (the command's own parser has the full text)
SUMMARIES: dict[str, str] = {
    "curve": "tabulate/plot the exact model curve w/w0 vs V/V0 (paper Fig. 4a)",
    "bench": "benchmarks: speed vs accuracy, stability maps, asymptotes, fitting strategies",
    "validate": "check measurement files and summarise them (exit 2 on any problem)",
    "fit": "fit the exact model to a G-V measurement (least squares + MCMC)",
    "report": "remake the HTML/Markdown report of a saved fit without refitting",
    "compare": "fit several formulations and compare their transition energies",
    "batch": "fit many files in parallel, skipping up-to-date results",
}


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The top-level parser; with ``command``, that command's full sub-parser is attached
    (importing its module), the others only as one-line stubs."""
    parser = argparse.ArgumentParser(
        prog="gvfit",
        description="Fit fixed-grip crack-propagation G-V data with the exact Zener "
        "velocity-jump model (Sakumichi & Okumura).",
    )
    parser.add_argument("--version", action="version", version=f"gvfit {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, module_name in COMMANDS.items():
        if name == command:
            importlib.import_module(module_name).add_parser(sub)
        else:
            sub.add_parser(name, help=SUMMARIES.get(name, ""), add_help=False)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    command = next((a for a in argv if not a.startswith("-")), None)
    parser = build_parser(command if command in COMMANDS else None)
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    module = importlib.import_module(COMMANDS[args.command])
    try:
        return int(module.run(args))
    except GvfitError as exc:
        print(f"gvfit {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # output piped into e.g. `head` that closed early: not an error of ours
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
