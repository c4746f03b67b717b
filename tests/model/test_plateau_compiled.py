"""The compiled jet loop of gvfit.model.plateau gives the numpy version's bits."""

from __future__ import annotations

import numpy as np
import pytest

from gvfit.model import _kernel
from gvfit.model import plateau as P
from gvfit.model._domain import s_of_lam
from gvfit.model.roots import xi


@pytest.mark.skipif(_kernel.get() is None, reason="compiled kernels not in use")
def test_compiled_jets_equal_numpy_bit_for_bit() -> None:
    assert P._compiled_jets() is not None
    rng = np.random.default_rng(11)
    lam = 10 ** rng.uniform(0.01, 6.0, 400)
    lam[::40] = np.inf  # Kelvin-Voigt rows
    Lam = np.maximum(1.0, lam * 10 ** rng.uniform(-2.0, 8.0, 400))
    Lam[::40] = 10 ** rng.uniform(0.0, 8.0, 10)
    nu = np.exp(np.linspace(-12.0, 20.0, 60))[None, :]
    got = P.log_slope_curvature(nu, lam[:, None], Lam[:, None])
    nu_a, lam_a, Lam_a = np.broadcast_arrays(nu, lam[:, None], Lam[:, None])
    with np.errstate(all="ignore"):
        x1 = np.asarray(xi(nu_a, lam_a, 1.0))
        xL = np.asarray(xi(nu_a, lam_a, Lam_a))
    ref = P._jets_numpy(nu_a, s_of_lam(lam_a), Lam_a, x1, xL)
    for a, b in zip(got, ref, strict=True):
        assert a.shape == nu_a.shape
        assert np.array_equal(a, b, equal_nan=True)


def test_scalar_inputs_give_scalars() -> None:
    s, c = P.log_slope_curvature(3.0, 100.0, 1e4)
    assert np.ndim(s) == 0 and np.ndim(c) == 0
