"""Starting points for the joint least squares, read off the data by profiled grids.

1. Per group, a grid over ln V0 (and lam, Lam where they are the group's own) with ln G0
   profiled out in closed form; the shared lam and Lam are gridded across groups, and the
   grid cost of a shared point is the sum of the groups' profiled costs. All grid points go
   through the model in one vectorised call per group and shared point.
2. The best few well-separated shared points become starts. From each group's best V0 the
   shift is read: log10 a_T,g = log10 V0(Tref) - log10 V0_g, then C1, C2 (WLF) or Ea
   (Arrhenius) by least squares on those values; pooled specimens start at their
   formulation's geometric mean with their own deviations as offsets; a DMA sweep gives E0
   (lowest E'), and t_fast from the loss peak, omega t_fast = 1/sqrt(lam), shifted to Tref.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import least_squares as _lsq

from gvfit.fitting.joint_groups import _temperature_label
from gvfit.fitting.joint_objective import POOLED, JointObjective, same_temperature
from gvfit.fitting.priors import Array
from gvfit.model import w_ratio
from gvfit.model.shift import GAS_CONSTANT, log10_shift_wlf


def _axis(obj: JointObjective, q: str, lo: float, hi: float, n: int) -> Array:
    name = q if q in obj.share else None
    p = obj.param(name) if name else None
    if p is not None and p.fixed is not None:
        return np.array([float(p.to_coord(p.fixed))])
    return np.linspace(lo, hi, n)


def _group_profile(V: Array, lnG: Array, lam: Array, Lam: Array, lV0: Array) -> tuple[Array, Array]:
    """Profiled (cost, ln G0) on the grid lam x Lam x V0 (flattened)."""
    L1, L2, L3 = np.meshgrid(lam, Lam, lV0, indexing="ij")
    la, La, v0 = L1.ravel(), L2.ravel(), 10.0 ** L3.ravel()
    lnw = np.log(w_ratio(V[None, :] / v0[:, None], la[:, None], La[:, None]))
    lnG0 = np.mean(lnG[None, :] - lnw, axis=1)
    cost = np.sum((lnG[None, :] - lnw - lnG0[:, None]) ** 2, axis=1)
    return cost.reshape(L1.shape), lnG0.reshape(L1.shape)


def _fit_shift(obj: JointObjective, T: Array, lV0: Array) -> dict[str, float]:
    """V0(Tref) and the shift parameters from per-group log10 V0 at temperatures T."""
    Tref = obj.Tref
    assert Tref is not None
    if obj.shift == "free":
        ref = np.mean([v for t, v in zip(T, lV0, strict=True) if same_temperature(t, Tref)])
        out = {"V0": 10.0**ref}
        for t, v in zip(T, lV0, strict=True):
            if not same_temperature(t, Tref):
                out[f"log10_aT[{_temperature_label(t)}]"] = float(np.clip(ref - v, -39, 39))
        return out
    fixed = {p.name: p.fixed for p in obj.parameters if p.fixed is not None}
    if obj.shift == "arrhenius":
        x = (1.0 / T - 1.0 / Tref) / (GAS_CONSTANT * np.log(10.0))
        if "Ea" in fixed:
            return {"V0": 10.0 ** float(np.mean(lV0 + fixed["Ea"] * x)), "Ea": fixed["Ea"]}
        A = np.stack([np.ones_like(x), -x], axis=1)
        c, *_ = np.linalg.lstsq(A, lV0, rcond=None)
        return {"V0": 10.0 ** c[0], "Ea": float(np.clip(c[1], 2e3, 5e6))}
    best = None
    for C1 in (fixed.get("C1", 5.0), fixed.get("C1", 17.0)):
        for C2 in (fixed.get("C2", 50.0), fixed.get("C2", 150.0)):
            c2min = max(1.5, float(np.max(Tref - T)) + 1.0)

            def res(x: Array) -> Array:
                c1 = fixed.get("C1", 10.0 ** x[1])
                c2 = fixed.get("C2", 10.0 ** x[2])
                if np.any(c2 + T - Tref <= 0):
                    return np.full(T.size, 1e3)
                return lV0 - (x[0] - log10_shift_wlf(T, Tref, c1, c2))

            x0 = np.array([float(np.mean(lV0)), np.log10(C1), np.log10(max(C2, c2min))])
            r = _lsq(res, x0, bounds=([-12, -1, np.log10(c2min)], [3, 2, 3]))
            if best is None or r.cost < best.cost:
                best = r
    assert best is not None
    return {"V0": 10.0 ** best.x[0], "C1": fixed.get("C1", 10.0 ** best.x[1]), "C2": fixed.get("C2", 10.0 ** best.x[2])}


def grid_starts(obj: JointObjective, n_best: int = 3) -> list[dict[str, float]]:
    """Physical starting values (by parameter name) from the best well-separated grid points.

    Parameters
    ----------
    obj : JointObjective
        The joint objective.
    n_best : int, optional
        Most starts returned.

    Returns
    -------
    list of dict of str to float
        Physical values (SI) by parameter name, best first.
    """
    groups = obj.groups
    lvmin = min(float(np.log10(g.V.min())) for g in groups)
    lvmax = max(float(np.log10(g.V.max())) for g in groups)
    span_G = max(float(np.ptp(g.lnG)) / np.log(10.0) for g in groups)
    lam_ax = np.linspace(-0.5, max(1.0, span_G + 1.5), 12)
    Lam_ax = np.linspace(0.5, 2.0 * (lvmax - lvmin) + 6.0, 14)
    shared_lam = _axis(obj, "lam", lam_ax[0], lam_ax[-1], lam_ax.size) if "lam" in obj.share else None
    shared_Lam = _axis(obj, "Lam", Lam_ax[0], Lam_ax[-1], Lam_ax.size) if "Lam" in obj.share else None
    lam_vals = 1.0 + 10.0 ** (shared_lam if shared_lam is not None else lam_ax)
    Lam_vals = 10.0 ** (shared_Lam if shared_Lam is not None else Lam_ax)
    profiles = []
    for g in groups:
        lV = np.linspace(np.log10(g.V.min()) - 3.0, np.log10(g.V.max()) + 0.5, 22)
        cost, lnG0 = _group_profile(g.V, g.lnG, lam_vals, Lam_vals, lV)
        profiles.append((cost, lnG0, lV))
    nl, nL = lam_vals.size, Lam_vals.size
    total = np.zeros(
        (nl, nL)
        if shared_lam is not None and shared_Lam is not None
        else (nl, 1)
        if shared_lam is not None
        else (1, nL)
        if shared_Lam is not None
        else (1, 1)
    )
    picks_per_group = []
    for cost, _, _ in profiles:
        c = cost
        if shared_lam is None:
            c = np.min(c, axis=0, keepdims=True)
        if shared_Lam is None:
            c = np.min(c, axis=1, keepdims=True)
        c = np.min(c, axis=2)
        total = total + c
        picks_per_group.append(c)
    order = np.argsort(total, axis=None)
    picked: list[tuple[int, int]] = []
    for flat in order:
        i, j = np.unravel_index(flat, total.shape)
        if not np.isfinite(total[i, j]):
            break
        if all(max(abs(int(i) - a), abs(int(j) - b)) >= 2 for a, b in picked):
            picked.append((int(i), int(j)))
        if len(picked) == n_best:
            break
    return [_start_at(obj, profiles, lam_vals, Lam_vals, i, j) for i, j in picked]


def _start_at(
    obj: JointObjective, profiles: list[tuple[Array, Array, Array]], lam_vals: Array, Lam_vals: Array, i: int, j: int
) -> dict[str, float]:
    per: dict[str, dict[str, float]] = {}
    for g, (cost, lnG0, lV) in zip(obj.groups, profiles, strict=True):
        c = cost.copy()
        if "lam" in obj.share:
            c = c[i : i + 1]
        if "Lam" in obj.share:
            c = c[:, j : j + 1]
        a, b, k = np.unravel_index(int(np.argmin(c)), c.shape)
        ia = i if "lam" in obj.share else a
        ib = j if "Lam" in obj.share else b
        per[g.name] = {
            "lam": float(lam_vals[ia]),
            "Lam": float(Lam_vals[ib]),
            "V0": float(10.0 ** lV[k]),
            "G0": float(np.exp(lnG0[ia, ib, k])),
            "sigma": float(max(np.sqrt(c.min() / g.n), 1e-3)),
        }
    return _assemble(obj, per)


def _assemble(obj: JointObjective, per: dict[str, dict[str, float]]) -> dict[str, float]:
    out: dict[str, float] = {}
    names = [g.name for g in obj.groups]
    gmean = {q: float(np.exp(np.mean([np.log(per[n][q]) for n in names]))) for q in ("G0", "V0", "Lam")}
    out["lam"] = float(np.exp(np.mean([np.log(per[n]["lam"]) for n in names])))
    out.update({q: gmean[q] for q in ("G0", "Lam")})
    out["V0"] = gmean["V0"]
    if obj.shift != "none":
        T = np.array([g.temperature for g in obj.groups], dtype=float)
        lV0 = np.log10([per[n]["V0"] for n in names])
        out.update(_fit_shift(obj, T, lV0))
    for u, members in obj.pools.items():
        for q in ("G0", "V0", "lam", "Lam"):
            out[f"{q}[{u}]"] = float(np.exp(np.mean([np.log(per[m.name][q]) for m in members])))
        if obj.pooled and len(members) > 1:
            lam_u = out["lam"] if "lam" in obj.share else out[f"lam[{u}]"]
            vals = {
                m.name: {
                    "Gc": np.log(lam_u * per[m.name]["G0"]),
                    "V1": np.log(np.sqrt(lam_u) * per[m.name]["V0"]),
                    "V2": np.log(np.sqrt(per[m.name]["Lam"]) * per[m.name]["V0"]),
                }
                for m in members
            }
            for k in POOLED:
                mean = float(np.mean([v[k] for v in vals.values()]))
                tau = float(np.clip(np.std([v[k] for v in vals.values()]), 0.02, 1.0))
                out[f"tau_{k}[{u}]"] = tau
                for m in members:
                    d = float(vals[m.name][k] - mean)
                    out[f"d{k}[{m.name}]"] = d
                    out[f"z{k}[{m.name}]"] = d / tau
    for g in obj.groups:
        out[f"sigma[{g.name}]"] = per[g.name]["sigma"]
    if obj.dma is not None:
        out.update(dma_start(obj, out))
    return out


def dma_start(obj: JointObjective, start: dict[str, float]) -> dict[str, float]:
    """E0 from the lowest storage modulus, t_fast(Tref) from the loss peak (omega t_fast = lam^-1/2).

    Parameters
    ----------
    obj : JointObjective
        A joint objective with a DMA sweep.
    start : dict of str to float
        Physical starting values of the crack parameters (lam and the shift are read).

    Returns
    -------
    dict of str to float
        Starting ``E0_dma`` (Pa), ``t_fast`` at Tref (s) and ``sigma_dma``.
    """
    d = obj.dma
    phys = {k: np.array([v]) for k, v in start.items()}
    lt = np.array([float(obj.log10_aT(phys, float(T))[0]) for T in d.temperature])
    omega_ref = d.omega * 10.0**lt  # the frequency that probes the same state at Tref
    peak = int(np.argmax(d.ln_loss))
    lam = start["lam"]
    return {
        "E0_dma": float(np.exp(d.ln_storage.min())),
        "t_fast": float(1.0 / (omega_ref[peak] * np.sqrt(lam))),
        "sigma_dma": float(max(0.05, 1e-3)),
    }


def to_coordinates(obj: JointObjective, phys: dict[str, float]) -> Array:
    """Coordinate vector of the free parameters, kept a little inside the bounds.

    Parameters
    ----------
    obj : JointObjective
        The joint objective.
    phys : dict of str to float
        Physical values (SI) by parameter name or quantity; missing ones start mid-range.

    Returns
    -------
    numpy.ndarray
        Coordinates of the free parameters, shape (k,), at least 1e-3 of the range inside the
        bounds.
    """
    out = []
    for p in obj.free:
        lo, hi = p.coord_bounds
        pad = 1e-3 * (hi - lo)
        v = phys.get(p.name)
        if v is None:
            v = phys.get(p.quantity, 0.0 if p.transform == "linear" else np.sqrt(p.lower * p.upper))
        with np.errstate(invalid="ignore", divide="ignore"):
            u = float(p.to_coord(v))
        if not np.isfinite(u):
            u = 0.5 * (lo + hi)
        out.append(float(np.clip(u, lo + pad, hi - pad)))
    return np.array(out)
