"""Bad input: every rule broken is reported at once, with file, 1-based line, column, rule."""

from __future__ import annotations

import pytest

import gvfit
from gvfit.data import DataError, Problem
from gvfit.errors import GvfitError


def problems(path, **kw) -> list[Problem]:
    with pytest.raises(DataError) as info:
        gvfit.load(path, **kw)
    assert isinstance(info.value, GvfitError)
    assert str(info.value).count("\n") == len(info.value.problems)
    return list(info.value.problems)


def one(path, **kw) -> Problem:
    (p,) = problems(path, **kw)
    assert p.file == str(path)
    return p


GOOD = "V [mm/s],G [kJ/m^2]\n0.1,1.0\n1,2.0\n10,3.5\n"


def test_missing_G_column(write) -> None:
    p = one(write("a.csv", "V [mm/s],height [mm]\n1,2\n"))
    assert p.line == 1 and "G, w or strain" in p.rule


def test_missing_V_column_names_recognised_aliases(write) -> None:
    p = one(write("a.csv", "speed of light [m/s],G [J/m^2]\n1,2\n"))
    assert p.line == 1 and "crack speed" in p.rule and "no crack velocity column" in p.rule


def test_unknown_unit(write) -> None:
    p = one(write("a.csv", "V [mmm/s],G [J/m^2]\n1,2\n"))
    assert (p.line, p.column) == (1, "V [mmm/s]") and "unknown unit 'mmm/s'" in p.rule


def test_velocity_in_energy_units_is_a_dimension_error(write) -> None:
    p = one(write("a.csv", "V [kJ/m^2],G [J/m^2]\n1,2\n"))
    assert p.column == "V [kJ/m^2]"
    assert "[length] / [time]" in p.rule and "fracture energy" in p.rule


def test_dimensional_column_without_unit(write) -> None:
    p = one(write("a.csv", "V,G [J/m^2]\n1,2\n"))
    assert p.column == "V" and "no unit" in p.rule and "units={'V': 'UNIT'}" in p.rule
    assert [k.name for k in p.keywords] == ["units"]


def test_units_option_supplies_a_missing_unit(write) -> None:
    m = gvfit.load(write("a.csv", "V,G [J/m^2]\n1,2\n"), units={"V": "mm/s"})
    assert m.V[0] == pytest.approx(1e-3)


def test_line_numbers_count_comments_and_blank_lines(write) -> None:
    text = "# comment\n\n# another\nV [mm/s],G [J/m^2]\n1,2\n\n2,abc\n"
    p = one(write("a.csv", text))
    assert (p.line, p.column) == (7, "G [J/m^2]") and "'abc' is not a number" in p.rule
    assert str(p).startswith(f"{p.file}:7: column 'G [J/m^2]'")


@pytest.mark.parametrize(
    ("cell", "words"),
    [
        ("nan", "not a measured value"),
        ("NaN", "not a measured value"),
        ("", "blank cell"),
        ("inf", "not a finite"),
        ("1,5", "decimal comma"),
        ("1.2.3", "not a number"),
        ("0", "must be > 0"),
        ("-3", "must be > 0"),
    ],
)
def test_bad_G_cells(write, cell: str, words: str) -> None:
    p = one(write("a.csv", f'V [mm/s],G [J/m^2]\n1,2\n2,"{cell}"\n'))
    assert (p.line, p.column) == (3, "G [J/m^2]") and words in p.rule


def test_zero_velocity(write) -> None:
    p = one(write("a.csv", "V [mm/s],G [J/m^2]\n0,2\n"))
    assert (p.line, p.column) == (2, "V [mm/s]") and "must be > 0" in p.rule


def test_every_problem_of_a_file_is_reported_at_once(write) -> None:
    text = "V [mm/s],G [J/m^2]\nx,1\n2,-1\n3,\n4,nan\n5,5\n5,5\n"
    ps = problems(write("a.csv", text))
    assert [p.line for p in ps] == [2, 3, 4, 5, 7]
    assert "duplicate row" in ps[-1].rule and "line 6" in ps[-1].rule


