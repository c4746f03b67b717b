"""``gvfit.fitting.joint.fit_joint``: one posterior over several G-V files (and a DMA sweep).

Groups (files, formulations, temperatures, specimens) -> one :class:`JointObjective` with
shared parameters, a time-temperature shift, optional partial pooling of replicate
specimens and an optional DMA term -> multi-start least squares -> emcee to a convergence
gate -> one record (:class:`JointResult`): shared parameters under ``parameters``, each
group's own parameters and derived quantities under ``groups.<name>``, the shift under
``shift``. See :mod:`gvfit.fitting.joint_objective` for the model.
"""

from __future__ import annotations

import datetime as _dt
import sys
from collections.abc import Iterable
from typing import Any

import numpy as np

from gvfit.data.digest import sha256_hasher
from gvfit.errors import keyword
from gvfit.fitting.errors import FitError
from gvfit.fitting.joint_engine import JointPosterior, fit_least_squares, sample
from gvfit.fitting.joint_groups import make_groups, parse_temperature
from gvfit.fitting.joint_objective import MATERIAL, ShiftKind, build_objective
from gvfit.fitting.joint_parameters import JointPrior
from gvfit.fitting.joint_record import JointResult, build_record
from gvfit.fitting.priors import Array
from gvfit.fitting.sampling import MAX_STEPS

LAPLACE_DRAWS = 4000
IMPORTANCE_FACTOR = 5
"""Proposals per kept draw of the importance-sampled Laplace approximation."""
IMPORTANCE_NU = 5
"""Degrees of freedom of the Student-t proposal (heavier tails than the posterior's)."""
IMPORTANCE_MIN_ESS = 400.0
"""Least Kish effective sample size of the importance weights for intervals to be reported
as the least-squares-only result (as the MCMC gate asks of its bulk ESS)."""
KELVIN = 273.15


def default_share(groups: Any, shift: str | None, pooled: bool) -> tuple[tuple[str, ...], ShiftKind]:
    """The default sharing of parameters across the groups.

    One material at several temperatures shares all four material
    parameters with V0 shifted by WLF; anything else must say what is shared.

    Parameters
    ----------
    groups : sequence of Group
        The joint fit's groups.
    shift : {"none", "wlf", "arrhenius", "free"} or None
        The shift the user asked for; None: the default for the case.
    pooled : bool
        Whether groups of one formulation are pooled as replicates.

    Returns
    -------
    share : tuple of str
        The shared material parameters (all four for a temperature series, none when pooled).
    shift : {"none", "wlf", "arrhenius", "free"}
        The shift (WLF by default for a temperature series, none when pooled).

    Raises
    ------
    FitError
        When the groups are neither one material at several temperatures nor pooled: the user
        must say what is shared.
    """
    temps = {None if g.temperature is None else round(g.temperature, 6) for g in groups}
    pools = {g.pool for g in groups}
    if None not in temps and len(temps) > 1 and (len(pools) == 1 or not pooled):
        return MATERIAL, (shift or "wlf")  # type: ignore[return-value]
    if pooled:
        return (), (shift or "none")  # type: ignore[return-value]
    kw = keyword("share", ("lam",))
    raise FitError(
        "the groups are not one material at several temperatures: say which parameters they share "
        f"({kw} for a cross-link series with one polymer and filler)"
    ).naming(kw)


def _hessian_covariance(obj: Any, theta: Array, step: float = 1e-3) -> Array | None:
    """Inverse of the Hessian of -ln p at ``theta`` by central second differences (one batch).

    The Gauss-Newton (J^T J)^-1 of least squares misses the curvature of the scatter's
    normalisation; the Hessian is the Laplace approximation proper. None when it is not
    positive definite or a difference leaves the support.
    """
    k = theta.size
    room = np.minimum(theta - obj.lower, obj.upper - theta)
    h = np.minimum(step, 0.5 * room)
    if np.any(h <= 0):
        return None
    E = np.diag(h)
    pts = [theta[None, :]]
    for i in range(k):
        pts += [theta + E[i] + E[j] for j in range(i, k)]
        pts += [theta + E[i] - E[j] for j in range(i, k)]
        pts += [theta - E[i] + E[j] for j in range(i, k)]
        pts += [theta - E[i] - E[j] for j in range(i, k)]
    lp = obj.log_posterior(np.vstack(pts))
    if not np.all(np.isfinite(lp)):
        return None
    H = np.empty((k, k))
    pos = 1
    for i in range(k):
        n = k - i
        pp, pm, mp, mm = (lp[pos + a * n : pos + (a + 1) * n] for a in range(4))
        H[i, i:] = -(pp - pm - mp + mm) / (4.0 * h[i] * h[i:])
        H[i:, i] = H[i, i:]
        pos += 4 * n
    try:
        cov = np.linalg.inv(H)
        np.linalg.cholesky(cov)
    except np.linalg.LinAlgError:
        return None
    return 0.5 * (cov + cov.T)


