"""Run every case of the bad-input catalogue (``cases_*.py`` in this folder)."""

from __future__ import annotations

import importlib
import re
from pathlib import Path

import pytest

from tests.catalogue.case import Case

HERE = Path(__file__).parent


def _all_cases() -> list[Case]:
    cases: list[Case] = []
    for path in sorted(HERE.glob("cases_*.py")):
        cases.extend(importlib.import_module(f"tests.catalogue.{path.stem}").CASES)
    names = [c.name for c in cases]
    dupes = sorted({n for n in names if names.count(n) > 1})
    if dupes:
        raise ValueError(f"catalogue case names must be unique; repeated: {dupes}")
    return cases


CASES = _all_cases()


def write_files(case: Case, folder: Path) -> None:
    """Write the case's files into ``folder``."""
    for rel, content in case.files.items():
        p = folder / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content, encoding="utf-8")


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_case(case: Case, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    from gvfit.cli import main

    write_files(case, tmp_path)
    monkeypatch.chdir(tmp_path)
    try:
        code = main(list(case.argv))
    except SystemExit as exc:  # argparse usage errors exit through SystemExit
        code = exc.code if isinstance(exc.code, int) else 2
    out, err = capsys.readouterr()
    assert "Traceback" not in err, err
    assert code == case.exit_code, f"exit {code}, expected {case.exit_code}\nstderr:\n{err}\nstdout:\n{out[-2000:]}"
    for pattern in case.stderr:
        assert re.search(pattern, err), f"stderr lacks /{pattern}/:\n{err}"
    for pattern in case.stdout:
        assert re.search(pattern, out), f"stdout lacks /{pattern}/:\n{out[-2000:]}"
    if case.check is not None:
        case.check(tmp_path)


def test_catalogue_size() -> None:
    """The committed catalogue covers at least 80 kinds of bad or tricky input."""
    assert len(CASES) >= 80, f"{len(CASES)} cases"
