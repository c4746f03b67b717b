"""Shared fixtures of the batch tests: example files copied into a fresh folder, which is
also the current directory (output folder names come from paths relative to it)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "data"


@pytest.fixture()
def example_copy(tmp_path, monkeypatch):
    """Copy an example data file into tmp_path/data (so tests can modify it)."""
    monkeypatch.chdir(tmp_path)

    def _copy(name: str) -> Path:
        dst = tmp_path / "data" / name
        dst.parent.mkdir(exist_ok=True)
        shutil.copy(EXAMPLES / name, dst)
        return dst

    return _copy
