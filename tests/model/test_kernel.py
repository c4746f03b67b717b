"""The compiled kernel against the numpy reference and the 60-digit cases; its fallbacks.

Both backends are held to the same tolerances against the same mpmath table
(tests/cases/model_reference.json). The kernel repeats the reference's arithmetic in the
same order, so on top of that the two must agree to the last bit for the roots, w/w0 and
the gradient (IEEE operations are deterministic; no fast-math).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import gvfit.model as m
from gvfit.errors import ModelDomainError
from gvfit.model import _kernel

RTOL = 1e-13  # the closed-form accuracy target against the 60-digit reference
BACKENDS = ("compiled", "numpy")
ROOT = Path(__file__).resolve().parents[2]


def _edge_inputs() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A seeded domain sample plus the special values 0, inf, NaN and lam = inf."""
    rng = np.random.default_rng(11)
    n = 3000
    nu = 10 ** rng.uniform(-12, 18, n)
    lam = np.where(rng.uniform(size=n) < 0.1, np.inf, 1 + 10 ** rng.uniform(-7, 13, n))
    Lam = 10 ** rng.uniform(0, 14, n)
    nu[:40] = [0.0, np.inf, np.nan, 1.0] * 10
    lam[40:50] = np.nan
    Lam[50:60] = np.nan
    return nu, lam, Lam


def test_the_compiled_kernel_is_in_use_by_default():
    if os.environ.get(_kernel.BACKEND_ENV):
        pytest.skip(f"{_kernel.BACKEND_ENV} is set")
    assert _kernel.get() is not None, m.kernel_status()
    assert m.kernel_status().startswith("numba ")


@pytest.mark.parametrize("backend", BACKENDS)
def test_both_backends_match_the_mpmath_cases(reference, backend):
    nu, lam, Lam = reference["nu"], reference["lam"], reference["Lam"]
    assert np.abs(m.w_ratio(nu, lam, Lam, backend=backend) / reference["w_ratio"] - 1).max() <= RTOL
    assert np.abs(m.xi(nu, lam, Lam, backend=backend) / reference["xi_pos"] - 1).max() <= RTOL
    assert np.abs(m.xi(nu, lam, 1.0, backend=backend) / reference["xi1"] - 1).max() <= RTOL
    r = m.roots(nu, lam, Lam, backend=backend)
    for name in ("neg1", "neg2"):
        ref, got = reference[f"xi_{name}"], getattr(r, name)
        zero = ref == 0.0
        assert np.all(got[zero] == 0.0)
        assert np.abs(got[~zero] / ref[~zero] - 1).max() <= RTOL, name


def test_kernel_repeats_the_reference_arithmetic_bit_for_bit():
    nu, lam, Lam = _edge_inputs()
    with np.errstate(all="ignore"):
        pairs = [
            (m.w_ratio(nu, lam, Lam, backend="compiled"), m.w_ratio(nu, lam, Lam, backend="numpy")),
            (m.xi(nu, lam, Lam, backend="compiled"), m.xi(nu, lam, Lam, backend="numpy")),
            *zip(m.roots(nu, lam, Lam, backend="compiled"), m.roots(nu, lam, Lam, backend="numpy"), strict=True),
            *zip(
                m.log_gradient(nu, lam, Lam, backend="compiled"),
                m.log_gradient(nu, lam, Lam, backend="numpy"),
                strict=True,
            ),
        ]
    for k, (a, b) in enumerate(pairs):
        np.testing.assert_array_equal(a, b, err_msg=f"output {k}")