def _laplace(obj: Any, ls: Any, rng: np.random.Generator) -> tuple[Array, dict[str, Any]]:
    """Posterior draws from the Laplace approximation, corrected by importance sampling.

    A Gaussian at the joint optimum treats each group's scatter sigma_g as known at its
    optimum, which is biased low by the degrees of freedom the model uses and ignores its
    uncertainty (with ~16 points per group the intervals of the shared parameters come out
    ~10 % too narrow). So the Gaussian (Hessian covariance, else Gauss-Newton) with
    Student-t tails (nu = IMPORTANCE_NU) is only the proposal: draws are weighted by
    p(theta | data)/q(theta) and LAPLACE_DRAWS are resampled by weight. The Kish effective
    sample size of the weights is returned with the draws; below IMPORTANCE_MIN_ESS the
    approximation is not trusted (the caller reports the fit as not converged).
    """
    if ls.covariance is None:
        raise FitError(
            "the joint least-squares covariance is singular: the data do not determine every parameter "
            f"of {list(obj.names)}; share or fix more, or run MCMC"
        )
    hess = _hessian_covariance(obj, ls.theta)
    cov = hess if hess is not None else 0.5 * (ls.covariance + ls.covariance.T)
    k = ls.theta.size
    n = IMPORTANCE_FACTOR * LAPLACE_DRAWS
    chol = np.linalg.cholesky(cov)
    z = rng.standard_normal((n, k))
    w_chi = rng.chisquare(IMPORTANCE_NU, size=n) / IMPORTANCE_NU
    x = ls.theta + (z / np.sqrt(w_chi)[:, None]) @ chol.T
    # ln q of a multivariate t (constants dropped: they cancel in the normalised weights)
    maha = np.sum(np.linalg.solve(chol, (x - ls.theta).T) ** 2, axis=0)
    lq = -0.5 * (IMPORTANCE_NU + k) * np.log1p(maha / IMPORTANCE_NU)
    lp = obj.log_posterior(x)
    ok = np.isfinite(lp)
    if ok.sum() < 100:
        raise FitError("the Laplace approximation leaves the prior support: run MCMC")
    lw = np.where(ok, lp - lq, -np.inf)
    w = np.exp(lw - np.max(lw))
    w /= w.sum()
    ess = float(1.0 / np.sum(w**2))
    # systematic resampling by weight: LAPLACE_DRAWS equally weighted draws
    u = (rng.random() + np.arange(LAPLACE_DRAWS)) / LAPLACE_DRAWS
    idx = np.minimum(np.searchsorted(np.cumsum(w), u), n - 1)
    info = {
        "method": f"Laplace proposal (Student-t, nu = {IMPORTANCE_NU}) + importance sampling",
        "covariance": "hessian" if hess is not None else "gauss-newton",
        "n_proposed": n,
        "n_in_support": int(ok.sum()),
        "ess": ess,
        "max_weight": float(w.max()),
        "min_ess": IMPORTANCE_MIN_ESS,
        "passed": ess >= IMPORTANCE_MIN_ESS,
    }
    return x[idx], info


