"""The data coordinates: exact Jacobian (prior draws agree in both systems), support, map."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from gvfit.fitting.coords import Coordinates
from gvfit.fitting.parameters import build_parameters

NAMES = ("G0", "V0", "lam", "Lam", "sigma")
# small bounds so that rejection from the data coordinates' box accepts often enough
BOUNDS = {"G0": (1.0, 1e3), "V0": (1e-6, 1e-2), "lam": (2.0, 1e4), "Lam": (10.0, 1e10)}
N = 20000
P_MIN = 1e-3  # KS p-value below which the two samples differ (5 marginals x 2 systems)


def _uniform_in_support(c: Coordinates, n: int, rng: np.random.Generator) -> np.ndarray:
    out = []
    while sum(len(x) for x in out) < n:
        x = c.lower + (c.upper - c.lower) * rng.random((20 * n, c.lower.size))
        out.append(x[c.in_support(x)])
    return np.concatenate(out)[:n]


@pytest.fixture(scope="module")
def systems():
    params = build_parameters(NAMES, bounds=BOUNDS)
    return Coordinates(params, "native"), Coordinates(params, "data"), Coordinates(params, "data", "limit")


def test_log_uniform_prior_is_uniform_in_both_systems(systems):
    """Flat in (log10 G0, log10 V0, log10(lam-1), log10 Lam) <=> flat in (log10 G_c, V1, V2,
    log10(lam-1)) on the support: the Jacobian is the constant 1/2. Draws made uniform in one
    system, mapped to the other, match draws made uniform in the other (KS, every marginal)."""
    native, data, _ = systems
    rng = np.random.default_rng(0)
    a = _uniform_in_support(native, N, rng)
    b = _uniform_in_support(data, N, rng)
    pa, pb = native.physical(a), data.physical(b)
    for name in ("G0", "V0", "lam", "Lam", "G_c", "V1", "V2"):
        xa = (
            np.log10(pa[name])
            if name in pa
            else np.log10(
                {"G_c": pa["lam"] * pa["G0"], "V1": np.sqrt(pa["lam"]) * pa["V0"], "V2": np.sqrt(pa["Lam"]) * pa["V0"]}[
                    name
                ]
            )
        )
        assert stats.ks_2samp(xa, np.log10(pb[name])).pvalue > P_MIN, name
    # and the round trip theta -> physical -> theta is the identity
    np.testing.assert_allclose(data.from_physical({k: v[0] for k, v in pb.items()}), b[0], atol=1e-12)
    np.testing.assert_allclose(native.native(a[:5]), a[:5])


def test_native_round_trip_of_data_coordinates(systems):
    native, data, _ = systems
    rng = np.random.default_rng(1)
    b = _uniform_in_support(data, 50, rng)
    u = data.native(b)  # native coordinates of the same points
    pb, pu = data.physical(b), native.physical(u)
    for name in ("G0", "V0", "lam", "Lam", "sigma"):
        np.testing.assert_allclose(pu[name], pb[name], rtol=1e-12)


def test_limit_prior_is_the_full_priors_marginal(systems):
    """The scaling limit's prior on (G_c, V1, V2) is the full prior with t integrated out:
    drawing (G_c, V1, V2, t) uniformly on the full support and dropping t must give the same
    (G_c, V1, V2) as drawing from the limit's prior (box draws accepted with probability
    exp(log_prior_extra))."""
    _, data, limit = systems
    rng = np.random.default_rng(2)
    full = _uniform_in_support(data, N, rng)[:, :3]
    out = []
    while sum(len(x) for x in out) < N:
        x = limit.lower + (limit.upper - limit.lower) * rng.random((20 * N, limit.lower.size))
        keep = limit.in_support(x)
        x = x[keep]
        acc = rng.random(x.shape[0]) < np.exp(limit.log_prior_extra(x))
        out.append(x[acc])
    lim = np.concatenate(out)[:N, :3]
    for j, name in enumerate(("G_c", "V1", "V2")):
        assert stats.ks_2samp(full[:, j], lim[:, j]).pvalue > P_MIN, name


def test_support_is_every_physical_parameter_within_its_bounds(systems):
    _, data, _ = systems
    inside = data.from_physical({"G0": 10.0, "V0": 1e-4, "lam": 100.0, "Lam": 1e6, "sigma": 0.05})
    assert data.in_support(inside)[0]
    # G0 = G_c / lam below its lower bound (1 J/m^2) although G_c and lam are in range
    out = data.from_physical({"G0": 0.5, "V0": 1e-4, "lam": 100.0, "Lam": 1e6, "sigma": 0.05})
    assert not data.in_support(out)[0]
    assert data.violation(out[None, :])[0] == pytest.approx(np.log10(2.0))
    back = data.pull_inside(out)
    assert data.in_support(back)[0]


EIV_NAMES = (*NAMES, "sigma_V")
NOISE_BOUNDS = {"sigma": (1e-3, 1.0), "sigma_V": (1e-3, 3.0)}


def test_the_noise_pair_keeps_the_priors_of_sigma_and_sigma_v():
    """With errors in variables the noise is sampled as (log10 hypot(sigma, sigma_V),
    log10(sigma_V/sigma)), Jacobian determinant 1 in log units: draws uniform in that pair on
    its (curved) support are uniform in (log10 sigma, log10 sigma_V) on their rectangle."""
    params = build_parameters(EIV_NAMES, bounds={**BOUNDS, **NOISE_BOUNDS})
    c = Coordinates(params, "data")
    assert c.noise_pair and c.names[-2:] == ("sigma_total", "V_share")
    # the native coordinates keep one coordinate per free parameter
    native = Coordinates(params, "native")
    assert not native.noise_pair and native.names[-2:] == ("sigma", "sigma_V")
    rng = np.random.default_rng(1)
    lo, hi = c.lower[-2:], c.upper[-2:]
    y = lo + (hi - lo) * rng.random((4 * N, 2))
    th = np.tile(
        c.from_physical({"G0": 10.0, "V0": 1e-4, "lam": 100.0, "Lam": 1e6, "sigma": 0.1, "sigma_V": 0.1}),
        (y.shape[0], 1),
    )
    th[:, -2:] = y
    inside = c.in_support(th)
    lg = c.noise_log10(th[inside])
    for n, (a, b) in NOISE_BOUNDS.items():
        u = (lg[n] - np.log10(a)) / (np.log10(b) - np.log10(a))
        assert u.min() >= 0.0 and u.max() <= 1.0  # the support is the rectangle, no more
        assert stats.kstest(u, "uniform").pvalue > P_MIN
    # and nothing of the rectangle is left out: its share of the pair's box is its area
    area = np.prod([np.log10(b) - np.log10(a) for a, b in NOISE_BOUNDS.values()])
    frac, se = inside.mean(), np.sqrt(inside.mean() * (1 - inside.mean()) / inside.size)
    assert abs(frac - area / np.prod(hi - lo)) < 4 * se


def test_the_noise_pair_maps_back_exactly():
    c = Coordinates(build_parameters(EIV_NAMES, bounds={**BOUNDS, **NOISE_BOUNDS}), "data")
    phys = {"G0": 10.0, "V0": 1e-4, "lam": 100.0, "Lam": 1e6, "sigma": 0.037, "sigma_V": 0.21}
    th = c.from_physical(phys)
    back = c.physical(th)
    for n in ("sigma", "sigma_V"):
        assert back[n][0] == pytest.approx(phys[n], rel=1e-13)
    assert 10.0 ** th[-2] == pytest.approx(np.hypot(0.037, 0.21), rel=1e-13)
    assert 10.0 ** th[-1] == pytest.approx(0.21 / 0.037, rel=1e-13)
    np.testing.assert_allclose(c.native(th)[0, -2:], np.log10([0.037, 0.21]), rtol=1e-13)
    # a point whose sigma lies below its bound is outside, and pull_inside brings it in
    out = th.copy()
    out[-1] = 4.0  # sigma_V/sigma = 1e4: sigma ~ 2e-5 < 1e-3
    assert not c.in_support(out)[0]
    assert c.violation(out)[0] > 1.0
    assert c.in_support(c.pull_inside(out))[0]
