"""Catalogue cases of the data side: reading, units, plausible magnitudes, redundant
columns, G's trend with V, metadata, curves, JSON/xlsx, and batch planning.

Every case needs no fit: the commands stop (or finish) at loading and planning, so the
table runs in seconds. Data are small made-up tables, not measurements.
"""

from __future__ import annotations

import io
import json
from pathlib import Path

from tests.catalogue.case import Case

HEAD = "V [mm/s],G [kJ/m^2]\n"
ROWS = "".join(f"{10.0 ** (i - 3):g},{1.5 + i}\n" for i in range(6))  # G rising with V
GOOD = HEAD + ROWS
H10 = "# sample_height: 10 mm\n"


def _xlsx(*sheets: tuple[str, list[list[object]]]) -> bytes:
    import openpyxl

    wb = openpyxl.Workbook()
    wb.remove(wb.active)
    for name, rows in sheets:
        ws = wb.create_sheet(name)
        for r in rows:
            ws.append(r)
    buf = io.BytesIO()
    wb.save(buf)
    return buf.getvalue()


def _v(
    name: str,
    files: dict[str, str | bytes],
    code: int,
    *err: str,
    out: tuple[str, ...] = (),
    extra: tuple[str, ...] = (),
    target: str = "a.csv",
) -> Case:
    """A ``gvfit validate`` case."""
    return Case(name, files, ["validate", target, *extra], code, stderr=err, stdout=out)


def _no_output(folder: Path) -> None:
    assert not (folder / "out").exists(), "a fit output folder was created"


def _no_fit_folder(folder: Path) -> None:
    out = folder / "o"
    assert not out.exists() or not any(out.iterdir()), list(out.iterdir())


def _fit(name: str, files: dict[str, str | bytes], *err: str, extra: tuple[str, ...] = ()) -> Case:
    """A ``gvfit fit`` case that must stop at loading (exit 2) and write nothing."""
    return Case(name, files, ["fit", "a.csv", "--no-mcmc", "--out", "o", *extra], 2, stderr=err, check=_no_fit_folder)


CURVE = "strain,stress [MPa]\n0,0\n1,1\n2,2\n"  # w(strain) = strain^2 / 2 MPa

