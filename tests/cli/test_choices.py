"""Every command-line choice is the library's ``Literal`` (one home for each set of names)."""

from __future__ import annotations

from typing import get_args

import pytest

from gvfit.cli import build_parser


def _choices(command: str, dest: str) -> tuple[str, ...]:
    parser = build_parser(command)
    sub = next(a for a in parser._actions if hasattr(a, "choices") and isinstance(a.choices, dict))
    action = next(a for a in sub.choices[command]._actions if a.dest == dest)  # type: ignore[union-attr]
    return tuple(action.choices)


@pytest.mark.parametrize(
    ("command", "dest", "literal"),
    [
        ("fit", "model", "gvfit.fitting.api:ModelChoice"),
        ("fit", "noise", "gvfit.fitting.api:NoiseChoice"),
        ("batch", "model", "gvfit.fitting.api:ModelChoice"),
        ("compare", "noise", "gvfit.fitting.api:NoiseChoice"),
        ("fit", "shift", "gvfit.fitting.joint_objective:ShiftKind"),
        ("simulate", "method", "gvfit.simulate.choices:Method"),
    ],
)
def test_choices_are_the_library_literal(command, dest, literal):
    import importlib

    module, name = literal.split(":")
    assert _choices(command, dest) == get_args(getattr(importlib.import_module(module), name))


def test_no_command_spells_its_choices_by_hand():
    """``choices=`` takes a name derived from a Literal, never a tuple or list written out."""
    import re
    from pathlib import Path

    cli = Path(__file__).parents[2] / "gvfit" / "cli"
    spelled = [
        f"{p.name}: {m.group(0)}"
        for p in sorted(cli.glob("*.py"))
        for m in re.finditer(r"choices=[(\[]\s*[\"']", p.read_text(encoding="utf-8"))
    ]
    assert not spelled, spelled
