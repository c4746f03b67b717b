"""Whether G rises with V, as the model needs: said in data terms when it does not.

In the exact model ``G = G0 w_ratio(V/V0)`` rises monotonically with V (from the threshold
G0 to the top plateau), so

* G the same on every row, or V the same on every row, leaves no curve to fit: an error;
* G falling as V rises on every step (rows sorted by V, at least three velocities) cannot be
  fitted at all: an error (often swapped columns, or V written as a time);
* G falling with V overall but not everywhere (negative rank correlation) is fitted, but the
  model will not follow it: a warning that ``gvfit validate`` prints.
"""

from __future__ import annotations

import numpy as np

from gvfit.data.columns import Column
from gvfit.data.problems import ProblemLog

MIN_ROWS = 3


def trend_problems(
    V: np.ndarray, G: np.ndarray, lines: list[int], V_col: Column, G_col: Column, log: ProblemLog, group: str = ""
) -> None:
    """Errors for data whose G cannot rise with V (see the module notes).

    Parameters
    ----------
    V : numpy.ndarray
        Crack velocities of the group, m/s.
    G : numpy.ndarray
        Fracture energies of the group, J/m^2, same length as ``V``.
    lines : list of int
        File line of each row.
    V_col, G_col : Column
        The columns the problems name.
    log : ProblemLog
        Receives the problems (constant V, constant G, G falling throughout).
    group : str, optional
        Label of the group in the messages, e.g. ``" (formulation 'A')"``.
    """
    n = len(V)
    if n < 2:
        return
    first = lines[0]
    if np.all(V == V[0]):
        log.add(
            first,
            V_col.header,
            f"V is the same ({V[0]:.4g} m/s) on every row{group}: a G(V) curve needs several crack velocities",
        )
        return
    if np.all(G == G[0]):
        log.add(
            first,
            G_col.header,
            f"G is the same ({G[0]:.4g} J/m^2) on every row{group}: "
            "in the model G rises with V, so a constant G gives no curve to fit (a cell "
            "copied down the column?)",
        )
        return
    order = np.argsort(V, kind="stable")
    v, g = V[order], G[order]
    steps = np.diff(v) > 0
    if len(np.unique(v)) >= MIN_ROWS and np.all(np.diff(g)[steps] < 0):
        log.add(
            first,
            G_col.header,
            f"G falls as V rises on every row{group} (from {g[0]:.4g} J/m^2 at "
            f"{v[0]:.3g} m/s to {g[-1]:.4g} J/m^2 at {v[-1]:.3g} m/s): in this model G "
            "rises with V, so these data cannot be fitted; check that the V and G columns "
            "are not swapped and that V is a velocity, not a time",
        )


def spearman(x: np.ndarray, y: np.ndarray) -> float:
    """Spearman rank correlation (ties get their mean rank).

    Parameters
    ----------
    x, y : numpy.ndarray
        Paired samples of equal length.

    Returns
    -------
    float
        The rank correlation in [-1, 1]; 0 when either sample is constant.
    """

    def ranks(a: np.ndarray) -> np.ndarray:
        order = np.argsort(a, kind="stable")
        r = np.empty(len(a))
        r[order] = np.arange(len(a), dtype=float)
        for value in np.unique(a):
            same = a == value
            r[same] = r[same].mean()
        return r

    rx, ry = ranks(np.asarray(x, float)), ranks(np.asarray(y, float))
    sx, sy = rx.std(), ry.std()
    if sx == 0 or sy == 0:
        return 0.0
    return float(np.mean((rx - rx.mean()) * (ry - ry.mean())) / (sx * sy))


def trend_warning(V: np.ndarray, G: np.ndarray) -> str | None:
    """A warning when G tends to fall with V overall (rank correlation < 0), else None.

    Parameters
    ----------
    V : numpy.ndarray
        Crack velocities, m/s.
    G : numpy.ndarray
        Fracture energies, J/m^2, same length as ``V``.

    Returns
    -------
    str or None
        The warning, None for fewer than the minimum number of rows or a non-negative trend.
    """
    if len(V) < MIN_ROWS:
        return None
    rho = spearman(V, G)
    if rho >= 0:
        return None
    return (
        f"G tends to fall as V rises (Spearman rank correlation {rho:.2f} over {len(V)} "
        "rows); in the model G rises with V, so a fit cannot follow this trend"
    )
