"""The command modules share helpers through cli/options.py and cli/output.py only: no command
imports another command's module (``fit`` dispatching to its joint form is the one exception)."""

from __future__ import annotations

import ast
from pathlib import Path

CLI = Path(__file__).parents[2] / "gvfit" / "cli"
SHARED = {"options", "output", "messages", "exit_codes"}
ALLOWED = {("fit", "fit_joint")}  # gvfit fit with several files is the joint fit


def _cli_imports(path: Path) -> set[str]:
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("gvfit.cli."):
            out.add(node.module.split(".")[2])
    return out


def test_commands_do_not_import_each_other():
    commands = {p.stem for p in CLI.glob("*.py") if not p.stem.startswith("_")} - SHARED
    crossing = sorted(
        (name, other)
        for name in commands
        for other in _cli_imports(CLI / f"{name}.py")
        if other in commands and other != name and (name, other) not in ALLOWED
    )
    assert not crossing, crossing
