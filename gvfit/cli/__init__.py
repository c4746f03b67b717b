"""Command line: ``gvfit <command> ...``, the layer above all others.

One module per command (``gvfit.cli.fit``, ``validate``, ``report``, ``compare``, ``batch``,
``curve``, ``bench``, ``simulate``), each providing ``add_parser(subparsers)`` and
``run(args) -> int``; the options they share live in :mod:`gvfit.cli.options`, the output
folders in :mod:`gvfit.cli.output`. This module only dispatches, and turns every way a
command can end into one of the documented exit codes (:data:`EXIT_CODES`).
"""

from __future__ import annotations

import argparse
import importlib
import os
import shlex
import sys
from collections.abc import Sequence

from gvfit._version import __version__
from gvfit.cli import interrupt
from gvfit.cli.exit_codes import (
    EXIT_CODES,
    EXIT_INTERNAL,
    EXIT_INTERRUPTED,
    EXIT_NOT_FINAL,
    EXIT_OK,
    EXIT_SOME_FAILED,
    EXIT_USAGE,
)
from gvfit.errors import GvfitError, caused_by_interrupt

__all__ = [
    "COMMANDS",
    "EXIT_CODES",
    "EXIT_INTERNAL",
    "EXIT_INTERRUPTED",
    "EXIT_NOT_FINAL",
    "EXIT_OK",
    "EXIT_SOME_FAILED",
    "EXIT_USAGE",
    "build_parser",
    "main",
]

# command name -> module providing add_parser/run. A command's module is imported only
# when that command runs (or asks for its own --help): ``gvfit --help`` stays fast.
COMMANDS: dict[str, str] = {
    "curve": "gvfit.cli.curve",
    "bench": "gvfit.cli.bench",
    "validate": "gvfit.cli.validate",
    "fit": "gvfit.cli.fit",
    "report": "gvfit.cli.report",
    "compare": "gvfit.cli.compare",
    "batch": "gvfit.cli.batch",
    "simulate": "gvfit.cli.simulate",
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
    "simulate": "simulate the discrete lattice and compare with the exact relation",
}


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """Build the top-level parser.

    With ``command``, that command's full sub-parser is attached (importing its module);
    the others are one-line stubs, so that ``gvfit --help`` imports no command.

    Parameters
    ----------
    command : str or None
        The command about to run (a key of :data:`COMMANDS`); None attaches stubs only.

    Returns
    -------
    argparse.ArgumentParser
        The ``gvfit`` parser.
    """
    parser = argparse.ArgumentParser(
        prog="gvfit",
        description="Fit fixed-grip crack-propagation G-V data with the exact Zener "
        "velocity-jump model (Sakumichi & Okumura).",
        epilog=exit_codes_text(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"gvfit {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, module_name in COMMANDS.items():
        if name == command:
            importlib.import_module(module_name).add_parser(sub)
        else:
            sub.add_parser(name, help=SUMMARIES.get(name, ""), add_help=False)
    return parser


def _command_parser(parser: argparse.ArgumentParser, name: str | None) -> argparse.ArgumentParser:
    """The sub-parser of command ``name`` (the top-level parser when there is none)."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction) and name in action.choices:
            sub: argparse.ArgumentParser = action.choices[name]
            return sub
    return parser


def exit_codes_text() -> str:
    """The exit-code table as ``gvfit --help`` prints it."""
    import textwrap

    lines = ["exit codes (every command):"]
    for code, text in EXIT_CODES.items():
        lines += textwrap.wrap(
            text, width=88, initial_indent=f"  {code:>3}  ", subsequent_indent=" " * 7, break_on_hyphens=False
        )
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Run one ``gvfit`` command and return its exit code (see :data:`EXIT_CODES`).

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after ``gvfit`` (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        0 final, 1 internal error, 2 bad input or usage, 3 not final, 4 some datasets of a
        batch failed, 130 interrupted. Usage errors found by argparse exit through
        ``SystemExit(2)``.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    command = next((a for a in argv if not a.startswith("-")), None)
    name = command if command in COMMANDS else None
    prefix = f"gvfit {name}" if name else "gvfit"
    with interrupt.watch():
        return _run(argv, name, prefix)


def _run(argv: list[str], name: str | None, prefix: str) -> int:
    """:func:`main` inside :func:`gvfit.cli.interrupt.watch`: every way out mapped to an exit code."""
    try:
        parser = build_parser(name)
        args, extra = parser.parse_known_args(argv)
        if extra:  # say it with the command's own usage line, not the top-level one
            _command_parser(parser, args.command).error(f"unrecognized arguments: {' '.join(extra)}")
        if args.command is None:
            parser.print_help()
            return EXIT_USAGE
        args.command_line = "gvfit " + shlex.join(argv)  # the provenance a record carries
        module = importlib.import_module(COMMANDS[args.command])
        code = int(module.run(args))
        if code != EXIT_INTERRUPTED:  # a command that reports its own interruption has said so
            interrupt.check()  # a Ctrl-C that Python swallowed on the way still ends in 130
        return code
    except GvfitError as exc:
        from gvfit.cli.messages import for_command_line

        print(f"{prefix}: error: {for_command_line(exc)}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"{prefix}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # output piped into e.g. `head` that closed early: not an error of ours
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_INTERNAL
    except Exception as exc:  # a bug: one line, the traceback only on request
        if caused_by_interrupt(exc):  # Ctrl-C inside an extension module's import, re-raised as ImportError
            print(f"{prefix}: interrupted", file=sys.stderr)
            return EXIT_INTERRUPTED
        if os.environ.get("GVFIT_TRACEBACK"):
            raise
        print(
            f"{prefix}: internal error: {type(exc).__name__}: {exc} (a bug in gvfit; "
            "please report it with the command line; GVFIT_TRACEBACK=1 shows the traceback)",
            file=sys.stderr,
        )
        return EXIT_INTERNAL
