"""The fit's string choices as ``Literal`` types: the one home of each set of names.

Standard library only, so that the command line can offer them (``typing.get_args``)
without importing numpy, lmfit or emcee.
"""

from __future__ import annotations

from typing import Literal, get_args

NoiseModel = Literal["lognormal", "errors-in-variables", "student-t"]
"""Noise models of the likelihood (see :mod:`gvfit.fitting.likelihood`)."""
NOISE_MODELS: tuple[str, ...] = get_args(NoiseModel)

NoiseChoice = Literal["auto", "lognormal", "errors-in-variables", "student-t"]
"""What :func:`gvfit.fit` accepts as ``noise``: one noise model, or ``auto`` (errors in
variables where the model is sampled in the data coordinates, else log-normal; see
:func:`gvfit.fitting.api.resolve_noise`)."""
NOISE_CHOICES: tuple[str, ...] = get_args(NoiseChoice)

ModelName = Literal["zener", "kelvin-voigt"]
"""Models a likelihood is built for."""
MODEL_NAMES: tuple[str, ...] = get_args(ModelName)

ModelChoice = Literal["zener", "kelvin-voigt", "auto"]
"""What :func:`gvfit.fit` accepts as ``model``: one model, or ``auto`` (the BIC picks)."""
MODEL_CHOICES: tuple[str, ...] = get_args(ModelChoice)

ShiftKind = Literal["none", "wlf", "arrhenius", "free"]
"""How a joint fit shifts V0 with temperature (see :mod:`gvfit.fitting.joint_objective`)."""
SHIFT_KINDS: tuple[str, ...] = get_args(ShiftKind)
