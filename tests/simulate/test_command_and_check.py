"""gvfit simulate and the lattice check a fit report calls."""

from __future__ import annotations

import json
import math

import pytest

import gvfit.model as m
from gvfit.cli import main
from gvfit.errors import ModelDomainError
from gvfit.simulate import lattice_check, simulate


def test_simulate_json_reports_simulated_exact_and_their_ratio(capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["simulate", "--lam", "10", "--Lam", "1e4", "--w-ratio", "3", "--spacing", "0.1", "--json"])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "steady"
    assert out["nu_exact"] == pytest.approx(float(m.nu_of_w(3.0, 10.0, 1e4)), rel=1e-12)
    assert out["ratio"] == pytest.approx(out["nu_simulated"] / out["nu_exact"], rel=1e-12)
    assert 0 < out["nu_simulated_err"] < 1e-4 * out["nu_simulated"]
    assert out["nu_simulated"] == pytest.approx(simulate(10.0, 1e4, 3.0, 0.1).nu, rel=1e-9)


def test_simulate_text_and_kelvin_voigt(capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["simulate", "--lam", "inf", "--Lam", "1e4", "--w-ratio", "50"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "simulated nu" in text and "exact nu" in text and "ratio" in text


def test_simulate_bad_input_is_a_clean_error(capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["simulate", "--lam", "10", "--Lam", "1e4", "--w-ratio", "0.5"])
    assert rc == 2
    assert "w/w0 must be finite and > 1" in capsys.readouterr().err


def test_lattice_check_fine_lattice_is_within_a_few_percent_scatter() -> None:
    """At a = 0.0125 x0 on the slow branch the lattice is within 1 % in ln G of the exact curve."""
    v = lattice_check(1e3, 1e9, (0.5, 5.0), 0.02, spacing=0.0125, points=2)
    assert v.all_steady and v.within_scatter
    assert v.worst < 0.02
    assert "within" in v.sentence() and "NOT" not in v.sentence()


def test_lattice_check_rubber_spacing_above_the_jump_is_not_within_scatter() -> None:
    """At a = l (a/x0 = 2.45) the front healing length x0/sqrt(lam) is far below the spacing:
    the fast branch of the exact curve does not describe the lattice."""
    nu_fast = 10 * math.sqrt(1e9)
    v = lattice_check(1e3, 1e9, (nu_fast, nu_fast), 0.1, points=1)
    assert not v.within_scatter
    assert v.worst > 1.0
    assert "NOT within" in v.sentence()


def test_lattice_check_rejects_bad_ranges() -> None:
    with pytest.raises(ModelDomainError, match="nu_range"):
        lattice_check(10.0, 1e4, (2.0, 1.0), 0.1)
    with pytest.raises(ModelDomainError, match="scatter"):
        lattice_check(10.0, 1e4, (1.0, 2.0), 0.0)


def test_report_table_line_states_the_lattice_verdict_for_the_fitted_parameters() -> None:
    from types import SimpleNamespace

    import numpy as np

    from gvfit.report.tables import lattice_check_line

    par = {k: SimpleNamespace(median=v) for k, v in (("lam", 1e3), ("Lam", 1e9), ("V0", 1e-3), ("sigma", 0.05))}
    result = SimpleNamespace(parameters=par)
    points = SimpleNamespace(V=np.array([1e-3, 1e-2]), available=True)
    line = lattice_check_line(result, points)
    assert line is not None and line.startswith("Lattice check (lattice spacing a = 2.45 x0 (a = l, mu = E0/3))")
    assert lattice_check_line(result, SimpleNamespace(V=np.empty(0), available=False)) is None
