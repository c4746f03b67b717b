"""Comparisons from one joint posterior: P(G_c,A > G_c,B) and rankings, from paired draws.

Groups fitted jointly share parameters, so their G_c are correlated; multiplying separate
posteriors would ignore that. Here every draw is one joint state: the probabilities and
rank frequencies are Monte-Carlo averages over the same draws (standard error
sqrt(p (1 - p)/n_eff), n_eff <= the number of draws).
"""

from __future__ import annotations

import numpy as np

from gvfit.fitting.errors import FitError
from gvfit.fitting.joint_record import JointResult


def _draws(result: JointResult, name: str, quantity: str) -> np.ndarray:
    key = f"{quantity}[{name}]"
    if key not in result.samples:
        have = sorted(k[len(quantity) + 1 : -1] for k in result.samples if k.startswith(quantity + "["))
        raise FitError(f"no {quantity} draws for {name!r}; groups/pools: {have}", value=name)
    return np.asarray(result.samples[key])


def probability_greater(result: JointResult, a: str, b: str, quantity: str = "G_c") -> float:
    """P(quantity_a > quantity_b) over the joint posterior's paired draws (a, b: group or pool).

    Parameters
    ----------
    result : JointResult
        A joint fit with posterior draws.
    a, b : str
        Group or pool names.
    quantity : str, optional
        The quantity compared, e.g. ``"G_c"`` (J/m^2).

    Returns
    -------
    float
        The fraction of paired draws with quantity_a > quantity_b.
    """
    return float(np.mean(_draws(result, a, quantity) > _draws(result, b, quantity)))


def rank_probabilities(result: JointResult, names: list[str], quantity: str = "G_c") -> dict[str, list[float]]:
    """For each name, the posterior probability of each rank (0 = highest quantity).

    Parameters
    ----------
    result : JointResult
        A joint fit with posterior draws.
    names : list of str
        Group or pool names to rank.
    quantity : str, optional
        The quantity ranked, e.g. ``"G_c"`` (J/m^2).

    Returns
    -------
    dict of str to list of float
        Per name, P(rank r) for r = 0 .. len(names) - 1.
    """
    x = np.stack([_draws(result, n, quantity) for n in names], axis=1)
    ranks = np.argsort(np.argsort(-x, axis=1), axis=1)
    return {n: [float(np.mean(ranks[:, i] == r)) for r in range(len(names))] for i, n in enumerate(names)}
