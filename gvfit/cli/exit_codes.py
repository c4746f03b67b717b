"""The one exit-code rule every ``gvfit`` command keeps to (``gvfit --help`` prints it)."""

from __future__ import annotations

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_USAGE = 2
EXIT_NOT_FINAL = 3
EXIT_SOME_FAILED = 4
EXIT_INTERRUPTED = 130

EXIT_CODES: dict[int, str] = {
    EXIT_OK: "done; every fitted result is final",
    EXIT_INTERNAL: "internal error (a bug in gvfit: please report it with the command line)",
    EXIT_USAGE: "bad input or usage: a data file, option or output path is wrong; nothing was fitted or written",
    EXIT_NOT_FINAL: "done, but a result is not final (not converged, or least squares only "
    "with --no-mcmc): it is written and marked, its numbers must not be quoted as final",
    EXIT_SOME_FAILED: "batch/compare: some datasets failed (named in the summary); the others were written",
    EXIT_INTERRUPTED: "interrupted (Ctrl-C): nothing partial is left behind",
}
"""The one exit-code rule every command keeps to (printed by ``gvfit --help``)."""
