"""The simulator's string choices as ``Literal`` types (standard library only).

The command line offers them (``typing.get_args``) without importing numpy or scipy.
"""

from __future__ import annotations

from typing import Literal, get_args

Method = Literal["auto", "accelerated", "integrate"]
"""How :func:`gvfit.simulate.simulate` reaches the steady state: ``accelerated`` (the period
map), ``integrate`` (plain time integration) or ``auto`` (accelerated without inertia)."""
METHODS: tuple[str, ...] = get_args(Method)
