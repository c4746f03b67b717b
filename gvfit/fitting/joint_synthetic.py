"""Seeded SYNTHETIC temperature series, replicate sets and DMA sweeps with known truth.

For tests, the calibration study and ``scripts/make_series_data.py``. Nothing here is
measured data; every record says ``synthetic: True``.

A temperature series mimics fixed-grip tests in a fixed lab window of crack velocities
(default 1e-7 .. 1 m/s): at temperature T the curve is G0 w_ratio(V a_T / V0ref; lam, Lam)
(WLF a_T); the lab sets G levels whose steady velocity falls inside the window, the velocity
follows from the exact inverse and log-normal scatter sigma is added to G.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from gvfit.fitting.priors import Array
from gvfit.model import nu_of_w, w_inf_ratio, w_ratio
from gvfit.model.shift import log10_shift_wlf, zener_storage_loss

KELVIN = 273.15


@dataclass(frozen=True)
class SeriesTruth:
    """The parameters a synthetic series is drawn from (SI units; V0 at Tref).

    G0 = 1 J/m^2 and lam = 1000 put G_c at 1 kJ/m^2 (an unfilled SBR's order) and keep the
    fast branch, up to G_inf = 5.8e5 J/m^2, inside the loaders' plausible range of G.

    Attributes
    ----------
    G0 : float
        Threshold fracture energy, J/m^2.
    V0 : float
        Reference velocity at Tref, m/s.
    lam : float
        E_inf/E0, dimensionless.
    Lam : float
        L/l, dimensionless.
    sigma : float
        Log-normal scatter of G (sd of ln G).
    sample_height : float
        Unstrained sample height L, m.
    mu_over_E0 : float
        mu/E0, dimensionless.
    Tref : float
        Reference temperature of the shift, K.
    C1 : float
        WLF constant C1, dimensionless.
    C2 : float
        WLF constant C2, K.
    temperatures : tuple[float, ...]
        Temperatures of the series' groups, K.
    """

    G0: float = 1.0
    V0: float = 10**-3.5
    lam: float = 1000.0
    Lam: float = 1e7
    sigma: float = 0.08
    sample_height: float = 0.1
    mu_over_E0: float = 1.0
    Tref: float = KELVIN + 23.0
    C1: float = 8.86
    C2: float = 101.6
    temperatures: tuple[float, ...] = tuple(KELVIN + t for t in (80.0, 40.0, 23.0, 0.0, -20.0))

    @property
    def G_c(self) -> float:
        """True transition energy lam G0, J/m^2."""
        return self.lam * self.G0

    @property
    def t_fast(self) -> float:
        """eta/E1 at Tref, s, consistent with V0 = x0/((lam - 1) t_fast) and mu/E0."""
        x0 = self.sample_height / self.Lam * np.sqrt((1 - 1 / self.Lam) * self.mu_over_E0 / 2)
        return float(x0 / ((self.lam - 1) * self.V0))

    def log10_aT(self, T: float) -> float:
        """True log10 a_T at T (K), WLF.

        Parameters
        ----------
        T : float
            Temperature, K.

        Returns
        -------
        float
            log10 a_T by WLF with the truth's C1, C2 and Tref.
        """
        return float(log10_shift_wlf(T, self.Tref, self.C1, self.C2))


@dataclass(frozen=True)
class SyntheticGroupData:
    """One synthetic G-V file (duck-types the data layer's Measurement for the fit).

    Attributes
    ----------
    V : Array
        Crack velocities, m/s.
    G : Array
        Fracture energies, J/m^2.
    sample_height : float
        Unstrained sample height L, m.
    metadata : dict[str, object]
        Metadata values by key (e.g. ``temperature`` in K).
    synthetic : bool
        Always True: the data are synthetic.
    """

    V: Array
    G: Array
    sample_height: float
    metadata: dict[str, object] = field(default_factory=dict)
    synthetic: bool = True


def series_group(
    t: SeriesTruth,
    T: float,
    rng: np.random.Generator,
    n_points: int = 16,
    window: tuple[float, float] = (1e-7, 1.0),
    V0: float | None = None,
    G0: float | None = None,
    Lam: float | None = None,
    metadata: dict[str, object] | None = None,
) -> SyntheticGroupData:
    """One file at temperature T (K): n_points G levels spread (in ln G) over the window.

    Parameters
    ----------
    t : SeriesTruth
        The truth.
    T : float
        Test temperature, K.
    rng : numpy.random.Generator
        Source of the scatter.
    n_points : int, optional
        Number of points.
    window : tuple of (float, float), optional
        Crack velocity window, m/s.
    V0 : float or None, optional
        V0 at Tref, m/s; None: the truth's.
    G0 : float or None, optional
        G0, J/m^2; None: the truth's.
    Lam : float or None, optional
        Lam, dimensionless; None: the truth's.
    metadata : dict or None, optional
        Extra metadata (besides synthetic, sample height and temperature).

    Returns
    -------
    SyntheticGroupData
        V (m/s), G (J/m^2) and metadata, labelled synthetic.
    """
    V0_T = (V0 if V0 is not None else t.V0) / 10.0 ** t.log10_aT(T)
    G0_ = G0 if G0 is not None else t.G0
    Lam_ = Lam if Lam is not None else t.Lam
    top = float(w_inf_ratio(t.lam, Lam_))
    lo = float(w_ratio(window[0] / V0_T, t.lam, Lam_))
    hi = min(float(w_ratio(window[1] / V0_T, t.lam, Lam_)), 0.97 * top)
    lo = max(lo, 1.0 + 1e-4)
    r = np.exp(np.linspace(np.log(lo), np.log(hi), n_points + 2)[1:-1])
    V = V0_T * np.asarray(nu_of_w(r, t.lam, Lam_))
    G = G0_ * r * np.exp(t.sigma * rng.standard_normal(r.size))
    meta = {"synthetic": True, "sample_height": t.sample_height, "temperature": T, **(metadata or {})}
    return SyntheticGroupData(V=V, G=G, sample_height=t.sample_height, metadata=meta)


def temperature_series(
    t: SeriesTruth | None = None, seed: int = 0, n_points: int = 16, window: tuple[float, float] = (1e-7, 1.0)
) -> list[SyntheticGroupData]:
    """A SYNTHETIC temperature series: one file per temperature of ``t``.

    Parameters
    ----------
    t : SeriesTruth or None, optional
        The truth; None: the defaults.
    seed : int, optional
        Seed of the scatter.
    n_points : int, optional
        Points per file.
    window : tuple of (float, float), optional
        Crack velocity window, m/s.

    Returns
    -------
    list of SyntheticGroupData
        One per temperature of ``t``.
    """
    t = t or SeriesTruth()
    rng = np.random.default_rng(seed)
    return [series_group(t, T, rng, n_points, window) for T in t.temperatures]


def replicate_set(
    t: SeriesTruth | None = None,
    n_specimens: int = 4,
    tau: float = 0.1,
    seed: int = 0,
    n_points: int = 16,
    formulation: str = "A",
) -> tuple[list[SyntheticGroupData], list[dict[str, float]]]:
    """Specimens of one formulation at Tref whose ln G_c, ln V1, ln V2 scatter by ``tau``.

    Returns the data and each specimen's true G0, V0, Lam (lam is the formulation's).

    Parameters
    ----------
    t : SeriesTruth or None, optional
        The formulation's truth; None: the defaults.
    n_specimens : int, optional
        Number of specimens.
    tau : float, optional
        Standard deviation of the specimens' offsets of ln G_c, ln V1, ln V2.
    seed : int, optional
        Seed of the offsets and the scatter.
    n_points : int, optional
        Points per specimen.
    formulation : str, optional
        The formulation's name, in each specimen's metadata.

    Returns
    -------
    data : list of SyntheticGroupData
        One per specimen.
    truths : list of dict of str to float
        Each specimen's true G0 (J/m^2), V0 (m/s) and Lam.
    """
    t = t or SeriesTruth()
    rng = np.random.default_rng(seed)
    out, truths = [], []
    for s in range(n_specimens):
        dG, d1, d2 = tau * rng.standard_normal(3)
        G0, V0, Lam = t.G0 * np.exp(dG), t.V0 * np.exp(d1), t.Lam * np.exp(2 * (d2 - d1))
        out.append(
            series_group(
                t,
                t.Tref,
                rng,
                n_points,
                V0=V0,
                G0=G0,
                Lam=Lam,
                metadata={"formulation": formulation, "specimen": f"{formulation}-{s + 1}"},
            )
        )
        truths.append({"G0": G0, "V0": V0, "Lam": Lam, "G_c": t.lam * G0})
    return out, truths


@dataclass(frozen=True)
class SyntheticDMA:
    """A SYNTHETIC DMA sweep (duck-types :class:`gvfit.data.dma.DMASweep` for the fit).

    Attributes
    ----------
    omega : Array
        Angular frequency, rad/s.
    temperature : Array
        Temperature of each point, K.
    ln_storage : Array
        ln E' (E' in Pa).
    ln_loss : Array
        ln E'' (E'' in Pa).
    u_ln_storage : Array
        sd of ln E' (u(E')/E').
    u_ln_loss : Array
        sd of ln E'' (u(E'')/E'').
    file : str
        Label standing in for a file name.
    sha256 : str
        Empty: there is no file to hash.
    synthetic : bool
        Always True: the sweep is synthetic.
    """

    omega: Array
    temperature: Array
    ln_storage: Array
    ln_loss: Array
    u_ln_storage: Array
    u_ln_loss: Array
    file: str = "<synthetic DMA>"
    sha256: str = ""
    synthetic: bool = True

    @property
    def n(self) -> int:
        """Number of points."""
        return int(self.omega.size)


def dma_sweep(
    t: SeriesTruth | None = None,
    E0: float = 1e6,
    t_fast: float | None = None,
    sigma: float = 0.03,
    temperatures: tuple[float, ...] | None = None,
    seed: int = 0,
    frequencies: Array | None = None,
) -> SyntheticDMA:
    """E', E'' of the Zener element (lam of ``t``, t_fast at Tref shifted by a_T) with scatter.

    ``t_fast`` defaults to the truth's (:attr:`SeriesTruth.t_fast`, so that mu/E0 is that of
    the truth); temperatures default to the coldest three of the series, where the glass
    transition falls into a 0.01 .. 100 Hz sweep.

    Parameters
    ----------
    t : SeriesTruth or None, optional
        The truth (lam, shift); None: the defaults.
    E0 : float, optional
        Rubbery modulus, Pa.
    t_fast : float or None, optional
        t_fast at Tref, s; None: the truth's.
    sigma : float, optional
        Scatter of ln E' and ln E''.
    temperatures : tuple of float or None, optional
        Sweep temperatures, K; None: the coldest three of the series.
    seed : int, optional
        Seed of the scatter.
    frequencies : array_like or None, optional
        Frequencies, Hz; None: 13 log-spaced from 0.01 to 100 Hz.

    Returns
    -------
    SyntheticDMA
        The sweep, labelled synthetic.
    """
    t = t or SeriesTruth()
    t_fast = t.t_fast if t_fast is None else t_fast
    rng = np.random.default_rng(seed)
    f = np.geomspace(0.01, 100.0, 13) if frequencies is None else np.asarray(frequencies, float)
    temps = temperatures or tuple(sorted(t.temperatures)[:3])
    om = np.tile(2 * np.pi * f, len(temps))
    T = np.repeat(np.asarray(temps, float), f.size)
    tf = t_fast * 10.0 ** np.array([t.log10_aT(x) for x in T])
    Es, El = zener_storage_loss(om, E0, t.lam, tf)
    z = sigma * rng.standard_normal((2, om.size))
    zeros = np.zeros(om.size)
    return SyntheticDMA(
        omega=om,
        temperature=T,
        ln_storage=np.log(Es) + z[0],
        ln_loss=np.log(El) + z[1],
        u_ln_storage=zeros,
        u_ln_loss=zeros,
    )
