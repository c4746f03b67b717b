"""``gvfit validate``: warnings for valid files that ``gvfit fit`` cannot use whole, and
the wording of its summaries and messages."""

from __future__ import annotations

import pytest

from gvfit.cli import main
from gvfit.data.readiness import edit_distance
from gvfit.fitting.inputs import MIN_POINTS

from .conftest import EXAMPLES


def _rows(name: str, n: int, start: int = 0) -> str:
    return "".join(f"{name},{10.0 ** (-6 + 0.5 * (i + start)):.6g},{100 + 50 * i}\n" for i in range(n))


def test_typo_formulation_with_one_row_warns_did_you_mean(write, capsys):
    f = write(
        "long.csv",
        "formulation,V [m/s],G [J/m^2]\n" + _rows("SBR-M6", 8) + _rows("SBR-M12", 7) + _rows("SBR-M21", 1, start=7),
    )
    assert main(["validate", str(f)]) == 0  # readable: still valid
    out = capsys.readouterr().out
    warnings = [line for line in out.splitlines() if "WARNING" in line]
    assert warnings == [
        f"  WARNING: formulation 'SBR-M21' has 1 row: too few to fit "
        f"(gvfit fit needs at least {MIN_POINTS}); did you mean 'SBR-M12'?"
    ]


def test_too_few_rows_warns(write, capsys):
    f = write("short.csv", "V [m/s],G [J/m^2]\n1e-6,10\n1e-5,20\n1e-4,30\n")
    assert main(["validate", str(f)]) == 0
    assert (
        f"  WARNING: 3 rows: too few to fit (gvfit fit needs at least {MIN_POINTS})"
        in capsys.readouterr().out.splitlines()
    )


def test_fittable_examples_have_no_warning(capsys):
    assert main(["validate", *map(str, sorted(p for p in EXAMPLES.iterdir() if p.is_file()))]) == 0
    assert "WARNING" not in capsys.readouterr().out


@pytest.mark.parametrize(
    ("a", "b", "d"), [("SBR-M12", "SBR-M21", 1), ("SBR-M6", "SBR-M7", 1), ("M6", "M6x", 1), ("SBR-M3", "SBR-M12", 2)]
)
def test_edit_distance_counts_a_swap_as_one(a, b, d):
    assert edit_distance(a, b) == d == edit_distance(b, a)


def test_one_excluded_row_is_line_singular(capsys):
    assert main(["validate", str(EXAMPLES / "sbr_unfilled.csv")]) == 0
    assert "  excluded rows: line 21" in capsys.readouterr().out.splitlines()


def test_sample_height_without_unit_is_one_problem(write, capsys):
    f = write("w.csv", "V [m/s],w [J/m^3]\n1e-6,1000\n1e-5,2000\n")
    assert main(["validate", str(f), "--sample-height", "10"]) == 2
    err = capsys.readouterr().err
    assert "1 problem:" in err and "e.g. '10 mm'" in err and "L is not given" not in err
