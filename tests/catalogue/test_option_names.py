"""The library's messages name Python keywords, the command line's name flags.

The same bad input is read twice: by ``gvfit.load`` (the message names ``accept_range={'G'}``,
``decimal=','`` ... and carries each as a :class:`gvfit.errors.Keyword`) and by
``gvfit validate`` (the message names ``--accept-range G``, ``--decimal-comma`` ...). The
inputs are every catalogue case that ``gvfit validate FILE`` refuses without further
options, and a source scan forbids flags in the library's own strings.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from tests.catalogue.test_catalogue import CASES, write_files

ROOT = Path(__file__).parents[2]
FLAG = re.compile(r"(?<![\w-])--[a-zA-Z][\w-]*")
# the layers below the command line: their strings speak Python
LIBRARY = ("model", "data", "fitting", "report", "batch", "simulate")

REFUSED = [c for c in CASES if len(c.argv) == 2 and c.argv[0] == "validate" and c.exit_code == 2]


def test_enough_refused_inputs_are_compared() -> None:
    assert len(REFUSED) >= 30, len(REFUSED)


@pytest.mark.parametrize("case", REFUSED, ids=[c.name for c in REFUSED])
def test_library_names_keywords_and_cli_names_flags(case, tmp_path, monkeypatch, capsys) -> None:
    import gvfit
    from gvfit.cli import main
    from gvfit.cli.messages import flag_text

    write_files(case, tmp_path)
    path = tmp_path / case.argv[1]
    monkeypatch.chdir(tmp_path)
    with pytest.raises(gvfit.GvfitError) as info:  # what a lab script catches
        gvfit.load(path)
    library = str(info.value)
    assert not FLAG.search(library), f"library message names a flag: {library}"
    for kw in info.value.keywords:  # each keyword recorded is one the message names
        assert kw.text and kw.text in library, (kw, library)
    assert main(list(case.argv)) == 2
    cli = capsys.readouterr().err
    for kw in info.value.keywords:
        assert flag_text(kw) in cli, (flag_text(kw), cli)
        if kw.name != "metadata":
            assert kw.text not in cli, (kw.text, cli)


def _strings(tree: ast.AST) -> list[ast.Constant]:
    """String constants that are not docstrings."""
    docs = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                docs.add(id(body[0].value))
    return [n for n in ast.walk(tree) if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docs]


def test_library_strings_name_no_flag() -> None:
    found = []
    for layer in LIBRARY:
        for path in sorted((ROOT / "gvfit" / layer).rglob("*.py")):
            for node in _strings(ast.parse(path.read_text(encoding="utf-8"))):
                m = FLAG.search(node.value)
                if m:
                    found.append(f"{path.relative_to(ROOT)}:{node.lineno}: {m.group()}")
    assert not found, "flags in library strings:\n" + "\n".join(found)


@pytest.mark.parametrize(
    ("name", "value", "python", "flag"),
    [
        ("accept_range", {"V", "G"}, "accept_range={'G', 'V'}", "--accept-range G --accept-range V"),
        ("decimal", ",", "decimal=','", "--decimal-comma"),
        ("decimal", ".", "decimal='.'", "without --decimal-comma"),
        ("units", {"V": "mm/s"}, "units={'V': 'mm/s'}", "--unit V=mm/s"),
        ("columns", {"v [mm/s]": "V"}, "columns={'v [mm/s]': 'V'}", "--column 'v [mm/s]=V'"),
        ("sheet", "NAME", "sheet='NAME'", "--sheet NAME"),
        ("sample_height", "10 mm", "sample_height='10 mm'", "--sample-height '10 mm'"),
        ("seed", 3, "seed=3", "--data-seed 3"),
        ("mcmc", False, "mcmc=False", "--no-mcmc"),
        ("jobs", 0, "jobs=0", "--jobs 0"),
    ],
)
def test_each_keyword_has_its_flag(name, value, python, flag) -> None:
    from gvfit.cli.messages import flag_text
    from gvfit.errors import keyword

    kw = keyword(name, value)
    assert kw.text == python and flag_text(kw) == flag


def test_batch_error_names_the_keyword(tmp_path) -> None:
    from gvfit.batch import run_batch
    from gvfit.batch.errors import BatchError
    from gvfit.cli.messages import for_command_line

    with pytest.raises(BatchError) as info:
        run_batch([], tmp_path / "out", jobs=0)
    assert info.value.option == "jobs" and str(info.value) == "jobs=0 must be >= 1"
    assert for_command_line(info.value) == "--jobs 0 must be >= 1"


def test_failed_dataset_keeps_its_keywords_through_the_summary_file(capsys) -> None:
    """``gvfit compare`` prints failures from ``batch_summary.json``: the keywords survive it."""
    import json

    from gvfit.batch import BatchSummary, Outcome
    from gvfit.cli.output import print_batch_summary as print_summary
    from gvfit.data.plausible import accepting
    from gvfit.errors import keyword

    kws = (accepting("G"), keyword("units", {"V": "mm/s"}))
    o = Outcome("a.csv", None, "out/a_csv", "failed", error=f"pass {kws[0]} or {kws[1]}", keywords=kws)
    row = json.loads(json.dumps(o.to_json()))
    again = Outcome(**row)
    assert again.keywords == kws and again.error == o.error
    print_summary(BatchSummary((again,), "out"))
    out = capsys.readouterr().out
    assert "FAILED: a.csv: pass --accept-range G or --unit V=mm/s" in out
