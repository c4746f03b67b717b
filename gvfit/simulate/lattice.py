r"""Direct simulation of the discrete minimal model (Supplement Secs. II-III) in the tip frame.

The lattice
-----------
Points i = ..., -1, 0, 1, ... at spacing a along the crack move in y only. With the long-element
strain E_i (total) and its dashpot strain E_{2,i}, the geometric constraint
L eps = (L - l) E_i + l E^(l)_i (Supplement Eq. epsilonepsilonepsilon) and the Zener
replacement (Supplement Sec. III-A), the equations of motion of Supplement Eq. EoSperAH
with the inertial term kept read, in t0 = eta/E0, x0 and eps_c units,

* intact (short element present, "front"):
  mu_m d^2E_i/dtau^2 + (E_i - eps) + dE_{2,i}/dtau - (E_{i+1} - 2 E_i + E_{i-1})/h^2 = 0,
* broken ("rear"):
  mu_m d^2E_i/dtau^2 + (E_i + dE_{2,i}/dtau)/Lam - (E_{i+1} - 2 E_i + E_{i-1})/h^2 = 0,
* every element: E_i = E_{2,i} + s dE_{2,i}/dtau, s = E0/E1 = 1/(lam - 1) (Eq. EE2dotE2;
  s = 0 is Kelvin-Voigt, E_2 = E),

with h = a/x0. Both rows are the Supplement's divided by (L/l) a h E0 (front) or its rear
analogue times 1/Lam: the shear term a l h mu Delta^2 u_i, with u_i = (L eps - (L-l) E_i)/2 and
x0^2 = l (L - l) mu / (2 E0 Lam), becomes the second difference in units of x0. The mass
m enters as m d^2u/dt^2 = -(L-l)/2 m d^2E/dt^2, giving the dimensionless inertia
mu_m = m l (L - l) / (2 a h L E0 t0^2) = (V0/c_s)^2, where c_s = sqrt(1/mu_m) V0 is the shear-wave
speed of the lattice (the same in both rows). mu_m = 0 is the overdamped limit.

A bond breaks when the short element at the tip reaches eps_c, i.e. when the tip's E falls to
f_c = (Lam eps - eps_c)/(Lam - 1) (Supplement, below Eq. bc-KVoigt-steady2).

Continuum limit
---------------
Replacing the second difference by d^2/dchi^2 and putting mu_m = 0 gives Supplement
Eq. EoM-Zener-EE2 (front row as printed, rear row times Lam), whose travelling wave is
Eq. eom-Zener-steady and whose solution with the tip condition is Theorem 1.
:mod:`gvfit.simulate.continuum` solves that travelling wave independently of
:mod:`gvfit.model`, and the tests assert that it equals Theorem 1 to rounding, and that the
simulated nu converges to :func:`gvfit.model.nu_of_w` as h -> 0 at a measured order.

Numerics
--------
Ahead of the tip E differs from eps by O(eps/Lam) only (the short element carries the load),
and the breaking strain f_c lies (1 - eps)/(Lam - 1) below eps: in E itself the tip dynamics
would lose log10(Lam) digits (a jitter of 1e-4 in nu at Lam = 1e6). So every field is carried
as the scaled deviation (Lam - 1)(E - eps): the equations keep their form with the applied
strain moved into a source on the broken rows, -(Lam - 1) eps (E = 0 far behind), and the bond
breaks when the deviation at the tip falls to eps - 1.

Frame of the tip: the tip site is node 0 of a :class:`gvfit.simulate.mesh.Mesh`; when its bond
breaks the fields are re-read one site ahead, so every node keeps its kind (intact or
broken) and the equations have fixed coefficients between breaks. Between breaks the system
is linear; it is stepped by BDF2 (one backward-Euler step after each break, where the
coefficients change), with the local ODEs for E_2 and dE/dtau eliminated node by node so
that each step is one tridiagonal solve (LAPACK gtsv): O(N) per step. The step that crosses
E_tip = f_c is repeated with a shorter step found by the Illinois method, so the break time is
that of the time-discrete solution to 1e-12. ``steps_per_break`` steps per interval give a
time error O(steps^-2) (checked in the tests against doubling it). The warm start is the
continuum travelling wave at the exact nu (or ``nu_start``); the steady window is judged on
the break intervals only, so the start does not decide the answer (tested by starting at
twice and half the exact speed).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import lapack

from gvfit.errors import GvfitError
from gvfit.simulate.continuum import Array
from gvfit.simulate.mesh import Mesh


class SimulationError(GvfitError):
    """The lattice simulation could not be run (bad input or a numerical breakdown).

    Parameters
    ----------
    message : str
        What went wrong (the value and the rule it broke, or the solver's failure code).
    """


@dataclass
class State:
    """Fields at every node: total strain E, dashpot strain E2 and P = dE/dtau.

    E2 is E at lam = inf (s = 0, Kelvin-Voigt); P is kept only with inertia. All as the
    scaled deviation (Lam - 1)(E - eps) from the applied strain (module docstring, "Numerics"):
    O(1) ahead of the tip, -(Lam - 1) eps far behind it.

    Attributes
    ----------
    E : ndarray
        Total long-element strain per node, scaled deviation in units of eps_c.
    E2 : ndarray
        Dashpot strain per node, scaled deviation in units of eps_c.
    P : ndarray
        dE/dtau per node, units of eps_c/t0 (t0 = eta/E0), scaled like E.
    """

    E: Array
    E2: Array
    P: Array


@dataclass(frozen=True)
class System:
    """The lattice equations on a mesh, with the coefficients that stay fixed between breaks.

    Attributes
    ----------
    mesh : Mesh
        The nodes in the tip frame.
    s : float
        E0/E1 = 1/(lam - 1), dimensionless (0: Kelvin-Voigt).
    mass : float
        Dimensionless inertia mu_m = (V0/c_s)^2 (0: overdamped).
    eps : float
        Applied strain, units of eps_c.
    r : ndarray
        Row weight of the Zener term: 1 intact, 1/Lam broken.
    load : ndarray
        The applied strain's term: -(Lam - 1) eps r on broken rows, 0 on intact rows.
    lower, upper : ndarray
        Sub- and super-diagonal of -D (length n - 1), D the second difference.
    ghost : float
        Contribution of the rear ghost value (E = 0) to the first row.
    """

    mesh: Mesh
    s: float
    mass: float
    eps: float
    r: Array  # row weight of the Zener term: 1 intact, 1/Lam broken
    load: Array  # the applied strain's term: -(Lam - 1) eps r on broken rows, 0 on intact rows
    lower: Array  # -D sub-diagonal (length n-1)
    upper: Array  # -D super-diagonal (length n-1)
    ghost: float  # contribution of the rear ghost value (E = 0) to the first row


def make_system(mesh: Mesh, s: float, mass: float, eps: float, Lam: float) -> System:
    """The lattice equations on ``mesh`` for s = 1/(lam - 1), inertia ``mass``, strain eps, Lam.

    Parameters
    ----------
    mesh : Mesh
        The nodes in the tip frame.
    s : float
        E0/E1 = 1/(lam - 1), >= 0 (0: Kelvin-Voigt).
    mass : float
        Dimensionless inertia mu_m = (V0/c_s)^2, >= 0.
    eps : float
        Applied strain, units of eps_c.
    Lam : float
        L/l > 1.

    Returns
    -------
    System
        The fixed coefficients of the equations.
    """
    r = np.where(mesh.intact, 1.0, 1.0 / Lam)
    far_rear = -(Lam - 1.0) * eps  # E = 0 far behind the tip
    load = np.where(mesh.intact, 0.0, r * far_rear)
    return System(
        mesh,
        s,
        mass,
        eps,
        r,
        load,
        -mesh.lap_lower[1:].copy(),
        -mesh.lap_upper[:-1].copy(),
        float(mesh.lap_lower[0] * far_rear),
    )


def step(sy: System, cur: State, prev: State | None, dt: float, dt_prev: float) -> State:
    """One BDF2 step (backward Euler when ``prev`` is None) of size dt.

    Parameters
    ----------
    sy : System
        The lattice equations.
    cur : State
        The state at the current time.
    prev : State or None
        The state one step earlier (None: take a backward-Euler step).
    dt : float
        Step size, units of t0 = eta/E0.
    dt_prev : float
        Size of the previous step, t0 (variable-step BDF2; unused without ``prev``).

    Returns
    -------
    State
        The state at the new time.

    Raises
    ------
    SimulationError
        When the tridiagonal solve fails.
    """
    if prev is None:
        a0 = 1.0
        hE, h2, hP = cur.E, cur.E2, cur.P
    else:
        w = dt / dt_prev
        a0 = (1.0 + 2.0 * w) / (1.0 + w)
        c1, c2 = 1.0 + w, w * w / (1.0 + w)
        hE = c1 * cur.E - c2 * prev.E
        h2 = c1 * cur.E2 - c2 * prev.E2
        hP = c1 * cur.P - c2 * prev.P
    z = dt + sy.s * a0  # dE2/dtau = (a0 E - h2) / z
    diag = sy.r * (1.0 + a0 / z) - sy.mesh.lap_diag
    rhs = sy.load + sy.r * (h2 / z)
    rhs[0] += sy.ghost
    if sy.mass > 0.0:
        diag = diag + sy.mass * a0 * a0 / (dt * dt)
        rhs = rhs + sy.mass * (a0 * hE / dt + hP) / dt
    _, _, _, E, info = lapack.dgtsv(sy.lower, diag, sy.upper, rhs)
    if info != 0:
        raise SimulationError(f"tridiagonal solve failed (LAPACK dgtsv info={info})")
    E2 = E - sy.s * (a0 * E - h2) / z if sy.s > 0.0 else E
    P = (a0 * E - hE) / dt if sy.mass > 0.0 else cur.P
    return State(E, E2, P)


def shift(sy: System, st: State) -> State:
    """Every field re-read one site ahead (the far-field value beyond the front end).

    Parameters
    ----------
    sy : System
        The lattice equations (its mesh does the shift).
    st : State
        The state just before the tip moves.

    Returns
    -------
    State
        The fields at p + h; the scaled deviation beyond the front end is 0 (E = eps).
    """
    m = sy.mesh
    E = m.shift(st.E, 0.0)  # E = eps beyond the front end
    E2 = m.shift(st.E2, 0.0) if sy.s > 0.0 else E
    P = m.shift(st.P, 0.0) if sy.mass > 0.0 else st.P
    return State(E, E2, P)


def locate_break(
    sy: System, cur: State, prev: State | None, dt: float, dt_prev: float, f_c: float, g_hi: float, new: State
) -> tuple[float, State]:
    """Fraction theta of the step at which E_tip = f_c (Illinois method) and the state there.

    Parameters
    ----------
    sy : System
        The lattice equations.
    cur : State
        The state at the start of the step.
    prev : State or None
        The state one step earlier (None: backward-Euler steps).
    dt : float
        Full step size, t0.
    dt_prev : float
        Size of the previous step, t0.
    f_c : float
        The tip's breaking value of the scaled deviation E.
    g_hi : float
        E_tip - f_c at the end of the full step (<= 0: the break lies within the step).
    new : State
        The state at the end of the full step.

    Returns
    -------
    theta : float
        The fraction of the step (in (0, 1]) at which the tip reaches f_c.
    state : State
        The state at that time.
    """
    tip = sy.mesh.tip
    lo, g_lo = 0.0, float(cur.E[tip] - f_c)
    hi, best = 1.0, new
    side = 0
    for _ in range(60):
        if hi - lo <= 1e-13:
            break
        th = (lo * g_hi - hi * g_lo) / (g_hi - g_lo)
        if not (lo < th < hi):
            th = 0.5 * (lo + hi)
        st = step(sy, cur, prev, th * dt, dt_prev)
        g = float(st.E[tip] - f_c)
        if g > 0.0:
            lo, g_lo = th, g
            if side == -1:
                g_hi *= 0.5
            side = -1
        else:
            hi, g_hi, best = th, g, st
            if side == 1:
                g_lo *= 0.5
            side = 1
        if abs(g) <= 1e-15 * max(1.0, abs(f_c)):
            break
    return hi, best


def elastic_response(sy: System, E2: Array) -> Array:
    """Total strain E in equilibrium with the dashpot strains E2 (overdamped Zener, s > 0).

    Without inertia the springs respond instantly: r (E - eps chi) + r (E - E2)/s - D E = 0,
    i.e. (r (1 + 1/s) - D) E = r E2 / s + r eps chi (in the scaled deviations of :class:`State`,
    r eps chi becomes ``load``). Needed right after a break, where the
    broken site's row changes and E jumps while E2 (the dashpots) cannot.

    Parameters
    ----------
    sy : System
        The lattice equations (s > 0).
    E2 : ndarray
        Dashpot strains per node (scaled deviation, eps_c).

    Returns
    -------
    ndarray
        The total strain E per node (scaled deviation, eps_c).

    Raises
    ------
    SimulationError
        When the tridiagonal solve fails.
    """
    diag = sy.r * (1.0 + 1.0 / sy.s) - sy.mesh.lap_diag
    rhs = sy.r * E2 / sy.s + sy.load
    rhs[0] += sy.ghost
    _, _, _, E, info = lapack.dgtsv(sy.lower, diag, sy.upper, rhs)
    if info != 0:
        raise SimulationError(f"tridiagonal solve failed (LAPACK dgtsv info={info})")
    return E


def advance(sy: System, st: State) -> State:
    """The tip bond breaks: fields re-read one site ahead, springs re-equilibrated if overdamped.

    Parameters
    ----------
    sy : System
        The lattice equations.
    st : State
        The state at the break.

    Returns
    -------
    State
        The state just after the break, in the frame of the new tip.
    """
    new = shift(sy, st)
    if sy.s > 0.0 and sy.mass == 0.0:
        E = elastic_response(sy, new.E2)
        return State(E, new.E2, new.P)
    return new


@dataclass(frozen=True)
class Interval:
    """One bond-breaking interval: the state just before the break, its duration and steps.

    Attributes
    ----------
    state : State
        The state at the break (or at ``t_cap`` when arrested).
    duration : float
        Time from the previous break, units of t0.
    steps : int
        Time steps taken.
    arrested : bool
        No break within the time cap: the crack stopped.
    """

    state: State
    duration: float
    steps: int
    arrested: bool


def interval(sy: System, cur: State, T_est: float, steps_per_break: int, f_c: float, t_cap: float) -> Interval:
    """Integrate from ``cur`` (just after a break) until the tip's E reaches f_c.

    Backward Euler for the first half step (the rows changed at the break), BDF2 after,
    ``steps_per_break`` steps of T_est/steps_per_break; past 1.5 T_est the step grows by 1.5
    per step so that a slowing crack is followed cheaply.

    Parameters
    ----------
    sy : System
        The lattice equations.
    cur : State
        The state just after a break.
    T_est : float
        Expected duration of the interval, t0 (sets the nominal step).
    steps_per_break : int
        Nominal steps per interval (time error O(steps^-2)).
    f_c : float
        The tip's breaking value of the scaled deviation E.
    t_cap : float
        Time after which the crack counts as arrested, t0.

    Returns
    -------
    Interval
        The state at the break, the interval's duration and steps; ``arrested`` when
        ``t_cap`` passes without a break.

    Raises
    ------
    SimulationError
        When a tridiagonal solve fails.
    """
    tip = sy.mesh.tip
    prev: State | None = None
    dt_prev = 0.0
    dt_nom = T_est / steps_per_break
    dt = 0.5 * dt_nom
    t = 0.0
    n = 0
    while True:
        new = step(sy, cur, prev, dt, dt_prev)
        n += 1
        g = float(new.E[tip] - f_c)
        if g <= 0.0:
            th, new = locate_break(sy, cur, prev, dt, dt_prev, f_c, g, new)
            return Interval(new, t + th * dt, n, False)
        prev, cur, dt_prev = cur, new, dt
        t += dt
        if t > t_cap:
            return Interval(cur, t, n, True)
        dt = dt_nom if t < 1.5 * T_est else 1.5 * dt
