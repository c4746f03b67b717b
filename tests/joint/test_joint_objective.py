"""The joint objective: its log-posterior against a direct Gaussian log-density, sharing,
shifts, pooling, and the up-front checks of the options."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from gvfit.fitting.errors import FitError
from gvfit.fitting.joint_groups import make_groups
from gvfit.fitting.joint_objective import build_objective
from gvfit.fitting.joint_synthetic import SeriesTruth, dma_sweep, replicate_set, temperature_series
from gvfit.model import w_ratio
from gvfit.model.shift import log10_shift_wlf, zener_storage_loss

T = SeriesTruth()


@pytest.fixture(scope="module")
def series() -> tuple:
    return make_groups(temperature_series(T, seed=3))


def _theta(obj, values: dict[str, float]) -> np.ndarray:
    return np.array([float(p.to_coord(values[p.name])) for p in obj.free])


def _truth_values(obj, sigma: float = 0.08) -> dict[str, float]:
    v = {"G0": T.G0, "V0": T.V0, "lam": T.lam, "Lam": T.Lam, "C1": T.C1, "C2": T.C2}
    v.update({f"sigma[{g.name}]": sigma for g in obj.groups})
    return v


def _direct_loglik(groups, vals: dict[str, float], E=None) -> float:
    """sum of Normal log-densities of ln G at the WLF-shifted model, written out independently."""
    out = 0.0
    for g in groups:
        V0 = vals["V0"] / 10 ** log10_shift_wlf(g.temperature, T.Tref, vals["C1"], vals["C2"])
        m = np.log(vals["G0"] * w_ratio(g.V / V0, vals["lam"], vals["Lam"]))
        out += stats.norm.logpdf(g.lnG, m, vals[f"sigma[{g.name}]"]).sum()
    if E is not None:
        tf = vals["t_fast"] * 10 ** log10_shift_wlf(E.temperature, T.Tref, vals["C1"], vals["C2"])
        Es, El = zener_storage_loss(E.omega, vals["E0_dma"], vals["lam"], tf)
        out += stats.norm.logpdf(E.ln_storage, np.log(Es), vals["sigma_dma"]).sum()
        out += stats.norm.logpdf(E.ln_loss, np.log(El), vals["sigma_dma"]).sum()
    return out


def test_log_posterior_differences_equal_the_gaussian_log_likelihood(series) -> None:
    # flat priors in the coordinates: ln p differences are ln L differences, including the
    # normalisation sum ln s that the objective writes as an extra residual component
    obj = build_objective(series, share=("G0", "V0", "lam", "Lam"), shift="wlf", Tref=T.Tref)
    a = _truth_values(obj)
    b = {**a, "lam": 700.0, "C1": 9.5, "sigma[23C]": 0.15, "sigma[80C]": 0.05}
    lp = obj.log_posterior(np.stack([_theta(obj, a), _theta(obj, b)]))
    assert lp[0] - lp[1] == pytest.approx(_direct_loglik(series, a) - _direct_loglik(series, b), rel=1e-10)


def test_dma_term_equals_its_gaussian_log_likelihood(series) -> None:
    d = dma_sweep(T, seed=4)
    obj = build_objective(series, share=("G0", "V0", "lam", "Lam"), shift="wlf", Tref=T.Tref, dma=d)
    a = {**_truth_values(obj), "E0_dma": 1e6, "t_fast": T.t_fast, "sigma_dma": 0.03}
    b = {**a, "lam": 900.0, "t_fast": 2 * T.t_fast, "sigma_dma": 0.05}
    lp = obj.log_posterior(np.stack([_theta(obj, a), _theta(obj, b)]))
    want = _direct_loglik(series, a, d) - _direct_loglik(series, b, d)
    assert lp[0] - lp[1] == pytest.approx(want, rel=1e-10)


def test_a_shared_parameter_is_one_object_read_by_every_group(series) -> None:
    obj = build_objective(series, share=("lam",))
    assert obj.names.count("lam") == 1
    assert {f"G0[{g.name}]" for g in series} <= set(obj.names)
    base = {
        "lam": 500.0,
        **{f"{q}[{g.name}]": v for g in series for q, v in (("G0", 50.0), ("V0", 1e-4), ("Lam", 1e7), ("sigma", 0.1))},
    }
    th = _theta(obj, base)
    gv1 = obj.group_values(obj.physical(th))
    th2 = th.copy()
    th2[obj.names.index("lam")] += 0.3
    gv2 = obj.group_values(obj.physical(th2))
    for g in series:
        assert gv2[g.name]["lam"][0] == pytest.approx(1 + (gv1[g.name]["lam"][0] - 1) * 10**0.3, rel=1e-12)
        assert gv2[g.name]["G0"][0] == gv1[g.name]["G0"][0]


def test_pooled_offsets_carry_a_normal_prior_with_the_fitted_sd() -> None:
    reps, _ = replicate_set(T, n_specimens=3, seed=5)
    groups = make_groups(reps)
    obj = build_objective(groups, share=(), pooled=True)
    names = [g.name for g in groups]
    v = {
        "G0[A]": 50.0,
        "V0[A]": T.V0,
        "lam[A]": 1000.0,
        "Lam[A]": 1e7,
        "tau_Gc[A]": 0.1,
        "tau_V1[A]": 0.2,
        "tau_V2[A]": 0.3,
        **{f"sigma[{n}]": 0.08 for n in names},
    }
    v.update({f"d{k}[{n}]": 0.0 for k in ("Gc", "V1", "V2") for n in names})
    w = {**v, "dGc[" + names[0] + "]": 0.05, "dV2[" + names[1] + "]": -0.1}
    # likelihood part from the group values, prior part written out: Normal(0, tau) offsets
    lp = obj.log_posterior(np.stack([_theta(obj, v), _theta(obj, w)]))
    gv = obj.group_values(obj.physical(np.stack([_theta(obj, v), _theta(obj, w)])))
    ll = []
    for j in range(2):
        s = 0.0
        for g in groups:
            x = {q: gv[g.name][q][j] for q in ("G0", "V0", "lam", "Lam", "sigma")}
            m = np.log(x["G0"] * w_ratio(g.V / x["V0"], x["lam"], x["Lam"]))
            s += stats.norm.logpdf(g.lnG, m, x["sigma"]).sum()
        ll.append(s)
    prior = stats.norm.logpdf(0.05, 0, 0.1) - stats.norm.logpdf(0, 0, 0.1)
    prior += stats.norm.logpdf(-0.1, 0, 0.3) - stats.norm.logpdf(0, 0, 0.3)
    assert lp[1] - lp[0] == pytest.approx(ll[1] - ll[0] + prior, rel=1e-9)
    # a specimen's G_c moves by e^dGc, its V2 by e^dV2, V1 unchanged
    g0, g1 = names[0], names[1]
    assert gv[g0]["G0"][1] / gv[g0]["G0"][0] == pytest.approx(np.exp(0.05), rel=1e-13)
    v2 = np.sqrt(gv[g1]["Lam"]) * gv[g1]["V0"]
    assert v2[1] / v2[0] == pytest.approx(np.exp(-0.1), rel=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "rule"),
    [
        ({"share": ("lam", "G1")}, "unknown parameter"),
        ({"share": ("lam",), "shift": "wlf"}, "add V0 to share"),
        (
            {"share": ("G0", "V0", "lam", "Lam"), "shift": "free", "Tref": 300.0},
            "must be one of the groups' temperatures",
        ),
        ({"share": ("G0", "V0", "Lam"), "dma": "dma"}, "share lam"),
        ({"share": ("G0", "V0", "lam", "Lam"), "shift": "wlf", "fix": {"C3": 1.0}}, "unknown parameter"),
        ({"share": ("G0", "V0", "lam", "Lam"), "shift": "wlf", "fix": {"C1": 1e4}}, "within its bounds"),
        ({"share": ("G0", "V0", "lam", "Lam"), "shift": "bogus"}, "must be one of"),
    ],
)
def test_options_checked_up_front(series, kwargs: dict, rule: str) -> None:
    if kwargs.get("dma") == "dma":
        kwargs = {**kwargs, "dma": dma_sweep(T)}
    with pytest.raises(FitError, match=rule):
        build_objective(series, **kwargs)


def test_a_shift_needs_every_temperature() -> None:
    ms = temperature_series(T, seed=1)
    ms[2].metadata.pop("temperature")
    with pytest.raises(FitError, match="needs every group's temperature"):
        build_objective(make_groups(ms), share=("G0", "V0", "lam", "Lam"), shift="wlf")


def test_fixed_shift_constants_leave_the_coordinates(series) -> None:
    obj = build_objective(
        series, share=("G0", "V0", "lam", "Lam"), shift="wlf", Tref=T.Tref, fix={"C1": 8.86, "C2": 101.6}
    )
    assert "C1" not in obj.names and "C2" not in obj.names
    phys = obj.physical(np.zeros((1, obj.nfree)))
    assert phys["C1"][0] == 8.86 and phys["C2"][0] == 101.6
    g80 = next(g for g in series if g.name == "80C")
    assert obj.log10_aT(phys, g80.temperature)[0] == pytest.approx(
        log10_shift_wlf(g80.temperature, T.Tref, 8.86, 101.6), rel=1e-14
    )


@pytest.mark.parametrize("kind", ["arrhenius", "free"])
def test_arrhenius_and_free_shifts_enter_v0_as_the_closed_form(series, kind: str) -> None:
    from gvfit.model.shift import log10_shift_arrhenius

    obj = build_objective(series, share=("G0", "V0", "lam", "Lam"), shift=kind, Tref=T.Tref)
    v = {"G0": T.G0, "V0": T.V0, "lam": T.lam, "Lam": T.Lam, "Ea": 1.5e5, **{f"sigma[{g.name}]": 0.1 for g in series}}
    want = {g.name: float(log10_shift_arrhenius(g.temperature, T.Tref, 1.5e5)) for g in series}
    if kind == "free":
        v.update({f"log10_aT[{g.name}]": 0.3 * i for i, g in enumerate(series) if g.name != "23C"})
        want = {g.name: (0.0 if g.name == "23C" else 0.3 * i) for i, g in enumerate(series)}
    gv = obj.group_values(obj.physical(_theta(obj, v)))
    for g in series:
        assert np.log10(T.V0 / gv[g.name]["V0"][0]) == pytest.approx(want[g.name], abs=1e-12)


def test_known_mu_over_e0_ties_v0_to_the_dma_time(series) -> None:
    obj = build_objective(
        series, share=("G0", "V0", "lam", "Lam"), shift="wlf", Tref=T.Tref, dma=dma_sweep(T), mu_over_E0=1.0
    )
    assert "V0" not in obj.names
    v = {**_truth_values(obj), "E0_dma": 1e6, "t_fast": T.t_fast, "sigma_dma": 0.03}
    gv = obj.group_values(obj.physical(_theta(obj, v)))
    # the synthetic truth's t_fast was built from V0 with mu/E0 = 1: V0(Tref) comes back
    assert gv["23C"]["V0"][0] == pytest.approx(T.V0, rel=1e-12)
    with pytest.raises(FitError, match="needs a DMA sweep"):
        build_objective(series, share=("G0", "V0", "lam", "Lam"), mu_over_E0=1.0)


def test_noncentred_pooling_is_the_centred_posterior_times_its_jacobian() -> None:
    """d = tau z: ln p_nc(z, tau) = ln p_c(d, tau) + sum ln tau (one per specimen and offset) + const."""
    from gvfit.fitting.joint_synthetic import replicate_set

    reps, _ = replicate_set(SeriesTruth(), n_specimens=3, seed=7)
    groups = make_groups(reps)
    c = build_objective(groups, share=(), pooled=True)
    nc = build_objective(groups, share=(), pooled=True, noncentred=True)
    assert [n.replace("z", "d", 1) if n[:2] in ("zG", "zV") else n for n in nc.names] == list(c.names)
    rng = np.random.default_rng(4)
    t = SeriesTruth()
    at = {"G0": t.G0, "V0": t.V0, "lam": t.lam, "Lam": t.Lam, "tau": 0.2, "sigma": 0.08, "offset": 0.0}
    base = np.array([float(p.to_coord(at[p.quantity])) for p in c.free])
    lo, hi = c.lower, c.upper
    diffs = []
    for _ in range(5):
        th_c = np.clip(base + 0.05 * rng.standard_normal(base.size), lo, hi)
        phys = c.physical(th_c)
        th_nc = th_c.copy()
        log_tau = 0.0
        for j, name in enumerate(c.names):
            if name[:2] in ("dG", "dV"):
                k, spec = name[1:].split("[", 1)
                tau = phys[f"tau_{k}[A]"][0]
                th_nc[j] = th_c[j] / tau
                log_tau += np.log(tau)
        diffs.append(float(nc.log_posterior(th_nc)[0] - c.log_posterior(th_c)[0] - log_tau))
    assert np.all(np.isfinite(diffs))
    assert np.ptp(diffs) < 1e-9 * max(1.0, abs(diffs[0]))
