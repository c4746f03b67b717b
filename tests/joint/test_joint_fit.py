"""Joint fits end to end on SYNTHETIC series (fixed seeds): recovery, the record and its
schema, Python = CLI, a short chain is never final, a DMA sweep narrows lam."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import gvfit.data
from gvfit.cli import main
from gvfit.data.schemas import validate_record
from gvfit.fitting.joint import fit_joint
from gvfit.fitting.joint_synthetic import SeriesTruth, dma_sweep, temperature_series

T = SeriesTruth()
DATA = Path(__file__).resolve().parents[2] / "examples" / "data"
# 80, 40, 23, 0, -20 degC: the order of the long-format example's temperature column
SERIES = sorted(DATA.glob("series_T*C.csv"), reverse=True)


@pytest.fixture(scope="module")
def series_record() -> dict:
    """The committed example series (five files) fitted from Python, Laplace, seed 3."""
    return fit_joint([gvfit.data.load(f) for f in SERIES], Tref="23 degC", mcmc=False, seed=3).record


@pytest.fixture(scope="module")
def laplace_fit():
    return fit_joint(temperature_series(T, seed=11), Tref=T.Tref, mcmc=False, seed=0)


def test_laplace_fit_of_seed_11_covers_the_truth_and_fills_every_group(laplace_fit) -> None:
    rec = laplace_fit.record
    validate_record("fit_result", rec)
    est = {**rec["parameters"], **rec["shift"]["parameters"]}
    for name, truth in (("lam", T.lam), ("G0", T.G0), ("V0", T.V0), ("Lam", T.Lam), ("C1", T.C1), ("C2", T.C2)):
        lo, hi = est[name]["ci95"]
        assert lo < truth < hi, name
    assert set(rec["groups"]) == {"80C", "40C", "23C", "0C", "-20C"}
    for g in rec["groups"].values():
        assert set(g["derived"]) >= {"G_c", "w_c", "V_jump_start", "V_jump_end"}
        # V0 at T is V0(Tref)/a_T: the jump moves with the shift
        ratio = g["parameters"]["V0"]["median"] / rec["parameters"]["V0"]["median"]
        assert np.log10(ratio) == pytest.approx(-g["log10_aT"]["median"], abs=0.02)
    assert rec["status"] == "least-squares-only"


def test_a_chain_too_short_for_the_gate_is_not_final() -> None:
    r = fit_joint(temperature_series(T, seed=11), Tref=T.Tref, seed=0, min_steps=120, max_steps=120)
    assert r.status == "not-converged"
    assert any("tau" in s or "ESS" in s for s in r.record["diagnostics"]["reasons"])
    assert r.chain is not None and r.chain.shape[0] == 120


def test_python_and_cli_give_identical_records(tmp_path: Path, series_record: dict) -> None:
    out = tmp_path / "cli"
    rc = main(
        [
            "fit",
            *map(str, SERIES),
            "--Tref",
            "23 degC",
            "--no-mcmc",
            "--seed",
            "3",
            "--out",
            str(out),
            "--quiet",
            "--report",
        ]
    )
    assert rc == 3  # least squares only: written, not final
    assert (out / "report" / "master_curve.png").stat().st_size > 10_000
    assert (out / "report" / "shift_factors.png").stat().st_size > 10_000
    cli = json.loads((out / "result.json").read_text())
    py = series_record
    for key in ("parameters", "derived", "groups", "shift"):
        assert cli[key] == py[key], key


def test_dma_sweep_narrows_lam(laplace_fit) -> None:
    with_dma = fit_joint(temperature_series(T, seed=11), Tref=T.Tref, mcmc=False, seed=0, dma=dma_sweep(T, seed=2))
    w0 = np.log(np.divide(*laplace_fit.record["parameters"]["lam"]["ci95"][::-1]))
    w1 = np.log(np.divide(*with_dma.record["parameters"]["lam"]["ci95"][::-1]))
    assert w1 < 0.6 * w0
    d = with_dma.record["dma"]
    lo, hi = d["derived"]["mu_over_E0"]["ci95"]
    assert lo < T.mu_over_E0 < hi
    validate_record("fit_result", with_dma.record)


def test_plots_return_axes_with_every_group(laplace_fit) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from gvfit.fitting.joint_plots import plot_master_curve, plot_shift_factors

    ax = plot_master_curve(laplace_fit, temperature_series(T, seed=11))
    assert len(ax.get_lines()) == 5 + 1  # five groups and the median curve
    ax2 = plot_shift_factors(laplace_fit)
    assert len(ax2.containers) == 1 and len(ax2.containers[0].lines[0].get_xdata()) == 5


def test_cli_fix_and_prior_values_take_units_and_comma_lists() -> None:
    from gvfit.cli.fit_joint import joint_fix_priors
    from gvfit.fitting.errors import FitError
    from gvfit.fitting.joint_parameters import Normal
    from gvfit.fitting.priors import LogNormal

    fix, priors = joint_fix_priors(["C1=8.86,C2=101.6 K", "Ea=80 kJ/mol"], ["lam=800,0.2", "log10_aT[40C]=-1.2,0.1"])
    assert fix == {"C1": 8.86, "C2": 101.6, "Ea": 80000.0}
    assert priors == {"lam": LogNormal(800.0, 0.2), "log10_aT[40C]": Normal(-1.2, 0.1)}
    with pytest.raises(FitError, match="unknown parameter 'C3'"):
        joint_fix_priors(["C3=1"], [])
    with pytest.raises(FitError, match="C2 is in K"):
        joint_fix_priors(["C2=5 m"], [])


def test_pooled_replicates_record_the_spread_and_a_new_specimen_is_wider() -> None:
    from gvfit.fitting.joint_synthetic import replicate_set

    reps, truths = replicate_set(T, n_specimens=3, tau=0.1, seed=21)
    r = fit_joint(reps, pool=True, seed=0, min_steps=150, max_steps=150)
    rec = r.record
    validate_record("fit_result", rec)
    assert r.status == "not-converged"  # 150 steps cannot pass the gate: never reported final
    pool = rec["pools"]["A"]
    assert len(pool["specimens"]) == 3 and set(pool["parameters"]) == {"tau_Gc", "tau_V1", "tau_V2"}
    typical, new = pool["derived"]["G_c"]["ci95"], pool["derived"]["G_c_new_specimen"]["ci95"]
    assert new[1] / new[0] > typical[1] / typical[0]
    for name, tr in zip(rec["groups"], truths, strict=True):  # each specimen's own G_c near its truth
        assert rec["groups"][name]["derived"]["G_c"]["median"] == pytest.approx(tr["G_c"], rel=0.25)


def test_comparisons_use_paired_draws(laplace_fit) -> None:
    from gvfit.fitting.joint_compare import probability_greater, rank_probabilities

    # shared G0 and lam: every group's G_c is the same draw, so "greater" never happens
    assert probability_greater(laplace_fit, "80C", "23C") == 0.0
    # V_jump_start = sqrt(lam) V0(T): colder is slower in every draw
    assert probability_greater(laplace_fit, "80C", "-20C", quantity="V_jump_start") == 1.0
    ranks = rank_probabilities(laplace_fit, ["80C", "23C", "-20C"], quantity="V_jump_start")
    assert ranks == {"80C": [1.0, 0.0, 0.0], "23C": [0.0, 1.0, 0.0], "-20C": [0.0, 0.0, 1.0]}
    with pytest.raises(Exception, match="no G_c draws for 'X'"):
        probability_greater(laplace_fit, "X", "23C")


def test_a_temperature_column_splits_one_long_file_into_the_series(series_record: dict) -> None:
    """The long-format example (one T [degC] column) holds the five files' rows: same fit."""
    got = gvfit.data.load(DATA / "series_temperature_column.csv")
    assert isinstance(got, gvfit.data.MeasurementSet) and len(got) == len(SERIES)
    assert got.names[-1] == "SBR-T @ -20 degC"
    a = fit_joint(got, Tref="23 degC", mcmc=False, seed=3).record
    b = series_record
    assert list(a["groups"]) == list(b["groups"]) == ["80C", "40C", "23C", "0C", "-20C"]
    for key in ("parameters", "derived"):
        for name, est in a[key].items():
            np.testing.assert_allclose(est["ci95"], b[key][name]["ci95"], rtol=1e-9, err_msg=name)
    for g, entry in a["groups"].items():
        assert entry["temperature"]["value"] == pytest.approx(b["groups"][g]["temperature"]["value"], abs=1e-9)
        assert entry["n_points"] == b["groups"][g]["n_points"] == 16


