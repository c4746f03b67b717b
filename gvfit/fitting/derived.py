"""Derived quantities with credible intervals, computed sample by sample from the chain.

From the scaled parameters (G0, V0, lam, Lam), for every posterior sample:

=================  =====================================  ======  ============================
name               definition                             unit    source
=================  =====================================  ======  ============================
G_c                lam G0                                 J/m^2   main-text Eq. TransitionEnergy
w_c                G_c / L = lam w0                       J/m^3   same, needs L
w0                 G0 / L                                 J/m^3   needs L
V_jump_start       sqrt(lam) V0                           m/s     :func:`gvfit.model.scales`
V_jump_end         sqrt(Lam) V0                           m/s     same
G_inf              G0 lam^2 Lam / (sqrt(Lam) + lam - 1)^2 J/m^2   :func:`gvfit.model.w_inf_ratio`
jump_decades       log10(V_jump_end / V_jump_start')      1       ``Scales.plateau_decades``
l                  L / Lam                                m       needs L
E0, E_inf, eps_c,  through :func:`gvfit.model.physical.physical_from_scaled` when the user
eta, mu            gives one of (E0, E_inf, eps_c) and one of (mu, eta)
=================  =====================================  ======  ============================

Summaries are the median and the central 68 % / 95 % intervals of the samples (equal-tailed,
so they transform with monotone maps: the interval of w_c is that of G_c over L).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from gvfit.fitting.errors import FitError
from gvfit.fitting.priors import Array
from gvfit.model import scales, w_inf_ratio
from gvfit.model.physical import physical_from_scaled

UNITS = {
    "G_c": "J/m^2",
    "w_c": "J/m^3",
    "w0": "J/m^3",
    "V_jump_start": "m/s",
    "V_jump_end": "m/s",
    "G_inf": "J/m^2",
    "jump_decades": "1",
    "l": "m",
    "E0": "Pa",
    "E_inf": "Pa",
    "eps_c": "1",
    "eta": "Pa s",
    "mu": "Pa",
}


@dataclass(frozen=True)
class KnownPhysical:
    """What the lab knows besides G-V (SI): one of E0/E_inf/eps_c, one of mu/eta.

    Attributes
    ----------
    E0 : float | None
        Rubbery (relaxed) Young's modulus, Pa.
    E_inf : float | None
        Glassy (instantaneous) modulus, Pa.
    eps_c : float | None
        Critical strain of a short element, dimensionless.
    mu : float | None
        Effective shear modulus, Pa.
    eta : float | None
        Dashpot viscosity, Pa s.
    """

    E0: float | None = None
    E_inf: float | None = None
    eps_c: float | None = None
    mu: float | None = None
    eta: float | None = None

    def __post_init__(self) -> None:
        for name in ("E0", "E_inf", "eps_c", "mu", "eta"):
            v = getattr(self, name)
            if v is not None and not (np.isfinite(v) and v > 0):
                raise FitError(f"known {name} = {v!r} must be finite and > 0", value=v)

    def given(self) -> dict[str, float]:
        """The quantities that were given.

        Returns
        -------
        dict of str to float
            Name to value (SI: Pa, Pa s or dimensionless) of every field that is not None.
        """
        return {k: v for k, v in self.__dict__.items() if v is not None}


@dataclass(frozen=True)
class Estimate:
    """Median and equal-tailed 68 % / 95 % intervals of one quantity, with its SI unit.

    ``median`` is None (and the intervals too) when the quantity does not exist for this
    model, e.g. G_c in the Kelvin-Voigt limit; ``note`` then says why.

    Attributes
    ----------
    median : float | None
        Median of the draws, in ``unit``; None where the quantity does not exist.
    ci68 : tuple[float, float] | None
        Equal-tailed 68 % interval (16th, 84th percentile), in ``unit``.
    ci95 : tuple[float, float] | None
        Equal-tailed 95 % interval (2.5th, 97.5th percentile), in ``unit``.
    unit : str
        SI unit of the quantity ("1" when dimensionless).
    fixed : bool
        Whether the quantity was held fixed in the fit.
    note : str | None
        Why the quantity is missing (or how it was obtained); None otherwise.
    """

    median: float | None
    ci68: tuple[float, float] | None
    ci95: tuple[float, float] | None
    unit: str
    fixed: bool = False
    note: str | None = None

    @classmethod
    def of(cls, x: Array, unit: str, fixed: bool = False, note: str | None = None) -> Estimate:
        """Summarise samples of one quantity by their median and equal-tailed quantiles.

        Parameters
        ----------
        x : array_like
            Samples of the quantity, in ``unit``.
        unit : str
            SI unit of the quantity (e.g. ``"J/m^2"``).
        fixed : bool
            Whether the quantity was held fixed in the fit.
        note : str or None
            Why the quantity is missing, if it is.

        Returns
        -------
        Estimate
            Median with the 16-84 % (ci68) and 2.5-97.5 % (ci95) quantiles; all None with note
            ``"infinite"`` (or the given note) when every sample is +inf.
        """
        x = np.asarray(x, dtype=float)
        if np.all(np.isposinf(x)):
            return cls(None, None, None, unit, fixed, note or "infinite")
        q = np.quantile(x, [0.5, 0.16, 0.84, 0.025, 0.975])
        return cls(float(q[0]), (float(q[1]), float(q[2])), (float(q[3]), float(q[4])), unit, fixed, note)

    def to_json(self) -> dict[str, object]:
        """The estimate as a JSON-ready dict.

        Returns
        -------
        dict
            ``median``, ``ci68``, ``ci95`` (lists or None), ``unit``, ``fixed`` and, when set,
            ``note``.
        """
        out: dict[str, object] = {
            "median": self.median,
            "ci68": None if self.ci68 is None else list(self.ci68),
            "ci95": None if self.ci95 is None else list(self.ci95),
            "unit": self.unit,
            "fixed": self.fixed,
        }
        if self.note:
            out["note"] = self.note
        return out

    @classmethod
    def from_json(cls, d: dict[str, object]) -> Estimate:
        """Rebuild an estimate from the dict :meth:`to_json` wrote.

        Parameters
        ----------
        d : dict
            The JSON dict (``median``, ``ci68``, ``ci95``, ``unit``, optional ``fixed`` and
            ``note``).

        Returns
        -------
        Estimate
        """
        ci68, ci95 = d.get("ci68"), d.get("ci95")
        return cls(
            median=None if d.get("median") is None else float(d["median"]),  # type: ignore[arg-type]
            ci68=None if ci68 is None else (float(ci68[0]), float(ci68[1])),  # type: ignore[index]
            ci95=None if ci95 is None else (float(ci95[0]), float(ci95[1])),  # type: ignore[index]
            unit=str(d["unit"]),
            fixed=bool(d.get("fixed", False)),
            note=None if d.get("note") is None else str(d["note"]),
        )


def __getattr__(name: str) -> Any:
    if name == "Summary":  # the former name of Estimate
        import warnings

        warnings.warn(
            "gvfit.fitting.derived.Summary is deprecated: use Estimate (the same class)",
            DeprecationWarning,
            stacklevel=2,
        )
        return Estimate
    raise AttributeError(f"module 'gvfit.fitting.derived' has no attribute {name!r}")


MOLECULAR_SCALE = 1e-9
"""m: below ~1 nm (a C-C bond is 0.15 nm, a cross-link distance a few nm) a fitted cutoff l
is not a structural length; Lam = L/l is then an effective parameter of the minimal model."""


def derived_samples(
    phys: dict[str, Array], sample_height: float | None, known: KnownPhysical | None = None
) -> dict[str, Array]:
    """Derived quantities per sample (arrays like ``phys['G0']``); see the module table.

    Parameters
    ----------
    phys : dict of str to numpy.ndarray
        Physical parameter samples: G0 (J/m^2), V0 (m/s), lam and Lam (dimensionless), equal
        shapes; lam = inf everywhere for the Kelvin-Voigt model.
    sample_height : float or None
        Sample height L, m; None: the quantities that need it (w_c, w0, l, moduli) are absent.
    known : KnownPhysical or None, optional
        Physical properties the user gave (e.g. E0, Pa), from which the remaining ones (E0,
        E_inf, eps_c, eta, mu) are derived.

    Returns
    -------
    dict of str to numpy.ndarray
        G_c, G_inf (J/m^2), V_jump_end (m/s), and for the Zener model V_jump_start (m/s) and
        jump_decades; with the height w_c, w0 (J/m^3), l (m); each shaped like ``phys["G0"]``.
    """
    G0, V0, lam, Lam = phys["G0"], phys["V0"], phys["lam"], phys["Lam"]
    kv = bool(np.all(np.isinf(lam)))
    out: dict[str, Array] = {
        "G_c": lam * G0,
        "V_jump_end": np.sqrt(Lam) * V0,
        "G_inf": G0 * np.asarray(w_inf_ratio(lam, Lam)),
    }
    if not kv:
        sc = scales(lam, Lam)
        out["V_jump_start"] = np.sqrt(lam) * V0
        out["jump_decades"] = np.asarray(sc.plateau_decades)
    if sample_height is not None:
        L = sample_height
        out["w_c"] = out["G_c"] / L
        out["w0"] = G0 / L
        out["l"] = L / Lam
        if known is not None and known.given():
            g = known.given()
            if kv:
                g.pop("E_inf", None)
            p = physical_from_scaled(G0, V0, lam, Lam, L, **g)
            for name in ("E0", "E_inf", "eps_c", "eta", "mu"):
                v = getattr(p, name)
                if v is not None and name not in g and not (kv and name == "E_inf"):
                    out[name] = np.broadcast_to(np.asarray(v, dtype=float), G0.shape)
    return out


NOTES = {
    "G_c": "Kelvin-Voigt limit (lam = inf): no velocity jump, so no G_c",
    "w_c": "Kelvin-Voigt limit (lam = inf): no velocity jump, so no w_c",
}


def summarise_derived(
    samples: dict[str, Array], kelvin_voigt: bool, sample_height: float | None
) -> dict[str, Estimate]:
    """Summarise samples of the derived quantities, with notes where one does not exist.

    Parameters
    ----------
    samples : dict of str to ndarray
        Samples of each derived quantity, in the SI unit :data:`UNITS` gives it.
    kelvin_voigt : bool
        Whether the model is the Kelvin-Voigt limit (lam = inf): G_c and w_c then carry a
        note saying there is no velocity jump.
    sample_height : float or None
        Sample height L (m); when None, w_c = G_c/L (J/m^3) is reported missing with a note.

    Returns
    -------
    dict of str to Estimate
        One estimate per quantity; ``w_c`` is a missing estimate with a note when L is not
        given or in the Kelvin-Voigt limit.
    """
    out = {}
    for name, x in samples.items():
        note = NOTES.get(name) if kelvin_voigt else None
        out[name] = Estimate.of(x, UNITS[name], note=note)
    if sample_height is None:
        need = "sample height L not given: w_c = G_c/L needs it"
        out["w_c"] = Estimate(None, None, None, UNITS["w_c"], note=need)
    elif kelvin_voigt:
        out["w_c"] = Estimate(None, None, None, UNITS["w_c"], note=NOTES["w_c"])
    return out
