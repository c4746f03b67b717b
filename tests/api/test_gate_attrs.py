"""ArviZ export carries the gate's R-hat/ESS; a MeasurementSet says how to pick a member."""

from __future__ import annotations

import json

import pytest

import gvfit


def test_inference_data_carries_the_gates_numbers(mcmc_fit):
    pytest.importorskip("arviz")
    attrs = mcmc_fit.to_inference_data().posterior.attrs
    gate = mcmc_fit.diagnostics.gate
    assert json.loads(attrs["gvfit_gate_rhat"]) == pytest.approx(gate.rhat)
    assert json.loads(attrs["gvfit_gate_ess"]) == pytest.approx(gate.ess)
    assert attrs["gvfit_gate_passed"] == 1 and json.loads(attrs["gvfit_left_out"]) == []


def test_a_measurement_set_has_no_single_name_and_says_how_to_pick_one(tmp_path):
    path = tmp_path / "long.csv"
    path.write_text("formulation,V [mm/s],G [J/m^2]\nA,1,2\nA,2,3\nB,1,2\nB,2,4\n", encoding="utf-8")
    ms = gvfit.load(path, sample_height="10 mm")
    with pytest.raises(AttributeError, match=r"formulations \['A', 'B'\].*ms\['A'\]"):
        _ = ms.name
    assert ms["A"].name == "A"
