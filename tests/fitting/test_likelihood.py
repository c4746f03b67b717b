"""The one objective: residuals and log-posterior agree; vectorised; Jacobian; noise models."""

from __future__ import annotations

import numpy as np
import pytest

from gvfit.fitting.errors import FitError
from gvfit.fitting.inputs import as_fit_data
from gvfit.fitting.likelihood import Objective, log_velocity_sensitivity
from gvfit.fitting.parameters import build_parameters
from gvfit.fitting.priors import LogNormal
from gvfit.fitting.synthetic import synthetic_measurement
from gvfit.model import dlogw_dlognu, nu_of_w, w_inf_ratio

NOISES = ["lognormal", "errors-in-variables", "student-t"]


def _objective(noise="lognormal", priors=None, data=None):
    names = ("G0", "V0", "lam", "Lam", "sigma") + (("sigma_V",) if noise == "errors-in-variables" else ())
    data = data or as_fit_data(synthetic_measurement(seed=0))
    return Objective(data, "zener", noise, build_parameters(names, priors=priors))


def _theta(obj):
    base = [np.log10(50.0), -5.0, np.log10(99.0), 6.0, np.log10(0.05), -2.0]
    return np.array(base[: obj.nfree])


@pytest.mark.parametrize("noise", NOISES)
def test_log_posterior_is_minus_half_sum_of_squared_residuals(noise):
    obj = _objective(noise, priors={"lam": LogNormal(100.0, 0.3)})
    th = _theta(obj)
    r = obj.residuals(th)
    assert obj.log_posterior(th)[0] == pytest.approx(-0.5 * np.sum(r**2), rel=1e-14)


@pytest.mark.parametrize("noise", NOISES)
def test_batched_log_posterior_equals_row_by_row(noise):
    obj = _objective(noise)
    rng = np.random.default_rng(3)
    batch = _theta(obj) + 0.05 * rng.standard_normal((17, obj.nfree))
    one_call = obj.log_posterior(batch)
    looped = np.array([obj.log_posterior(b)[0] for b in batch])
    np.testing.assert_allclose(one_call, looped, rtol=1e-13)


def test_outside_prior_bounds_is_minus_inf():
    obj = _objective()
    th = _theta(obj)
    th[3] = -0.5  # log10 Lam < 0: Lam < 1 is outside the support
    assert obj.log_posterior(th)[0] == -np.inf


def test_jacobian_v0_column_matches_analytic_model_slope():
    # d r_i / d log10 V0 = ln10 * dlogw_dlognu / s_i for the lognormal model (r = (lnG-m)/s);
    # central differences with h = 1e-5 should agree to ~1e-7 relative (see Objective.jacobian)
    obj = _objective()
    th = _theta(obj)
    J = obj.jacobian(th)
    phys = {k: v[0] for k, v in obj.physical(th).items()}
    nu = obj.data.V / phys["V0"]
    analytic = np.log(10.0) * dlogw_dlognu(nu, phys["lam"], phys["Lam"]) / phys["sigma"]
    np.testing.assert_allclose(J[: obj.ndata, 1], analytic, rtol=1e-6, atol=1e-9)


def test_residual_in_log_v_is_ill_conditioned_on_the_jump():
    # why the errors-in-variables likelihood takes the residual in ln G at the measured V:
    # on a wide plateau (lam = 1e3, Lam = 1e12: 4 decades) a 1 % error in G moves V(G) by
    # 30-80 %; even on the narrow plateau of lam = 100, Lam = 1e6 the gain is 3-5; above
    # G_inf, V(G) has no value at all
    lam, Lam = 1e3, 1e12
    assert np.all(log_velocity_sensitivity(np.geomspace(1e3, 1e4, 4), lam, Lam) > 30.0)
    assert np.all(log_velocity_sensitivity(np.geomspace(30.0, 300.0, 5), 100.0, 1e6) > 2.5)
    assert np.isinf(nu_of_w(1.01 * w_inf_ratio(lam, Lam), lam, Lam))
    assert log_velocity_sensitivity(np.array([0.3]), lam, Lam)[0] < 5.0  # slow branch: fine


def test_file_uncertainties_enter_the_variance():
    m = synthetic_measurement(seed=0)

    class WithErrors:
        V, G = m.V, m.G
        G_err = 0.2 * m.G  # 20 % per-point uncertainty

    plain = _objective(data=as_fit_data(m))
    werr = _objective(data=as_fit_data(WithErrors()))
    th = _theta(plain)
    # larger per-point variance -> smaller standardised residuals
    assert np.sum(werr.residuals(th)[:30] ** 2) < 0.2 * np.sum(plain.residuals(th)[:30] ** 2)
    assert werr.data.has_G_uncertainty and not plain.data.has_G_uncertainty


