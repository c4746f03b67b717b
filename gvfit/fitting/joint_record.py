"""The joint fit's record: :class:`JointResult`, saved as result.json + chain.npz (no pickle).

``result.json`` follows ``data_schemas/fit_result.schema.json``: shared parameters under
``parameters`` (V0 there is V0 at Tref when shifted), shared derived quantities under
``derived``, each group under ``groups.<name>`` with its own ``parameters`` (G0, V0, lam,
Lam at its temperature; sigma) and ``derived`` (G_c, w_c, V_jump_start, V_jump_end), the shift
under ``shift`` (kind, Tref, C1/C2/Ea or free log10 a_T, each group's log10_aT), pooled
formulations under ``pools`` and the DMA term under ``dma``. Every estimate is
{median, ci68, ci95, unit}.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gvfit._version import __version__
from gvfit.fitting.derived import UNITS as DERIVED_UNITS
from gvfit.fitting.derived import Estimate
from gvfit.fitting.joint_objective import MATERIAL, POOLED, JointObjective
from gvfit.fitting.parameters import UNITS as PARAMETER_UNITS
from gvfit.fitting.priors import Array
from gvfit.fitting.records import plain

UNITS = {**PARAMETER_UNITS, **DERIVED_UNITS, "log10_aT": "1"}
"""SI unit of every quantity of the record: the single-file fit's tables plus the free shift."""


def _versions() -> dict[str, str]:
    import emcee
    import scipy

    return {"gvfit": __version__, "numpy": np.__version__, "scipy": scipy.__version__, "emcee": emcee.__version__}


def _s(x: Array, unit: str, fixed: bool = False, note: str | None = None) -> dict[str, Any]:
    return Estimate.of(np.asarray(x, dtype=float), unit, fixed=fixed, note=note).to_json()


def group_derived(vals: dict[str, Array], L: float | None) -> dict[str, Array]:
    """G_c = lam G0, w_c = G_c/L, V_jump_start = sqrt(lam) V0, V_jump_end = sqrt(Lam) V0 per sample.

    Parameters
    ----------
    vals : dict of str to numpy.ndarray
        One group's G0 (J/m^2), V0 (m/s), lam and Lam draws.
    L : float or None
        Sample height, m; None: no w_c.

    Returns
    -------
    dict of str to numpy.ndarray
        G_c (J/m^2), V_jump_start, V_jump_end (m/s) and w_c (J/m^3) per draw.
    """
    out = {
        "G_c": vals["lam"] * vals["G0"],
        "V_jump_start": np.sqrt(vals["lam"]) * vals["V0"],
        "V_jump_end": np.sqrt(vals["Lam"]) * vals["V0"],
    }
    if L is not None:
        out["w_c"] = out["G_c"] / L
    return out


@dataclass(frozen=True)
class JointResult:
    """Everything a joint fit produced; ``record`` is the JSON document.

    Attributes
    ----------
    record : dict[str, Any]
        The JSON document of the fit (``data_schemas/fit_result.schema.json``).
    chain : Array | None
        The kept chain (steps, walkers, k); None when not kept.
    log_prob : Array | None
        ln posterior per step and walker; None when not kept.
    chain_names : tuple[str, ...]
        Parameter names along the chain's last axis.
    samples : dict[str, Array]
        Posterior draws (burn-in removed) of every parameter and group quantity, by name: ``"lam"``, ``"C1"``,
        ``"G_c[23C]"``, ``"log10_aT[80C]"`` ... (in memory only).
    """

    record: dict[str, Any]
    chain: Array | None = field(default=None, repr=False)
    log_prob: Array | None = field(default=None, repr=False)
    chain_names: tuple[str, ...] = ()
    samples: dict[str, Array] = field(default_factory=dict, repr=False)

    @property
    def status(self) -> str:
        """``final``, ``not-converged`` or ``least-squares-only``."""
        return str(self.record["status"])

    @property
    def final(self) -> bool:
        """Whether the result is final (least squares converged and the gate passed)."""
        return self.status == "final"

    def to_json(self) -> dict[str, Any]:
        """The JSON record (``data_schemas/fit_result.schema.json``)."""
        return self.record

    def save(self, out: str | Path) -> Path:
        """Write DIR/result.json (and DIR/chain.npz with the chain); return the result path.

        Parameters
        ----------
        out : str or pathlib.Path
            The result folder, created if missing.

        Returns
        -------
        pathlib.Path
            Path of the written ``result.json``.
        """
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        path = out / "result.json"
        path.write_text(json.dumps(self.record, indent=1) + "\n")
        if self.chain is not None:
            np.savez_compressed(
                out / "chain.npz",
                chain=self.chain,
                log_prob=np.asarray(self.log_prob),
                names=np.array(self.chain_names),
            )
        return path

    def summary(self) -> str:
        """A few lines for the terminal: shared estimates, each group's G_c, reasons not final."""
        r = self.record
        lines = [f"joint fit of {len(r['groups'])} groups: {r['status']}"]
        for name, est in r["parameters"].items():
            lo, hi = est["ci95"]
            lines.append(f"  {name:>8} = {est['median']:.4g} [{lo:.4g}, {hi:.4g}] {est['unit']}")
        for gname, g in r["groups"].items():
            gc = g["derived"]["G_c"]
            lines.append(f"  {gname:>8}: G_c = {gc['median']:.4g} [{gc['ci95'][0]:.4g}, {gc['ci95'][1]:.4g}] J/m^2")
        for reason in r["diagnostics"]["reasons"]:
            lines.append(f"  not final: {reason}")
        return "\n".join(lines)


