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
SERIES = sorted((Path(__file__).resolve().parents[2] / "examples" / "data" / "series").glob("temperature_*.csv"))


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


def test_python_and_cli_give_identical_records(tmp_path: Path) -> None:
    out = tmp_path / "cli"
    # the synthetic -20 degC fast branch reaches 19 MJ/m^2, beyond the plausible G of rubber
    rc = main(["fit", *map(str, SERIES), "--Tref", "23 degC", "--no-mcmc", "--seed", "3", "--out", str(out),
               "--quiet", "--accept-range", "G"])
    assert rc == 0
    cli = json.loads((out / "result.json").read_text())
    py = fit_joint([gvfit.data.load(f, accept_range={"G"}) for f in SERIES], Tref=T.Tref, mcmc=False,
                   seed=3).record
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