def test_duplicates_within_one_formulation_only(write) -> None:
    text = "formulation,V [mm/s],G [J/m^2]\nA,1,2\nB,1,2\n"
    ms = gvfit.load(write("a.csv", text))
    assert ms.names == ("A", "B")


def test_missing_sample_height_when_G_is_derived(write) -> None:
    p = one(write("a.csv", "V [mm/s],w [J/m^3]\n1,2\n"))
    assert p.column == "w [J/m^3]" and "sample height" in p.rule
    assert "sample_height='10 mm'" in p.rule and [k.name for k in p.keywords] == ["sample_height"]


def test_sample_height_from_keyword_derives_G(write) -> None:
    m = gvfit.load(write("a.csv", "V [mm/s],w [kJ/m^3]\n1,2\n"), sample_height="10 mm")
    assert m.G[0] == pytest.approx(2e3 * 0.01)
    assert "G = w * L" in m.provenance.G_formula and "keyword argument" in m.provenance.G_formula


def test_keyword_quantities_are_si_numbers_text_with_units_or_pint(write) -> None:
    """load() reads a plain number as SI, like fit() (it was refused with a hint 1000x off)."""
    path = write("a.csv", GOOD)
    assert gvfit.load(path, sample_height=0.01).sample_height == 0.01
    assert gvfit.load(path, sample_height="10 mm").sample_height == pytest.approx(0.01, rel=1e-15)
    pint = pytest.importorskip("pint")
    assert gvfit.load(path, sample_height=pint.UnitRegistry().Quantity(1, "cm")).sample_height == pytest.approx(0.01)
    (p,) = problems(path, sample_height="10")  # text (a command line's) still needs its unit
    assert "has no unit" in p.rule
    (p,) = problems(path, sample_height=-0.01)  # and the schema's rules still apply
    assert "sample_height" in p.rule and "-0.01" in p.rule


def test_a_file_quantity_needs_a_unit(write) -> None:
    (p,) = problems(write("a.csv", "# sample_height: 10\n" + GOOD))
    assert "'10' has no unit" in p.rule


@pytest.mark.parametrize("text", ["", "\n\n", "# only a comment\n"])
def test_empty_file(write, text: str) -> None:
    p = one(write("a.csv", text))
    assert "empty" in p.rule or "only comment lines" in p.rule


def test_header_without_rows(write) -> None:
    p = one(write("a.csv", "V [mm/s],G [J/m^2]\n"))
    assert "no data rows" in p.rule


def test_commented_header_hint(write) -> None:
    p = one(write("a.txt", "# V [m/s]  G [J/m^2]\n1 2\n"))
    assert p.line == 2 and "commented-out header" in p.rule


def test_field_count_mismatch_hints_at_decimal_comma(write) -> None:
    p = one(write("a.csv", "V [mm/s],G [J/m^2]\n1,5,2\n"))
    assert p.line == 2 and "3 fields" in p.rule and "decimal comma" in p.rule


def test_decimal_comma_accepted_with_option(write) -> None:
    m = gvfit.load(write("a.csv", "V [mm/s];G [J/m^2]\n0,5;1,25\n"), decimal=",")
    assert (m.V[0], m.G[0]) == (pytest.approx(0.5e-3), pytest.approx(1.25))


def test_decimal_option_is_checked() -> None:
    with pytest.raises(GvfitError, match="valid"):
        gvfit.load("x.csv", decimal=";")  # type: ignore[arg-type]


def test_unsupported_suffix_and_missing_file(tmp_path) -> None:
    assert "unsupported file type" in one(tmp_path / "a.docx").rule
    assert "no such file" in one(tmp_path / "a.csv").rule


def test_xlsx_without_that_sheet(tmp_path) -> None:
    import openpyxl

    wb = openpyxl.Workbook()
    wb.active.title = "data"
    wb.active.append(["V [mm/s]", "G [J/m^2]"])
    wb.active.append([1, 2])
    wb.create_sheet("notes")
    path = tmp_path / "a.xlsx"
    wb.save(path)
    p = one(path, sheet="Sheet9")
    assert "no sheet 'Sheet9'" in p.rule and "'data'" in p.rule
    assert "2 sheets" in one(path).rule
    assert gvfit.load(path, sheet="data").n == 1


