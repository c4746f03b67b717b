"""The DMA loader: units, both input forms, and every problem named by line and column."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from gvfit.data.dma import load_dma
from gvfit.data.problems import DataError

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "dma" / "sweep.csv"


def test_example_sweep_in_si() -> None:
    d = load_dma(EXAMPLE)
    assert d.n == 39
    assert d.omega[0] == pytest.approx(2 * np.pi * 0.01, rel=1e-12)  # Hz -> rad/s
    assert d.temperature[0] == pytest.approx(253.15, abs=1e-9)  # degC -> K
    assert 1e5 < d.storage.min() < d.storage.max() < 1e10  # MPa -> Pa


def test_magnitude_and_tan_delta_give_the_same_moduli(tmp_path: Path) -> None:
    a = tmp_path / "a.csv"
    a.write_text("f [Hz],E' [MPa],E'' [kPa]\n1,2.0,500\n10,3.0,900\n")
    b = tmp_path / "b.csv"
    Es, El = np.array([2e6, 3e6]), np.array([5e5, 9e5])
    rows = [f"{w},{float(np.hypot(s, e)) / 1e6!r},{float(e / s)!r}" for w, s, e in zip((1, 10), Es, El, strict=True)]
    b.write_text("omega [rad/s],|E*| [MPa],tan delta\n" + "\n".join(rows) + "\n")
    da, db = load_dma(a, temperature="23 degC"), load_dma(b, temperature="296.15 K")
    np.testing.assert_allclose(da.storage, Es, rtol=1e-12)
    np.testing.assert_allclose(db.storage, Es, rtol=1e-12)
    np.testing.assert_allclose(db.loss, El, rtol=1e-12)
    np.testing.assert_allclose(da.omega, 2 * np.pi * np.array([1, 10]), rtol=1e-14)
    np.testing.assert_allclose(db.omega, [1, 10], rtol=1e-14)  # rad/s taken as angular
    assert da.temperature[0] == pytest.approx(db.temperature[0], abs=1e-9)


def test_problems_name_line_column_and_rule(tmp_path: Path) -> None:
    p = tmp_path / "bad.csv"
    p.write_text("f [Hz],T [degC],E' [MPa],E'' [MPa]\n1,23,2.0,0.5\n10,23,-3.0,0.9\n100,23,abc,1.0\n")
    with pytest.raises(DataError) as err:
        load_dma(p)
    probs = {(q.line, q.column) for q in err.value.problems}
    assert probs == {(3, "E' [MPa]"), (4, "E' [MPa]")}
    assert "must be > 0" in str(err.value)


@pytest.mark.parametrize(
    ("text", "rule"),
    [
        ("f,E' [MPa],E'' [MPa]\n1,2,0.5\n", "needs a unit"),
        ("f [Hz],E' [MPa],E'' [MPa],|E*| [MPa],tan delta\n1,2,0.5,2,0.2\n", "not both"),
        ("f [Hz],E' [MPa],E'' [MPa]\n1,2,0.5\n", "no temperature"),
        ("f [Hz],E' [m],E'' [MPa]\n1,2,0.5\n", "not a modulus"),
    ],
)
def test_file_level_rules(tmp_path: Path, text: str, rule: str) -> None:
    p = tmp_path / "x.csv"
    p.write_text(text)
    with pytest.raises(DataError, match=rule):
        load_dma(p)
