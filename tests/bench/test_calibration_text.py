"""The interval-calibration figures quoted in reports/benchmarks/README.md are those of the
committed run output ``calibration.txt`` (a text file, so the JSON claim markers do not reach
them)."""

from __future__ import annotations

import re
from pathlib import Path

BENCH = Path(__file__).resolve().parents[2] / "reports" / "benchmarks"
SYMBOL = {"G_c": "G_c", "G0": "G0", "lam": "λ", "Lam": "Λ"}


def _committed() -> dict[tuple[str, str], tuple[float, float]]:
    out = {}
    for line in (BENCH / "calibration.txt").read_text(encoding="utf-8").splitlines():
        m = re.match(r"(\w+)\s+coverage 68 %: ([\d.]+) \+- ([\d.]+)\s+95 %: ([\d.]+) \+- ([\d.]+)", line)
        if m:
            name = m[1]
            out[name, "68"] = (float(m[2]), float(m[3]))
            out[name, "95"] = (float(m[4]), float(m[5]))
    return out


def _quoted() -> dict[tuple[str, str], tuple[float, float]]:
    text = (BENCH / "README.md").read_text(encoding="utf-8")
    section = text.split("## Interval calibration", 1)[1].split("\n## ", 1)[0]
    out = {}
    for level, words in (("95", "Coverage of the 95 % interval:"), ("68", "of the 68 % interval:")):
        part = section.split(words, 1)[1]
        for name, sym in SYMBOL.items():
            m = re.search(rf"(?<![\w]){re.escape(sym)}\s+([\d.]+)\s+±\s+([\d.]+)", part)
            assert m, f"no {sym} figure after {words!r}"
            out[name, level] = (float(m[1]), float(m[2]))
    return out


def test_quoted_calibration_figures_are_the_committed_ones() -> None:
    committed, quoted = _committed(), _quoted()
    assert set(committed) == set(quoted)
    for key, (p, se) in quoted.items():
        q, qse = committed[key]
        # quoted to two or three digits: equal up to that rounding
        assert abs(p - q) <= 0.005 and abs(se - qse) <= 0.0005 + 0.005 * (se < 0.1), (key, (p, se), (q, qse))
