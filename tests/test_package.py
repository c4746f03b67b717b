"""Package-level contracts: light import, version, console script."""

from __future__ import annotations

import subprocess
import sys

import gvfit


def test_import_gvfit_is_light():
    code = (
        "import sys, gvfit, gvfit.model; "
        "heavy = [m for m in ('matplotlib', 'lmfit', 'emcee', 'pandas', 'pint') if m in sys.modules]; "
        "print(heavy); raise SystemExit(1 if heavy else 0)"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_version_from_console_script():
    proc = subprocess.run([sys.executable, "-m", "gvfit.cli", "--version"], capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout.strip() == f"gvfit {gvfit.__version__}"


def test_help_lists_every_command_and_each_command_parses():
    from gvfit.cli import COMMANDS, SUMMARIES, build_parser

    text = build_parser().format_help()
    for name in COMMANDS:
        assert name in text and SUMMARIES.get(name), name
        sub = build_parser(name)._subparsers._group_actions[0].choices[name]  # type: ignore[union-attr]
        assert sub.format_help().startswith("usage: gvfit " + name)


def test_top_level_help_does_not_import_heavy_modules():
    code = (
        "import sys, contextlib, io; from gvfit.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()): rc = main([])\n"
        "heavy = [m for m in ('matplotlib', 'lmfit', 'emcee', 'pandas') if m in sys.modules]\n"
        "raise SystemExit(1 if heavy or rc != 2 else 0)"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_unknown_attribute_is_an_attribute_error():
    import pytest

    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        gvfit.nope  # noqa: B018
