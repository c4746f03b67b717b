"""The fast schema checks (quick_check, the record's number arrays) find what jsonschema finds.

:func:`gvfit.data.schemas.record_problems` screens the items of a fit record's point arrays in
Python and leaves only suspect items to jsonschema; the loader screens each row the same way.
These tests compare both with jsonschema over the whole instance, on valid and broken input.
"""

from __future__ import annotations

import copy
import math

import pytest

import gvfit
from gvfit.data import load
from gvfit.data.problems import DataError
from gvfit.data.schemas import quick_check, record_problems, validator
from gvfit.fitting.errors import NotFinalWarning
from gvfit.fitting.synthetic import SyntheticTruth, synthetic_measurement


def _reference(name, obj):
    """record_problems as it was: jsonschema over the whole record, sorted by path."""
    out = []
    for err in sorted(validator(name).iter_errors(obj), key=lambda e: list(map(str, e.path))):
        path = "".join(f"[{p!r}]" if isinstance(p, str) else f"[{p}]" for p in err.path)
        out.append(f"{path or '(top level)'}: {err.message}")
    return out


@pytest.fixture(scope="module")
def record():
    d = synthetic_measurement(SyntheticTruth(), n_points=40, seed=3)
    with pytest.warns(NotFinalWarning):
        return gvfit.fit(d, mcmc=False).to_json()


BAD_ITEMS = [-1.0, 0.0, 0, -3, "1.5", None, True, False, [1.0], {"a": 1}, 10**400, -(10**400)]


def test_valid_record_has_no_problem(record):
    assert record["data"]["points"]["V"], "the record stores its points"
    assert record_problems("fit_result", record) == _reference("fit_result", record) == []


@pytest.mark.parametrize("key", ["V", "G", "V_err", "G_err", "lines"])
def test_bad_points_give_the_same_problems_as_jsonschema(record, key):
    rec = copy.deepcopy(record)
    pts = rec["data"]["points"]
    n = len(pts["V"])
    base = list(pts[key]) if pts.get(key) is not None else [1.0] * n
    # every kind of bad (or odd but valid) item, at indices whose string order differs from
    # their numeric order (2 < 10 but "10" < "2")
    odd = [*BAD_ITEMS, 1.5, 7, math.nan, math.inf, -math.inf]
    for i, v in enumerate(odd):
        base[(i * 7 + 2) % n] = v
    pts[key] = base
    rec["data"]["n_points"] = -1  # and a problem elsewhere in the record
    got = [p.rule for p in record_problems("fit_result", rec)]
    assert got == _reference("fit_result", rec)
    assert len(got) > 1


@pytest.mark.parametrize("value", [[], "not an array", {"0": 1.0}, None])
def test_arrays_themselves_are_still_checked(record, value):
    rec = copy.deepcopy(record)
    rec["data"]["points"]["V"] = value
    assert [p.rule for p in record_problems("fit_result", rec)] == _reference("fit_result", rec)


def test_points_of_other_types_are_still_checked(record):
    for points in (None, [], "x", {"V": [1.0]}):
        rec = copy.deepcopy(record)
        rec["data"]["points"] = points
        assert [p.rule for p in record_problems("fit_result", rec)] == _reference("fit_result", rec)


def test_quick_check_passes_only_what_jsonschema_accepts():
    schemas = [
        {"type": "number", "exclusiveMinimum": 0},
        {"type": "integer", "minimum": -2, "exclusiveMaximum": 5},
        {"type": ["number"], "maximum": 1.5},
        {"type": "integer"},
        validator("table", "/$defs/row").schema,
    ]
    values = [*BAD_ITEMS, 1.5, 2, 5, 4.0, 1e-300, math.nan, math.inf, {"V": 1.0, "G": -1.0}, {"V": 2.0, "x": "s"}]
    values += [{"V": 1.0, "G": 2.0}, {"formulation": "A"}, {"V": True}, {"G": 1.0, "w": 0.0}]
    for schema in schemas:
        check = quick_check(schema)
        assert check is not None
        passed = 0
        for v in values:
            if check(v):
                passed += 1
                assert not list(validator("table").__class__(schema).iter_errors(v)), (schema, v)
        assert passed >= 1


def test_quick_check_declines_keywords_it_does_not_know():
    assert quick_check({"type": "number", "multipleOf": 2}) is None
    assert quick_check({"type": "string"}) is None
    assert quick_check({"type": "object", "required": ["V"], "properties": {}}) is None
    assert quick_check({"type": "number", "minimum": "0"}) is None


def test_loader_reports_bad_rows_as_before(tmp_path):
    """The loader's messages for values that break the row schema (the screen passes none)."""
    f = tmp_path / "bad.csv"
    f.write_text("V [mm/s],G [J/m^2]\n1,10\n-2,20\n3,0\n4,40\n5,50\n6,60\n")
    with pytest.raises(DataError) as exc:
        load(f)
    text = str(exc.value)
    assert text.startswith("2 problems:")
    assert "bad.csv:3: column 'V [mm/s]': V = -0.002 m/s (cell '-2' mm/s) must be > 0\n" in text
    assert text.endswith("bad.csv:4: column 'G [J/m^2]': G = 0 J/m^2 (cell '0' J/m^2) must be > 0")


@pytest.mark.parametrize(
    "column",
    [
        ["1", "2.5", "-3e4", ".5", "5.", "+1E-3"],
        ["1", " 2"],
        ["1", "1e400"],
        ["1\n2", "3"],
        ["1", ""],
        ["1", None],
        ["1", 2.0],
        ["1", True],
        ["1,5", "2"],
        ["nan", "1"],
        ["1", "inf"],
        ["0x10"],
        ["1_000"],
        [],
    ],
)
def test_a_column_read_at_once_gives_the_values_of_cell_by_cell(column):
    """parse_column: the values parse_number gives, or None whenever a cell is not plain."""
    from gvfit.data.cells import parse_column, parse_number

    got = parse_column(column)
    each = [parse_number(c) for c in column]
    if all(isinstance(v, float) for v in each) and all(type(c) is str and c == c.strip() for c in column):
        assert got == each
    else:
        assert got is None
