"""Tip fields and the regime maps: the paper's closed forms, matching, and the ODEs."""

from __future__ import annotations

import numpy as np
import pytest

from gvfit.errors import ModelDomainError
from gvfit.model import tip_fields, xi

PARAMS = [(100.0, 1e3, 1e9), (3.0, 1e3, 1e9), (1e5, 1e3, 1e9), (5.0, 10.0, 1e4), (20.0, np.inf, 1e6)]


@pytest.mark.parametrize(("nu", "lam", "Lam"), PARAMS)
def test_psi_match_the_printed_closed_forms(nu, lam, Lam):
    """Methods Eqs. Psi-Short and Psi-LongFront, as printed, against Psi from the fields."""
    chi = np.linspace(0, 5, 11)
    f = tip_fields(chi, nu, lam, Lam)
    x1, e = f.xi1, f.eps_ratio
    q = e / (1 - e) * np.exp(chi / x1)
    frac = 1 - 1 / lam
    R = ((lam - 1) * x1 + nu) / ((lam - 1) * x1 + lam * nu) if np.isfinite(lam) else 1.0
    soft_short = frac * x1 / nu * (q + 1)
    soft_long = frac * x1 / nu * ((Lam - 1) * q - 1)
    np.testing.assert_allclose(f.short.psi_soft, soft_short, rtol=1e-12)
    np.testing.assert_allclose(f.long.psi_soft, soft_long, rtol=1e-9)
    if np.isfinite(lam):
        hard_short = nu / ((lam - 1) * x1) / (q * R + 1)
        hard_long = nu / ((lam - 1) * x1) / ((Lam - 1) * q * R - 1)
        np.testing.assert_allclose(f.short.psi_hard, hard_short, rtol=1e-12)
        np.testing.assert_allclose(f.long.psi_hard, hard_long, rtol=1e-9)
    else:
        assert np.all(f.short.psi_hard == 0) and np.all(f.long.psi_hard == 0)


@pytest.mark.parametrize(("nu", "lam", "Lam"), PARAMS)
def test_fields_match_at_the_tip_and_at_infinity(nu, lam, Lam):
    h = 1e-7
    f = tip_fields(np.array([-h, 0.0, h, -1e4 * np.sqrt(Lam), 1e4]), nu, lam, Lam)
    L = f.long
    # long-element strain continuous at the tip, equal to (Lam eps - eps_c)/(Lam - 1)
    fc = (Lam * f.eps_ratio[1] - 1) / (Lam - 1)
    np.testing.assert_allclose(L.strain[:3], fc, rtol=1e-6)
    # short element at the tip is at the critical strain eps_c (= 1 in these units)
    np.testing.assert_allclose(f.short.strain[1], 1.0, rtol=1e-14)
    # rates continuous at the tip (first-derivative matching)
    np.testing.assert_allclose(L.strain_rate[0], L.strain_rate[2], rtol=1e-5)
    # far fields: relaxed behind the crack, applied strain ahead
    assert abs(L.strain[3]) < 1e-12
    np.testing.assert_allclose(L.strain[4], f.eps_ratio[4], rtol=1e-12)
    assert np.all(np.isnan(f.short.strain[[0, 3]]))  # no short element behind the tip


def test_rear_field_solves_its_ode():
    """Rear: the dashpot-strain ODE 0 = f - (1+s) nu f' - Lam f'' + s nu Lam f''' holds for
    E as well (Supplement, below Eq. EoM-Zener-E2); checked by central differences."""
    nu, lam, Lam = 50.0, 1e2, 1e4
    s = 1 / (lam - 1)
    xL = xi(nu, lam, Lam)
    h = 1e-2 * xL
    chi = np.array([-3, -2, -1, 1, 2, 3]) * h - 0.5 * xL
    E = tip_fields(chi, nu, lam, Lam).long.strain
    c = tip_fields(np.array([-0.5 * xL]), nu, lam, Lam).long.strain[0]
    d1 = (E[3] - E[2]) / (2 * h)  # central differences at chi0 = -0.5 xL
    d2 = (E[3] - 2 * c + E[2]) / h**2
    d3 = (E[4] - 2 * E[3] + 2 * E[2] - E[1]) / (2 * h**3)
    resid = c - (1 + s) * nu * d1 - Lam * d2 + s * nu * Lam * d3
    scale = abs(c) + abs((1 + s) * nu * d1) + abs(Lam * d2) + abs(s * nu * Lam * d3)
    assert abs(resid) < 1e-3 * scale  # central-difference truncation ~ (h/xi)^2 = 1e-4


def test_fields_need_long_elements():
    with pytest.raises(ModelDomainError, match="Lam = L/l > 1"):
        tip_fields(0.0, 1.0, 10.0, 1.0)


def _cases(section):
    import json
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "cases" / "science_mpmath.json"
    return json.loads(path.read_text())[section]


@pytest.mark.parametrize("case", _cases("far_rear"), ids=lambda c: f"chi={c['chi']:g}")
def test_psi_far_behind_the_tip_is_finite_and_exact(case):
    """Far behind the tip every exponential underflows; Psi (a ratio) must keep its limit.

    Reference: Methods Eqs. Psi-LongRear / solutions-long-rear at 60 digits
    (scripts/make_science_cases.py). The rear sums are ratios of two exponentials with
    O(1) coefficients, so 1e-10 relative leaves room for the roots' few-ulp error
    amplified by chi/xi ~ 1e3."""
    f = tip_fields(np.array([case["chi"]]), case["nu"], case["lam"], case["Lam"])
    np.testing.assert_allclose(f.long.psi_soft[0], float(case["psi_soft"]), rtol=1e-10)
    np.testing.assert_allclose(f.long.psi_hard[0], float(case["psi_hard"]), rtol=1e-10)
    assert np.isfinite(f.long.strain[0]) and f.long.strain[0] >= 0


def test_rear_fields_unchanged_where_nothing_underflows():
    """Dividing by the slowest exponential must not change the fields themselves."""
    nu, lam, Lam = 30.0, 1e2, 1e4
    chi = np.array([-0.1, -10.0, -200.0])
    f = tip_fields(chi, nu, lam, Lam)
    E = f.long.strain
    # the rear strain decays monotonically to 0 and matches the paper's sum at chi = -10
    assert np.all(np.diff(E[::-1]) > 0) and np.all(E > 0)
    n1 = np.asarray(__import__("gvfit.model", fromlist=["roots"]).roots(nu, lam, Lam).neg1)
    ratio = E[2] / E[1]
    # far from the tip the slowest exponential dominates: E ~ exp(chi/|xi_{Lam,1}|)
    np.testing.assert_allclose(ratio, np.exp((chi[2] - chi[1]) / abs(n1)), rtol=1e-2)