def fit_joint(
    measurements: Iterable[Any],
    *,
    share: Iterable[str] | None = None,
    shift: ShiftKind | None = None,
    Tref: float | str | None = None,  # noqa: N803
    pool: bool = False,
    noncentred: bool = False,
    dma: Any = None,
    mu_over_E0: float | None = None,  # noqa: N803
    fix: dict[str, Any] | None = None,
    priors: dict[str, JointPrior] | None = None,
    names: Iterable[str] | None = None,
    mcmc: bool = True,
    seed: int | None = 0,
    n_walkers: int | None = None,
    min_steps: int = 1500,
    max_steps: int = MAX_STEPS,
    progress: bool = False,
) -> JointResult:
    """Fit several G-V datasets with one posterior.

    Parameters
    ----------
    measurements : iterable of Measurement
        ``gvfit.data.Measurement`` records (or a MeasurementSet, or objects with SI ``.V``
        [m/s], ``.G`` [J/m^2] and ``.metadata``); temperatures (K) from their metadata.
    share : iterable of {"G0", "V0", "lam", "Lam"}, optional
        Parameters common to all groups. Default for one material at several temperatures:
        all four, with V0 shifted (``shift="wlf"``); otherwise required.
    shift : {"none", "wlf", "arrhenius", "free"}, optional
        Time-temperature shift of V0: V0(T) = V0(Tref)/a_T. Parameters C1, C2 [K]; Ea
        [J/mol]; or log10_aT[<T>] per temperature.
    Tref : float or str, optional
        Reference temperature, K, or a quantity such as ``"23 degC"`` (default: the first
        group's temperature).
    pool : bool
        Pool replicate specimens of a formulation (same ``formulation`` metadata)
        partially: their ln G_c, ln V1, ln V2 scatter about the formulation's with fitted sds.
    noncentred : bool
        Sample the pooled offsets as d = tau z with z ~ Normal(0, 1) instead of d itself.
        Default centred: the ensemble sampler mixes better so (``scripts/bench_joint.py ess``,
        reports/benchmarks/joint.md); the non-centred form suits gradient-based samplers.
    dma : DMASweep, optional
        A DMA sweep (:func:`gvfit.data.dma.load_dma`) sharing lam and the shift.
    mu_over_E0 : float, optional
        Known mu/E0: ties V0 to the DMA's t_fast (V0 = x0/((lam - 1) t_fast)).
    fix, priors : dict, optional
        By parameter name (``result.chain_names`` lists them): e.g. ``fix={"C1": 8.86,
        "C2": 101.6}`` or ``priors={"lam": LogNormal(800, 0.2)}``. Fixed values and log-normal
        medians may carry units (``fix={"G0": "3 J/m^2"}``, pint); plain numbers are SI.
    names : iterable of str, optional
        One group name per measurement (default: the first of specimen, formulation,
        temperature, formulation@temperature or file stem that tells every group apart).
    mcmc : bool
        False: least squares and Laplace intervals, status "least-squares-only".
    seed : int or None
        Seeds one ``numpy.random.Generator`` for the walkers, emcee and Laplace draws.
    n_walkers : int, optional
        Walkers of the ensemble (default max(32, 4k), k free coordinates; at least 2k + 2).
    min_steps, max_steps : int
        The sampler runs at least ``min_steps`` (capped at ``max_steps``) and extends until
        the gate passes, at most ``max_steps``.
    progress : bool
        Show emcee's progress bar.

    Returns
    -------
    JointResult
        ``status == "final"`` only when least squares converged and the MCMC gate passed.
    """
    if isinstance(Tref, str):
        Tref = parse_temperature(Tref, "Tref")
    groups = make_groups(measurements, names)
    if share is None:
        share_t, shift_k = default_share(groups, shift, pool)
    else:
        share_t, shift_k = tuple(share), (shift or "none")
    obj = build_objective(
        groups,
        share=share_t,
        shift=shift_k,
        Tref=Tref,
        pooled=pool,
        dma=dma,
        mu_over_E0=mu_over_E0,
        fix=fix,
        priors=priors,
        noncentred=noncentred,
    )
    rng = np.random.default_rng(seed)
    ls = fit_least_squares(obj)
    post: JointPosterior | None = None
    importance: dict[str, Any] | None = None
    if mcmc:
        post = sample(
            obj,
            ls,
            rng,
            n_walkers=n_walkers,
            min_steps=min(min_steps, max_steps),
            max_steps=max_steps,
            progress=progress,
        )
        samples = post.samples
    else:
        samples, importance = _laplace(obj, ls, rng)
    reasons: list[str] = []
    if not ls.success:
        reasons.append(f"least squares did not converge: {ls.message}")
    if ls.at_bound:
        reasons.append(f"least-squares optimum at a prior bound for {list(ls.at_bound)}")
    if post is not None and not post.gate.passed:
        reasons.extend(post.gate.reasons)
    if importance is not None and not importance["passed"]:
        reasons.append(
            f"importance sampling of the Laplace approximation: effective sample size "
            f"{importance['ess']:.0f} < {IMPORTANCE_MIN_ESS:g} (the posterior is far from Gaussian); "
            "run MCMC"
        )
    converged = (
        ls.success
        and not ls.at_bound
        and (post is None or post.gate.passed)
        and (importance is None or importance["passed"])
    )
    status = "not-converged" if not converged else ("final" if post is not None else "least-squares-only")
    # the calling program; a caller with more to say (the command line) stamps its own
    cmd = "gvfit.fitting.joint.fit_joint(" + " ".join(sys.argv[:1]) + ")"
    return build_record(
        obj,
        ls,
        post,
        samples,
        status=status,
        reasons=reasons,
        seed=seed,
        command=cmd,
        created=_dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        settings={
            "share": list(share_t),
            "shift": shift_k,
            "Tref": obj.Tref,
            "pool": pool,
            "pooling": "non-centred" if noncentred else "centred",
            "fix": {p.name: p.fixed for p in obj.parameters if p.fixed is not None and p.name in (fix or {})},
            "priors": {p.name: p.prior.to_json() for p in obj.parameters if p.name in (priors or {})},
            "mu_over_E0": mu_over_E0,
            "mcmc": mcmc,
        },
        hash_of=sha256_hasher,
        importance=importance,
    )