def test_student_t_bounds_the_pull_of_an_outlier():
    obj_n, obj_t = _objective("lognormal"), _objective("student-t")
    th = _theta(obj_n)
    # a residual of 20 sigma costs 400 in the normal model, ~5 ln(1+100) ~ 23 in Student-t(4)
    zn = obj_n.residuals(th)[:30]
    zt = obj_t.residuals(th)[:30]
    big = np.argmax(np.abs(zn))
    assert abs(zt[big]) <= abs(zn[big])


def test_more_free_parameters_than_points_is_an_error():
    m = synthetic_measurement(seed=0, n_points=6)
    names = ("G0", "V0", "lam", "Lam", "sigma", "sigma_V")
    with pytest.raises(FitError, match="6 data points for 6 free parameters"):
        Objective(as_fit_data(m), "zener", "errors-in-variables", build_parameters(names))


def test_unknown_noise_model_lists_the_choices():
    with pytest.raises(FitError, match=r"noise model 'gauss' must be one of \['lognormal'"):
        Objective(
            as_fit_data(synthetic_measurement()),
            "zener",
            "gauss",  # type: ignore[arg-type]
            build_parameters(("G0", "V0", "lam", "Lam", "sigma")),
        )


def test_fixed_value_outside_bounds_is_rejected():
    with pytest.raises(FitError, match=r"fixed lam = 0.5 must lie within its bounds"):
        build_parameters(("G0", "V0", "lam", "Lam", "sigma"), fix={"lam": 0.5})


@pytest.mark.parametrize("system", ["native", "data"])
def test_analytic_jacobian_matches_central_differences(system):
    """The production least-squares Jacobian (analytic, from gvfit.model.log_gradient) against
    central differences of the residuals; both carry ~1e-8 relative error (the difference
    step), so 1e-6 relative to the column scale is a real check of the chain rule."""
    names = ("G0", "V0", "lam", "Lam", "sigma")
    obj = Objective(
        as_fit_data(synthetic_measurement(seed=0)), "zener", "lognormal", build_parameters(names), system=system
    )
    th = obj.coords.from_physical({"G0": 48.0, "V0": 1.1e-5, "lam": 90.0, "Lam": 8e5, "sigma": 0.06})
    assert obj._analytic_ok(th)
    A, N = obj.analytic_jacobian(th), obj.jacobian(th)
    assert A.shape == N.shape
    scale = np.max(np.abs(N), axis=0)
    np.testing.assert_allclose(A / scale, N / scale, atol=1e-6)


@pytest.mark.parametrize("limiter", ["lam", "G0", "V0", "Lam"])
def test_lam_note_names_the_bound_it_runs_to(limiter):
    """Samples whose t sits at the upper end of its allowed interval: the coordinate map names
    the bound that sets that end, and lam's note names it (not lam's own bound regardless)."""
    from gvfit.fitting.api import _lam_summary

    names = ("G0", "V0", "lam", "Lam", "sigma")
    obj = Objective(
        as_fit_data(synthetic_measurement(seed=0)), "zener", "lognormal", build_parameters(names), system="data"
    )
    lg = {n: np.log10([obj.param(n).lower, obj.param(n).upper]) for n in ("G0", "V0", "lam", "Lam")}
    # (log10 G_c, log10 V1, log10 V2) with the named bound the tightest of the four upper ends
    gc, v1, v2 = {
        "lam": (
            lg["G0"][0] + lg["lam"][1] + 2.0,
            lg["V0"][0] + lg["lam"][1] / 2 + 2.0,
            lg["V0"][0] + lg["lam"][1] / 2 + 3.0,
        ),
        "G0": (lg["G0"][0] + 3.0, lg["V0"][0] + 4.0, lg["V0"][0] + 5.0),
        "V0": (lg["G0"][0] + 6.0, lg["V0"][0] + 1.5, lg["V0"][0] + 2.5),
        "Lam": (lg["G0"][0] + 6.0, lg["V0"][0] + 4.0, lg["V0"][0] + 4.0 + (lg["Lam"][1] - 5.0) / 2),
    }[limiter]
    rng = np.random.default_rng(0)
    x = np.zeros((400, obj.nfree))
    x[:, :3] = [gc, v1, v2]
    t_lo, t_hi = obj.coords.lam_interval(x)
    x[:, obj.names.index("lam")] = t_hi - (t_hi - t_lo) * 0.02 * rng.random(400)
    x[:, obj.names.index("sigma")] = np.log10(0.05)
    assert set(obj.coords.lam_upper_limiter(x)) == {limiter}
    lam = obj.physical(x)["lam"]
    note = _lam_summary(obj, x, "full", lam).note
    assert note is not None and "bounded below only" in note
    assert f"the prior bound {limiter} " in note, note
    assert "its median and upper limits are the prior's" in note  # every sample at the edge
    j = obj.names.index("lam")
    x[:360, j] = t_lo[:360] + 0.5 * (t_hi[:360] - t_lo[:360])  # the bulk inside, a tail of 10 % at the edge
    note = _lam_summary(obj, x, "full", obj.physical(x)["lam"]).note
    assert note is not None and "so its 95 % upper limit is the prior's" in note, note
