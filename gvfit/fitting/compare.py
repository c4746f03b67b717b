r"""``gvfit.compare(results)``: formulations ranked by G_c, P(G_c,A > G_c,B), the scaling.

* **P(G_c,A > G_c,B)**: the posteriors of different formulations are independent (separate
  specimens, separate fits), so P = (1/(n m)) Σ_i #{j : b_j < a_i} over *all* pairs of
  draws (ties count 1/2), computed exactly by sorting (:func:`prob_greater`).
* **Ranking**: by posterior median of G_c, with P(rank 1) from independent draws.
* **Scaling** G_c ∝ x^b against a structural variable from the records' metadata (e.g.
  ⟨M⟩), given values, or the fitted l = L/Λ (paired with G_c draw by draw); see
  :mod:`gvfit.fitting.scaling`. A fit whose record does not determine l (the scaling limit
  lam, Lam -> inf: its ``derived["l"]`` is null with a note) is left out of the scaling
  against l, and ``notes`` says so with the record's reason.

Fits without a chain (``mcmc=False``) enter through a log-normal matched to their reported
68 % interval; the comparison says so in ``notes``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from gvfit.fitting.derived import Estimate
from gvfit.fitting.draws import draws_for, undetermined_note
from gvfit.fitting.errors import FitError
from gvfit.fitting.priors import Array
from gvfit.fitting.scaling import ScalingFit, scaling_fit

if TYPE_CHECKING:
    from gvfit.fitting.result import FitResult

RANK_DRAWS = 20000
STRUCTURAL_DEFAULT = "crosslink_molar_mass"
"""The metadata key of the default structural variable x of the scaling: the cross-link molar
mass ⟨M⟩ (kg/mol)."""


def prob_greater(a: Array, b: Array) -> float:
    """P(A > B) for independent A, B given by draws a, b (all pairs; ties count 1/2).

    Parameters
    ----------
    a : array_like
        Draws of A (any shape; flattened).
    b : array_like
        Draws of B, in the same unit as ``a``.

    Returns
    -------
    float
        The fraction of all pairs (a_i, b_j) with a_i > b_j, ties counted 1/2.

    Raises
    ------
    FitError
        If either has no draws.
    """
    a, b = np.asarray(a, float).ravel(), np.sort(np.asarray(b, float).ravel())
    if a.size == 0 or b.size == 0:
        raise FitError("prob_greater needs draws of both quantities", value=(a.size, b.size))
    below = np.searchsorted(b, a, side="left")
    equal = np.searchsorted(b, a, side="right") - below
    return float((below.sum() + 0.5 * equal.sum()) / (a.size * b.size))


@dataclass(frozen=True)
class Ranked:
    """One formulation in the ranking.

    Attributes
    ----------
    name : str
        The formulation's name.
    G_c : Estimate
        Its transition fracture energy G_c = lam G0, J/m^2.
    p_best : float
        P(this formulation has the highest G_c).
    """

    name: str
    G_c: Estimate
    p_best: float


def joint_draws(draws: Mapping[str, Array], n: int = RANK_DRAWS, seed: int = 0) -> dict[str, Array]:
    """Draw ``n`` independent values per formulation (with replacement), aligned by index.

    Parameters
    ----------
    draws : mapping of str to array_like
        Draws of one quantity (e.g. G_c, J/m^2) per formulation; lengths may differ.
    n : int, optional
        Number of joint draws.
    seed : int, optional
        Seed of the resampling.

    Returns
    -------
    dict of str to numpy.ndarray
        ``n`` resampled draws per formulation; index i across formulations is one joint draw
        of independent quantities.
    """
    rng = np.random.default_rng(seed)
    return {k: np.asarray(v, float)[rng.integers(0, len(v), n)] for k, v in draws.items()}


def ranking(draws: Mapping[str, Array], seed: int = 0) -> list[Ranked]:
    """Formulations ordered by median G_c (highest first), with P(rank 1).

    Parameters
    ----------
    draws : mapping of str to array_like
        G_c draws (J/m^2) per formulation.
    seed : int, optional
        Seed of the joint resampling that gives P(rank 1).

    Returns
    -------
    list of Ranked
        Highest median G_c first; empty without formulations.
    """
    if not draws:
        return []
    J = joint_draws(draws, seed=seed)
    names = list(J)
    M = np.column_stack([J[k] for k in names])
    best = np.bincount(np.argmax(M, axis=1), minlength=len(names)) / M.shape[0]
    out = [Ranked(k, Estimate.of(draws[k], "J/m^2"), float(best[i])) for i, k in enumerate(names)]
    return sorted(out, key=lambda r: -(r.G_c.median or 0.0))


def pairwise(draws: Mapping[str, Array]) -> dict[tuple[str, str], float]:
    """P(G_c,A > G_c,B) for every ordered pair A != B.

    Parameters
    ----------
    draws : mapping of str to array_like
        G_c draws (J/m^2) per formulation.

    Returns
    -------
    dict of (str, str) to float
        P(G_c,A > G_c,B) by (A, B).
    """
    return {(a, b): prob_greater(draws[a], draws[b]) for a in draws for b in draws if a != b}


@dataclass(frozen=True)
class Comparison:
    """Formulations compared by G_c: ranking, pairwise probabilities, scaling with x.

    Attributes
    ----------
    names : tuple[str, ...]
        The formulations compared, in input order.
    status : dict[str, str]
        Each fit's status ("final" when its gate passed), by formulation.
    ranking : tuple[Ranked, ...]
        Formulations ordered by median G_c, largest first.
    pairwise : dict[tuple[str, str], float]
        P(G_c of the first > G_c of the second) for each ordered pair of names.
    scaling : ScalingFit | None
        Fit of G_c against the formulations' composition variable x; None without one.
    notes : tuple[str, ...]
        Caveats for the reader (unconverged fits, approximate draws, ...).
    draws_source : dict[str, str]
        Where each formulation's draws came from ("mcmc" or "laplace-lognormal"), by name.
    """

    names: tuple[str, ...]
    status: dict[str, str]
    ranking: tuple[Ranked, ...]
    pairwise: dict[tuple[str, str], float]
    scaling: ScalingFit | None
    notes: tuple[str, ...] = ()
    draws_source: dict[str, str] = field(default_factory=dict)

    @property
    def final(self) -> bool:
        """True when every compared fit is final."""
        return all(s == "final" for s in self.status.values())

    def prob_greater(self, a: str, b: str) -> float:
        """P(G_c,a > G_c,b).

        Parameters
        ----------
        a, b : str
            Names of two compared formulations (see ``names``).

        Returns
        -------
        float
            The posterior probability that a's G_c exceeds b's.

        Raises
        ------
        FitError
            When the pair was not compared; the message lists the formulations.
        """
        try:
            return self.pairwise[(a, b)]
        except KeyError:
            raise FitError(
                f"no comparison of {a!r} with {b!r}; formulations: {list(self.names)}", value=(a, b)
            ) from None

    def to_frame(self) -> Any:
        """The ranking as a pandas DataFrame (index: formulation, best first).

        Column ``notes`` holds the notes about each formulation (e.g. left out of the scaling);
        ``attrs["notes"]`` all of them and ``attrs["scaling"]`` the scaling statement.
        """
        import pandas as pd  # type: ignore[import-untyped]

        rows = []
        for i, r in enumerate(self.ranking, 1):
            s = r.G_c
            lo, hi = s.ci95 if s.ci95 is not None else (np.nan, np.nan)
            rows.append(
                {
                    "rank": i,
                    "G_c_median": s.median,
                    "G_c_ci95_low": lo,
                    "G_c_ci95_high": hi,
                    "unit": s.unit,
                    "P_highest": r.p_best,
                    "status": self.status[r.name],
                    "draws": self.draws_source.get(r.name, "mcmc"),
                    "notes": "; ".join(n for n in self.notes if n.startswith(f"{r.name}: ")),
                }
            )
        frame = pd.DataFrame(rows, index=pd.Index([r.name for r in self.ranking], name="formulation"))
        if self.scaling is not None:
            frame.attrs["scaling"] = self.scaling.statement
        frame.attrs["notes"] = list(self.notes)
        return frame

    def pairwise_frame(self) -> Any:
        """P(G_c,row > G_c,column) as a square DataFrame (NaN on the diagonal)."""
        import pandas as pd  # type: ignore[import-untyped]

        names = [r.name for r in self.ranking]
        return pd.DataFrame(
            [[np.nan if a == b else self.pairwise[(a, b)] for b in names] for a in names],
            index=pd.Index(names, name="row"),
            columns=names,
        )

    def to_json(self) -> dict[str, Any]:
        """JSON-ready record (what ``compare.json`` holds besides the per-fit rows)."""
        from gvfit.fitting.records import plain

        return plain(
            {
                "ranking": [{"name": r.name, "G_c": r.G_c.to_json(), "p_best": r.p_best} for r in self.ranking],
                "pairwise": [{"A": a, "B": b, "P_A_greater": p} for (a, b), p in self.pairwise.items()],
                "scaling": None if self.scaling is None else _scaling_json(self.scaling),
                "notes": list(self.notes),
            }
        )

    def __repr__(self) -> str:
        lines = [f"<Comparison of {len(self.names)} formulations" + ("" if self.final else " (NOT ALL FINAL)") + ">"]
        for i, r in enumerate(self.ranking, 1):
            s = r.G_c
            ci = f" [{s.ci95[0]:.3g}, {s.ci95[1]:.3g}]" if s.ci95 else ""
            lines.append(
                f"  {i}. {r.name}: G_c {s.median:.4g} J/m^2{ci}  P(highest) {r.p_best:.3f}"
                + ("" if self.status[r.name] == "final" else f"  ({self.status[r.name]})")
            )
        if self.scaling is not None:
            lines.append(f"  {self.scaling.statement}")
        lines += [f"  note: {n}" for n in self.notes]
        return "\n".join(lines)


def _scaling_json(s: ScalingFit) -> dict[str, Any]:
    return {
        "variable": s.variable,
        "unit": s.unit,
        "exponent": s.exponent.to_json(),
        "prefactor_at_median_x": s.prefactor_at_median_x.to_json(),
        "chi2": s.chi2,
        "dof": s.dof,
        "p_value": s.p_value,
        "inflated": s.inflated,
        "x": s.x,
        "expected": s.expected,
        "assumption": s.assumption,
        "statement": s.statement,
    }


def _as_named(results: Mapping[str, FitResult] | Sequence[FitResult]) -> dict[str, FitResult]:
    if isinstance(results, Mapping):
        return dict(results)
    out: dict[str, FitResult] = {}
    for i, r in enumerate(results):
        from pathlib import Path

        f = r.data.file
        name = r.data.formulation or (Path(f).stem if f and f != "<in-memory>" else f"fit {i + 1}")
        if name in out:
            name = f"{name} ({i + 1})"
        out[name] = r
    return out


def _structural(
    res: dict[str, FitResult], structural: str | Mapping[str, Any], unit: str | None = None
) -> dict[str, float] | None:
    if isinstance(structural, Mapping):
        from gvfit.data.quantity import to_si

        unknown = sorted(set(structural) - set(res))
        if unknown:
            raise FitError(
                f"structural values given for {unknown}, which are not compared ({list(res)})", value=unknown
            )
        return {k: to_si(v, unit or "kg/mol", f"structural value of {k}") for k, v in structural.items()}
    out = {}
    for k, r in res.items():
        entry = (r.data.metadata or {}).get(structural)
        if entry is None:
            return None
        try:
            out[k] = float(entry["value"])
        except (TypeError, ValueError):
            raise FitError(
                f"{k}: metadata {structural!r} = {entry['value']!r} is not a number, so it "
                "cannot be the structural variable of the scaling",
                value=entry["value"],
            ) from None
    return out


def compare(
    results: Mapping[str, FitResult] | Sequence[FitResult],
    *,
    structural: str | Mapping[str, Any] = STRUCTURAL_DEFAULT,
    structural_label: str | None = None,
    structural_unit: str | None = None,
    expected_exponent: float | None = None,
    assumption: str | None = None,
    seed: int = 0,
) -> Comparison:
    """Compare fitted formulations by G_c.

    Parameters
    ----------
    results : mapping of name to FitResult, or sequence of FitResult
        E.g. what ``gvfit.fit(measurement_set)`` returns. Unnamed results are named by their
        formulation, else their file's stem.
    structural : str or mapping
        The structural variable x of the scaling G_c ∝ x^b: a metadata key every record has
        (default the cross-link molar mass ⟨M⟩, in kg/mol), or ``{name: value}``. When not
        every fit has it, x is the fitted l = L/Λ (paired draw by draw with G_c).
    structural_label : str, optional
        Name of x in the scaling statement and plot (default ⟨M⟩ for the cross-link molar
        mass, else the metadata key).
    structural_unit : str, optional
        Unit of x: the unit of ``{name: value}`` values (default kg/mol) and the unit shown
        (default the metadata entry's unit).
    expected_exponent, assumption : optional
        The exponent a stated assumption predicts against ⟨M⟩ (e.g. 0.5 with
        ``assumption="l ∝ ⟨M⟩^½ (Gaussian strands)"``); against the fitted l the paper's
        G_c ∝ l (b = 1) is used. None: b is reported without a verdict.
    seed : int
        Seed of the resampling.

    Returns
    -------
    Comparison

    Raises
    ------
    FitError
        Without results, or when no result has G_c draws.
    """
    res = _as_named(results)
    if len(res) < 1:
        raise FitError("compare needs at least one fit result")
    notes: list[str] = []
    G_c: dict[str, Array] = {}
    l_paired: dict[str, Array] = {}
    l_left_out: list[str] = []
    source: dict[str, str] = {}
    for k, r in res.items():
        d = draws_for(r, seed=seed)
        source[k] = d.source
        g = d.get("G_c")
        if g is None or not np.all(np.isfinite(g)):
            notes.append(f"{k}: no G_c (model {r.model}): left out of the ranking")
            continue
        G_c[k] = g
        if d.source != "mcmc":
            notes.append(
                f"{k}: no posterior chain (status {r.status}); its G_c enters as a log-normal "
                "matched to the reported 68 % interval"
            )
        why = undetermined_note(r, "l")
        lv = d.get("l")
        if why is not None:
            l_left_out.append(f"{k}: left out of the scaling against l, which its record does not determine ({why})")
        elif d.source == "mcmc" and lv is not None and np.all(np.isfinite(lv)) and lv.size == g.size:
            l_paired[k] = lv
    if not G_c:
        raise FitError("no fit has G_c draws to compare: " + "; ".join(notes))
    scal: ScalingFit | None = None
    xs = _structural({k: res[k] for k in G_c}, structural, structural_unit)
    if xs is not None and len(xs) >= 2 and set(xs) >= set(G_c):
        label = structural_label or (
            "⟨M⟩" if structural == STRUCTURAL_DEFAULT else str(structural) if isinstance(structural, str) else "x"
        )
        unit = structural_unit or _unit_of(res, structural)
        scal = scaling_fit(G_c, xs, label, unit, expected=expected_exponent, assumption=assumption)
    elif len(l_paired) >= 2:
        notes.extend(l_left_out)
        if len(l_paired) < len(G_c):
            notes.append(f"scaling against l uses {sorted(l_paired)} only (the others have no chain or no l)")
        scal = scaling_fit(
            {k: G_c[k] for k in l_paired},
            l_paired,
            "l",
            "m",
            expected=1.0,
            assumption="the paper's G_c = w_c L ∝ l (l = L/Λ fitted; at fixed E∞, ε_c and L)",
        )
    elif l_left_out:
        notes.extend(l_left_out)
        notes.append(f"no scaling against l: fewer than 2 fits determine l ({sorted(l_paired)})")
    return Comparison(
        names=tuple(res),
        status={k: r.status for k, r in res.items()},
        ranking=tuple(ranking(G_c, seed=seed)),
        pairwise=pairwise(G_c),
        scaling=scal,
        notes=tuple(notes),
        draws_source=source,
    )


def _unit_of(res: dict[str, FitResult], structural: str | Mapping[str, Any]) -> str:
    if not isinstance(structural, str):
        return "kg/mol"
    for r in res.values():
        entry = (r.data.metadata or {}).get(structural)
        if entry is not None and entry.get("unit"):
            return str(entry["unit"])
    return "1"