def build_record(
    obj: JointObjective,
    ls: Any,
    post: Any,
    samples: Array,
    *,
    status: str,
    reasons: list[str],
    seed: int | None,
    command: str,
    created: str,
    settings: dict[str, Any],
    hash_of: Callable[..., Any],
    importance: dict[str, Any] | None = None,
) -> JointResult:
    """Summaries of the draws into the record (see the module docs for its layout).

    Parameters
    ----------
    obj : JointObjective
        The joint objective.
    ls : JointLeastSquares
        The least-squares optimum.
    post : JointPosterior or None
        The MCMC run; None: the draws come from importance sampling of the Laplace
        approximation.
    samples : numpy.ndarray
        Posterior draws in the objective's coordinates, shape (draws, k).
    status : str
        The fit's status (``"final"``, ``"not-converged"``, ...).
    reasons : list of str
        Why it is not final.
    seed : int or None
        The fit's seed.
    command : str
        The command line that made the fit.
    created : str
        ISO 8601 creation time.
    settings : dict
        The fit's options, recorded as given.
    hash_of : callable
        Makes a fresh hash object (e.g. ``hashlib.sha256``) for the data digest.
    importance : dict or None, optional
        Importance-sampling diagnostics, recorded when given.

    Returns
    -------
    JointResult
        The record with the chain and the draws.
    """
    phys = obj.physical(samples)
    gv = obj.group_values(phys)
    draws: dict[str, Array] = dict(phys)
    L_all = {g.sample_height for g in obj.groups}
    parameters: dict[str, Any] = {}
    for q in obj.share:
        if obj.has(q):
            p = obj.param(q)
            note = f"at Tref = {obj.Tref:.2f} K" if (q == "V0" and obj.shift != "none") else None
            parameters[q] = _s(phys[q], UNITS[q], fixed=p.fixed is not None, note=note)
        elif q == "V0":
            v0 = gv[obj.groups[0].name]["V0"] * 10.0 ** obj.log10_aT(phys, obj.groups[0].temperature)
            parameters[q] = _s(v0, "m/s", note="from the DMA's t_fast and mu/E0: x0/((lam - 1) t_fast)")
            draws["V0"] = v0
    derived: dict[str, Any] = {}
    if {"G0", "lam"} <= set(obj.share):
        gc = phys["lam"] * phys["G0"]
        derived["G_c"] = _s(gc, "J/m^2")
        draws["G_c"] = gc
        if len(L_all) == 1 and None not in L_all:
            derived["w_c"] = _s(gc / next(iter(L_all)), "J/m^3")  # type: ignore[operator]
        else:
            derived["w_c"] = Estimate(
                None, None, None, "J/m^3", note="the groups differ in sample height (or have none): see groups"
            ).to_json()
    groups: dict[str, Any] = {}
    for g in obj.groups:
        vals = gv[g.name]
        d = group_derived(vals, g.sample_height)
        gp = {q: _s(vals[q], UNITS[q]) for q in (*MATERIAL, "sigma")}
        gd = {k: _s(v, UNITS[k]) for k, v in d.items()}
        if "w_c" not in gd:
            gd["w_c"] = Estimate(None, None, None, "J/m^3", note="sample height L not given").to_json()
        temp = None if g.temperature is None else {"value": g.temperature, "unit": "K"}
        entry: dict[str, Any] = {
            "file": g.file,
            "sha256": g.sha256,
            "n_points": g.n,
            "temperature": temp,
            "pool": g.pool,
            "parameters": gp,
            "derived": gd,
        }
        if obj.shift != "none":
            la = obj.log10_aT(phys, g.temperature)
            entry["log10_aT"] = _s(la, "1")
            draws[f"log10_aT[{g.name}]"] = la
        groups[g.name] = entry
        for k, v in {**d, **{q: vals[q] for q in MATERIAL}}.items():
            draws[f"{k}[{g.name}]"] = v
    record: dict[str, Any] = {
        "schema_version": "1",
        "model": "zener",
        "noise": {
            "name": "lognormal",
            "scatter": "one sigma per group",
            "uses_file_uncertainties": bool(any(np.any(g.u_lnG > 0) for g in obj.groups)),
        },
        "status": status,
        "interval_method": "mcmc" if post is not None else "laplace-importance",
        "parameters": parameters,
        "derived": derived,
        "groups": groups,
    }
    if obj.shift != "none":
        sh: dict[str, Any] = {
            "kind": obj.shift,
            "Tref": {"value": obj.Tref, "unit": "K"},
            "definition": {
                "wlf": "log10 a_T = -C1 (T - Tref)/(C2 + T - Tref)",
                "arrhenius": "log10 a_T = Ea/(R ln 10) (1/T - 1/Tref)",
                "free": "one log10 a_T per temperature, 0 at Tref",
            }[obj.shift],
            "parameters": {},
        }
        for p in obj.parameters:
            if p.quantity in ("C1", "C2", "Ea", "log10_aT"):
                sh["parameters"][p.name] = _s(phys[p.name], p.unit, fixed=p.fixed is not None)
        record["shift"] = sh
    if obj.pooled:
        pools: dict[str, Any] = {}
        rng = np.random.default_rng(0 if seed is None else seed + 1)
        for u, members in obj.pools.items():
            if len(members) < 2:
                continue
            lam = phys["lam"] if "lam" in obj.share else phys[f"lam[{u}]"]
            G0 = phys["G0"] if "G0" in obj.share else phys[f"G0[{u}]"]
            gc = lam * G0
            tau = {k: phys[f"tau_{k}[{u}]"] for k in POOLED}
            new = gc * np.exp(tau["Gc"] * rng.standard_normal(gc.shape))
            pools[u] = {
                "specimens": [m.name for m in members],
                "parameters": {f"tau_{k}": _s(tau[k], "1") for k in POOLED},
                "derived": {
                    "G_c": _s(gc, "J/m^2", note="the formulation's typical (median) specimen"),
                    "G_c_new_specimen": _s(new, "J/m^2", note="a new specimen: posterior and specimen spread"),
                },
            }
            draws[f"G_c[{u}]"] = gc
            draws[f"G_c_new[{u}]"] = new
        record["pools"] = pools
    if obj.dma is not None:
        lam, tf = phys["lam"], phys["t_fast"]
        dd: dict[str, Any] = {
            "t_slow": _s(lam * tf, "s"),
            "t0": _s((lam - 1.0) * tf, "s"),
            "E_inf": _s(lam * phys["E0_dma"], "Pa"),
        }
        if "V0" in draws or "V0" in phys:
            v0 = draws["V0"] if "V0" in draws else phys["V0"]
            x0 = v0 * (lam - 1.0) * tf
            dd["x0"] = _s(x0, "m", note="V0 t0 = l sqrt((1 - 1/Lam) mu/(2 E0))")
            if "Lam" in obj.share and len(L_all) == 1 and None not in L_all and obj.mu_over_E0 is None:
                L = float(next(iter(L_all)))  # type: ignore[arg-type]
                Lam = phys["Lam"]
                dd["mu_over_E0"] = _s(
                    2.0 * (x0 * Lam / L) ** 2 / (1.0 - 1.0 / Lam),
                    "1",
                    note="implied by x0 and l = L/Lam; the paper expects O(1) (mu ~ E0)",
                )
        record["dma"] = {
            "file": obj.dma.file,
            "n_points": obj.dma.n,
            "parameters": {
                n: _s(phys[n], obj.param(n).unit, fixed=obj.param(n).fixed is not None)
                for n in ("E0_dma", "t_fast", "sigma_dma")
            },
            "derived": dd,
            "shared": "lam (= E_inf/E0 = t_slow/t_fast) and the shift a_T (t_fast(T) = t_fast(Tref) a_T)",
        }
    gate = {"passed": False, "tau": None, "ess": None, "acceptance": None, "rhat": None}
    if post is not None:
        gt = post.gate
        gate = {
            "passed": gt.passed,
            "tau": gt.tau,
            "ess": gt.ess,
            "acceptance": gt.acceptance,
            "rhat": gt.rhat,
            "n_steps": gt.n_steps,
            "discard": gt.discard,
            "n_walkers": gt.n_walkers,
            "seconds": post.seconds,
        }
    record["diagnostics"] = {
        "converged": status != "not-converged",
        "reasons": reasons,
        "gate": gate,
        "least_squares": {
            "success": ls.success,
            "message": ls.message,
            "cost": ls.cost,
            "n_starts": ls.n_starts,
            "n_reached_optimum": ls.n_reached,
            "at_bound": list(ls.at_bound),
            "optimum": dict(zip(obj.names, ls.theta.tolist(), strict=True)),
            "coordinates": [f"{p.transform}({p.name})" for p in obj.free],
        },
    }
    if importance is not None:
        record["diagnostics"]["importance"] = importance
    h = hash_of()
    for g in obj.groups:
        h.update(g.sha256.encode())
    record["data"] = {
        "file": "; ".join(g.file for g in obj.groups),
        "sha256": h.hexdigest(),
        "n_points": int(sum(g.n for g in obj.groups)),
        "rows_excluded": [],
        "formulation": None,
        "n_groups": len(obj.groups),
        "synthetic": bool(all(g.synthetic for g in obj.groups)),
    }
    record["settings"] = settings
    record["versions"] = _versions()
    record["seed"] = seed
    record["command"] = command
    record["created"] = created
    return JointResult(
        record=plain(record),
        chain=None if post is None else post.chain,
        log_prob=None if post is None else post.log_prob,
        chain_names=obj.names,
        samples=draws,
    )