CASES: list[Case] = [
    # --- cells and numbers -------------------------------------------------------------
    _v(
        "cell-1e400-beyond-double",
        {"a.csv": HEAD + "1,1e400\n"},
        2,
        r"a\.csv:2: column 'G \[kJ/m\^2\]': '1e400' is not a finite number",
    ),
    _v(
        "cell-inf-text",
        {"a.csv": HEAD + "inf,2\n"},
        2,
        r"a\.csv:2: column 'V \[mm/s\]'",
        r"'inf' is not a finite number",
    ),
    _v("cell-nan", {"a.csv": GOOD + "10,NaN\n"}, 2, r"a\.csv:8", r"not a measured value"),
    _v("cell-blank", {"a.csv": GOOD + "10,\n"}, 2, r"a\.csv:8", r"blank cell"),
    _v(
        "cell-decimal-comma-unflagged",
        {"a.csv": "V [mm/s];G [kJ/m^2]\n0,5;1,2\n"},
        2,
        r"decimal comma",
        r"--decimal-comma",
    ),
    _v(
        "cell-decimal-comma-flagged",
        {
            "a.csv": "V [mm/s];G [kJ/m^2]\n"
            + "".join(f"{10.0 ** (i - 3):g};{1.5 + i}\n".replace(".", ",") for i in range(6))
        },
        0,
        out=(r"a\.csv: OK, measurement",),
        extra=("--decimal-comma",),
    ),
    _v(
        "cell-decimal-point-with-comma-flag",
        {"a.csv": "V [mm/s];G [kJ/m^2]\n1.5;2\n"},
        2,
        r"decimal point but a decimal comma was asked for",
        extra=("--decimal-comma",),
    ),
    _v("cell-two-points", {"a.csv": HEAD + "1.2.3,2\n"}, 2, r"'1\.2\.3' is not a number"),
    _v("cell-space-thousands", {"a.csv": HEAD + '1,"1 200"\n'}, 2, r"'1 200' is not a number"),
    _v("cell-underscore-digits", {"a.csv": HEAD + "1,1_000\n"}, 2, r"'1_000' is not a number"),
    _v("cell-hex", {"a.csv": HEAD + "0x10,2\n"}, 2, r"'0x10' is not a number"),
    _v("cell-excel-error", {"a.csv": HEAD + "1,#VALUE!\n"}, 2, r"not a measured value"),
    _v("cell-date-text", {"a.csv": HEAD + "2024-01-05,2\n"}, 2, r"'2024-01-05' is not a number"),
    _v("cell-negative-G", {"a.csv": HEAD + "1,-2\n"}, 2, r"a\.csv:2", r"must be > 0"),
    _v("cell-negative-V", {"a.csv": HEAD + "-1,2\n"}, 2, r"a\.csv:2", r"must be > 0"),
    # --- encodings ---------------------------------------------------------------------
    _v("encoding-utf16-bom", {"a.csv": GOOD.encode("utf-16")}, 0, out=(r"a\.csv: OK, measurement \(csv\), 6 rows",)),
    _v("encoding-utf16le-no-bom", {"a.csv": GOOD.encode("utf-16-le")}, 0, out=(r"a\.csv: OK, measurement",)),
    _v("encoding-utf16be-no-bom", {"a.csv": GOOD.encode("utf-16-be")}, 0, out=(r"a\.csv: OK, measurement",)),
    _v("encoding-utf8-bom", {"a.csv": GOOD.encode("utf-8-sig")}, 0, out=(r"'V \[mm/s\]' -> V",)),
    _v(
        "encoding-latin1-micro",
        {"a.csv": ("V [µm/s],G [kJ/m^2]\n" + ROWS).encode("latin-1")},
        0,
        out=(r"V: 0\.001 \.\. 100 um/s|V: 0\.001 \.\. 100 µm/s",),
    ),
    _v(
        "encoding-cp1252-degree",
        {"a.csv": ("# temperature: 23 °C\n" + GOOD).encode("cp1252")},
        0,
        out=(r"temperature = 23 °C",),
    ),
    _v(
        "encoding-binary",
        {"a.csv": b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x00\x01\x02\x03"},
        2,
        r"binary file, not a text table",
    ),
    _v("file-empty", {"a.csv": ""}, 2, r"a\.csv: is empty"),
    _v("file-only-comments", {"a.csv": "# nothing\n# here\n"}, 2, r"only comment lines"),
    _v("file-directory", {"d/a.csv": GOOD}, 2, r"is a directory, not a data file", target="d"),
    _v("file-unsupported-suffix", {"a.ods": "x"}, 2, r"unsupported file type '\.ods'", target="a.ods"),
    _v("file-missing-suffix-csv", {}, 2, r"no such file", target="nothere.csv"),
    # --- table structure ---------------------------------------------------------------
    _v("header-missing", {"a.csv": ROWS}, 2, r"no header line"),
    _v("header-commented-out", {"a.csv": "# V [mm/s],G [kJ/m^2]\n" + ROWS}, 2, r"looks like a commented-out header"),
    _v("header-only", {"a.csv": HEAD}, 2, r"has a header but no data rows"),
    _v(
        "row-too-many-fields",
        {"a.csv": HEAD + "1,2,3\n"},
        2,
        r"row has 3 fields but the header "
        r"has 2",
    ),
    _v(
        "row-too-few-fields",
        {"a.csv": "V [mm/s],G [kJ/m^2],dG [kJ/m^2]\n1,2\n"},
        2,
        r"row has 2 fields but the header has 3",
    ),
    _v("row-unbalanced-quote", {"a.csv": HEAD + '1,"2\n'}, 2, r"unbalanced quote"),
    _v("column-G-missing", {"a.csv": "V [mm/s],height [mm]\n1,2\n"}, 2, r"G, w or strain"),
    _v("column-V-missing", {"a.csv": "speed of light [m/s],G [J/m^2]\n1,2\n"}, 2, r"no crack velocity column"),
    _v("column-V-twice", {"a.csv": "V [mm/s],velocity [mm/s],G [kJ/m^2]\n1,1,2\n"}, 2, r"two columns have role 'V'"),
    _v(
        "column-values-without-header",
        {"a.csv": "V [mm/s],G [kJ/m^2],\n1,2,3\n"},
        2,
        r"a\.csv:2: row has 3 fields but the header has 2",
    ),
    _v("column-trailing-delimiter-ok", {"a.csv": GOOD.replace("\n", ",\n")}, 0, out=(r"a\.csv: OK",)),
    _v("table-tsv-ok", {"a.tsv": GOOD.replace(",", "\t")}, 0, out=(r"a\.tsv: OK",), target="a.tsv"),
    _v(
        "table-whitespace-txt-ok",
        {"a.txt": "V [mm/s]   G [kJ/m^2]\n" + ROWS.replace(",", "  ")},
        0,
        out=(r"a\.txt: OK",),
        target="a.txt",
    ),
    # --- units -------------------------------------------------------------------------
    _v(
        "unit-furlong-per-s-implausible",
        {
            "a.csv": "V [furlong/s],G [kJ/m^2]\n"
            + "".join(f"{v},{1.5 + i}\n" for i, v in enumerate([0.001, 0.01, 0.05, 0.1, 0.5, 1]))
        },
        2,
        r"values of V lie outside the plausible range 1e-12 \.\. 100 m/s",
        r"check the unit in the header \('furlong/s'\)",
        r"--accept-range V",
    ),
    _v("unit-V-in-energy-units", {"a.csv": "V [kJ/m^2],G [J/m^2]\n1,2\n"}, 2, r"\[length\] / \[time\]"),
    _v("unit-V-missing", {"a.csv": "V,G [J/m^2]\n1,2\n"}, 2, r"no unit in the header", r"--unit V="),
    _v(
        "unit-given-on-command-line",
        {"a.csv": "V,G [kJ/m^2]\n" + ROWS},
        0,
        out=(r"a\.csv: OK",),
        extra=("--unit", "V=mm/s"),
    ),
    _v(
        "unit-conflicts-with-header",
        {"a.csv": GOOD},
        2,
        r"header states unit 'mm/s' but --unit "
        r"gives 'm/s'",
        extra=("--unit", "V [mm/s]=m/s"),
    ),
    _v("unit-N-per-mm-ok", {"a.csv": GOOD.replace("kJ/m^2", "N/mm")}, 0, out=(r"N/mm -> J/m\^2",)),
    # --- plausible magnitudes ----------------------------------------------------------
    _v(
        "range-G-MJ-holding-kJ",
        {"a.csv": "V [mm/s],G [MJ/m^2]\n" + ROWS},
        2,
        r"a\.csv:2: column 'G \[MJ/m\^2\]'",
        r"plausible range 0\.01 \.\. 1e\+06 J/m\^2",
        r"or pass --accept-range G$",
    ),
    _fit(
        "range-G-MJ-holding-kJ-fit", {"a.csv": "V [mm/s],G [MJ/m^2]\n" + ROWS}, r"plausible range", r"--accept-range G"
    ),
    _v(
        "range-G-accepted",
        {"a.csv": "V [mm/s],G [MJ/m^2]\n" + ROWS},
        0,
        out=(r"ACCEPTED: G: 6 of 6 values",),
        extra=("--accept-range", "G"),
    ),
    _v(
        "range-V-mm-labelled-m",
        {
            "a.csv": "V [m/s],G [kJ/m^2]\n"
            + "".join(f"{v},{1.5 + i}\n" for i, v in enumerate([0.02, 0.3, 2, 17, 80, 174]))
        },
        2,
        r"a\.csv:7: column 'V \[m/s\]'",
        r"174 m/s on line 7",
        r"--accept-range V",
    ),
    _fit(
        "range-V-mm-labelled-m-fit",
        {
            "a.csv": "V [m/s],G [kJ/m^2]\n"
            + "".join(f"{v},{1.5 + i}\n" for i, v in enumerate([0.02, 0.3, 2, 17, 80, 174]))
        },
        r"--accept-range V",
    ),
    _v(
        "range-V-too-slow",
        {"a.csv": "V [m/s],G [kJ/m^2]\n" + "".join(f"{10.0 ** (i - 16):g},{1.5 + i}\n" for i in range(6))},
        2,
        r"values of V lie outside",
    ),
    _v(
        "range-G-too-small",
        {"a.csv": "V [mm/s],G [mJ/m^2]\n" + ROWS},
        2,
        r"values of G lie outside the plausible range",
    ),
    _v(
        "range-height-10-km",
        {"a.csv": "# sample_height: 10 km\n" + GOOD},
        2,
        r"a\.csv:1: metadata sample_height = '10 km'",
        r"--accept-range sample_height",
    ),
    _v(
        "range-height-command-line",
        {"a.csv": GOOD},
        2,
        r"sample_height = '10km'.*command line",
        extra=("--sample-height", "10km"),
    ),
    _fit("range-height-fit", {"a.csv": "# sample_height: 10 km\n" + GOOD}, r"--accept-range sample_height"),
    _v(
        "range-strain-percent-as-ratio",
        {
            "a.csv": H10 + "# stress_strain_curve: c.csv\n"
            "V [mm/s],strain\n" + "".join(f"{10.0 ** (i - 3):g},{40 + i}\n" for i in range(6)),
            "c.csv": "strain,stress [MPa]\n0,0\n100,1\n",
        },
        2,
        r"values of strain lie outside the plausible range 0 \.\. 20",
        r"--accept-range strain",
    ),
    _v(
        "range-derived-G-from-w",
        {"a.csv": H10 + "V [mm/s],w [GJ/m^3]\n" + ROWS},
        2,
        r"derived G",
        r"check the units of w and the sample height",
    ),
    Case(
        "range-unknown-name",
        {"a.csv": GOOD},
        ["validate", "a.csv", "--accept-range", "g"],
        2,
        stderr=(r"invalid choice: 'g'",),
    ),
    Case(
        "range-batch-fails-at-planning",
        {"a.csv": "V [mm/s],G [MJ/m^2]\n" + ROWS},
        ["batch", "a.csv", "--out", "out", "--no-mcmc", "--no-report", "--quiet"],
        4,
        stdout=(r"(?s)FAILED: a\.csv: DataError:.*--accept-range G",),
    ),
    # --- redundant columns -------------------------------------------------------------
    _v(
        "redundant-G-vs-wL-5x",
        {
            "a.csv": H10
            + "V [mm/s],G [J/m^2],w [kJ/m^3]\n"
            + "".join(f"{10.0 ** (i - 3):g},{100 * (i + 1)},{50 * (i + 1)}\n" for i in range(6))
        },
        2,
        r"a\.csv:3: column 'w \[kJ/m\^3\]': redundant columns disagree",
        r"G / \(w L\).*is 0\.2 on 6 of 6 rows",
        r"--column 'w \[kJ/m\^3\]=ignore'",
    ),
    _fit(
        "redundant-G-vs-wL-5x-fit",
        {
            "a.csv": H10
            + "V [mm/s],G [J/m^2],w [kJ/m^3]\n"
            + "".join(f"{10.0 ** (i - 3):g},{100 * (i + 1)},{50 * (i + 1)}\n" for i in range(6))
        },
        r"redundant columns disagree",
    ),
    _v(
        "redundant-G-and-wL-agree",
        {
            "a.csv": H10
            + "V [mm/s],G [J/m^2],w [kJ/m^3]\n"
            + "".join(f"{10.0 ** (i - 3):g},{100 * (i + 1)},{10 * (i + 1)}\n" for i in range(6))
        },
        0,
        out=(r"a\.csv: OK",),
    ),
    _v(
        "redundant-G-w-no-height-inconsistent",
        {"a.csv": "V [mm/s],G [J/m^2],w [kJ/m^3]\n1,100,10\n2,200,20\n3,300,60\n"},
        2,
        r"G / w \(which is the sample height L",
    ),
    _v(
        "redundant-w-vs-strain-curve",
        {
            "a.csv": H10 + "# stress_strain_curve: c.csv\n"
            "V [mm/s],strain,w [MJ/m^3]\n1,0.7,0.125\n2,1,0.5\n"
            "3,1.5,1.125\n",
            "c.csv": CURVE,
        },
        2,
        r"a\.csv:4: column 'strain': redundant columns disagree",
        r"w / w\(strain\)",
    ),
    _v(
        "redundant-G-vs-strain-curve",
        {
            "a.csv": H10 + "# stress_strain_curve: c.csv\nV [mm/s],strain,G [kJ/m^2]\n1,0.5,3\n2,1,5\n3,1.5,11\n",
            "c.csv": CURVE,
        },
        2,
        r"G / \(L w\(strain\)\)",
    ),
    _v(
        "redundant-column-ignored",
        {
            "a.csv": H10
            + "V [mm/s],G [J/m^2],w [kJ/m^3]\n"
            + "".join(f"{10.0 ** (i - 3):g},{100 * (i + 1)},{50 * (i + 1)}\n" for i in range(6))
        },
        0,
        out=(r"unused columns \(kept as text\): 'w \[kJ/m\^3\]'",),
        extra=("--column", "w [kJ/m^3]=ignore"),
    ),
    # --- G against V -------------------------------------------------------------------
    _v(
        "trend-G-falls-everywhere",
        {"a.csv": HEAD + "".join(f"{10.0 ** (i - 3):g},{9 - i}\n" for i in range(6))},
        2,
        r"G falls as V rises on every row",
        r"cannot be fitted",
        r"swapped",
    ),
    _fit(
        "trend-G-falls-everywhere-fit",
        {"a.csv": HEAD + "".join(f"{10.0 ** (i - 3):g},{9 - i}\n" for i in range(6))},
        r"G falls as V rises",
    ),
    _v(
        "trend-G-constant",
        {"a.csv": HEAD + "".join(f"{10.0 ** (i - 3):g},2\n" for i in range(6))},
        2,
        r"G is the same \(2000 J/m\^2\) on every row",
    ),
    _v(
        "trend-V-constant",
        {"a.csv": HEAD + "".join(f"1,{1.5 + i}\n" for i in range(6))},
        2,
        r"V is the same \(0\.001 m/s\) on every row",
    ),
    _v(
        "trend-G-falls-overall",
        {"a.csv": HEAD + "".join(f"{10.0 ** (i - 3):g},{g}\n" for i, g in enumerate([9, 7, 8, 5, 6, 3]))},
        0,
        out=(r"WARNING: G tends to fall as V rises \(Spearman rank correlation -0\.\d+ over 6",),
    ),
    # --- metadata, curves --------------------------------------------------------------
    _v("meta-height-without-unit", {"a.csv": "# sample_height: 10\n" + GOOD}, 2, r"'10' has no unit"),
    _v(
        "meta-conflict-sidecar-header",
        {"a.csv": H10 + GOOD, "a.json": json.dumps({"sample_height": "12 mm"})},
        2,
        r"metadata conflict: sample_height",
    ),
    _v(
        "meta-unknown-key-sidecar",
        {"a.csv": GOOD, "a.json": json.dumps({"sampel_height": "1 mm"})},
        2,
        r"unknown metadata key 'sampel_height'",
    ),
    _v(
        "meta-w-without-height",
        {"a.csv": "V [mm/s],w [kJ/m^3]\n" + ROWS},
        2,
        r"sample height L is not given",
        r"--sample-height",
    ),
    _v("curve-missing-for-strain", {"a.csv": H10 + "V [mm/s],strain\n1,0.5\n"}, 2, r"no stress-strain curve is given"),
    _v(
        "curve-strain-beyond",
        {"a.csv": H10 + "# stress_strain_curve: c.csv\nV [mm/s],strain\n1,0.5\n2,3\n", "c.csv": CURVE},
        2,
        r"beyond the stress-strain curve's last strain 2",
    ),
    _v(
        "curve-not-from-zero",
        {
            "a.csv": H10 + "# stress_strain_curve: c.csv\nV [mm/s],strain\n1,0.5\n",
            "c.csv": "strain,stress [MPa]\n0.1,0\n1,1\n",
        },
        2,
        r"must start at strain 0",
    ),
    _v(
        "curve-file-missing",
        {"a.csv": H10 + "# stress_strain_curve: nope.csv\nV [mm/s],strain\n1,0.5\n"},
        2,
        r"nope\.csv: no such file",
    ),
    # --- JSON and xlsx -----------------------------------------------------------------
    _v(
        "json-invalid",
        {"a.json": '{"columns": ["V [mm/s]", "G [kJ/m^2]"], "rows": [[1, 2],]}'},
        2,
        r"invalid JSON",
        target="a.json",
    ),
    _v(
        "json-duplicate-key",
        {"a.json": '{"columns": ["V [mm/s]"], "columns": ["G"], "rows": []}'},
        2,
        r"duplicate key 'columns'",
        target="a.json",
    ),
    _v(
        "json-row-length",
        {"a.json": json.dumps({"columns": ["V [mm/s]", "G [kJ/m^2]"], "rows": [[1]]}, indent=1)},
        2,
        r"row has 1 values but 'columns' has 2",
        target="a.json",
    ),
    _v(
        "json-1e400",
        {"a.json": '{"columns": ["V [mm/s]", "G [kJ/m^2]"], "rows": [[1, 1e400]]}'},
        2,
        r"inf is not a finite number",
        target="a.json",
    ),
    _v("json-not-a-table", {"a.json": json.dumps({"title": "x"})}, 2, r"not a JSON table", target="a.json"),
    _v(
        "xlsx-two-sheets",
        {"a.xlsx": _xlsx(("one", [["V [mm/s]", "G [kJ/m^2]"], [1, 2]]), ("two", [["x"]]))},
        2,
        r"has 2 sheets",
        r"--sheet NAME",
        target="a.xlsx",
    ),
    _v(
        "xlsx-corrupt",
        {"a.xlsx": b"PK\x03\x04 not really a zip"},
        2,
        r"not a readable \.xlsx workbook",
        target="a.xlsx",
    ),
    _v("xlsx-sheet-option-on-csv", {"a.csv": GOOD}, 2, r"a csv file has no sheets", extra=("--sheet", "one")),
    # --- rows: duplicates, exclusions, formulations ------------------------------------
    _v(
        "row-duplicate",
        {"a.csv": GOOD + "1,4.5\n"},
        2,
        r"a\.csv:8",
        r"duplicate row: same values "
        r"as line 5",
    ),
    _v("exclude-bad-flag", {"a.csv": "V [mm/s],G [kJ/m^2],exclude\n1,2,maybe\n"}, 2, r"'maybe' is not a yes/no value"),
    _v(
        "exclude-every-row",
        {"a.csv": "V [mm/s],G [kJ/m^2],exclude\n1,2,yes\n2,3,yes\n"},
        2,
        r"every row \(2\) is marked in the exclude column",
    ),
    _v("formulation-blank", {"a.csv": "formulation,V [mm/s],G [kJ/m^2]\nA,1,2\n,2,3\n"}, 2, r"blank formulation"),
    # --- batch planning (no fit runs) --------------------------------------------------
    Case(
        "batch-output-names-collide",
        {"a b.csv": GOOD, "a_b.csv": GOOD},
        ["batch", "a b.csv", "a_b.csv", "--out", "out", "--no-mcmc", "--quiet"],
        2,
        stderr=(
            r"output folders collide, nothing was fitted",
            r"out/a_b_csv would hold "
            r"'a b\.csv' and 'a_b\.csv'",
        ),
        check=_no_output,
    ),
    Case(
        "batch-same-file-twice",
        {"a.csv": GOOD},
        ["batch", "a.csv", "./a.csv", "--out", "out", "--no-mcmc", "--quiet"],
        2,
        stderr=(r"a file named twice",),
        check=_no_output,
    ),
    Case(
        "batch-folder-inside-another",
        {"a.csv": GOOD, "a_csv/b.csv": GOOD},
        ["batch", "a.csv", "a_csv/b.csv", "--out", "out", "--no-mcmc", "--quiet"],
        2,
        stderr=(r"would lie inside the folder of 'a\.csv'",),
        check=_no_output,
    ),
    Case(
        "batch-only-a-curve",
        {"c.csv": CURVE},
        ["batch", "c.csv", "--out", "out", "--quiet"],
        0,
        stdout=(r"0 fitted.*1 not G-V data", r"c\.csv: skipped: a stress-strain curve"),
    ),
    Case(
        "batch-only-broken-file",
        {"a.csv": HEAD + "1,abc\n"},
        ["batch", "a.csv", "--out", "out", "--quiet"],
        4,
        stdout=(
            r"(?s)FAILED: a\.csv: DataError: .*a\.csv:2: column 'G \[kJ/m\^2\]': 'abc' is not a "
            r"number",
        ),
    ),
    Case(
        "batch-jobs-zero",
        {"a.csv": GOOD},
        ["batch", "a.csv", "--out", "out", "--jobs", "0"],
        2,
        stderr=(r"--jobs 0 must be >= 1",),
        check=_no_output,
    ),
]
