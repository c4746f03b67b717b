r"""Toughness guidance from a fit: pure numbers (no matplotlib), computed from the posterior.

The paper's principle (main-text Eq. TransitionEnergy, section "Guiding principles"):

.. math::  w_c = \lambda w_0 = \frac{l E_\infty \varepsilon_c^2}{2 L}, \qquad G_c = w_c L

so the jump (catastrophic failure) is pushed to higher G by raising the glassy modulus
E_inf and/or the cutoff length l; the rubbery modulus E0 does not enter and may stay.

What is computed, each from the posterior draws of :mod:`gvfit.report.draws` (a fraction
of draws for a probability; quantiles for an interval):

* G_c and w_c with 68 %/95 % intervals (as in the fit record);
* for a target G_c (only when a jump is likely, P(jump) >= 0.5: without one there is no G_c
  to move): the factor F = G_c,target / G_c on E_inf eps_c^2 l (G_c = lam G0 =
  E_inf eps_c^2 l / 2, so L does not enter), with its interval, the probability that the
  material already reaches the target, the E_inf (l fixed) or l (E_inf fixed) it implies when
  those are known, and for each route the jump criterion recomputed at the new parameters:
  E_inf x F gives lam' = F lam, l x F gives Lam' = Lam/F, both x sqrt(F) both; each raises
  (lam-1)/sqrt(lam Lam) by about sqrt(F) and narrows the plateau, while eps_c x sqrt(F)
  leaves lam and Lam (and the jump) as they are;
* for a service G: P(G_service > G_c); for a service strain: the energy density the model
  assigns to it, w = E0 eps^2 / 2 (linear, relaxed modulus E0: needs E0), and
  P(w_service > w_c);
* whether there is a jump: P(jump), the fraction of draws whose flattest log-slope of the
  plateau is <= :data:`gvfit.model.plateau.JUMP_MAX_SLOPE`, with Theorem 3's number
  (lam - 1)/sqrt(lam Lam) and the plateau's width in decades for orientation;
* the plateau level G_plateau = G0 w(nu*)/w0 at the flattest point nu* (what a lab reads as
  the jump), beside G_c = lam G0; where they differ by more than G_c's 95 % interval a
  caveat says so. The guidance (target, service checks, principle) uses G_c = lam G0, the
  paper's transition point, the one that scales as l E_inf eps_c^2; the service-G check adds
  the probability against the plateau level where it differs;
* caveats: what the model cannot say (overdamped limit and inertia, the cutoff l, molecular
  scale of l, the implied critical strain, Kelvin-Voigt-like materials, one-sided
  identifiability; :mod:`gvfit.report.validity`).

Under the scaling-limit scene (``selection.scene.scene == "limit"``) lam and Lam are not
determined: every number above is computed from the draws of G_c, V1 = sqrt(lam) V0 and
V2 = sqrt(Lam) V0 with lam, Lam taken to the limit at fixed V2/V1, and a caveat says that lam
(hence G0 = G_c/lam, l, E_inf) is not determined and which measurement would determine it
(:mod:`gvfit.report.limit_scene`).

Monte-Carlo error of a probability p from n_eff effectively independent draws is
sqrt(p (1 - p) / n_eff), with n_eff the smallest bulk ESS of the MCMC gate.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from gvfit.fitting.derived import MOLECULAR_SCALE, Estimate
from gvfit.fitting.report_text import not_final_headline
from gvfit.report import limit_scene, validity
from gvfit.report.draws import Array, Draws, draws_for
from gvfit.report.errors import ReportError
from gvfit.report.guidance_records import (  # noqa: F401 - re-exported: the guidance's records
    Caveat,
    Guidance,
    JumpMargin,
    Probability,
    ServiceCheck,
    TargetAdvice,
    TargetRoute,
    finite,
    fmt,
    fmt_summary,
    probability,
    to_plain,
)
from gvfit.report.jump_guidance import (  # noqa: F401 - FACTOR_ASSUMPTION re-exported
    FACTOR_ASSUMPTION,
    jump_margin,
    plateau_caveat,
    target_advice,
)

PRINCIPLE = (
    "w_c = l·E∞·ε_c²/(2L) (paper Eq. TransitionEnergy): raise the glassy modulus E∞ "
    "and/or the cutoff length l (cross-link distance, filler size or spacing, the "
    "largest inhomogeneity); the rubbery modulus E0 does not enter and may stay."
)


def _n_eff(result, draws: Draws) -> float:
    ess = ((result.diagnostics.get("gate") or {}).get("ess") or {}).values()
    vals = [float(v) for v in ess if v is not None and np.isfinite(v)]
    return min(min(vals), draws.n) if vals and draws.source == "mcmc" else float(draws.n)


def _E0_draws(result, draws: Draws, E0: float | None) -> Array | None:
    if E0 is not None:
        if not (np.isfinite(E0) and E0 > 0):
            raise ReportError(f"E0 = {E0!r} Pa must be finite and > 0", value=E0)
        return np.full(draws.n, float(E0))
    known = (result.settings.get("known") or {}).get("E0")
    if known is not None:
        return np.full(draws.n, float(known))
    return finite(draws.get("E0"))


def _service_G(G_c: Array, value: float, L: float | None, n_eff: float, plateau: Array | None = None) -> ServiceCheck:
    if not (np.isfinite(value) and value > 0):
        raise ReportError(f"service G = {value!r} J/m^2 must be finite and > 0", value=value)
    p = probability(G_c < value, n_eff, f"P(service G = {fmt(value, 'J/m^2')} > G_c)")
    txt = f"{p.statement} = {p.value:.3g} ± {p.mc_error:.1g} (Monte-Carlo)"
    if plateau is not None:
        q = probability(plateau < value, min(n_eff, plateau.size), "the plateau level")
        txt += (
            f"; against the plateau level (the flattest point of the curve, below G_c) it is "
            f"{q.value:.3g} ± {q.mc_error:.1g}"
        )
    return ServiceCheck("G", value, "J/m^2", None, p, txt)


def _service_strain(G_c: Array, value: float, E0: Array | None, L: float | None, n_eff: float) -> ServiceCheck:
    if not (np.isfinite(value) and value > 0):
        raise ReportError(f"service strain = {value!r} must be finite and > 0 (a ratio, 0.5 = 50 %)", value=value)
    if E0 is None or L is None:
        need = "E0 (from a tensile test)" if E0 is None else "the sample height L"
        return ServiceCheck(
            "strain",
            value,
            "1",
            None,
            None,
            f"P(service strain {value:.4g} exceeds the jump strain) needs {need}: "
            "the model turns a strain into energy density as w = E0 ε²/2",
        )
    Gs = 0.5 * E0 * value**2 * L
    p = probability(G_c < Gs, n_eff, f"P(service strain {value:.4g} gives G = E0 ε² L/2 > G_c)")
    return ServiceCheck(
        "strain",
        value,
        "1",
        Estimate.of(Gs, "J/m^2"),
        p,
        f"{p.statement} = {p.value:.3g} ± {p.mc_error:.1g} (linear model w = E0 ε²/2; "
        "for large strains convert with the measured stress-strain curve and give "
        "a service G instead)",
    )


def _scalar(x: Array | None) -> float | None:
    return None if x is None else float(np.median(x))


def _caveats(
    result,
    draws: Draws,
    jump: JumpMargin,
    *,
    E0_d: Array | None,
    wave_speed: float | None,
    density: float | None,
    target_refused: float | None,
    lam_bound: float | None = None,
) -> list[Caveat]:
    out: list[Caveat] = []
    limit = limit_scene.is_limit(result)
    if result.status != "final":
        out.append(
            Caveat(
                "not-final",
                "warning",
                not_final_headline(result) + "".join(f". Reason: {r}" for r in result.diagnostics.get("reasons") or []),
            )
        )
    if limit:
        out.append(limit_scene.lam_caveat(result, draws, lam_bound))
    if draws.source != "mcmc":
        out.append(
            Caveat(
                "no-chain",
                "warning",
                "no posterior chain (least squares only): probabilities use independent "
                "log-normals matched to the reported 68 % intervals, an approximation",
            )
        )
    G_inf = result.derived.get("G_inf")
    g_inf = f" (G∞ = {fmt_summary(G_inf)})" if G_inf is not None and G_inf.median else ""
    out.append(
        Caveat(
            "overdamped",
            "limit",
            "Overdamped limit: the model neglects inertia, so the divergence of the "
            f"crack velocity as G approaches G∞{g_inf} is an artefact; the model says "
            "nothing reliable about the fast branch near G∞ or a terminal crack speed.",
        )
    )
    c, how = validity.shear_wave_speed(_scalar(E0_d), density, wave_speed)
    V_pred = (result.predictive or {}).get("V") or []
    V_max = float(V_pred[-1]) / 3.0 if V_pred else None  # the predictive grid ends at 3 max(V)
    extra = {
        name: result.derived[key].median
        for name, key in (("start of the jump √λ·V0", "V_jump_start"), ("end of the jump √Λ·V0", "V_jump_end"))
        if result.derived.get(key) is not None and result.derived[key].median is not None
    }
    msg = validity.inertia_message(c, how, V_max, extra)
    if msg is not None:
        out.append(Caveat("inertia", *msg))
    if target_refused is not None:
        pj = "" if jump.has_jump is None else f" (P(jump) = {jump.has_jump.value:.2f})"
        out.append(
            Caveat(
                "no-target-advice",
                "limit",
                f"No advice for the target G_c = {fmt(target_refused, 'J/m^2')}: no velocity "
                f"jump is likely{pj}, so there is no G_c to move — the curve bends smoothly "
                "and w_c ∝ l·E∞ does not describe a transition.",
            )
        )
    if (
        result.model == "kelvin-voigt"
        or result.selection.get("preferred") == "kelvin-voigt"
        or (jump.has_jump is not None and jump.has_jump.value < 0.5)
    ):
        why = (
            result.selection.get("statement") or "the Kelvin-Voigt model has no velocity jump"
            if jump.has_jump is None
            else f"no velocity jump is likely (P(jump) = {jump.has_jump.value:.2f}: the plateau is not flat enough)"
        )
        out.append(
            Caveat(
                "kelvin-voigt",
                "limit",
                f"Kelvin-Voigt-like material: {why}. Without a jump there is no G_c and "
                "the principle w_c ∝ l·E∞ does not apply.",
            )
        )
    lam_d, Lam_d = finite(draws.get("lam")), finite(draws.get("Lam"))
    mu_d = finite(draws.get("mu"))
    known_mu = (result.settings.get("known") or {}).get("mu")
    if mu_d is None and known_mu is not None:
        mu_d = np.full(draws.n, float(known_mu))
    mu_E0 = None if mu_d is None or E0_d is None else float(np.median(mu_d / E0_d))
    if limit:  # lam only bounded below, Lam -> inf: the fast-branch length is at most the bound's
        msg = None if lam_bound is None else validity.cutoff_message(lam_bound, np.inf, mu_E0, lam_is_bound=True)
        if msg is not None:
            out.append(Caveat("cutoff", *msg))
    elif lam_d is not None and Lam_d is not None and np.all(np.isfinite(lam_d)):
        msg = validity.cutoff_message(float(np.median(lam_d)), float(np.median(Lam_d)), mu_E0)
        if msg is not None:
            out.append(Caveat("cutoff", *msg))
    l = finite(draws.get("l"))  # noqa: E741
    if limit:
        out.append(limit_scene.l_caveat())
    elif l is not None:
        p_small = float(np.mean(l < MOLECULAR_SCALE))
        ls = result.derived.get("l")
        if p_small > 0.5:
            out.append(
                Caveat(
                    "molecular-scale",
                    "warning",
                    f"The fitted cutoff l = {fmt_summary(ls)} lies below "
                    f"{MOLECULAR_SCALE:g} m (molecular scale; a C–C bond is 1.5e-10 m) "
                    f"with probability {p_small:.2f}: it is not a structural length, so it "
                    "can be read neither as the cross-link distance nor as a way to rank "
                    "formulations by their structure; it is an effective parameter of the "
                    "minimal lattice model (Λ = L/l). Compare formulations by G_c itself.",
                )
            )
    else:
        out.append(Caveat("no-l", "info", "l = L/Λ needs the sample height L (not given)."))
    for item in result.identifiability:
        if limit:  # said once, in the lam-not-determined caveat
            continue
        if item.get("name") in ("lam", "Lam", "G0") and item.get("status") != "constrained":
            out.append(Caveat(f"identifiability-{item['name']}", "info", item["message"]))
    return out


def _eps_c(draws: Draws, E0_d: Array | None, limit: bool = False, L: float | None = None) -> Estimate | None:
    if limit:  # eps_c = (V2/V1) sqrt(2 G_c/(E0 L)): lam cancels
        x = limit_scene.eps_c_draws(draws, E0_d, L)
        return None if x is None else Estimate.of(x, "1")
    l = finite(draws.get("l"))  # noqa: E741
    if E0_d is None or l is None:
        return None
    G0 = finite(draws.get("G0"))
    if G0 is None:
        G_c, lam = finite(draws.get("G_c")), finite(draws.get("lam"))
        if G_c is None or lam is None:
            return None
        G0 = G_c / lam
    return Estimate.of(np.sqrt(2.0 * G0 / (E0_d * l)), "1")


GUIDANCE_UNITS = {
    "target_G_c": "J/m^2",
    "service_G": "J/m^2",
    "service_strain": "1",
    "E0": "Pa",
    "wave_speed": "m/s",
    "density": "kg/m^3",
}
"""SI unit of each guidance keyword (plain numbers are in it; text and pint are converted)."""


def _si_keywords(**given: Any) -> dict[str, float | None]:
    """The guidance keywords in SI (:func:`gvfit.data.quantity.to_si`); None stays None."""
    from gvfit.data.quantity import QuantityError, to_si

    out: dict[str, float | None] = {}
    for name, value in given.items():
        try:
            out[name] = None if value is None else to_si(value, GUIDANCE_UNITS[name], name)
        except QuantityError as exc:
            raise ReportError(str(exc), value=value) from None
    return out


def toughness_guidance(
    result,
    *,
    target_G_c: Any = None,
    service_G: Any = None,
    service_strain: Any = None,
    E0: Any = None,
    wave_speed: Any = None,
    density: Any = None,
    seed: int = 0,
) -> Guidance:
    """How tough the material is and how to make it tougher, from a FitResult.

    Parameters
    ----------
    result : FitResult
        The fit record (its G_c and w_c draws, jump probability and known physical values).
    target_G_c : float, str or pint.Quantity, optional
        Desired transition fracture energy, J/m^2 (advice only when a jump is likely). Every
        keyword below may carry a unit (``"5 kJ/m^2"``, a pint Quantity); plain numbers are
        in the SI unit of :data:`GUIDANCE_UNITS`.
    service_G : float, optional
        Fracture energy the part sees in service, J/m^2.
    service_strain : float, optional
        Applied strain in service (dimensionless ratio); needs E0 (known in the fit or given).
    E0 : float, optional
        Rubbery modulus, Pa, for the strain check, the implied critical strain and the
        shear-wave speed (overrides the fit's known E0).
    wave_speed : float, optional
        Shear-wave speed, m/s, for the inertia check (default from E0 and the density).
    density : float, optional
        Mass density, kg/m^3, for the shear-wave speed sqrt(E0/(3 rho)) (default 1000).
    seed : int
        Seed of the thinning of the chain / the log-normal fallback.

    Returns
    -------
    Guidance
    """
    q = _si_keywords(
        target_G_c=target_G_c,
        service_G=service_G,
        service_strain=service_strain,
        E0=E0,
        wave_speed=wave_speed,
        density=density,
    )
    target_G_c, service_G, service_strain = q["target_G_c"], q["service_G"], q["service_strain"]
    E0, wave_speed, density = q["E0"], q["wave_speed"], q["density"]
    if target_G_c is not None and not (np.isfinite(target_G_c) and target_G_c > 0):
        raise ReportError(f"target G_c = {target_G_c!r} J/m^2 must be finite and > 0", value=target_G_c)
    validity.shear_wave_speed(None, density, wave_speed)  # checks the values up front
    draws = draws_for(result, seed=seed)
    n_eff = _n_eff(result, draws)
    limit = limit_scene.is_limit(result)
    lam_bound = None
    if limit:  # only G_c, V1, V2 are determined: lam, Lam are the limit's (see limit_scene)
        lam_bound = limit_scene.lam_lower_bound(result, draws)
        draws = limit_scene.limit_draws(result, draws, seed)
    G_c_s = result.derived.get("G_c") or Estimate(None, None, None, "J/m^2", note="not derived")
    w_c_s = result.derived.get("w_c") or Estimate(None, None, None, "J/m^3", note="not derived")
    G_c = finite(draws.get("G_c"))
    L = result.data.get("sample_height")
    E0_d = _E0_draws(result, draws, E0)
    crit_strain = None
    w_c = finite(draws.get("w_c"))
    if E0_d is not None and w_c is not None:
        crit_strain = Estimate.of(np.sqrt(2.0 * w_c / E0_d), "1")
    jump, plateau = jump_margin(result, draws, n_eff, limit=limit)
    differs = plateau_caveat(G_c_s, jump.plateau_G)
    target = None
    refused = None
    checks: list[ServiceCheck] = []
    if G_c is not None:
        if target_G_c is not None:
            if jump.has_jump is not None and jump.has_jump.value >= 0.5:
                target = target_advice(result, draws, G_c, target_G_c, n_eff, jump.has_jump, limit)
            else:
                refused = target_G_c
        if service_G is not None:
            checks.append(_service_G(G_c, service_G, L, n_eff, plateau if differs else None))
        if service_strain is not None:
            checks.append(_service_strain(G_c, service_strain, E0_d, L, n_eff))
    else:
        refused = target_G_c
        for kind, v in (("G", service_G), ("strain", service_strain)):
            if v is not None:
                checks.append(
                    ServiceCheck(
                        kind,
                        v,
                        "J/m^2" if kind == "G" else "1",
                        None,
                        None,
                        "no G_c for this fit (no velocity jump): nothing to compare the service load with",
                    )
                )
    caveats = _caveats(
        result,
        draws,
        jump,
        E0_d=E0_d,
        wave_speed=wave_speed,
        density=density,
        target_refused=refused,
        lam_bound=lam_bound,
    )
    eps_c = _eps_c(draws, E0_d, limit, L)
    if eps_c is not None and eps_c.median is not None:
        msg = validity.critical_strain_message(eps_c.median, limit)
        if msg is not None:
            lo, hi = eps_c.ci95 or (np.nan, np.nan)
            caveats.append(Caveat("critical-strain", msg[0], msg[1] + f" (95 %: [{lo:.3g}, {hi:.3g}])"))
    if differs is not None:
        caveats.insert(0, differs)
    return Guidance(
        status=result.status,
        draws_source=draws.source,
        G_c=G_c_s,
        w_c=w_c_s,
        critical_strain=crit_strain,
        principle=PRINCIPLE,
        target=target,
        service=tuple(checks),
        jump=jump,
        caveats=tuple(caveats),
        eps_c=eps_c,
        scene="limit" if limit else "full",
    )
