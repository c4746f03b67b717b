"""Describe the machine a benchmark ran on (printed with every benchmark's figures)."""

from __future__ import annotations

import os
import platform
from typing import Any

import numpy as np
import scipy


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def describe() -> dict[str, Any]:
    """CPU, core count, memory, Python/numpy/scipy versions and the BLAS numpy uses."""
    info: dict[str, Any] = {
        "cpu": _cpu_model(),
        "cores": os.cpu_count(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
    }
    try:
        pages, size = os.sysconf("SC_PHYS_PAGES"), os.sysconf("SC_PAGE_SIZE")
        info["memory_GiB"] = round(pages * size / 2**30, 1)
    except (ValueError, OSError, AttributeError):
        info["memory_GiB"] = None
    try:
        cfg = np.show_config(mode="dicts")
        blas = cfg.get("Build Dependencies", {}).get("blas", {})
        info["blas"] = f"{blas.get('name', '?')} {blas.get('version', '')}".strip()
    except Exception:  # noqa: BLE001 - informational only; older numpy has no mode="dicts"
        info["blas"] = "unknown"
    info["OPENBLAS_CORETYPE"] = os.environ.get("OPENBLAS_CORETYPE")
    return info


def format_machine(info: dict[str, Any]) -> str:
    """One line describing the machine: CPU, cores, memory (GiB), Python, numpy, BLAS, scipy.

    Parameters
    ----------
    info : dict of str to object
        The description of :func:`describe`.

    Returns
    -------
    str
        The line, starting ``"machine: "``.
    """
    return (
        f"machine: {info['cpu']}, {info['cores']} cores, {info.get('memory_GiB')} GiB; "
        f"Python {info['python']}, numpy {info['numpy']} ({info['blas']}), scipy {info['scipy']}"
    )
