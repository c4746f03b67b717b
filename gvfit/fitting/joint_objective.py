r"""One objective over several groups: shared parameters, shifts, pooled replicates, DMA.

As :class:`gvfit.fitting.likelihood.Objective` for one file, the joint objective is a
matrix of residual components R(theta), -2 ln p(theta | all data) = sum R^2 + const inside
the bounds, serving least squares (one row) and emcee (all walkers in one call). Its pieces:

* **Groups** (:mod:`gvfit.fitting.joint_groups`): ln G_i ~ Normal(m_g(V_i), u_i^2 + sigma_g^2)
  with m_g = ln G0_g + ln w_ratio(V_i/V0_g; lam_g, Lam_g) and one scatter sigma_g per group
  (files differ in how well they were measured). The normalisation enters as
  sqrt(sum ln(s_i^2/s_min,i^2)) per group, as in the single-file objective.
* **Shared parameters**: a material parameter q in ``share`` is one parameter read by every
  group's model; otherwise each group (pool) has its own q[g].
* **Time-temperature shift** (:mod:`gvfit.model.shift`): V0_g = V0(Tref)/a_T(T_g); every
  relaxation time of the Zener element scales by a_T, and V0 = x0/t0 with a temperature-
  independent length x0 (no vertical shift: the moduli's ~T dependence, b_T, is neglected).
* **Pooled replicates**: specimens s of one formulation f share lam and scatter about it,
  ln G_c,s = ln G_c,f + dGc_s, ln V1,s = ln V1,f + dV1_s, ln V2,s = ln V2,f + dV2_s with
  d ~ Normal(0, tau) and tau fitted (half-normal prior). In model parameters:
  G0_s = G0_f e^dGc, V0_s = V0_f e^dV1, Lam_s = Lam_f e^(2 (dV2 - dV1)). Centred, the
  offsets d are the coordinates (``dGc[s]``...); non-centred, standard-normal z are
  (``zGc[s]``..., d = tau z), which removes the funnel between d and a small tau.
* **DMA** (:mod:`gvfit.data.dma`): ln E'_i, ln E''_i ~ Normal(ln of the Zener element's
  E', E'', u^2 + sigma_dma^2) with lam the *same* parameter as the crack model's (lam =
  E_inf/E0 = t_slow/t_fast exactly) and t_fast(T) = t_fast(Tref) a_T(T) under the same
  shift. The crack model's V0 = x0/((lam - 1) t_fast) needs x0 = l sqrt((1 - 1/Lam) mu/(2E0)),
  i.e. mu/E0: unknown by default, so the DMA pins lam and the shift, and x0 is reported;
  given ``mu_over_E0`` (and L), V0 follows from t_fast and is no longer a free parameter.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from gvfit.fitting.choices import SHIFT_KINDS, ShiftKind  # noqa: F401 (re-exported)
from gvfit.fitting.errors import FitError
from gvfit.fitting.joint_groups import Group, _temperature_label
from gvfit.fitting.joint_parameters import MATERIAL, JointParameter, JointPrior, apply_user, make_parameter
from gvfit.fitting.priors import Array
from gvfit.model import w_ratio
from gvfit.model.shift import log10_shift_arrhenius, zener_storage_loss

POOLED = ("Gc", "V1", "V2")
INVALID_RESIDUAL = 1e3
"""Residual given to every component of a row whose group parameters leave the model's
domain (e.g. a specimen's Lam < 1): least squares needs finite numbers, and the penalty is
far above any fit (the posterior is -inf there)."""


def same_temperature(a: float, b: float) -> bool:
    """Whether two temperatures (K) are the same test temperature (within 1e-6 K).

    Parameters
    ----------
    a, b : float
        Temperatures, K.

    Returns
    -------
    bool
        Whether they differ by less than 1e-6 K.
    """
    return abs(a - b) < 1e-6


@dataclass(frozen=True)
class JointObjective:
    """Log-posterior / residuals of the Zener model over several groups (see module docs).

    Attributes
    ----------
    groups : tuple[Group, ...]
        The G-V datasets fitted together.
    parameters : tuple[JointParameter, ...]
        Every parameter of the joint table, shared and per group, in coordinate order.
    share : tuple[str, ...]
        Material parameters shared by every group (one parameter read by all).
    shift : ShiftKind
        Time-temperature shift of V0: "none", "wlf", "arrhenius" or "free".
    Tref : float | None
        Reference temperature of the shift, K; None without a shift.
    pooled : bool
        Whether replicate specimens of a formulation share lam and scatter about it.
    dma : Any
        DMA sweep(s) fitted with the crack data; None without DMA.
    mu_over_E0 : float | None
        Known mu/E0 (dimensionless), fixing V0 from t_fast; None when unknown.
    noncentred : bool
        Pooled offsets as standard-normal z with d = tau z (else the offsets d themselves).
    """

    groups: tuple[Group, ...]
    parameters: tuple[JointParameter, ...]
    share: tuple[str, ...]
    shift: ShiftKind
    Tref: float | None
    pooled: bool
    dma: Any = None
    mu_over_E0: float | None = None
    noncentred: bool = False

    # -- bookkeeping ------------------------------------------------------------------------
    @cached_property
    def free(self) -> tuple[JointParameter, ...]:
        """The free parameters, in coordinate order."""
        return tuple(p for p in self.parameters if p.fixed is None)

    @property
    def names(self) -> tuple[str, ...]:
        """Names of the free parameters (the coordinates of theta)."""
        return tuple(p.name for p in self.free)

    @property
    def nfree(self) -> int:
        """Number of free parameters."""
        return len(self.free)

    @property
    def ndata(self) -> int:
        """Number of data values (G-V points, and two per DMA point)."""
        return sum(g.n for g in self.groups) + (0 if self.dma is None else 2 * self.dma.n)

    @cached_property
    def lower(self) -> Array:
        """Lower coordinate bounds of the free parameters."""
        return np.array([p.coord_bounds[0] for p in self.free])

    @cached_property
    def upper(self) -> Array:
        """Upper coordinate bounds of the free parameters."""
        return np.array([p.coord_bounds[1] for p in self.free])

    def param(self, name: str) -> JointParameter:
        """The parameter called ``name`` (free or fixed).

        Parameters
        ----------
        name : str
            A parameter name, e.g. ``"lam"`` or ``"G0[A]"``.

        Returns
        -------
        JointParameter
            The parameter.

        Raises
        ------
        KeyError
            If there is none of that name.
        """
        for p in self.parameters:
            if p.name == name:
                return p
        raise KeyError(name)

    def has(self, name: str) -> bool:
        """Whether a parameter called ``name`` exists.

        Parameters
        ----------
        name : str
            A parameter name.

        Returns
        -------
        bool
            Whether the objective has it.
        """
        return any(p.name == name for p in self.parameters)

    def unit_of(self, g: Group) -> str:
        """The label whose per-group material parameters ``g`` reads (its pool when pooled).

        Parameters
        ----------
        g : Group
            A group of the objective.

        Returns
        -------
        str
            Its pool when pooled, else its name.
        """
        return g.pool if self.pooled else g.name

    @cached_property
    def pools(self) -> dict[str, tuple[Group, ...]]:
        """Groups by the label whose material parameters they read (pool or own name)."""
        out: dict[str, list[Group]] = {}
        for g in self.groups:
            out.setdefault(self.unit_of(g), []).append(g)
        return {k: tuple(v) for k, v in out.items()}

    def physical(self, theta: Array) -> dict[str, Array]:
        """Physical values of every parameter (fixed ones broadcast), each shape (batch,).

        Parameters
        ----------
        theta : array_like
            Coordinate vectors of the free parameters, shape (k,) or (batch, k).

        Returns
        -------
        dict of str to numpy.ndarray
            Physical values (SI) by parameter name, each shape (batch,).
        """
        theta = np.atleast_2d(theta)
        out: dict[str, Array] = {}
        j = 0
        for p in self.parameters:
            if p.fixed is None:
                out[p.name] = p.from_coord(theta[:, j])
                j += 1
            else:
                out[p.name] = np.full(theta.shape[0], p.fixed)
        return out

    def in_bounds(self, theta: Array) -> Array:
        """Rows of theta inside the coordinate bounds and finite.

        Parameters
        ----------
        theta : array_like
            Coordinate vectors, shape (k,) or (batch, k).

        Returns
        -------
        numpy.ndarray of bool
            Shape (batch,).
        """
        theta = np.atleast_2d(theta)
        return np.all((theta >= self.lower) & (theta <= self.upper), axis=1) & np.all(np.isfinite(theta), axis=1)

    # -- the model --------------------------------------------------------------------------
    def log10_aT(self, phys: dict[str, Array], T: float | None) -> Array:
        """log10 a_T at temperature T (K), shape (batch,); 0 without a shift.

        Parameters
        ----------
        phys : dict of str to numpy.ndarray
            Physical values as :meth:`physical` returns them.
        T : float or None
            Temperature, K; None: no shift.

        Returns
        -------
        numpy.ndarray
            log10 a_T, shape (batch,); NaN where the WLF denominator C2 + T - Tref is not > 0.

        Raises
        ------
        FitError
            For a free shift at a temperature none of the groups has.
        """
        batch = next(iter(phys.values())).shape[0]
        if self.shift == "none" or T is None or self.Tref is None:
            return np.zeros(batch)
        if self.shift == "wlf":
            dT = T - self.Tref
            den = phys["C2"] + dT
            with np.errstate(divide="ignore", invalid="ignore"):
                return np.where(den > 0, -phys["C1"] * dT / den, np.nan)
        if self.shift == "arrhenius":
            return log10_shift_arrhenius(T, self.Tref, phys["Ea"])
        if same_temperature(T, self.Tref):
            return np.zeros(batch)
        key = f"log10_aT[{_temperature_label(T)}]"
        if key not in phys:
            raise FitError(f"free shift: no a_T for {T:.2f} K; a free a_T exists only at the groups' temperatures")
        return phys[key]

    def x0(self, phys: dict[str, Array]) -> Array | None:
        """x0 = l sqrt((1 - 1/Lam) mu/(2 E0)) from a known mu/E0 and the sample height, m.

        Parameters
        ----------
        phys : dict of str to numpy.ndarray
            Physical values as :meth:`physical` returns them.

        Returns
        -------
        numpy.ndarray or None
            x0, m, shape (batch,); None when mu/E0 is not known.
        """
        if self.mu_over_E0 is None:
            return None
        L = float(self.groups[0].sample_height)  # type: ignore[arg-type]  # checked in build_objective
        Lam = phys["Lam"]
        return (L / Lam) * np.sqrt((1.0 - 1.0 / Lam) * self.mu_over_E0 / 2.0)

    def group_values(self, phys: dict[str, Array]) -> dict[str, dict[str, Array]]:
        """Per group: G0, V0, lam, Lam (and sigma), each shape (batch,).

        Parameters
        ----------
        phys : dict of str to numpy.ndarray
            Physical values as :meth:`physical` returns them.

        Returns
        -------
        dict of str to dict of str to numpy.ndarray
            By group name: G0 (J/m^2), V0 at the group's temperature (m/s), lam, Lam and sigma
            (dimensionless), with shift and pooled offsets applied.
        """
        out: dict[str, dict[str, Array]] = {}
        x0 = self.x0(phys)
        for g in self.groups:
            u = self.unit_of(g)
            vals = {}
            for q in MATERIAL:
                if q == "V0" and x0 is not None:
                    vals[q] = x0 / ((phys["lam"] - 1.0) * phys["t_fast"])
                else:
                    vals[q] = phys[q] if q in self.share else phys[f"{q}[{u}]"]
            vals["V0"] = vals["V0"] * 10.0 ** (-self.log10_aT(phys, g.temperature))
            if self.pooled and len(self.pools[u]) > 1:
                dG, d1, d2 = (self.offset(phys, k, g.name, u) for k in POOLED)
                vals["G0"] = vals["G0"] * np.exp(dG)
                vals["V0"] = vals["V0"] * np.exp(d1)
                vals["Lam"] = vals["Lam"] * np.exp(2.0 * (d2 - d1))
            vals["sigma"] = phys[f"sigma[{g.name}]"]
            out[g.name] = vals
        return out

    def offset(self, phys: dict[str, Array], k: str, specimen: str, pool: str) -> Array:
        """Specimen offset d (ln units) of pooled quantity ``k`` (Gc, V1, V2), shape (batch,).

        Parameters
        ----------
        phys : dict of str to numpy.ndarray
            Physical values as :meth:`physical` returns them.
        k : {"Gc", "V1", "V2"}
            The pooled quantity.
        specimen : str
            The specimen's group name.
        pool : str
            Its formulation (pool).

        Returns
        -------
        numpy.ndarray
            The offset d, ln units, shape (batch,).
        """
        if self.noncentred:
            return phys[f"tau_{k}[{pool}]"] * phys[f"z{k}[{specimen}]"]
        return phys[f"d{k}[{specimen}]"]

    def log_model(self, vals: dict[str, Array], V: Array) -> Array:
        """Ln G_model at V for one group's values, shape (batch, n).

        Parameters
        ----------
        vals : dict of str to numpy.ndarray
            One group's G0 (J/m^2), V0 (m/s), lam and Lam, each shape (batch,).
        V : numpy.ndarray
            Crack velocities, m/s, shape (n,).

        Returns
        -------
        numpy.ndarray
            ln(G_model / (1 J/m^2)), shape (batch, n).
        """
        nu = V[None, :] / vals["V0"][:, None]
        return np.log(vals["G0"])[:, None] + np.log(w_ratio(nu, vals["lam"][:, None], vals["Lam"][:, None]))

    # -- the one definition -----------------------------------------------------------------
    def residual_matrix(self, theta: Array) -> Array:
        """Residual components, shape (batch, m); rows must be in bounds.

        Parameters
        ----------
        theta : array_like
            Coordinate vectors inside the bounds, shape (k,) or (batch, k).

        Returns
        -------
        numpy.ndarray
            Residual components (data, normalisation, DMA, prior), dimensionless, shape (batch, m);
            a row where the model is not defined has every component INVALID_RESIDUAL.
        """
        theta = np.atleast_2d(theta)
        phys = self.physical(theta)
        batch = theta.shape[0]
        gv = self.group_values(phys)
        ok = np.ones(batch, dtype=bool)
        for vals in gv.values():
            ok &= (
                np.isfinite(vals["V0"])
                & (vals["V0"] > 0)
                & (vals["Lam"] >= 1.0)
                & (vals["lam"] > 1.0)
                & (vals["G0"] > 0)
            )
        safe = {
            g: {k: np.where(ok, v, 1.0 + (k == "lam") + (k == "Lam") * 1e3) for k, v in vals.items()}
            for g, vals in gv.items()
        }
        cols: list[Array] = []
        for g in self.groups:
            vals = safe[g.name]
            var = g.u_lnG**2 + vals["sigma"][:, None] ** 2
            var_min = g.u_lnG**2 + self.param(f"sigma[{g.name}]").lower ** 2
            cols.append((g.lnG[None, :] - self.log_model(vals, g.V)) / np.sqrt(var))
            cols.append(np.sqrt(np.maximum(np.sum(np.log(var / var_min), axis=1), 0.0))[:, None])
        if self.dma is not None:
            cols.extend(self._dma_columns(phys))
        for p in self.free:
            if p.quantity == "offset":
                continue
            for c in p.prior.components(phys[p.name], p.transform):  # type: ignore[arg-type]
                cols.append(np.atleast_1d(c)[:, None] * np.ones((batch, 1)))
        if self.pooled:
            cols.extend(self._pool_columns(phys))
        R = np.concatenate(cols, axis=1)
        R[~ok] = INVALID_RESIDUAL
        return R

    def _dma_columns(self, phys: dict[str, Array]) -> list[Array]:
        d = self.dma
        lt = np.stack([self.log10_aT(phys, float(T)) for T in d.temperature], axis=1)  # (batch, n)
        t_fast = phys["t_fast"][:, None] * 10.0**lt
        Es, El = zener_storage_loss(d.omega[None, :], phys["E0_dma"][:, None], phys["lam"][:, None], t_fast)
        sig2 = phys["sigma_dma"][:, None] ** 2
        lo = self.param("sigma_dma").lower ** 2
        cols = []
        norm = np.zeros(Es.shape[0])
        for data, model, u in ((d.ln_storage, Es, d.u_ln_storage), (d.ln_loss, El, d.u_ln_loss)):
            var = u**2 + sig2
            cols.append((data[None, :] - np.log(model)) / np.sqrt(var))
            norm = norm + np.sum(np.log(var / (u**2 + lo)), axis=1)
        cols.append(np.sqrt(np.maximum(norm, 0.0))[:, None])
        return cols

    def _pool_columns(self, phys: dict[str, Array]) -> list[Array]:
        """Normal(0, tau) of every specimen offset: d/tau and sqrt(2 n ln(tau/tau_min)).

        Non-centred: z ~ Normal(0, 1), the component z alone (no tau in the density of z).
        """
        cols: list[Array] = []
        for pool, members in self.pools.items():
            if len(members) < 2:
                continue
            for k in POOLED:
                if self.noncentred:
                    cols.extend(phys[f"z{k}[{g.name}]"][:, None] for g in members)
                    continue
                tau = phys[f"tau_{k}[{pool}]"]
                tmin = self.param(f"tau_{k}[{pool}]").lower
                for g in members:
                    cols.append((phys[f"d{k}[{g.name}]"] / tau)[:, None])
                cols.append(np.sqrt(2.0 * len(members) * np.maximum(np.log(tau / tmin), 0.0))[:, None])
        return cols

    def residuals(self, theta: Array) -> Array:
        """Residual vector of one coordinate vector (least squares: sum of squares = -2 ln p + const).

        Parameters
        ----------
        theta : array_like
            One coordinate vector, shape (k,).

        Returns
        -------
        numpy.ndarray
            Shape (m,).
        """
        return self.residual_matrix(np.asarray(theta, dtype=float)[None, :])[0]

    def log_posterior(self, theta: Array) -> Array:
        """Ln posterior (up to a constant) for a batch, shape (batch,); -inf outside support.

        Parameters
        ----------
        theta : array_like
            Coordinate vectors, shape (k,) or (batch, k).

        Returns
        -------
        numpy.ndarray
            Shape (batch,).
        """
        theta = np.atleast_2d(np.asarray(theta, dtype=float))
        out = np.full(theta.shape[0], -np.inf)
        ok = self.in_bounds(theta)
        if ok.any():
            R = self.residual_matrix(theta[ok])
            with np.errstate(over="ignore", invalid="ignore"):
                lp = -0.5 * np.sum(R * R, axis=1)
            lp[np.all(R == INVALID_RESIDUAL, axis=1)] = -np.inf
            out[ok] = np.where(np.isfinite(lp), lp, -np.inf)
        return out

    def jacobian(self, theta: Array, step: float = 1e-5) -> Array:
        """D residuals / d theta by central differences in one batched call, shape (m, k).

        Parameters
        ----------
        theta : array_like
            One coordinate vector, shape (k,).
        step : float, optional
            Central-difference step per coordinate (shortened inwards at a bound).

        Returns
        -------
        numpy.ndarray
            d residuals / d theta, shape (m, k).
        """
        theta = np.asarray(theta, dtype=float)
        k = theta.size
        room = np.minimum(theta - self.lower, self.upper - theta)
        h = np.minimum(np.full(k, step), np.maximum(room, 1e-9))
        pts = np.clip(np.concatenate([theta + np.diag(h), theta - np.diag(h)]), self.lower, self.upper)
        R = self.residual_matrix(pts)
        return ((R[:k] - R[k:]) / (pts[:k] - pts[k:]).diagonal()[:, None]).T


def build_objective(
    groups: tuple[Group, ...],
    *,
    share: tuple[str, ...],
    shift: ShiftKind = "none",
    Tref: float | None = None,  # noqa: N803
    pooled: bool = False,
    dma: Any = None,
    mu_over_E0: float | None = None,  # noqa: N803
    fix: dict[str, float] | None = None,
    priors: dict[str, JointPrior] | None = None,
    noncentred: bool = False,
) -> JointObjective:
    """The parameter table for ``groups`` and the options, checked up front (see module docs).

    Parameters
    ----------
    groups : tuple of Group
        The data sets.
    share : tuple of str
        Material parameters (of G0, V0, lam, Lam) shared by all groups; the others are per
        group (per pool when pooled).
    shift : {"none", "wlf", "arrhenius", "free"}, optional
        Time-temperature shift of V0 (and of the DMA's t_fast).
    Tref : float or None, optional
        Reference temperature, K; None: the default for the shift.
    pooled : bool, optional
        Groups of one formulation are replicates that scatter about it.
    dma : DMASweep or None, optional
        A DMA sweep fitted with the crack data (shares lam and the shift).
    mu_over_E0 : float or None, optional
        Known mu/E0, dimensionless; ties V0 to the DMA's t_fast (needs a DMA sweep).
    fix : dict of str to float, optional
        Values (SI) to hold fixed, by parameter name.
    priors : dict of str to JointPrior, optional
        Priors replacing the defaults, by parameter name.
    noncentred : bool, optional
        Use the non-centred coordinates of the pooled offsets.

    Returns
    -------
    JointObjective
        The objective.

    Raises
    ------
    FitError
        For an unknown shift or shared name, a shift without temperatures or without V0
        shared, a bad Tref, an inconsistent DMA or mu/E0 setting, pooled specimens at several
        temperatures, or fewer data values than free parameters.
    """
    if shift not in SHIFT_KINDS:
        raise FitError(f"shift {shift!r} must be one of {list(SHIFT_KINDS)}", value=shift)
    bad = sorted(set(share) - set(MATERIAL))
    if bad:
        raise FitError(f"share: unknown parameter(s) {bad}; shareable are {list(MATERIAL)}", value=bad)
    share = tuple(q for q in MATERIAL if q in share)
    temps = [g.temperature for g in groups]
    if shift != "none":
        missing = [g.name for g in groups if g.temperature is None]
        if missing:
            raise FitError(
                f"shift {shift!r} needs every group's temperature; none for {missing} (give it in the "
                "file's header, sidecar or temperature= metadata)",
                value=missing,
            )
        if "V0" not in share:
            raise FitError(
                f"shift {shift!r} shifts the shared velocity scale V0(Tref): add V0 to share (share = {list(share)})"
            )
        if Tref is None:
            Tref = float(temps[0])  # type: ignore[arg-type]
        if not (np.isfinite(Tref) and Tref > 0):
            raise FitError(f"Tref {Tref!r} K must be > 0", value=Tref)
        if shift == "free" and not any(same_temperature(float(t), Tref) for t in temps):  # type: ignore[arg-type]
            raise FitError(
                f"free shift: Tref = {Tref:.2f} K must be one of the groups' temperatures "
                f"{sorted({round(float(t), 2) for t in temps})} K (a_T = 1 there anchors the others)",  # type: ignore[arg-type]
                value=Tref,
            )
    if dma is not None and "lam" not in share:
        raise FitError("a DMA sweep pins lam = E_inf/E0 of the material: share lam (share must include 'lam')")
    if mu_over_E0 is not None:
        if dma is None:
            raise FitError("mu_over_E0 ties V0 to the DMA's t_fast: it needs a DMA sweep")
        if not {"V0", "Lam"} <= set(share):
            raise FitError("mu_over_E0 needs V0 and Lam shared (V0 = x0/((lam-1) t_fast) with x0 from L/Lam)")
        if not (np.isfinite(mu_over_E0) and mu_over_E0 > 0):
            raise FitError(f"mu_over_E0 {mu_over_E0!r} must be > 0", value=mu_over_E0)
        heights = {g.sample_height for g in groups}
        if None in heights or len(heights) != 1:
            raise FitError(f"mu_over_E0 needs one sample height L for all groups (x0 = (L/Lam) ...); got {heights}")
    units: dict[str, list[Group]] = {}
    for g in groups:
        units.setdefault(g.pool if pooled else g.name, []).append(g)
    if pooled:
        for u, members in units.items():
            ts = {None if m.temperature is None else round(m.temperature, 6) for m in members}
            if len(ts) > 1:
                raise FitError(
                    f"pooled specimens of {u!r} were tested at temperatures {sorted(map(str, ts))}: "
                    "pool replicates of one condition",
                    value=u,
                )
    params: list[JointParameter] = []
    for q in share:
        if q == "V0" and mu_over_E0 is not None:
            continue
        params.append(make_parameter(q))
    if shift == "wlf":
        params += [make_parameter("C1"), make_parameter("C2")]
    elif shift == "arrhenius":
        params.append(make_parameter("Ea"))
    elif shift == "free":
        seen: list[float] = []
        for t in temps:
            if t is not None and not same_temperature(t, Tref) and not any(same_temperature(t, s) for s in seen):  # type: ignore[arg-type]
                seen.append(t)
                params.append(make_parameter("log10_aT", _temperature_label(t)))
    for u in units:
        for q in MATERIAL:
            if q not in share:
                params.append(make_parameter(q, u))
    if pooled:
        for u, members in units.items():
            if len(members) < 2:
                continue
            for k in POOLED:
                params.append(make_parameter("tau", u, name=f"tau_{k}[{u}]"))
            for g in members:
                for k in POOLED:
                    params.append(make_parameter("offset", g.name, name=f"{'z' if noncentred else 'd'}{k}[{g.name}]"))
    for g in groups:
        params.append(make_parameter("sigma", g.name))
    if dma is not None:
        params += [make_parameter("E0_dma"), make_parameter("t_fast"), make_parameter("sigma_dma")]
        if shift == "none" and len({round(float(t), 6) for t in dma.temperature}) > 1:
            raise FitError(f"{dma.file}: the DMA sweep spans several temperatures; give a shift (wlf, arrhenius, free)")
        if shift == "free":
            for t in dma.temperature:
                if not any(same_temperature(float(t), float(s)) for s in temps):  # type: ignore[arg-type]
                    raise FitError(
                        f"{dma.file}: DMA temperature {float(t):.2f} K is not one of the G-V groups' "
                        "temperatures; a free shift has a_T only there (use wlf or arrhenius)"
                    )
    obj = JointObjective(
        groups=groups,
        parameters=apply_user(params, dict(fix or {}), dict(priors or {})),
        share=share,
        shift=shift,
        Tref=Tref,
        pooled=pooled,
        dma=dma,
        mu_over_E0=mu_over_E0,
        noncentred=noncentred,
    )
    if obj.nfree >= obj.ndata:
        raise FitError(f"{obj.ndata} data values for {obj.nfree} free parameters: share or fix more", value=obj.ndata)
    return obj
