"""A fast-branch window with a threshold rival is weighed by evidence in the full model (issue 9).

The one-branch screen adopts a reading when 2 (ln L_full - ln L_one) < ONE_BRANCH_DELTA: a
likelihood-ratio cut, not evidence. On a window at the threshold end of the slow branch (the
40 C file of the SYNTHETIC temperature series) it read the points as the fast branch and
reported G_c at the floor (~0.9 J/m^2; truth 1000 J/m^2) as final and decided. These tests
pin the rule that replaces that: the fast reading and the threshold reading are weighed as
basins of one full model (one prior), and G_c is not reported decided unless one reading
carries DECIDED_WEIGHT of that evidence.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

import gvfit
from gvfit.fitting.branch_scene import DECIDED_WEIGHT, threshold_rival, undecided_note
from gvfit.fitting.joint_synthetic import SeriesTruth, temperature_series


def _scene(reading: str, log10_floor: float = 0.0) -> SimpleNamespace:
    samples = np.full((50, 5), log10_floor)
    return SimpleNamespace(
        reading=reading, delta=5.5, readings=SimpleNamespace(posteriors={"fast": SimpleNamespace(samples=samples)})
    )


def test_only_a_fast_reading_with_an_optimum_above_every_point_is_sent_to_the_full_model():
    g_max = 584.0
    why = threshold_rival(_scene("fast"), [995.0, 1.02], g_max)  # type: ignore[arg-type]
    assert why is not None and "995" in why and "threshold reading" in why and "5.50" in why
    assert threshold_rival(_scene("fast"), [1.02, 300.0], g_max) is None  # type: ignore[arg-type]  # no optimum above
    assert threshold_rival(_scene("slow"), [995.0], g_max) is None  # type: ignore[arg-type]  # slow reading: not this rival


def _modes(w_floor: float, se: float = 0.01) -> list[dict[str, object]]:
    def m(w: float, thr: bool, g: float) -> dict[str, object]:
        return {
            "G_c": g,
            "weight": w,
            "weight_se": se,
            "threshold_reading": thr,
            "summaries": {"G_c": {"median": g, "ci95": [0.8 * g, 1.5 * g]}},
        }

    return [m(w_floor, False, 1.0), m(1.0 - w_floor, True, 1000.0)]


@pytest.mark.parametrize("w_floor", [0.14, 0.5, 0.9])
def test_readings_below_the_decided_weight_give_a_not_decided_note_with_each_reading(w_floor):
    note = undecided_note(_modes(w_floor))
    assert note is not None and note.startswith("not decided")
    assert f"weight {w_floor:.2f} +- 0.01" in note and f"weight {1 - w_floor:.2f} +- 0.01" in note
    assert "threshold reading" in note
    small = undecided_note(_modes(w_floor, se=0.004))  # a small error is shown, not rounded to 0.00
    assert small is not None and f"weight {w_floor:.2f} +- 0.004" in small


def test_a_decided_reading_or_weights_that_are_not_evidence_give_no_note():
    assert undecided_note(_modes(0.97)) is None  # the floor decides
    assert undecided_note(_modes(0.02)) is None  # the threshold reading decides
    shares = [{"G_c": 1.0, "weight": 0.5, "unit": "J/m^2"}, {"G_c": 1e3, "weight": 0.5, "unit": "J/m^2"}]
    assert undecided_note(shares) is None  # shares of walkers (no standard error) are not evidence


@pytest.fixture(scope="module")
def edge_fit() -> tuple[gvfit.FitResult, float]:
    """SYNTHETIC: the 40 C file of temperature_series(SeriesTruth(), seed=2), the slow branch
    from its threshold G0 = 1 J/m^2 up to ~0.6 G_c (G_c = 1000 J/m^2)."""
    m = next(m for m in temperature_series(SeriesTruth(), seed=2) if round(m.metadata["temperature"] - 273.15) == 40)
    return gvfit.fit(m, seed=0), float(np.min(m.G))


def test_the_40C_seed_2_file_does_not_end_decided_at_the_floor(edge_fit):
    r, g_min = edge_fit
    assert r.selection["scene"]["scene"] != "fast-branch"
    assert "threshold reading" in r.selection["scene"]["reason"]
    modes = r.diagnostics["mode_weights"]
    thr = [m for m in modes if m["threshold_reading"]]
    floor = [m for m in modes if m["summaries"]["G_c"]["ci95"][1] < g_min * 1.5]
    assert len(thr) == 1 and len(floor) == 1
    g = r.derived["G_c"]
    # decided at the floor only if the floor carries DECIDED_WEIGHT of the full model's evidence
    if floor[0]["weight"] < DECIDED_WEIGHT:
        assert g.note is not None and g.note.startswith("not decided")
        assert g.ci95 is not None and g.ci95[1] > 1e3 * g_min  # the interval reaches the threshold reading
    assert r.status != "final" or all(m["gate_passed"] for m in modes if m["pooled_fraction"] > 0)


def test_both_readings_are_basins_of_one_prior_partitioning_G_c(edge_fit):
    """The weights are valid only if the readings are slices of one posterior: adjacent slices
    of log10 G_c that cover the axis, with weights summing to one."""
    r, _ = edge_fit
    modes = sorted(r.diagnostics["mode_weights"], key=lambda m: m["G_c"])
    edges = [m["log10_G_c_slice"] for m in modes]
    assert edges[0][0] is None and edges[-1][1] is None
    assert all(a[1] == b[0] for a, b in zip(edges[:-1], edges[1:], strict=True))
    assert abs(sum(m["weight"] for m in modes) - 1.0) < 1e-12
    assert all(0.0 < m["weight_se"] < 0.5 for m in modes)


def test_an_undecided_G_c_is_shown_as_pooled_with_each_reading_in_the_summary_and_repr(edge_fit):
    r, _ = edge_fit
    g = r.derived["G_c"]
    if not (g.note and g.note.startswith("not decided")):
        pytest.skip("this run decided the window: nothing pooled to show")
    text = r.summary()
    (g_line,) = [ln for ln in text.splitlines() if ln.strip().startswith("G_c ")]
    assert "pooled over readings" in g_line
    assert f"readings: {g.note}" in text.splitlines()
    (repr_line,) = [ln for ln in repr(r).splitlines() if ln.strip().startswith("G_c ")]
    assert repr_line.endswith("(not decided)")