def test_laplace_intervals_integrate_the_scatter_out(laplace_fit) -> None:
    """Importance sampling moves each group's sigma above its optimum (the optimum is biased low
    by the degrees of freedom the model uses; ~16 points per group give ~5-8 %)."""
    rec = laplace_fit.record
    imp = rec["diagnostics"]["importance"]
    assert imp["passed"] and imp["ess"] >= imp["min_ess"] and imp["covariance"] == "hessian"
    opt = rec["diagnostics"]["least_squares"]["optimum"]
    for g, entry in rec["groups"].items():
        # Monte-Carlo error of the median ~0.3 % at ESS ~6000: 2 % is a real shift
        assert entry["parameters"]["sigma"]["median"] > 1.02 * 10 ** opt[f"sigma[{g}]"], g


def test_too_few_effective_importance_draws_is_not_converged(monkeypatch) -> None:
    import gvfit.fitting.joint as joint

    monkeypatch.setattr(joint, "IMPORTANCE_MIN_ESS", 1e9)
    r = joint.fit_joint(temperature_series(T, seed=11)[1:4], Tref=T.Tref, mcmc=False, seed=0)  # 40, 23, 0 degC
    assert r.status == "not-converged"
    assert any("effective sample size" in s for s in r.record["diagnostics"]["reasons"])
