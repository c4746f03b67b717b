"""The README's lab script (load three files, fit, compare, table) runs as written."""

from __future__ import annotations

import re
import shutil

import pytest

from tests.api.conftest import EXAMPLES, ROOT


def _lab_script() -> str:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    m = re.search(r"<!-- lab-script -->\s*```python\n(.*?)```\s*<!-- /lab-script -->", text, re.S)
    assert m, "README.md has no lab-script block"
    return m.group(1)


@pytest.mark.slow
def test_readme_lab_script_runs_as_written(tmp_path, monkeypatch, capsys):
    shutil.copytree(EXAMPLES, tmp_path / "examples" / "data")
    monkeypatch.chdir(tmp_path)
    scope: dict = {"__name__": "__lab_script__"}
    exec(compile(_lab_script(), "README.md:lab-script", "exec"), scope)
    out = capsys.readouterr().out
    cmp, again, r = scope["cmp"], scope["again"], scope["r"]
    assert list(cmp.to_frame().index) == [x.name for x in cmp.ranking] and len(cmp.ranking) == 3
    assert "P(G_c of sbr_strain > G_c of sbr_unfilled) = " in out and "G_c_median" in out
    assert again.derived == r.derived and again.data.points == r.data.points
    assert (tmp_path / "fits" / "sbr_unfilled" / "chain.npz").is_file()
