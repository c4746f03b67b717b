"""The self-contained result record: typed sub-records, golden repr, points in the record,
schema-validated atomic save with the chain referenced by hash, thinned chain."""

from __future__ import annotations

import json
import os
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import gvfit
from gvfit.fitting.errors import FitError
from gvfit.fitting.records import (
    STATUSES,
    AdviceRecord,
    DataRecord,
    DiagnosticsRecord,
    GateRecord,
    IdentifiabilityRecord,
    LeastSquaresRecord,
    PointsRecord,
    SelectionRecord,
)
from gvfit.fitting.result import FitResult
from gvfit.fitting.result_io import MIN_SAVED_DRAWS, storage_thin

CASES = Path(__file__).parent / "cases"


def _record() -> dict:
    return json.loads((CASES / "record.json").read_text())


def test_repr_and_html_match_the_golden_strings():
    r = FitResult.from_json(_record())
    assert repr(r) + "\n" == (CASES / "repr.txt").read_text()
    assert r._repr_html_() + "\n" == (CASES / "repr.html").read_text()


def test_sub_records_are_typed_and_read_by_key_too():
    r = FitResult.from_json(_record())
    assert isinstance(r.diagnostics, DiagnosticsRecord) and isinstance(r.diagnostics.gate, GateRecord)
    assert isinstance(r.data, DataRecord) and isinstance(r.data.points, PointsRecord)
    assert r.diagnostics["gate"]["passed"] is r.diagnostics.gate.passed is False
    assert r.data.get("n_points") == r.data.n_points == len(r.data.points.V) == 28
    assert r.advice and r.advice[0].ci95_shrink == r.advice[0]["ci95_shrink"]


def test_the_pipeline_returns_typed_records_and_a_mapping_given_later_becomes_one(mcmc_fit):
    r = mcmc_fit
    d = r.diagnostics
    assert type(d) is DiagnosticsRecord and type(d.gate) is GateRecord and type(d.least_squares) is LeastSquaresRecord
    assert type(r.selection) is SelectionRecord and type(r.data) is DataRecord and r.status in STATUSES
    assert r.identifiability and all(type(i) is IdentifiabilityRecord for i in r.identifiability)
    assert all(type(a) is AdviceRecord for a in r.advice)  # none here: w_c is already narrow
    # fields the pipeline writes beyond the typed ones stay in the record's JSON
    out = r.to_json()
    assert "accepted_ranges" in out["data"] and "gate_limit" in out["diagnostics"] and "scene" in out["selection"]
    again = replace(
        r, selection=out["selection"], identifiability=out["identifiability"]
    )  # JSON mappings, as code may pass
    assert type(again.selection) is SelectionRecord
    assert all(type(i) is IdentifiabilityRecord for i in again.identifiability)
    assert again.to_json() == out


def test_unknown_fields_survive_a_round_trip_and_bad_status_is_refused():
    d = _record()
    d["diagnostics"]["gate"]["a_later_field"] = [1, 2]
    d["data"]["another"] = {"x": 1}
    r = FitResult.from_json(d)
    out = r.to_json()
    assert out["diagnostics"]["gate"]["a_later_field"] == [1, 2] and out["data"]["another"] == {"x": 1}
    assert FitResult.from_json(out).to_json() == out
    with pytest.raises(FitError, match="status 'done' must be one of"):
        replace(r, status="done")


def test_record_holds_the_points_and_how_the_file_was_read(example_copy, tmp_path):
    from gvfit.fitting.api import fit
    from gvfit.report.points import resolve_points

    f = example_copy("sbr_unfilled.csv")
    m = gvfit.load(f)
    r = fit(m, mcmc=False)
    assert np.array_equal(r.data.points.arrays()[0], m.V) and np.array_equal(r.data.points.arrays()[1], m.G)
    assert r.data.read["columns"][0]["header"] and r.data.metadata["sample_height"]["value"] == 0.01
    d = tmp_path / "fit"
    r.save(d)
    f.unlink()  # the data file is gone: the saved fit does not need it
    again = FitResult.load(d)
    pts = resolve_points(again, d)
    assert pts.origin == "record" and np.array_equal(pts.V, m.V)
    assert again.to_json()["data"] == r.to_json()["data"]


