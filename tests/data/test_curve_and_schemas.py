"""Stress-strain integration, the schemas, the CLI, packaging and import weight."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import jsonschema
import numpy as np
import pytest

import gvfit
from gvfit.cli import main
from gvfit.data import DataError, StressStrainCurve, load_schema, validate_record
from gvfit.data.schemas import SCHEMA_NAMES

from .conftest import EXAMPLES

ROOT = Path(__file__).resolve().parents[2]


def test_linear_curve_integrates_exactly() -> None:
    e = np.linspace(0, 2, 11)
    curve = StressStrainCurve(e, 3e6 * e, "c.csv", "0" * 64)
    x = np.array([0.0, 0.05, 0.3, 1.234, 2.0])
    # a linear sigma is its own piecewise-linear interpolant: w = E eps^2 / 2 exactly
    np.testing.assert_allclose(curve.energy_density(x), 3e6 * x**2 / 2, rtol=1e-14, atol=0)


def test_strain_table_with_curve(write) -> None:
    write("curve.csv", "strain [%],stress [MPa]\n0,0\n100,2\n200,4\n")
    data = write(
        "s.csv", "# sample_height: 10 mm\n# stress_strain_curve: curve.csv\nstrain [%],V [mm/s]\n50,1\n150,2\n"
    )
    m = gvfit.load(data)
    np.testing.assert_allclose(m.G, 0.01 * 2e6 * np.array([0.5, 1.5]) ** 2 / 2, rtol=1e-14)
    assert "curve.csv" in m.provenance.G_formula


def test_strain_beyond_curve_is_not_extrapolated(write) -> None:
    write("curve.csv", "strain,stress [MPa]\n0,0\n1,2\n")
    data = write("s.csv", "strain,V [mm/s]\n0.5,1\n1.5,2\n")
    with pytest.raises(DataError) as info:
        gvfit.load(data, sample_height="1 cm", stress_strain_curve=str(data.parent / "curve.csv"))
    (p,) = info.value.problems
    assert p.line == 3 and "beyond" in p.rule and "extrapolate" in p.rule


def test_bad_curve_is_reported_in_its_own_file(write) -> None:
    curve = write("curve.csv", "strain,stress [MPa]\n0.1,0\n0.05,2\n")
    data = write("s.csv", "strain,V [mm/s]\n0.05,1\n")
    with pytest.raises(DataError) as info:
        gvfit.load(data, sample_height="1 cm", stress_strain_curve=str(curve))
    assert {p.file for p in info.value.problems} == {str(curve)}
    rules = " ".join(p.rule for p in info.value.problems)
    assert "start at strain 0" in rules and "increase strictly" in rules


@pytest.mark.parametrize("name", SCHEMA_NAMES)
def test_schemas_are_valid_json_schemas(name: str) -> None:
    schema = load_schema(name)
    jsonschema.validators.validator_for(schema).check_schema(schema)


def _estimate(unit: str) -> dict:
    return {"median": 1.0, "ci68": [0.9, 1.1], "ci95": [0.8, 1.2], "unit": unit}


def fit_record() -> dict:
    return {
        "model": "zener",
        "noise": "lognormal",
        "parameters": {
            "G0": _estimate("J/m^2"),
            "V0": _estimate("m/s"),
            "lam": _estimate("1"),
            "Lam": _estimate("1"),
            "G_inf": _estimate("J/m^2"),
        },
        "derived": {"G_c": _estimate("J/m^2"), "w_c": _estimate("J/m^3")},
        "diagnostics": {
            "converged": True,
            "gate": {"passed": False, "tau": None, "ess": None, "acceptance": None, "rhat": None},
        },
        "data": {"file": "a.csv", "sha256": "a" * 64, "n_points": 28, "rows_excluded": [21]},
        "versions": {"gvfit": "0.1.0"},
        "seed": 1,
        "command": "gvfit fit a.csv",
        "status": "least-squares-only",
        "created": "2025-01-01T00:00:00Z",
    }


def test_fit_result_schema_accepts_a_complete_record() -> None:
    validate_record("fit_result", fit_record())


@pytest.mark.parametrize(
    ("edit", "words"),
    [
        (lambda r: r["parameters"].pop("Lam"), "'Lam' is a required property"),
        (lambda r: r["derived"]["G_c"].update(unit="kJ/m^2"), "'J/m^2' was expected"),
        (lambda r: r["derived"]["w_c"].update(ci95=[1.0]), "too short"),
        (lambda r: r.update(status="done"), "is not one of"),
        (lambda r: r.update(model="maxwell"), "is not one of"),
        (lambda r: r["diagnostics"]["gate"].pop("rhat"), "'rhat' is a required property"),
        (lambda r: r["data"].update(sha256="xyz"), "does not match"),
    ],
)
def test_fit_result_schema_rejects(edit, words: str) -> None:
    rec = fit_record()
    edit(rec)
    with pytest.raises(DataError, match=re.escape(words)):
        validate_record("fit_result", rec)


def test_cli_validate_exit_codes(write, capsys) -> None:
    good = write("g.csv", "V [mm/s],w [J/m^3]\n1,2\n")
    bad = write("b.csv", "V [mm/s],G [J/m^2]\n1,x\n")
    assert main(["validate", str(good), "--sample-height", "10mm"]) == 0
    out = capsys.readouterr().out
    assert "OK" in out and "sample_height = 10mm" in out and "0.02 J/m^2" in out.replace("0.02 .. 0.02", "0.02")
    assert main(["validate", str(good), str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:2: column 'G [J/m^2]'" in err and "sample height" in err


def test_cli_validates_all_examples(capsys) -> None:
    files = sorted(str(p) for p in EXAMPLES.iterdir() if p.is_file())
    assert main(["validate", *files]) == 0
    out = capsys.readouterr().out
    assert out.count(": OK") == len(files)


def test_every_gvfit_package_is_listed_in_pyproject() -> None:
    tomllib = pytest.importorskip("tomllib")  # Python >= 3.11
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "gvfit").rglob("__init__.py")}
    assert found - listed == set(), "add these packages to [tool.setuptools] packages"
    assert "gvfit._schemas" in listed


def test_data_layer_import_stays_light() -> None:
    code = (
        "import sys, gvfit; assert 'pandas' not in sys.modules and 'pint' not in "
        "sys.modules; import gvfit.data; heavy = {'matplotlib', 'lmfit', 'emcee'} & "
        "set(sys.modules); assert not heavy, heavy; print(gvfit.load is gvfit.data.load)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "True"


def test_json_round_trip_of_metadata_entry_text() -> None:
    m = gvfit.load(EXAMPLES / "sbr_unfilled_table.json")
    doc = json.loads((EXAMPLES / "sbr_unfilled_table.json").read_text())
    assert m.metadata["sample_height"].text == doc["metadata"]["sample_height"]
    assert m.metadata["temperature"].value == pytest.approx(296.15)


def test_data_load_stays_the_function_whichever_module_is_imported_first() -> None:
    """The loader's module is ``gvfit.data.loader``: a submodule named ``load`` would replace
    the lazily exported function ``gvfit.data.load`` once something imported it first."""
    code = (
        "import gvfit.data.summary, gvfit.data.options, gvfit.cli.options, gvfit.data; "
        "print(callable(gvfit.data.load) and callable(gvfit.data.load_set))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    assert out.stdout.strip() == "True", out.stderr
