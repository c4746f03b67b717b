r"""Analytic gradient of the joint log-posterior (groups and pooled replicates, no shift/DMA).

For gradient-based samplers. With m_i = ln G0_g + ln w(nu_i; lam_g, Lam_g), nu_i = V_i/V0_g,
the model's analytic log-gradient (:func:`gvfit.model.log_gradient`) gives dm/d ln nu,
d ln(lam - 1), d ln Lam; the group log-likelihood
l_g = -1/2 sum (y_i - m_i)^2/s_i^2 - sum ln s_i, s_i^2 = u_i^2 + sigma_g^2, then chains through

    ln G0_g = ln G0_f + dGc_g,  ln V0_g = ln V0_f + dV1_g,  ln Lam_g = ln Lam_f + 2 (dV2_g - dV1_g)

to the coordinates (log10 of G0, V0, Lam, sigma, tau; log10(lam - 1); the linear offsets),
plus the priors: Normal(0, tau) offsets (-d/tau^2; sum d^2/tau^2 - n per ln tau; non-centred,
d = tau z with z ~ Normal(0, 1): the data term's dl/dd times tau per z and times d per ln tau) and the
half-normal of tau in log10 tau (1 - tau^2/s^2 per ln tau). Log-uniform priors are flat in
the coordinates. The value agrees with :meth:`JointObjective.log_posterior` up to a
constant; both value and gradient are checked against it (central differences) in
``tests/joint/test_joint_gradient.py``.
"""

from __future__ import annotations

import numpy as np

from gvfit.fitting.errors import FitError
from gvfit.fitting.joint_objective import POOLED, JointObjective
from gvfit.fitting.joint_parameters import HalfNormal, LogNormal
from gvfit.fitting.priors import Array
from gvfit.model import log_gradient, w_ratio

LN10 = np.log(10.0)


def check_supported(obj: JointObjective) -> None:
    """The analytic gradient covers groups with shared/per-unit material and pooled offsets.

    Parameters
    ----------
    obj : JointObjective
        The joint objective.

    Raises
    ------
    FitError
        With a shift, a DMA term or a log-normal prior.
    """
    if obj.shift != "none" or obj.dma is not None:
        raise FitError("the analytic joint gradient covers fits without a shift or DMA term")
    bad = [p.name for p in obj.free if isinstance(p.prior, LogNormal)]
    if bad:
        raise FitError(f"the analytic joint gradient covers log-uniform priors only; {bad} have log-normal ones")


def log_posterior_and_gradient(obj: JointObjective, theta: Array) -> tuple[Array, Array]:
    """(ln p, d ln p / d theta) for a batch of coordinate vectors, shapes (batch,), (batch, k).

    Parameters
    ----------
    obj : JointObjective
        The joint objective (see :func:`check_supported`).
    theta : array_like
        Coordinate vectors, shape (k,) or (batch, k).

    Returns
    -------
    lp : numpy.ndarray
        ln posterior up to a constant, shape (batch,); -inf outside the support.
    grad : numpy.ndarray
        Its gradient in the coordinates, shape (batch, k).

    Raises
    ------
    FitError
        If the objective is not covered.
    """
    check_supported(obj)
    theta = np.atleast_2d(np.asarray(theta, dtype=float))
    batch = theta.shape[0]
    index = {n: j for j, n in enumerate(obj.names)}
    grad = np.zeros_like(theta)
    lp = np.zeros(batch)
    ok: np.ndarray = np.asarray(obj.in_bounds(theta), dtype=bool)
    phys = obj.physical(theta)
    gv = obj.group_values(phys)

    def add(name: str, value: Array) -> None:
        j = index.get(name)
        if j is not None:
            grad[:, j] += value

    for g in obj.groups:
        u = obj.unit_of(g)
        v = gv[g.name]
        ok &= (v["Lam"] >= 1.0) & (v["lam"] > 1.0)
        La = np.where(ok, v["Lam"], 2.0)
        la = np.where(ok, v["lam"], 2.0)
        nu = g.V[None, :] / v["V0"][:, None]
        m = np.log(v["G0"])[:, None] + np.log(w_ratio(nu, la[:, None], La[:, None]))
        d = log_gradient(nu, la[:, None], La[:, None])
        s2 = g.u_lnG[None, :] ** 2 + v["sigma"][:, None] ** 2
        r = g.lnG[None, :] - m
        lp += -0.5 * np.sum(r * r / s2, axis=1) - 0.5 * np.sum(np.log(s2), axis=1)
        a = r / s2  # d l / d m
        dG0 = np.sum(a, axis=1)
        dV0 = -np.sum(a * d.d_ln_nu, axis=1)
        dlam = np.sum(a * d.d_ln_lam_minus_1, axis=1)
        dLam = np.sum(a * d.d_ln_Lam, axis=1)
        dsig2 = np.sum(0.5 * r * r / s2**2 - 0.5 / s2, axis=1)
        add(f"sigma[{g.name}]", dsig2 * 2.0 * v["sigma"] ** 2 * LN10)
        for q, dv in (("G0", dG0), ("V0", dV0), ("lam", dlam), ("Lam", dLam)):
            add(q if q in obj.share else f"{q}[{u}]", dv * LN10)
        if obj.pooled and len(obj.pools[u]) > 1:
            for k, dd in (("Gc", dG0), ("V1", dV0 - 2.0 * dLam), ("V2", 2.0 * dLam)):
                if obj.noncentred:  # d = tau z: dd/dz = tau, dd/d ln tau = d
                    add(f"z{k}[{g.name}]", dd * phys[f"tau_{k}[{u}]"])
                    add(f"tau_{k}[{u}]", dd * obj.offset(phys, k, g.name, u) * LN10)
                else:
                    add(f"d{k}[{g.name}]", dd)
    if obj.pooled:
        for pool, members in obj.pools.items():
            if len(members) < 2:
                continue
            for k in POOLED:
                tname = f"tau_{k}[{pool}]"
                tau = phys[tname]
                dlntau = np.zeros(batch)
                for g in members:
                    if obj.noncentred:
                        z = phys[f"z{k}[{g.name}]"]
                        lp += -0.5 * z * z
                        add(f"z{k}[{g.name}]", -z)
                        continue
                    dk = phys[f"d{k}[{g.name}]"]
                    lp += -0.5 * dk * dk / tau**2 - np.log(tau)
                    add(f"d{k}[{g.name}]", -dk / tau**2)
                    dlntau += dk * dk / tau**2 - 1.0
                p = obj.param(tname)
                if isinstance(p.prior, HalfNormal):
                    lp += -0.5 * tau**2 / p.prior.scale**2 + np.log(tau)
                    dlntau += 1.0 - tau**2 / p.prior.scale**2
                add(tname, dlntau * LN10)
    lp = np.where(ok & np.isfinite(lp), lp, -np.inf)
    return lp, np.where(np.isfinite(lp)[:, None], grad, 0.0)