@pytest.mark.parametrize("backend", BACKENDS)
def test_inverse_round_trips_to_the_same_accuracy(backend):
    rng = np.random.default_rng(12)
    n = 4000
    nu = 10 ** rng.uniform(-10, 16, n)
    lam = np.where(rng.uniform(size=n) < 0.1, np.inf, 1 + 10 ** rng.uniform(-6, 12, n))
    Lam = 10 ** rng.uniform(0, 14, n)
    r = m.w_ratio(nu, lam, Lam)
    inside = (r > 1) & (r < m.w_inf_ratio(lam, Lam))
    got = m.nu_of_w(r[inside], lam[inside], Lam[inside], backend=backend)
    back = m.w_ratio(got, lam[inside], Lam[inside])
    assert np.all(np.abs(back / r[inside] - 1) <= 1e-12)
    # where w determines nu well (slope >= 0.1), the velocity itself comes back
    slope = m.dlogw_dlognu(nu[inside], lam[inside], Lam[inside])
    good = slope >= 0.1
    assert good.sum() > 300
    assert np.all(np.abs(got[good] / nu[inside][good] - 1) <= 1e-11)


def test_inverse_edges_and_shapes_agree_between_backends():
    r = np.array([[0.5, 1.0, 2.0, np.nan, 1e30]])
    lam = np.array([[10.0], [1e3], [np.inf]])
    for backend in BACKENDS:
        got = m.nu_of_w(r, lam, 1e6, backend=backend)
        assert got.shape == (3, 5)
        assert np.all(got[:, :2] == 0.0) and np.all(np.isnan(got[:, 3])) and np.all(np.isinf(got[:, 4]))
    np.testing.assert_allclose(
        m.nu_of_w(r, lam, 1e6, backend="compiled")[:, 2], m.nu_of_w(r, lam, 1e6, backend="numpy")[:, 2], rtol=1e-12
    )


def test_log_w_ratio_rows_is_the_broadcast_model_call():
    rng = np.random.default_rng(13)
    V = np.geomspace(1e-9, 1.0, 30)
    V0 = 10 ** rng.uniform(-7, -3, 16)
    lam = 1 + 10 ** rng.uniform(0, 6, 16)
    Lam = 10 ** rng.uniform(2, 12, 16)
    want = np.log(m.w_ratio(V[None, :] / V0[:, None], lam[:, None], Lam[:, None], backend="numpy"))
    for backend in BACKENDS:
        got = m.log_w_ratio_rows(V, V0, lam, Lam, backend=backend)
        assert got.shape == (16, 30)
        # w/w0 is bit-identical and both take numpy's logarithm
        np.testing.assert_array_equal(got, want)
        with pytest.raises(ModelDomainError, match="V0 must be > 0"):
            m.log_w_ratio_rows(V, np.r_[V0[:-1], 0.0], lam, Lam, backend=backend)
        with pytest.raises(ModelDomainError, match="lam = E_inf/E0 must be > 1"):
            m.log_w_ratio_rows(V, V0, np.r_[lam[:-1], 0.5], Lam, backend=backend)


def test_kernel_path_raises_the_documented_errors_and_shapes():
    with pytest.raises(ModelDomainError, match="nu = V/V0 must be >= 0"):
        m.w_ratio(np.array([1.0, -1.0]), 10.0, 10.0, backend="compiled")
    with pytest.raises(ValueError, match="shape mismatch|broadcast"):
        m.w_ratio(np.ones(3), 10.0, np.full(4, 10.0), backend="compiled")
    with pytest.raises(TypeError, match="must be real"):
        m.w_ratio(1.0 + 1j, 10.0, 10.0, backend="compiled")
    with pytest.raises(ModelDomainError, match="w/w0 must be > 0"):
        m.nu_of_w(np.array([2.0, 0.0]), 10.0, 10.0, backend="compiled")
    # 3-d input, ints, float32 and 0-d take the same path as in numpy
    x = np.full((2, 3, 4), 0.5)
    np.testing.assert_array_equal(m.w_ratio(x, 10.0, 100.0), m.w_ratio(x, 10.0, 100.0, backend="numpy"))
    assert m.w_ratio(2, 10, 100) == m.w_ratio(2.0, 10.0, 100.0, backend="numpy")
    assert isinstance(m.w_ratio(np.float32(2.0), 10.0, 100.0), float)


