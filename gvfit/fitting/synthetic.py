"""Seeded synthetic G-V datasets with known truth, for tests and benchmarks (SYNTHETIC).

Mimics a fixed-grip experiment: the lab sets the applied energy (strain), i.e. G, and
measures the steady crack velocity V. Points are therefore placed at chosen G levels,
V = V0 nu(G/G0) is computed from the exact inverse, and multiplicative log-normal scatter
is added to G at that V (the default noise model of :mod:`gvfit.fitting.likelihood`).
Nothing here is measured data; every record says ``synthetic: True``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from gvfit.fitting.priors import Array
from gvfit.model import nu_of_w, w_inf_ratio, w_ratio


@dataclass(frozen=True)
class SyntheticTruth:
    """The parameters a synthetic dataset was drawn from (SI units).

    Attributes
    ----------
    G0 : float
        Threshold fracture energy, J/m^2.
    V0 : float
        Reference velocity, m/s.
    lam : float
        E_inf/E0, dimensionless.
    Lam : float
        L/l, dimensionless.
    sigma : float
        Log-normal scatter of G (sd of ln G).
    sample_height : float
        Unstrained sample height L, m.
    """

    G0: float = 50.0
    V0: float = 1e-5
    lam: float = 100.0
    Lam: float = 1e6
    sigma: float = 0.05
    sample_height: float = 0.01

    @property
    def G_c(self) -> float:
        """Transition energy G_c = lam * G0 (J/m^2)."""
        return self.lam * self.G0

    @property
    def w_c(self) -> float:
        """Transition energy density w_c = G_c / L (J/m^3), L the sample height."""
        return self.G_c / self.sample_height


@dataclass(frozen=True)
class SyntheticMeasurement:
    """A labelled synthetic measurement (duck-types the data layer's Measurement).

    Attributes
    ----------
    V : Array
        Crack velocities, m/s.
    G : Array
        Fracture energies, J/m^2.
    sample_height : float
        Unstrained sample height L, m.
    truth : SyntheticTruth
        The parameters the data were drawn from.
    seed : int
        Seed of the random generator that drew the scatter.
    synthetic : bool
        Always True: the data are synthetic.
    metadata : dict[str, object]
        Metadata values by key (``synthetic``, ``sample_height``, ...).
    """

    V: Array
    G: Array
    sample_height: float
    truth: SyntheticTruth
    seed: int
    synthetic: bool = True
    metadata: dict[str, object] = field(default_factory=dict)


def synthetic_measurement(
    truth: SyntheticTruth | None = None,
    n_points: int = 30,
    seed: int = 0,
    branches: tuple[str, ...] = ("slow", "fast"),
    outliers: int = 0,
) -> SyntheticMeasurement:
    """Draw a synthetic measurement.

    ``branches`` picks where the G levels lie: "slow" spreads them over (1.05, 0.8 lam) G0
    (the slow branch up to just below G_c), "fast" over (1.3 lam, 0.95 G_inf/G0) G0 (above
    the jump), both capped at 0.95 G_inf/G0 (no steady crack above G_inf), "plateau" over
    (0.9, 1.1) lam G0 (all on one plateau). Points are split evenly between the chosen
    branches. ``outliers`` multiplies that many randomly chosen
    G values by 3 (a gross error).

    Parameters
    ----------
    truth : SyntheticTruth or None, optional
        The parameters to draw from; None: the defaults of :class:`SyntheticTruth`.
    n_points : int, optional
        Number of points.
    seed : int, optional
        Seed of the G levels, the scatter and the outliers.
    branches : tuple of {"slow", "fast", "plateau"}, optional
        Where the G levels lie.
    outliers : int, optional
        Number of G values multiplied by 3.

    Returns
    -------
    SyntheticMeasurement
        V (m/s) and G (J/m^2), labelled synthetic, with the truth and the seed.
    """
    t = truth or SyntheticTruth()
    rng = np.random.default_rng(seed)
    top = float(w_inf_ratio(t.lam, t.Lam))
    ranges = {
        "slow": (1.05, min(0.8 * t.lam, 0.95 * top)),
        "fast": (1.3 * t.lam, 0.95 * top),
        "plateau": (0.9 * t.lam, 1.1 * t.lam),
    }
    counts = np.full(len(branches), n_points // len(branches))
    counts[: n_points - counts.sum()] += 1
    levels = []
    for b, c in zip(branches, counts, strict=True):
        lo, hi = ranges[b]
        levels.append(np.geomspace(lo, hi, int(c)))
    r = np.concatenate(levels)
    nu = np.asarray(nu_of_w(r, t.lam, t.Lam))
    V = t.V0 * nu
    G_true = t.G0 * np.asarray(w_ratio(nu, t.lam, t.Lam))
    G = G_true * np.exp(t.sigma * rng.standard_normal(r.size))
    if outliers:
        idx = rng.choice(r.size, size=outliers, replace=False)
        G[idx] *= 3.0
    order = np.argsort(V)
    return SyntheticMeasurement(
        V=V[order],
        G=G[order],
        sample_height=t.sample_height,
        truth=t,
        seed=seed,
        metadata={"synthetic": True, "sample_height": t.sample_height},
    )


LabScene = Literal["both", "slow-only", "no-slow", "threshold"]
LAB_SCENES: tuple[str, ...] = ("both", "slow-only", "no-slow")
"""The lab-window scenes (no point near G0); "threshold" is the control with points near G0."""


def lab_window_measurement(
    seed: int, scene: LabScene = "both", n_points: int = 30, velocity_scatter: bool = True
) -> SyntheticMeasurement:
    """A SYNTHETIC lab-window measurement: no point near the threshold G0.

    The truth is drawn from the seed: G0 = 10^U(-1, 2) J/m^2, V0 = 10^U(-8, -4) m/s,
    lam = 10^U(2, 4), Lam = lam 10^U(2.5, 5), L = 10 mm. G levels (log-spaced) lie on the slow
    branch at 0.15-0.9 G_c and/or on the fast branch at 1.1-30 G_c (capped at 0.9 G_inf), so
    no point is within 3x of G0. ``scene``: "both" (half on each branch), "slow-only",
    "no-slow" (fast branch only); "threshold" is the control that breaks the window rule: half
    the points on the slow branch from 1.05 G0 (near the threshold, where the curve is set by
    lam) to 0.9 G_c, half on the fast branch, so lam is identified and the scaling limit would
    misplace V2. Scatter: ln G gets N(0, s_G^2) with s_G = U(0.03, 0.10) and
    ln V gets N(0, s_V^2) with s_V = U(0.02, 0.10) (a lab's velocity error, which the default
    lognormal noise model absorbs into its fitted scatter). ``velocity_scatter=False`` leaves V
    on the curve and changes nothing else: the same truth, G levels and G scatter (the ln V
    draws are still made, so the random stream is the same), for a diagnostic of what the
    velocity scatter does to a fit.

    Parameters
    ----------
    seed : int
        Seed of the truth, the G levels and the scatter.
    scene : {"both", "slow-only", "no-slow", "threshold"}, optional
        Which branches the points lie on.
    n_points : int, optional
        Number of points.
    velocity_scatter : bool, optional
        False: no scatter in ln V (the record's ``sigma_lnV`` is then 0).

    Returns
    -------
    SyntheticMeasurement
        V (m/s) and G (J/m^2), labelled synthetic, with the truth and the seed.

    Raises
    ------
    ValueError
        For an unknown ``scene``.
    """
    if scene not in (*LAB_SCENES, "threshold"):
        raise ValueError(f"scene {scene!r} must be one of {[*LAB_SCENES, 'threshold']}")
    rng = np.random.default_rng(seed)
    lam = 10.0 ** rng.uniform(2.0, 4.0)
    t = SyntheticTruth(
        G0=10.0 ** rng.uniform(-1.0, 2.0),
        V0=10.0 ** rng.uniform(-8.0, -4.0),
        lam=lam,
        Lam=lam * 10.0 ** rng.uniform(2.5, 5.0),
        sigma=rng.uniform(0.03, 0.10),
    )
    s_V = rng.uniform(0.02, 0.10)
    top = float(w_inf_ratio(t.lam, t.Lam))
    slow = (0.15 * lam, 0.9 * lam)
    fast = (1.1 * lam, min(30.0 * lam, 0.9 * top))
    if scene in ("both", "threshold"):
        lo: tuple[float, float] = (1.05, slow[1]) if scene == "threshold" else slow
        r = np.concatenate(
            [np.geomspace(lo[0], lo[1], n_points // 2), np.geomspace(fast[0], fast[1], n_points - n_points // 2)]
        )
    else:
        one = slow if scene == "slow-only" else fast
        r = np.geomspace(one[0], one[1], n_points)
    nu = np.asarray(nu_of_w(r, t.lam, t.Lam))
    if not velocity_scatter:
        s_V = 0.0
    V = t.V0 * nu * np.exp(s_V * rng.standard_normal(r.size))
    G = t.G0 * r * np.exp(t.sigma * rng.standard_normal(r.size))
    order = np.argsort(V)
    return SyntheticMeasurement(
        V=V[order],
        G=G[order],
        sample_height=t.sample_height,
        truth=t,
        seed=seed,
        metadata={"synthetic": True, "sample_height": t.sample_height, "scene": scene, "sigma_lnV": s_V},
    )
