"""The discrete lattice: its numerics are converged, its steady state does not depend on the route."""

from __future__ import annotations

import math

import pytest

import gvfit.model as m
from gvfit.errors import ModelDomainError
from gvfit.simulate import simulate

POINT = (10.0, 1e4, 3.0, 0.1)  # a cheap point on the slow branch


def test_accelerated_period_map_reaches_the_state_plain_integration_reaches() -> None:
    plain = simulate(*POINT, method="integrate")
    fast = simulate(*POINT, method="accelerated")
    assert plain.status == fast.status == "steady"
    assert fast.breaks < plain.breaks
    # both are the same fixed point; each is converged to its rtol (1e-5) -> allow 3e-5
    assert fast.nu == pytest.approx(plain.nu, rel=3e-5)


def test_kelvin_voigt_accelerated_equals_integrated() -> None:
    plain = simulate(math.inf, 1e4, 50.0, 0.1, method="integrate")
    fast = simulate(math.inf, 1e4, 50.0, 0.1)
    assert fast.nu == pytest.approx(plain.nu, rel=3e-5)


@pytest.mark.parametrize("factor", [0.5, 2.0])
def test_steady_velocity_does_not_depend_on_the_initial_state(factor: float) -> None:
    ref = simulate(*POINT)
    nu_exact = float(m.nu_of_w(POINT[2], POINT[0], POINT[1]))
    other = simulate(*POINT, nu_start=factor * nu_exact, method="integrate")
    assert other.status == "steady"
    assert other.nu == pytest.approx(ref.nu, rel=3e-5)


def test_time_and_far_field_discretisation_errors_are_far_below_the_lattice_error() -> None:
    """12 steps per break and a 2 % stretched far field are converged to ~1e-4, while the
    discreteness error at this spacing is ~10 %."""
    ref = simulate(*POINT)
    finer_t = simulate(*POINT, steps_per_break=24)
    finer_x = simulate(*POINT, stretch=1.01, uniform=16.0)
    assert finer_t.nu == pytest.approx(ref.nu, rel=5e-4)
    assert finer_x.nu == pytest.approx(ref.nu, rel=5e-4)
    nu_exact = float(m.nu_of_w(POINT[2], POINT[0], POINT[1]))
    assert abs(ref.nu / nu_exact - 1) > 0.05


def test_small_inertia_leaves_the_overdamped_speed() -> None:
    """Shear-wave speed c_s = 1000 V0 against nu ~ 1.3: the inertial correction is ~(nu/c_s)^2."""
    over = simulate(*POINT)
    heavy = simulate(*POINT, mass=1e-6)
    assert heavy.status == "steady"
    assert heavy.nu == pytest.approx(over.nu, rel=1e-3)


def test_inertia_sets_a_terminal_speed_of_the_order_of_the_shear_wave_speed() -> None:
    """Near w_inf the overdamped speed diverges (nu_exact = 445 at w = 0.999 w_inf, Lam = 100,
    Kelvin-Voigt). With inertia the lattice crack runs at a speed set by the shear-wave speed
    c_s = mass^-1/2: of order c_s, and scaling as c_s (measured 1.55 c_s and 1.65 c_s)."""
    lam, Lam = math.inf, 1e2
    w = 0.999 * Lam
    speeds = {}
    for mass in (1e-2, 1e-1):
        res = simulate(lam, Lam, w, 0.2, mass=mass)
        assert res.status == "steady"
        speeds[mass] = res.nu * math.sqrt(mass)  # nu / c_s
        assert 0.5 < speeds[mass] < 3.0
    assert speeds[1e-2] == pytest.approx(speeds[1e-1], rel=0.25)
    assert float(m.nu_of_w(w, lam, Lam)) > 20 * max(speeds[1e-2] / math.sqrt(1e-2), 1.0)


@pytest.mark.parametrize(
    ("kwargs", "rule"),
    [
        (dict(lam=1.0), "lam"),
        (dict(Lam=1.0), "Lam"),
        (dict(w_ratio=1.0), "w/w0"),
        (dict(w_ratio=2e4), "Lam"),
        (dict(spacing=0.0), "spacing"),
        (dict(mass=-1.0), "mass"),
        (dict(method="fast"), "method"),
        (dict(method="accelerated", mass=1.0), "overdamped"),
    ],
)
def test_bad_inputs_name_the_rule(kwargs: dict, rule: str) -> None:
    args = dict(lam=10.0, Lam=1e4, w_ratio=3.0, spacing=0.1)
    args.update(kwargs)
    with pytest.raises(ModelDomainError, match=rule):
        simulate(**args)
