"""A first few catalogue cases that already behave (the table grows in cases_data.py/cases_cli.py)."""

from __future__ import annotations

from tests.catalogue.case import Case

GOOD = "V [mm/s],G [kJ/m^2]\n0.1,1.0\n1,2.0\n10,3.5\n"

CASES: list[Case] = [
    Case(
        "validate-unknown-unit",
        {"a.csv": "V [mmm/s],G [J/m^2]\n1,2\n"},
        ["validate", "a.csv"],
        2,
        stderr=(r"a\.csv:1", r"unknown unit 'mmm/s'"),
    ),
    Case("validate-missing-file", {}, ["validate", "nope.csv"], 2, stderr=(r"nope\.csv",)),
    Case(
        "validate-zero-velocity",
        {"a.csv": "V [mm/s],G [J/m^2]\n0,2\n"},
        ["validate", "a.csv"],
        2,
        stderr=(r"a\.csv:2", r"must be > 0"),
    ),
]
