"""Command line: ``gvfit <command> ...``.

Thin by design: each command lives in its own module, which provides
``add_parser(subparsers)`` and ``run(args) -> int``; this file only dispatches.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from gvfit._version import __version__
from gvfit.errors import GvfitError

# command name -> module providing add_parser/run. Imported lazily so that
# ``gvfit --help`` does not pay for matplotlib or lmfit.
COMMANDS: dict[str, str] = {
    "curve": "gvfit.report.curve_cli",
    "bench": "gvfit.bench.cli",
    "validate": "gvfit.data.cli",
    "fit": "gvfit.fitting.cli",
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="gvfit",
        description="Fit fixed-grip crack-propagation G-V data with the exact Zener "
        "velocity-jump model (Sakumichi & Okumura).",
    )
    parser.add_argument("--version", action="version", version=f"gvfit {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, module_name in COMMANDS.items():
        module = importlib.import_module(module_name)
        module.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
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


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
