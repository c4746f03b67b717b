r"""Where to measure next, from the posterior itself (preposterior analysis).

A fixed-grip lab sets G and measures V. For each candidate G level the expected posterior
variance after one more point is estimated by importance reweighting of the posterior
draws theta_i (no Gaussian approximation, so it holds on the curved, half-bounded
posteriors of lab windows):

1. each draw predicts ln V_i(G) (exact inverse :func:`gvfit.model.nu_of_w`) with the
   scatter of a point there, s_i = sigma_i / k_i (k = d ln G / d ln V, the likelihood's
   scatter in ln G carried to ln V; on a plateau k -> 0 and the point says little), and
   under errors in variables s_i^2 = sigma_i^2 / k_i^2 + sigma_V,i^2;
2. J simulated outcomes y_j are drawn from the posterior predictive;
3. for each y_j the draws are reweighted by N(y_j; ln V_i, s_i) and the variance of
   ln w_c (and of log10(lam - 1)) recomputed; the mean over j is the expected variance.

The shrink factor of a 95 % interval is sqrt(expected variance / current variance). Rows
whose shrink exceeds :data:`USEFUL_SHRINK` (narrowing by less than 10 %) are left out; when
none is left, a note says so and, when lam is not determined, that only another kind of
test helps (a point near the threshold G0, where the curve is set by lam, or a DMA value of
lam = E_inf/E0 given as ``fix`` or a prior).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gvfit.fitting.likelihood import Objective
from gvfit.fitting.priors import Array
from gvfit.model import dlogw_dlognu, nu_of_w, w_inf_ratio

USEFUL_SHRINK = 0.9
MAX_ADVISED_V = 10.0
"""m/s: no measurement is advised above this crack speed (inertia, neglected by the model)."""
N_DRAWS = 400
N_OUTCOMES = 48
N_CANDIDATES = 24


@dataclass(frozen=True)
class Advice:
    """One advised measurement: a G level and what one more point there would narrow.

    Attributes
    ----------
    G : float
        G level to measure at, J/m^2.
    V_expected : float
        Velocity the posterior expects there (median), m/s.
    ci95_shrink : float
        Expected factor by which the 95 % interval of w_c (and G_c) narrows (< 1).
    lam_ci95_shrink : float | None
        The same for lam (None when lam is not sampled).
    """

    G: float
    V_expected: float
    ci95_shrink: float
    lam_ci95_shrink: float | None = None


def _expected_shrink(m: Array, s: Array, q: Array, rng: np.random.Generator) -> float:
    """sqrt(E_y Var_w(q) / Var(q)) for predictions m_i +- s_i of the new point (draws i)."""
    var0 = float(np.var(q))
    if not var0 > 0:
        return 1.0
    a = rng.integers(0, m.size, N_OUTCOMES)
    y = m[a] + s[a] * rng.standard_normal(N_OUTCOMES)
    lw = -0.5 * ((y[:, None] - m[None, :]) / s[None, :]) ** 2 - np.log(s)[None, :]
    w = np.exp(lw - lw.max(axis=1, keepdims=True))
    w /= w.sum(axis=1, keepdims=True)
    mean = w @ q
    var = w @ (q * q) - mean**2
    return float(np.sqrt(np.clip(np.mean(var) / var0, 0.0, 1.0)))


def next_measurements(
    obj: Objective, samples: Array, n_best: int = 3, seed: int = 0
) -> tuple[list[Advice], str | None]:
    """Best G levels for one more point, and a note when no level helps (native ``obj``).

    Parameters
    ----------
    obj : Objective
        The fit's objective in the native coordinates.
    samples : numpy.ndarray
        Posterior samples in its coordinates, shape (draws, k).
    n_best : int, optional
        Most advice items returned.
    seed : int, optional
        Seed of the draw subsampling.

    Returns
    -------
    advice : list of Advice
        Best first; empty for Kelvin-Voigt or fewer than 50 samples.
    note : str or None
        Why no level helps, when none does.
    """
    if obj.model != "zener" or samples.shape[0] < 50:
        return [], None
    rng = np.random.default_rng(seed)
    x = samples[rng.choice(samples.shape[0], min(N_DRAWS, samples.shape[0]), replace=False)]
    ph = obj.physical(x)
    G0, V0, lam, Lam, sig = ph["G0"], ph["V0"], ph["lam"], ph["Lam"], ph["sigma"]
    sig_V = ph.get("sigma_V")
    q_wc = np.log(lam * G0)
    lam_free = "lam" in obj.names
    q_lam = np.log10(lam - 1.0) if lam_free else None
    d = obj.data
    top = float(np.quantile(G0 * np.asarray(w_inf_ratio(lam, Lam)), 0.05)) * 0.5
    lo = max(1.05 * float(np.quantile(G0, 0.975)), float(d.G.min()) / 30.0)
    hi = min(top, 10.0 * float(d.G.max()))
    out: list[Advice] = []
    if hi > lo * 1.05:
        rows = []
        Gs = np.geomspace(lo, hi, N_CANDIDATES)
        r = Gs[:, None] / G0[None, :]  # every candidate and draw in one vectorised inverse
        with np.errstate(all="ignore"):
            nu_all = np.asarray(nu_of_w(r, lam[None, :], Lam[None, :]))
            k_all = np.asarray(dlogw_dlognu(nu_all, lam[None, :], Lam[None, :]))
        for G, nu, k in zip(Gs, nu_all, k_all, strict=True):
            V = V0 * nu
            ok = np.isfinite(V) & (V > 0) & (k > 0)
            if ok.mean() < 0.95:
                continue
            Vmed = float(np.median(V[ok]))
            if Vmed > min(MAX_ADVISED_V, 10.0 * float(d.V.max())):
                continue
            m = np.log(np.where(ok, V, Vmed))
            s = np.where(ok, sig / np.maximum(k, 1e-12), 1e6)
            if sig_V is not None:  # errors in variables: the point's V scatters by sigma_V as well
                s = np.where(ok, np.sqrt(s**2 + sig_V**2), 1e6)
            sh = _expected_shrink(m, s, q_wc, rng)
            sl = _expected_shrink(m, s, q_lam, rng) if q_lam is not None else None
            rows.append((sh if sl is None else min(sh, sl), G, Vmed, sh, sl))
        for _, G, Vmed, sh, sl in sorted(rows):
            if sh > USEFUL_SHRINK and (sl is None or sl > USEFUL_SHRINK):
                break
            if all(abs(np.log10(G / a.G)) > 0.15 for a in out):
                out.append(Advice(float(G), Vmed, sh, sl))
            if len(out) == n_best:
                break
    note = None
    lam_undetermined = q_lam is not None and float(np.ptp(np.quantile(q_lam, [0.025, 0.975]))) > 2.0
    if not out:
        note = (
            "one more point at any G the model can describe narrows the 95 % intervals of w_c"
            + (" and lam" if q_lam is not None else "")
            + f" by less than {1 - USEFUL_SHRINK:.0%}"
        )
    if lam_undetermined and not any(a.lam_ci95_shrink is not None and a.lam_ci95_shrink <= USEFUL_SHRINK for a in out):
        note = ((note + "; ") if note else "") + (
            "lam = E_inf/E0 is not determined by this window and no G-V point in it would fix it: only "
            "another kind of test helps -- points near the threshold G0 (the slowest steady cracks), or a "
            "DMA value of lam (fix lam or give it a prior)"
        )
    return out, note
