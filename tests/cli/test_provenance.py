"""The command line's own facts stay on the command line.

The library's signatures carry no command-line parameter (the command line that made a
record, whether metadata came as flag text); the CLI stamps the command line into the
record it writes and turns its flags' text into the schema's types itself.
"""

from __future__ import annotations

import inspect
import json
import shlex
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[2]
DATA = ROOT / "examples" / "data" / "sbr_unfilled.csv"


@pytest.mark.parametrize(
    ("module", "name", "gone"),
    [
        ("gvfit.data.loader", "load", "from_command_line"),
        ("gvfit.data.summary", "validate", "cli"),
        ("gvfit.data.loader", "read_measurements", "cli"),
        ("gvfit.fitting.api", "fit", "command"),
        ("gvfit.fitting.joint", "fit_joint", "command"),
    ],
)
def test_library_signatures_have_no_command_line_parameter(module, name, gone) -> None:
    import importlib

    fn = getattr(importlib.import_module(module), name)
    assert gone not in inspect.signature(fn).parameters


def test_fit_record_carries_the_command_line_that_made_it(tmp_path, monkeypatch) -> None:
    from gvfit.cli import main

    monkeypatch.chdir(tmp_path)
    argv = ["fit", str(DATA), "--no-mcmc", "--quiet", "--seed", "3", "--out", "my fit"]
    assert main(argv) == 3  # least squares only: not final
    rec = json.loads((tmp_path / "my fit" / "result.json").read_text())
    assert rec["command"] == "gvfit " + shlex.join(argv)  # the argv given to main, quoted


@pytest.fixture
def table(tmp_path: Path) -> Path:
    """A small made-up G-V table without metadata."""
    p = tmp_path / "a.csv"
    p.write_text("V [mm/s],G [kJ/m^2]\n" + "".join(f"{10.0 ** (i - 3):g},{1.5 + i}\n" for i in range(6)))
    return p


def test_flag_text_is_typed_by_the_command_line(table, capsys) -> None:
    from gvfit.cli import main

    assert main(["validate", str(table), "--synthetic", "true", "--data-seed", "7"]) == 0
    out = capsys.readouterr().out
    assert "synthetic = true  [command line]" in out and "seed = 7  [command line]" in out
    assert main(["validate", str(table), "--data-seed", "x"]) == 2
    assert "metadata seed (command line): 'x' must be of type integer" in capsys.readouterr().err


def test_python_metadata_is_typed_by_the_caller(table) -> None:
    """In Python, text is not coerced: ``synthetic="true"`` is a string, not a bool."""
    import gvfit
    from gvfit.data.problems import DataError

    assert gvfit.load(table, synthetic=True, seed=7).metadata["seed"].value == 7
    with pytest.raises(
        DataError,
        match=r"metadata synthetic \(keyword argument\): 'true' must be of "
        "type boolean",
    ):
        gvfit.load(table, synthetic="true")
