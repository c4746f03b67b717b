"""`gvfit fit` end to end, and a short interval-calibration check (long one: bench_fit.py)."""

from __future__ import annotations

import json

import numpy as np

import gvfit
from gvfit.cli import main
from gvfit.data.schemas import validate_record
from gvfit.fitting.synthetic import synthetic_measurement


def _csv(path, m):
    rows = "".join(f"{v:.10g},{g:.10g}\n" for v, g in zip(m.V, m.G, strict=True))
    path.write_text("# SYNTHETIC data from gvfit.fitting.synthetic\nV [m/s],G [J/m^2]\n" + rows)
    return path


def test_cli_writes_valid_result_and_summary(tmp_path, capsys):
    f = _csv(tmp_path / "spec.csv", synthetic_measurement(seed=3))
    rc = main(
        [
            "fit",
            str(f),
            "--sample-height",
            "10mm",
            "--out",
            str(tmp_path / "o"),
            "--seed",
            "4",
            "--quiet",
            "--E0",
            "1 MPa",
        ]
    )
    out = capsys.readouterr().out
    assert rc == 0
    rec = json.loads((tmp_path / "o" / "result.json").read_text())
    validate_record("fit_result", rec)
    assert rec["status"] == "final" and rec["seed"] == 4
    assert rec["command"].startswith("gvfit ") and rec["data"]["file"].endswith("spec.csv")
    assert rec["derived"]["w_c"]["unit"] == "J/m^3" and rec["derived"]["E_inf"]["median"] > 0
    assert (tmp_path / "o" / "chain.npz").exists()
    assert "G_c" in out and "gate passed" in out


def test_cli_not_converged_exit_code_and_fix_errors(tmp_path, capsys):
    f = _csv(tmp_path / "spec.csv", synthetic_measurement(seed=3))
    rc = main(["fit", str(f), "--out", str(tmp_path / "o"), "--quiet", "--max-steps", "300", "--fix", "Lam=1e6"])
    assert rc == 3  # the record is written but marked
    assert json.loads((tmp_path / "o" / "result.json").read_text())["status"] == "not-converged"
    assert "NOT FINAL" in capsys.readouterr().out
    rc = main(["fit", str(f), "--fix", "lam=big", "--no-mcmc"])
    assert rc == 2 and "--fix lam='big'" in capsys.readouterr().err


def test_short_interval_calibration():
    # 10 synthetic datasets, full MCMC each; coverage of the 95 % intervals of G0, lam, Lam
    # and G_c (40 intervals). A calibrated posterior gives Binomial(40, 0.95): P(<= 33) is
    # 0.5 %, so >= 34 fails a correct method rarely while a badly overconfident one
    # (e.g. 80 % real coverage: P(>= 34) = 20 %) is caught most of the time. The long
    # version (200 datasets) is in scripts/bench_fit.py. These data scatter in G only, so
    # they are fitted with the model that made them, log-normal noise (the default, which
    # fits the scatter of V too, is checked on lab windows below).
    hits = []
    for seed in range(100, 110):
        m = synthetic_measurement(seed=seed)
        t = m.truth
        r = gvfit.fit(m, seed=seed, max_steps=6000, noise="lognormal")
        assert r.status == "final"
        truth = {"G0": t.G0, "lam": t.lam, "Lam": t.Lam}
        for name, x in truth.items():
            lo, hi = r.parameters[name].ci95
            hits.append(lo <= x <= hi)
        lo, hi = r.derived["G_c"].ci95
        hits.append(lo <= t.G_c <= hi)
    assert np.sum(hits) >= 34, f"coverage {np.mean(hits):.2f}"


def test_short_calibration_of_the_default_on_lab_windows():
    # 10 SYNTHETIC lab windows (no point near G0, 3-10 % scatter in G and 2-10 % in V) fitted
    # with the defaults (noise "auto": errors in variables); 95 % intervals of G_c and the
    # jump velocities V1, V2 (30 intervals). Calibrated: Binomial(30, 0.95), P(<= 24) = 0.3 %;
    # a method covering 80 % passes with probability 0.43, one covering 60 % almost never.
    # The long version (200 sets) is scripts/bench_fit.py lab-calibration.
    from gvfit.fitting.synthetic import lab_window_measurement

    hits = []
    for seed in range(300, 310):
        m = lab_window_measurement(seed, "both")
        t = m.truth
        r = gvfit.fit(m, seed=seed)
        assert r.status == "final" and r.noise["name"] == "errors-in-variables"
        truth = {"G_c": t.G_c, "V_jump_start": np.sqrt(t.lam) * t.V0, "V_jump_end": np.sqrt(t.Lam) * t.V0}
        for name, x in truth.items():
            lo, hi = r.derived[name].ci95
            hits.append(lo <= x <= hi)
    assert np.sum(hits) >= 25, f"coverage {np.mean(hits):.2f}"
