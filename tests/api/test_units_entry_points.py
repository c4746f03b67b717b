"""Units in the remaining Python entry points: priors, the report's guidance keywords and the
joint fit's fixed values (plain numbers SI, text and pint converted, bad values named)."""

from __future__ import annotations

import pytest

from gvfit.fitting.errors import FitError
from gvfit.fitting.front import si_arguments
from gvfit.fitting.joint_parameters import apply_user, make_parameter
from gvfit.fitting.priors import LogNormal
from gvfit.report.errors import ReportError
from gvfit.report.guidance import toughness_guidance


def test_lognormal_takes_a_median_with_a_unit_and_fit_converts_it():
    out = si_arguments({"priors": {"G0": LogNormal("3 kJ/m^2", 0.2), "lam": LogNormal(800, 0.2)}})["priors"]
    assert out["G0"] == LogNormal(3000.0, 0.2) and out["lam"] == LogNormal(800, 0.2)
    with pytest.raises(FitError, match=r"prior of G0: median '3 m/s'"):
        si_arguments({"priors": {"G0": LogNormal("3 m/s", 0.2)}})
    with pytest.raises(FitError, match=r"priors: unknown parameter 'g0'"):
        si_arguments({"priors": {"g0": LogNormal("3 J/m^2", 0.2)}})


@pytest.mark.parametrize(
    ("median", "sigma_ln", "rule"),
    [
        (None, 0.2, r"median None must be a number \(in the parameter's SI unit\), a string with a unit"),
        ([3.0], 0.2, r"median \[3.0\] must be a number"),
        (3.0, "0.2", r"sigma_ln '0.2' must be a number"),
        (-3.0, 0.2, r"median -3.0 must be finite and > 0"),
    ],
)
def test_lognormal_names_the_problem_with_a_non_number(median, sigma_ln, rule):
    with pytest.raises(FitError, match=rule):
        LogNormal(median, sigma_ln)


def test_an_unconverted_median_is_not_used_as_a_number():
    import numpy as np

    with pytest.raises(FitError, match="has not been converted to SI"):
        LogNormal("3 J/m^2", 0.2).components(np.ones(2), "log10")


def test_guidance_keywords_take_units(quick_fit):
    si = toughness_guidance(quick_fit, service_G=1000.0, E0=1.2e6, density=1100.0, service_strain=0.05)
    text = toughness_guidance(quick_fit, service_G="1 kJ/m^2", E0="1.2 MPa", density="1.1 g/cm^3", service_strain="5 %")
    assert repr(text) == repr(si)
    with pytest.raises(ReportError, match=r"target_G_c '5 kJ'.*J/m\^2"):
        toughness_guidance(quick_fit, target_G_c="5 kJ")


def test_joint_fixed_values_and_prior_medians_take_units():
    params = [make_parameter("G0"), make_parameter("lam"), make_parameter("C2")]
    out = apply_user(params, {"G0": "3 J/m^2", "C2": "101.6 K"}, {"lam": LogNormal("800", 0.2)})
    assert [p.fixed for p in out] == [3.0, None, 101.6] and out[1].prior == LogNormal(800.0, 0.2)
    with pytest.raises(FitError, match=r"fixed G0 '3 m'.*J/m\^2"):
        apply_user(params, {"G0": "3 m"}, {})
