r"""Steady crack velocity of the lattice: plain time integration, or its accelerated fixed point.

A steadily running lattice crack is periodic: after each break the fields, re-read one site
ahead, are what they were after the previous break. So the steady state is the fixed point
x* = G(x*) of the *period map* G: integrate the lattice equations from just after a break to the
next break (time T(x)), then advance the frame one site. x is the dashpot strain E2 at every
node (E for Kelvin-Voigt): without inertia the springs follow it instantly.

``method="integrate"`` iterates x <- G(x), i.e. it simply runs the lattice in time until the
break intervals stop changing. That is the literal experiment, but its transient decays on
the slow relaxation time t0 of the material, which takes ~ nu t0 / a breaks: ~1e6 at
nu ~ 1e5. ``method="accelerated"`` (the default without inertia) iterates
x <- x - M^{-1} (G(x) - x) (a Newton iteration with an approximate Jacobian), where
M ~ dG/dx - I is the one-period linearisation with the flow over one period approximated by one
backward-Euler step, exp(T J) ~ B^-1, B = I - T J:
M = S B^-1 - I - u v^T, u = S xdot / (dE_tip/dtau), B^T v = g. J is the generator of the
lattice equations between breaks, S the one-site shift, and the rank-one term the change of
the break time T with the state (g = dE_tip/dx). Solving M y = b as ((S - B) - u g^T) z = b,
y = B z, needs one sparse banded factorisation (SuperLU) and Sherman-Morrison. A mode with
T J = zeta (real, <= 0) contracts by (1 - (1 - zeta) e^zeta)/zeta per period: O(zeta) for the
slow modes that plain integration takes ~1/|zeta| periods to remove, -> 0 for the stiff ones,
at worst ~0.3 in between; so a few tens of periods replace ~1e6. Every period is still a
genuine time integration of the lattice, and the answer is the same fixed point as plain
integration (tested to 1e-6 where both run), only reached faster.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np
import scipy.sparse as sp
from scipy.linalg import lapack
from scipy.sparse.linalg import splu

from gvfit.errors import ModelDomainError
from gvfit.model import nu_of_w, w_inf_ratio
from gvfit.simulate.choices import METHODS, Method
from gvfit.simulate.continuum import Array, profile, travelling_wave
from gvfit.simulate.lattice import (
    SimulationError,
    State,
    System,
    advance,
    elastic_response,
    interval,
    make_system,
)
from gvfit.simulate.mesh import build_mesh
from gvfit.simulate.result import LatticeResult, Status


def _window_estimate(T: list[float], window: int) -> tuple[float, float]:
    """Mean interval of the last window and its relative uncertainty (three windows compared)."""
    a = np.asarray(T[-3 * window :])
    m1, m2, m3 = (float(np.mean(a[k * window : (k + 1) * window])) for k in range(3))
    d1, d2 = m2 - m1, m3 - m2
    err = abs(d2)
    if d1 != 0.0:
        rho = d2 / d1
        if 0.0 < rho < 1.0:
            err = max(err, abs(d2) * rho / (1.0 - rho))
        elif rho >= 1.0:
            err = max(err, 3.0 * abs(d2) * window)  # not contracting: no steady state yet
    err = max(err, float(np.std(a[2 * window :])) / math.sqrt(window))
    return m3, err / m3


def _check_inputs(
    lam: float,
    Lam: float,
    w_ratio: float,
    spacing: float,
    mass: float,
    steps_per_break: int,
    stretch: float,
    method: str,
) -> None:
    if not lam > 1.0:
        raise ModelDomainError(f"lam = E_inf/E0 must be > 1 (inf for Kelvin-Voigt), got {lam!r}")
    if not (1.0 < Lam < math.inf):
        raise ModelDomainError(f"Lam = L/l must be finite and > 1, got {Lam!r}")
    if not (w_ratio > 1.0 and math.isfinite(w_ratio)):
        raise ModelDomainError(f"w/w0 must be finite and > 1 (below w0 the crack does not run), got {w_ratio!r}")
    if w_ratio >= Lam:
        raise ModelDomainError(f"w/w0 must be < Lam = {Lam:g} (there eps reaches eps_c), got {w_ratio!r}")
    if not (spacing > 0.0 and math.isfinite(spacing)):
        raise ModelDomainError(f"spacing a/x0 must be finite and > 0, got {spacing!r}")
    if not (mass >= 0.0 and math.isfinite(mass)):
        raise ModelDomainError(f"mass must be finite and >= 0, got {mass!r}")
    if steps_per_break < 2:
        raise ModelDomainError(f"steps_per_break must be >= 2, got {steps_per_break!r}")
    if not stretch > 1.0:
        raise ModelDomainError(f"stretch must be > 1, got {stretch!r}")
    if method not in METHODS:
        raise ModelDomainError(f"method must be one of {METHODS}, got {method!r}")
    if method == "accelerated" and mass > 0.0:
        raise ModelDomainError(
            "method='accelerated' is for the overdamped lattice (mass = 0); with inertia use 'integrate' (or 'auto')"
        )


def simulate(
    lam: float,
    Lam: float,
    w_ratio: float,
    spacing: float,
    mass: float = 0.0,
    *,
    method: Method = "auto",
    nu_start: float | None = None,
    steps_per_break: int = 12,
    stretch: float = 1.02,
    rtol: float = 1e-5,
    window: int = 16,
    max_breaks: int = 50_000,
    uniform: float = 8.0,
) -> LatticeResult:
    r"""Steady crack velocity of the discrete minimal model at a fixed applied w/w0.

    Parameters
    ----------
    lam : float
        E_inf/E0 > 1; ``math.inf`` for Kelvin-Voigt. Dimensionless.
    Lam : float
        L/l > 1. Dimensionless.
    w_ratio : float
        Applied energy density w/w0 (fixed grip), 1 < w/w0 < Lam. Dimensionless.
    spacing : float
        Lattice spacing a/x0 > 0 along the crack.
    mass : float
        Dimensionless inertia mu_m = (V0/c_s)^2 >= 0 (c_s: shear-wave speed of the lattice,
        :mod:`gvfit.simulate.lattice`); 0 is the overdamped limit of the exact relation.
    method : {"auto", "accelerated", "integrate"}
        Fixed point of the period map by preconditioned iteration, or plain time integration
        (module docstring). "auto": accelerated without inertia, integrate with it.
    nu_start : float, optional
        Speed of the continuum travelling wave used as the initial state (default: the exact
        nu at w/w0, or 10 max(1, x0/a) at and above w_inf).
    steps_per_break : int
        BDF2 time steps per bond-breaking interval.
    stretch : float
        Ratio of consecutive node spacings beyond the exact-lattice part of the mesh.
    rtol : float
        Relative uncertainty of nu at which the steady state is declared (accelerated: the
        spread of the last four periods, which is then the reported uncertainty; the time
        discretisation itself is ~1e-4 relative at 12 steps per break).
    window : int
        Break intervals per averaging window of plain integration (three are compared).
    max_breaks : int
        Budget of bond breaks (periods); when spent the status is ``"not_steady"``.
    uniform : float
        Half-width (x0) of the exact-lattice part around the tip (at least 20 sites).

    Returns
    -------
    LatticeResult
    """
    _check_inputs(lam, Lam, w_ratio, spacing, mass, steps_per_break, stretch, method)
    t0 = time.perf_counter()
    s = 0.0 if math.isinf(lam) else 1.0 / (lam - 1.0)
    eps = math.sqrt(w_ratio / Lam)
    f_c = eps - 1.0  # the breaking strain (Lam eps - 1)/(Lam - 1) as a scaled deviation (Lam - 1)(E - eps)
    h = float(spacing)
    if nu_start is None:
        nu0 = float(nu_of_w(w_ratio, lam, Lam)) if w_ratio < float(w_inf_ratio(lam, Lam)) else math.inf
        if not math.isfinite(nu0):
            nu0 = 10.0 * max(1.0, 1.0 / h)
    else:
        nu0 = float(nu_start)
    rear_len = max(max(abs(r) for r in travelling_wave(v, s, Lam).rear) for v in (0.25 * nu0, nu0, 4.0 * nu0))
    mesh = build_mesh(
        h,
        rear=40.0 * max(rear_len, h),
        front=40.0 * max(1.0, h),
        uniform_rear=max(uniform, 20 * h),
        uniform_front=max(uniform, 20 * h),
        stretch=stretch,
    )
    sy = make_system(mesh, s, mass, eps, Lam)
    E, E2, P = ((Lam - 1.0) * f for f in profile(mesh.p, travelling_wave(nu0, s, Lam), eps))
    if s > 0.0 and mass == 0.0:
        E = elastic_response(sy, E2)
    cur = State(E, E2 if s > 0 else E, P if mass > 0 else np.zeros(1))
    use = ("accelerated" if mass == 0.0 else "integrate") if method == "auto" else method
    run = _accelerated if use == "accelerated" else _integrate
    status, nu, rel, T, steps = run(sy, cur, h / nu0, f_c, steps_per_break, rtol, window, max_breaks)
    with np.errstate(divide="ignore"):
        trace = h / np.asarray(T, dtype=float)  # inf for a break with no time after the previous one
    return LatticeResult(
        lam=float(lam),
        Lam=float(Lam),
        w_ratio=float(w_ratio),
        spacing=h,
        mass=float(mass),
        status=status,
        nu=float(nu),
        nu_err=float(abs(nu) * rel) if status != "arrested" else 0.0,
        breaks=len(T),
        steps=steps,
        nodes=mesh.size,
        seconds=time.perf_counter() - t0,
        nu_trace=trace,
    )


Outcome = tuple[Status, float, float, list[float], int]


def _cascade(sy: System, cur: State, f_c: float, T: list[float]) -> State:
    """Breaks with no time in between while the tip is already at or past the breaking strain."""
    n = 0
    while cur.E[sy.mesh.tip] <= f_c:
        cur = advance(sy, cur)
        T.append(0.0)
        n += 1
        if n > 10 * sy.mesh.size:
            raise SimulationError("bonds break one after another without end: no finite crack speed")
    return cur


def _integrate(
    sy: System, cur: State, T_est: float, f_c: float, steps_per_break: int, rtol: float, window: int, max_breaks: int
) -> Outcome:
    T: list[float] = []
    steps = 0
    nu, rel = math.nan, math.inf
    h = sy.mesh.h
    while len(T) < max_breaks:
        cur = _cascade(sy, cur, f_c, T)
        iv = interval(sy, cur, T_est, steps_per_break, f_c, 1e4 * max(1.0, T_est))
        steps += iv.steps
        if iv.arrested:
            return "arrested", 0.0, 0.0, T, steps
        T.append(iv.duration)
        T_est = max(iv.duration, 1e-300)
        cur = advance(sy, iv.state)
        if len(T) >= 3 * window:
            mean_T, rel = _window_estimate(T, window)
            nu = h / mean_T
            if rel <= rtol:
                return "steady", nu, rel, T, steps
    return "not_steady", nu, rel, T, steps


def _vec(sy: System, st: State) -> Array:
    return st.E2 if sy.s > 0.0 else st.E


def _state(sy: System, x: Array) -> State:
    if sy.s > 0.0:
        return State(elastic_response(sy, x), x, np.zeros(1))
    return State(x, x, np.zeros(1))


def _rate(sy: System, st: State) -> Array:
    """Rate d x / d tau of the semi-discrete equations (x = E2, or E at lam = inf)."""
    if sy.s > 0.0:
        return (st.E - st.E2) / sy.s
    m, E = sy.mesh, st.E
    DE = m.lap_diag * E
    DE[1:] += m.lap_lower[1:] * E[:-1]
    DE[:-1] += m.lap_upper[:-1] * E[1:]
    DE[0] += sy.ghost
    return (DE - sy.r * E + sy.load) / sy.r


def _operator(sy: System, T: float, end: State) -> Callable[[Array], Array]:
    """Solver of M y = b with M = S B^-1 - I - u v^T, B = I - T J, B^T v = g (module docstring).

    With y = B z this is ((S - B) - u g^T) z = b: a sparse banded matrix plus a rank-one term.
    """
    m = sy.mesh
    n = m.size
    rows = np.repeat(np.arange(n), 4)
    w = np.where(m.shift_far[:, None], 0.0, m.shift_w)
    S = sp.csr_matrix((w.ravel(), (rows, m.shift_idx.ravel())), shape=(n, n))
    D = sp.diags([m.lap_lower[1:], m.lap_diag, m.lap_upper[:-1]], [-1, 0, 1], format="csr")
    eye = sp.identity(n, format="csr")
    tip = m.tip
    if sy.s > 0.0:
        # J z = (q - z)/s with H q = R z / s: unknowns (z, q)
        s = sy.s
        H = sp.diags(sy.r * (1.0 + 1.0 / s)) - D
        top = sp.hstack([S - eye * (1.0 + T / s), eye * (T / s)])
        bottom = sp.hstack([sp.diags(-sy.r / s), H])
        lu = splu(sp.vstack([top, bottom]).tocsc())
        e = np.zeros(n)
        e[tip] = 1.0
        # g = dE_tip/dE2 = (r/s) H^-T e_tip: H^T has H's bands swapped
        Hd = sy.r * (1.0 + 1.0 / s) - m.lap_diag
        _, _, _, qt, info = lapack.dgtsv(-m.lap_upper[:-1], Hd, -m.lap_lower[1:], e)
        if info != 0:
            raise SimulationError(f"tridiagonal solve failed (LAPACK dgtsv info={info})")
        g = sy.r * qt / s

        def solve0(b: Array) -> tuple[Array, Array]:
            zq = lu.solve(np.concatenate([b, np.zeros(n)]))
            z, q = zq[:n], zq[n:]
            return z, z - (T / s) * (q - z)  # z and y = B z
    else:
        J = sp.diags(1.0 / sy.r) @ D - eye
        B = (eye - T * J).tocsr()
        lu = splu((S - B).tocsc())
        g = np.zeros(n)
        g[tip] = 1.0

        def solve0(b: Array) -> tuple[Array, Array]:
            z = lu.solve(b)
            return z, B @ z

    xdot = _rate(sy, end)
    edot = float(g @ xdot)
    if not edot < 0.0:
        return lambda b: solve0(b)[1]  # the tip is not closing in on f_c: no rank-one term
    zu, yu = solve0((S @ xdot) / edot)
    denom = 1.0 - float(g @ zu)

    def solve(b: Array) -> Array:
        z, y = solve0(b)
        return y + yu * (float(g @ z) / denom)

    return solve


def _accelerated(
    sy: System, cur: State, T_est: float, f_c: float, steps_per_break: int, rtol: float, window: int, max_breaks: int
) -> Outcome:
    T: list[float] = []
    steps = 0
    h = sy.mesh.h
    tip = sy.mesh.tip
    cur = _cascade(sy, cur, f_c, T)
    T.clear()
    x = _vec(sy, cur)
    nu, rel = math.nan, math.inf
    while len(T) < max_breaks:
        iv = interval(sy, cur, T_est, steps_per_break, f_c, 1e4 * max(1.0, T_est))
        steps += iv.steps
        if iv.arrested:
            return "arrested", 0.0, 0.0, T, steps
        Tk = iv.duration
        after = advance(sy, iv.state)
        if after.E[tip] <= f_c:
            # the next bond breaks at once: not a one-site periodic state; run the lattice plainly
            status, nu, rel, T2, st2 = _integrate(
                sy, after, max(Tk, 1e-300), f_c, steps_per_break, rtol, window, max_breaks - len(T)
            )
            return status, nu, rel, T + [Tk] + T2, steps + st2
        xG = _vec(sy, after)
        x_new = x - _operator(sy, Tk, iv.state)(xG - x)
        T.append(Tk)
        if len(T) <= 3:
            # then frozen: the same time grid every period keeps G smooth near its fixed point
            # (a step count that changes from one period to the next would add a jitter of the
            # size of the time-discretisation error)
            T_est = Tk
        if len(T) >= 4:
            last = np.asarray(T[-4:])
            mean_T = float(np.mean(last))
            nu, rel = h / mean_T, float(np.ptp(last)) / mean_T
            if rel <= rtol:
                return "steady", nu, rel, T, steps
        trial = _state(sy, x_new)
        if trial.E[tip] <= f_c or not np.all(np.isfinite(x_new)):
            trial, x_new = after, xG  # the correction overshot past the break: take the plain period
        cur, x = trial, x_new
    return "not_steady", nu, rel, T, steps