def test_save_refuses_a_record_that_breaks_the_schema_and_writes_nothing(quick_fit, tmp_path):
    bad = replace(quick_fit, data=replace(quick_fit.data, sha256="not-a-hash"))
    with pytest.raises(FitError, match="does not follow"):
        bad.save(tmp_path / "x")
    assert list((tmp_path / "x").iterdir()) == []


def test_interrupted_save_is_detected_by_the_chain_hash(mcmc_fit, tmp_path, monkeypatch):
    d = tmp_path / "fit"
    mcmc_fit.save(d)
    before = (d / "result.json").read_text()
    other = replace(mcmc_fit, chain=mcmc_fit.chain[:, ::-1].copy())  # another chain, same shape
    real = os.replace
    calls = []

    def stop_before_record(src, dst):
        calls.append(Path(dst).name)
        if Path(dst).name == "result.json":
            raise KeyboardInterrupt  # killed between the two moves
        real(src, dst)

    monkeypatch.setattr(os, "replace", stop_before_record)
    with pytest.raises(KeyboardInterrupt):
        other.save(d)
    monkeypatch.undo()
    assert calls == ["chain.npz", "result.json"]  # the chain moves first, the record last
    assert (d / "result.json").read_text() == before
    assert sorted(p.name for p in d.iterdir()) == ["chain.npz", "result.json"]  # no temp files left
    with pytest.raises(FitError, match="does not belong"):
        FitResult.load(d)


def test_saved_chain_is_thinned_and_reproduces_the_record(mcmc_fit, tmp_path):
    d = tmp_path / "fit"
    mcmc_fit.save(d)
    g = mcmc_fit.diagnostics.gate
    full = mcmc_fit.chain.size * 8
    size = (d / "chain.npz").stat().st_size
    assert size < full / 4, (size, full)
    again = FitResult.load(d)
    assert again.chain_thin == storage_thin(g.tau, g.n_steps - g.discard, g.n_walkers) > 1
    kept, _ = again.kept_chain()
    n_kept = kept.shape[0] * kept.shape[1]
    assert n_kept >= min(MIN_SAVED_DRAWS, (g.n_steps - g.discard) * g.n_walkers)
    # the record's median of G_c (full chain) against the saved draws': within Monte-Carlo error
    # of a median, sd * sqrt(pi/2) / sqrt(ESS), times 4 (ESS: the gate's smallest)
    G_c = again.draws("G_c")["G_c"]
    s = mcmc_fit.derived["G_c"]
    mc = np.std(G_c) * np.sqrt(np.pi / 2) / np.sqrt(min(g.ess.values()))
    assert abs(np.median(G_c) - s.median) < 4 * mc
    # trace plot x axis: saved rows are chain_thin sampler steps apart, burn-in included
    assert kept.shape[0] == again.chain.shape[0] - (-(-g.discard // again.chain_thin))


@pytest.mark.parametrize(
    "tau, steps, walkers, expected",
    [
        ({"a": 40.0, "b": 60.0}, 2000, 32, 16),  # floor(min tau / 2) = 20 would leave 3200 < 4000 draws
        ({"a": 10.0}, 10000, 32, 16),  # floor(10 / 2) = 5 would keep 64000 > 20000 draws
        ({"a": 30.0}, 3000, 32, 15),  # floor(30 / 2), 6400 draws
        (None, 1000, 32, 2),  # no tau: just the 20000 cap
        ({"a": float("nan")}, 100, 32, 1),  # tiny chain: keep everything
    ],
)
def test_storage_thin_rule(tau, steps, walkers, expected):
    assert storage_thin(tau, steps, walkers) == expected
