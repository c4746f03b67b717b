"""The read record says how the data were read: format ("dataframe" for a DataFrame), the
decimal separator, and whether each column's unit and role came from its header or from the
``units=`` / ``columns=`` overrides; the fit-result schema accepts it."""

from __future__ import annotations

import json

import pytest

import gvfit
from gvfit.data.schemas import validate_record
from gvfit.fitting.front import _read_record
from tests.api.conftest import ROOT


def test_a_dataframe_is_recorded_as_one_with_its_overrides(quick_fit):
    pd = pytest.importorskip("pandas")
    frame = pd.DataFrame({"v_crack": [0.1, 1.0, 10.0], "G [kJ/m^2]": [1.0, 2.0, 3.5]})
    m = gvfit.load(frame, units={"V": "mm/s"}, columns={"v_crack": "V"}, decimal=",")
    assert m.provenance.format == "dataframe"
    read = _read_record(m)
    assert read["format"] == "dataframe" and read["decimal"] == ","
    assert read["units"] == {"V": "mm/s"} and read["columns_given"] == {"v_crack": "V"}
    by = {c["header"]: c for c in read["columns"]}
    assert (by["v_crack"]["unit_from"], by["v_crack"]["role_from"]) == ("units", "columns")
    assert (by["G [kJ/m^2]"]["unit_from"], by["G [kJ/m^2]"]["role_from"]) == ("header", "header")
    rec = quick_fit.to_json()
    rec["data"]["read"] = json.loads(json.dumps(read))
    validate_record("fit_result", rec)
    # this tree's schema of the read record (the installed gvfit._schemas may be another tree's)
    schema = json.loads((ROOT / "data_schemas" / "fit_result.schema.json").read_text(encoding="utf-8"))
    jsonschema = pytest.importorskip("jsonschema")
    sub = schema["properties"]["data"]["properties"]["read"]
    jsonschema.validate(rec["data"]["read"], sub)
    with pytest.raises(jsonschema.ValidationError, match="parquet"):
        jsonschema.validate({**rec["data"]["read"], "format": "parquet"}, sub)


def test_a_file_read_records_its_decimal_and_where_each_unit_came_from(tmp_path):
    from tests.api.conftest import EXAMPLES

    read = _read_record(gvfit.load(EXAMPLES / "sbr_unfilled.csv"))
    assert read["decimal"] == "." and read["units"] == {} and read["columns_given"] == {}
    assert {c["unit_from"] for c in read["columns"] if c["unit"]} == {"header"}

    f = tmp_path / "lab.csv"
    f.write_text("v_crack;G [kJ/m^2]\n0,1;1,0\n1,0;2,0\n10,0;3,5\n", encoding="utf-8")
    read = _read_record(gvfit.load(f, units={"V": "mm/s"}, columns={"v_crack": "V"}, decimal=",", delimiter=";"))
    assert read["decimal"] == "," and read["units"] == {"V": "mm/s"} and read["columns_given"] == {"v_crack": "V"}
    by = {c["header"]: c for c in read["columns"]}
    assert (by["v_crack"]["unit_from"], by["v_crack"]["role_from"]) == ("units", "columns")
    assert (by["G [kJ/m^2]"]["unit_from"], by["G [kJ/m^2]"]["role_from"]) == ("header", "header")