def test_backend_choice_is_checked():
    with pytest.raises(ValueError, match="backend must be one of"):
        m.w_ratio(1.0, 10.0, 10.0, backend="numba")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="method='stable' only"):
        m.xi(1.0, 10.0, 10.0, method="cardano", backend="compiled")
    # other root methods run in numpy under "auto"
    assert np.isfinite(m.w_ratio(1.0, 10.0, 10.0, method="trig"))


_PROBE = """
import numpy as np, gvfit.model as m
from gvfit.model import _kernel
w = m.w_ratio(np.array([0.0, 1.0, 1e3]), 1e3, 1e9)
print(repr(w.tolist()), _kernel.get() is None, m.kernel_status(), sep="|")
"""


def _probe(prelude: str = "", env: dict[str, str] | None = None) -> list[str]:
    full_env = {k: v for k, v in os.environ.items() if k != _kernel.BACKEND_ENV}
    full_env.update({"PYTHONPATH": str(ROOT), **(env or {})})
    out = subprocess.run(
        [sys.executable, "-W", "error", "-c", prelude + _PROBE],
        capture_output=True,
        text=True,
        env=full_env,
        timeout=120,
        check=True,
    )
    return out.stdout.strip().split("|")


def _reference_line() -> str:
    return repr(m.w_ratio(np.array([0.0, 1.0, 1e3]), 1e3, 1e9, backend="numpy").tolist())


@pytest.mark.parametrize(
    ("prelude", "env", "why"),
    [
        ("import sys; sys.modules['numba'] = None\n", None, "numba not importable"),
        (
            "import numba.core.caching as c\n"
            "def _nowrite(self): raise PermissionError('read-only file system')\n"
            "c._CacheLocator.ensure_cache_path = _nowrite\n",
            None,
            "compiled kernel unavailable",
        ),
        ("", {_kernel.BACKEND_ENV: "numpy"}, "GVFIT_BACKEND=numpy"),
    ],
    ids=["no-numba", "no-writable-cache", "forced-numpy"],
)
def test_missing_numba_or_unwritable_cache_degrade_to_numpy(prelude, env, why):
    """A fresh process where numba cannot be imported, or no cache directory is writable,
    or numpy is asked for: the same numbers, no warning (-W error), no crash."""
    w, is_none, reason = _probe(prelude, env)
    assert w == _reference_line()
    assert is_none == "True" and why in reason, reason


def test_one_call_lane_takes_every_array_layout_numpy_takes():
    """The compiled lane's cheap path (C-contiguous 2-D float64) and its slower one (views,
    broadcast views, 1-d rows, scalars, ints) give numpy's numbers and shapes, and a view
    from np.broadcast_arrays passes without numpy's writeable-flag warning (-W error)."""
    rng = np.random.default_rng(14)
    nu = 10 ** rng.uniform(-6, 6, (16, 30))
    lam = (1 + 10 ** rng.uniform(-2, 6, 16))[:, None]
    Lam = (10 ** rng.uniform(0, 10, 16))[:, None]
    b_nu, b_lam, b_Lam = np.broadcast_arrays(nu[:1], lam, Lam)  # warn-on-write views
    cases = [
        (nu, lam, Lam),
        (nu[:, ::2], lam, Lam),
        (nu.T, lam.T, 10.0),
        (b_nu, b_lam, b_Lam),
        (nu[0], lam[0, 0], float(Lam[0, 0])),
        (np.asfortranarray(nu), lam, Lam),
        (3, 10, 100),
        (nu, np.broadcast_to(lam, nu.shape), Lam),
    ]
    for args in cases:
        want = m.w_ratio(*args, backend="numpy")
        got = m.w_ratio(*args, backend="compiled")
        assert np.shape(got) == np.shape(want)
        np.testing.assert_array_equal(got, want)
        for a, b in zip(m.log_gradient(*args, backend="compiled"), m.log_gradient(*args, backend="numpy"), strict=True):
            np.testing.assert_array_equal(a, b)