def test_xlsx_problem_lines_are_row_numbers(tmp_path) -> None:
    import openpyxl

    wb = openpyxl.Workbook()
    ws = wb.active
    ws.append(["# synthetic test sheet"])
    ws.append(["V [mm/s]", "G [J/m^2]"])
    ws.append([1, 2])
    ws.append([2, "n/a"])
    path = tmp_path / "a.xlsx"
    wb.save(path)
    p = one(path)
    assert (p.line, p.column) == (4, "G [J/m^2]")


def test_corrupt_xlsx(write) -> None:
    assert "not a readable .xlsx" in one(write("a.xlsx", "not a zip")).rule


def test_conflicting_metadata_sources(write) -> None:
    path = write("a.csv", "# sample_height: 10 mm\n" + GOOD)
    (p,) = problems(path, sample_height="12 mm")
    assert "conflict" in p.rule and "header line 1" in p.rule and "keyword argument" in p.rule
    m = gvfit.load(path, sample_height="1 cm")  # the same length: no conflict
    assert m.sample_height == pytest.approx(0.01)


def test_sidecar_metadata_and_its_conflicts(write, tmp_path) -> None:
    path = write("a.csv", "# L = 12 mm\n" + GOOD)
    write("a.json", '{\n  "sample_height": "10 mm",\n  "temprature": "23 degC"\n}\n')
    ps = problems(path)
    rules = " | ".join(p.rule for p in ps)
    assert "unknown metadata key 'temprature'" in rules and "did you mean 'temperature'" in rules
    assert "conflict" in rules
    side = next(p for p in ps if "temprature" in p.rule)
    assert side.file == str(tmp_path / "a.json") and side.line == 3


def test_per_formulation_metadata_column_must_be_constant(write) -> None:
    text = "formulation,M [kg/mol],V [mm/s],G [J/m^2]\nA,5,1,2\nA,6,2,3\nB,7,1,2\n"
    p = one(write("a.csv", text))
    assert p.line == 3 and "crosslink_molar_mass" in p.rule and "conflict" in p.rule


def test_exclude_column_values_are_checked(write) -> None:
    p = one(write("a.csv", "V [mm/s],G [J/m^2],exclude\n1,2,maybe\n"))
    assert (p.line, p.column) == (2, "exclude") and "yes/no" in p.rule


def test_excluded_rows_skip_value_checks_but_are_kept(write) -> None:
    m = gvfit.load(write("a.csv", "V [mm/s],G [J/m^2],exclude\n1,2,\n2,n/a,x\n3,4,0\n"))
    assert m.n == 2
    (ex,) = m.provenance.excluded
    assert ex.line == 3 and ex.cells["G [J/m^2]"] == "n/a"


def test_unrecognised_columns_are_kept_as_text(write) -> None:
    m = gvfit.load(write("a.csv", "V [mm/s],G [J/m^2],specimen\n1,2,S1\n3,4,S2\n"))
    assert m.extra["specimen"] == ("S1", "S2")
    assert m.provenance.ignored_columns == ("specimen",)


def test_json_table_errors_have_row_lines(write) -> None:
    text = '{\n "columns": ["V [mm/s]", "G [J/m^2]"],\n "rows": [\n  [1, 2],\n  [2, {}]\n ]\n}\n'
    p = one(write("a.json", text))
    assert p.line == 5


def test_invalid_json_reports_line(write) -> None:
    p = one(write("a.json", '{\n "columns": ["V [mm/s]"],\n "rows": [[1,]\n}\n'))
    assert p.line == 3 and "invalid JSON" in p.rule


def test_sidecar_alone_is_not_a_table(write) -> None:
    p = one(write("a.json", '{"sample_height": "10 mm"}'))
    assert "not a JSON table" in p.rule
