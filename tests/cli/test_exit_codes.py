"""The one exit-code rule: documented in ``gvfit --help`` and the README, kept by the commands."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from gvfit.cli import EXIT_CODES, build_parser, main

README = Path(__file__).resolve().parents[2] / "README.md"


def test_exit_codes_are_the_documented_set():
    assert sorted(EXIT_CODES) == [0, 1, 2, 3, 4, 130]


def test_help_prints_every_exit_code():
    text = build_parser().format_help()
    for code, meaning in EXIT_CODES.items():
        assert re.search(rf"^\s+{code}\s+{re.escape(meaning[:30])}", text, re.M), (code, text)


def test_readme_documents_every_exit_code():
    text = README.read_text(encoding="utf-8")
    section = text[text.index("## Exit codes") :]
    section = section[: section.find("\n## ", 3) if "\n## " in section[3:] else None]
    for code in EXIT_CODES:
        assert re.search(rf"^\| {code} \|", section, re.M), f"README lacks exit code {code}"


def test_internal_error_is_one_line_and_exit_1(monkeypatch, capsys):
    import gvfit.cli.curve

    def bug(args):
        raise ZeroDivisionError("division by zero")

    monkeypatch.setattr(gvfit.cli.curve, "run", bug)
    monkeypatch.delenv("GVFIT_TRACEBACK", raising=False)
    assert main(["curve"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("gvfit curve: internal error: ZeroDivisionError: division by zero")
    assert err.count("\n") == 1 and "Traceback" not in err
    monkeypatch.setenv("GVFIT_TRACEBACK", "1")
    with pytest.raises(ZeroDivisionError):
        main(["curve"])