def test_cached_kernels_load_without_numbas_whole_library_refresh():
    """A fresh process loads the cached drivers and the fused log-posterior without importing
    numba's typing/lowering library (numba.np.arraymath: ~0.5 s of start-up), and the numbers
    are the numpy reference's."""
    if os.environ.get(_kernel.BACKEND_ENV):
        pytest.skip(f"{_kernel.BACKEND_ENV} is set")
    m.w_ratio(1.0, 10.0, 100.0)  # the cache is filled in this process if it was empty
    probe = (
        "import sys, numpy as np, gvfit.model as m\n"
        "from gvfit.fitting import fused\n"
        "w = m.w_ratio(np.array([0.0, 1.0, 1e3]), 1e3, 1e9)\n"
        "m.nu_of_w(np.array([2.0, 20.0]), 1e3, 1e9)\n"
        "print(repr(w.tolist()), fused.compiled() is not None, 'numba.np.arraymath' in sys.modules, sep='|')\n"
    )
    env = {k: v for k, v in os.environ.items() if k != _kernel.BACKEND_ENV}
    env["PYTHONPATH"] = str(ROOT)
    run = lambda: subprocess.run(  # noqa: E731
        [sys.executable, "-W", "error", "-c", probe], capture_output=True, text=True, env=env, timeout=300, check=True
    )
    run()  # fills the fused kernel's cache if it was empty
    w, has_fused, refreshed = run().stdout.strip().split("|")
    assert w == _reference_line()
    assert has_fused == "True"
    assert refreshed == "False"


def test_a_fallback_does_not_swallow_an_interrupt():
    """An ImportError raised from a KeyboardInterrupt (an extension interrupted while it
    initialises) comes back out of the fallbacks as the interrupt; other errors pass."""
    from gvfit.model._kernel import raise_interrupt

    try:
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as ki:
            raise ImportError("initialization failed") from ki
    except ImportError as exc:
        with pytest.raises(KeyboardInterrupt):
            raise_interrupt(exc)
    raise_interrupt(ImportError("no numba"))  # nothing raised


def test_w_ratio_and_slope_is_w_ratio_and_dlogw_dlognu_from_one_root_solve():
    """The sampler's shape (rows sharing lam, Lam) takes the one-solve lane: w to the last bit
    of w_ratio's, the slope to rounding of the reference's (its largest relative gaps are where
    the slope is ~1e-8, on the plateaus: there the slope is a difference of two O(1) terms, so
    the gap is bounded absolutely, by ~1e-14); other shapes take the point kernels."""
    if _kernel.get() is None:
        pytest.skip(f"no compiled kernel: {_kernel.status()}")
    nu = np.concatenate([[0.0], np.geomspace(1e-8, 1e14, 600), [np.inf]])[None, :]
    lam = np.array([[1.0 + 1e-6], [3.0], [1e3], [1e8]])
    Lam = np.array([[2.0], [1e4], [1e9], [1e12]])
    w, k = m.w_ratio_and_slope(nu, lam, Lam)
    assert w.shape == k.shape == (4, nu.size)
    np.testing.assert_array_equal(w, m.w_ratio(nu, lam, Lam))
    k_ref = m.dlogw_dlognu(nu, lam, Lam, backend="numpy")
    assert np.all(np.abs(k - k_ref) <= 1e-13 * np.maximum(np.abs(k_ref), 0.1))
    assert k[:, 0].tolist() == [0.0] * 4 and k[:, -1].tolist() == [0.0] * 4
    # a mixed shape (lam per point): the point kernels, the same values
    w2, k2 = m.w_ratio_and_slope(nu[0, 1:-1], np.full(nu.size - 2, 3.0), 1e4)
    np.testing.assert_allclose(w2, w[1, 1:-1], rtol=1e-15)
    np.testing.assert_allclose(k2, k_ref[1, 1:-1], rtol=1e-12, atol=1e-14)
    w3, k3 = m.w_ratio_and_slope(nu, lam, Lam, backend="numpy")
    np.testing.assert_array_equal(k3, k_ref)
