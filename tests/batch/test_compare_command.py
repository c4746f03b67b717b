"""``gvfit compare``: the batch fits, gvfit.compare compares, the report renders (one module
each); two files of one formulation stay two entries instead of one silently replacing the other."""

from __future__ import annotations

import json
import shutil

import pytest

from gvfit.cli import main
from tests.api.conftest import EXAMPLES


@pytest.mark.slow
def test_compare_keeps_two_files_of_one_formulation_apart(tmp_path, capsys):
    for name in ("sbr_unfilled.csv", "sbr_strain.csv", "sbr_strain.json", "sbr_stress_strain.csv"):
        shutil.copy(EXAMPLES / name, tmp_path / name)
    # both files are of the formulation "SBR unfilled" (their metadata say so)
    argv = ["compare", str(tmp_path / "sbr_unfilled.csv"), str(tmp_path / "sbr_strain.csv")]
    code = main([*argv, "--out", str(tmp_path / "out"), "--no-mcmc", "--quiet"])
    assert code == 3  # least squares only: written, marked not final
    rec = json.loads((tmp_path / "out" / "compare.json").read_text())
    assert sorted(f["name"] for f in rec["formulations"]) == [
        "SBR unfilled (sbr_strain)",
        "SBR unfilled (sbr_unfilled)",
    ]
    assert len(rec["ranking"]) == 2 and len(rec["pairwise"]) == 2
    out = capsys.readouterr().out
    assert "note: SBR unfilled (sbr_strain): no posterior chain" in out
    md = (tmp_path / "out" / "compare.md").read_text()
    assert "- note: SBR unfilled (sbr_unfilled): no posterior chain" in md
