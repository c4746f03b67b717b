r"""The nodes of a simulation in the frame of the tip: the lattice near the tip, coarse far away.

Positions p (units of x0) are measured from the tip site (p = 0, the first intact site).
Within ``|p| <= uniform`` every lattice site of spacing h is a node, so the discrete model is
simulated exactly there. Beyond, nodes are spaced geometrically (ratio ``stretch``) out to the
far ends: there the fields vary on the rear lengths (~sqrt(Lam), sqrt(Lam/lam), (1+s) nu)
which are >> h, the lattice is its own continuum limit, and the three-point second
difference on the stretched nodes is a second-order approximation of the lattice's
(h^2-accurate) second difference. This is what makes Lam = 1e9 (rear lengths ~3e4 x0)
affordable at h ~ 1e-2: a few thousand nodes instead of ~1e7 sites.

When the tip bond breaks, the tip moves one site ahead and every field is re-read at p + h:
exact (an index shift) on the lattice part, four-point Lagrange interpolation on the
stretched part (precomputed weights; its error is h * O(Delta^3 f'''') per break, far below
the discreteness error being measured).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gvfit._types import Array

IntArray = NDArray[np.intp]


@dataclass(frozen=True)
class Mesh:
    """Nodes, second-difference coefficients and the one-site shift of the tip frame.

    (D E)_k = lower_k E_{k-1} + diag_k E_k + upper_k E_{k+1} with E = 0 beyond the rear end and
    E = eps beyond the front end (``upper[-1]`` multiplies that eps).

    Attributes
    ----------
    h : float
        Lattice spacing a/x0.
    p : ndarray
        Node positions, units of x0, increasing; the tip site is p = 0.
    tip : int
        Index of p = 0.
    intact : ndarray of bool
        True ahead of the crack (p >= 0).
    lap_lower, lap_diag, lap_upper : ndarray
        The coefficients of the second difference D at each node, 1/x0^2.
    shift_idx : ndarray of int, shape (n, 4)
        Nodes whose values give the value at p_k + h.
    shift_w : ndarray, shape (n, 4)
        Their weights: the value at p_k + h is sum_j w_kj x[idx_kj] (exact index shift on the
        lattice part, four-point Lagrange interpolation beyond).
    shift_far : ndarray of bool
        Nodes whose p_k + h lies beyond the front end (they take the far-field value).
    """

    h: float
    p: Array
    tip: int
    intact: NDArray[np.bool_]
    lap_lower: Array
    lap_diag: Array
    lap_upper: Array
    shift_idx: IntArray
    shift_w: Array
    shift_far: NDArray[np.bool_]

    @property
    def size(self) -> int:
        """Number of nodes."""
        return int(self.p.size)

    def shift(self, x: Array, far: float) -> Array:
        """Field x re-read at p + h (the tip moved one site ahead); ``far`` beyond the front end.

        Parameters
        ----------
        x : ndarray
            A field at the nodes.
        far : float
            The field's value beyond the front end.

        Returns
        -------
        ndarray
            The field at p + h at every node.
        """
        out = np.einsum("kj,kj->k", self.shift_w, x[self.shift_idx])
        out[self.shift_far] = far
        return out


def _side(h: float, uniform: float, extent: float, stretch: float) -> Array:
    """Positive distances of the nodes on one side: lattice sites to ``uniform``, then geometric."""
    n_u = int(np.floor(min(uniform, extent) / h + 1e-9))
    d = list(h * np.arange(1, n_u + 1))
    last, step = (d[-1] if d else 0.0), h
    while last < extent:
        step *= stretch
        last += step
        d.append(last)
    return np.asarray(d)


def build_mesh(h: float, rear: float, front: float, uniform_rear: float, uniform_front: float, stretch: float) -> Mesh:
    """Nodes from -rear to +front around the tip, lattice spacing h within the uniform parts.

    Parameters
    ----------
    h : float
        Lattice spacing a/x0 > 0.
    rear, front : float
        Extent of the domain behind and ahead of the tip, x0.
    uniform_rear, uniform_front : float
        Extent of the exact-lattice part on each side, x0.
    stretch : float
        Ratio of consecutive spacings beyond the lattice part, > 1.

    Returns
    -------
    Mesh
        The nodes, second-difference coefficients and shift weights.

    Raises
    ------
    ValueError
        When h, rear or front is not > 0 or stretch is not > 1.
    """
    if not (h > 0 and rear > 0 and front > 0 and stretch > 1):
        raise ValueError(
            f"mesh needs h, rear, front > 0 and stretch > 1; got h={h!r}, rear={rear!r}, "
            f"front={front!r}, stretch={stretch!r}"
        )
    dr = _side(h, uniform_rear, rear, stretch)
    df = _side(h, uniform_front, front, stretch)
    p = np.concatenate([-dr[::-1], [0.0], df])
    tip = dr.size
    gap = np.diff(p)
    left = np.concatenate([[gap[0]], gap])  # spacing to the left neighbour (ghost at the rear end)
    right = np.concatenate([gap, [gap[-1]]])  # spacing to the right neighbour (ghost at the front end)
    lower = 2.0 / (left * (left + right))
    upper = 2.0 / (right * (left + right))
    diag = -(lower + upper)
    idx, w, far = _shift_weights(p, h)
    return Mesh(
        h=h,
        p=p,
        tip=tip,
        intact=p >= 0,
        lap_lower=lower,
        lap_diag=diag,
        lap_upper=upper,
        shift_idx=idx,
        shift_w=w,
        shift_far=far,
    )


def _shift_weights(p: Array, h: float) -> tuple[IntArray, Array, NDArray[np.bool_]]:
    n = p.size
    q = p + h
    far = q > p[-1] + 1e-12 * h
    j = np.clip(np.searchsorted(p, q, side="right") - 1, 0, n - 1)
    on_node = np.abs(p[j] - q) <= 1e-9 * h
    idx = np.clip(j[:, None] + np.arange(-1, 3)[None, :], 0, n - 1)
    # keep four distinct nodes at the ends
    idx = np.where(idx[:, :1] == 0, np.arange(4)[None, :], idx)
    idx = np.where(idx[:, -1:] == n - 1, n - 4 + np.arange(4)[None, :], idx)
    x = p[idx]
    w = np.ones_like(x)
    for a in range(4):
        for b in range(4):
            if a != b:
                w[:, a] *= (q - x[:, b]) / (x[:, a] - x[:, b])
    exact = np.zeros_like(w)
    exact[:, 0] = 1.0
    idx = np.where(on_node[:, None], np.concatenate([j[:, None], j[:, None], j[:, None], j[:, None]], axis=1), idx)
    w = np.where(on_node[:, None], exact, w)
    return idx.astype(np.intp), w, far
