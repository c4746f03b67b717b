"""``load_dma``: a DMA frequency (and temperature) sweep -> :class:`DMASweep` in SI units.

A table (any format :func:`gvfit.data.load` reads: .csv .tsv .txt .xlsx .json) with columns

================  ==============================================  ==========================
role              accepted headers (case-insensitive)             unit (required)
================  ==============================================  ==========================
frequency         f, freq, frequency                              Hz, kHz, 1/s: omega = 2 pi f
                  omega, angular frequency (or any unit rad/s)    rad/s: omega as given
storage           E', E_storage, storage modulus                  Pa, kPa, MPa, GPa
loss              E'', E", E_loss, loss modulus                   same
magnitude         |E*|, E*, complex modulus                       same (with tan delta)
tan_delta         tan delta, tan_delta, tand, tan δ               dimensionless (no unit)
temperature       T, temperature                                  degC, K (or ``temperature=``)
u_storage ...     u(E'), u(E''): standard uncertainties           as the modulus
================  ==============================================  ==========================

Either E' and E'' or |E*| and tan delta, never both pairs. The rules are those of G-V files:
every cell a finite number, a unit on every dimensional column, values > 0; every problem is
collected with file, line and column and raised together as one
:class:`gvfit.data.problems.DataError`. Nothing is dropped or clipped.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from gvfit._types import Array
from gvfit.data.cells import Decimal, parse_number
from gvfit.data.options import ReadOptions
from gvfit.data.problems import ProblemLog
from gvfit.data.read import read_raw
from gvfit.data.units import UnitParseError, has_dimension, parse_unit, quantity_to_si, split_quantity

_ROLES: dict[str, tuple[str, ...]] = {
    "frequency": ("f", "freq", "frequency"),
    "omega": ("omega", "ω", "angular frequency", "angular_frequency"),
    "storage": ("e'", "e_storage", "storage modulus", "storage_modulus", "e_prime"),
    "loss": ("e''", 'e"', "e_loss", "loss modulus", "loss_modulus", "e_double_prime"),
    "magnitude": ("|e*|", "e*", "complex modulus", "complex_modulus", "|e|"),
    "tan_delta": ("tan delta", "tan_delta", "tand", "tan δ", "tanδ", "tan(delta)", "loss factor"),
    "temperature": ("t", "temperature", "temp"),
    "u_storage": ("u(e')",),
    "u_loss": ("u(e'')", 'u(e")'),
}
_UNIT = re.compile(r"^(?P<name>.*?)\s*(?:\[(?P<u1>[^\]]*)\]|\((?P<u2>[^)]*)\)|/\s*(?P<u3>[^/]+))\s*$")


@dataclass(frozen=True)
class DMASweep:
    """A DMA sweep in SI units, one entry per measured point (file order).

    Attributes
    ----------
    omega : Array
        Angular frequency, rad/s.
    temperature : Array
        Temperature of each point, K.
    ln_storage : Array
        ln E' (E' in Pa).
    ln_loss : Array
        ln E'' (E'' in Pa).
    u_ln_storage : Array
        sd of ln E' from the file (u(E')/E'; zeros when absent).
    u_ln_loss : Array
        sd of ln E'' from the file (u(E'')/E''; zeros when absent).
    file : str
        The file as the user named it.
    sha256 : str
        SHA-256 hex digest of the file's bytes.
    lines : NDArray[np.int64]
        1-based line (spreadsheet row) of each point in the file.
    """

    omega: Array
    temperature: Array
    ln_storage: Array
    ln_loss: Array
    u_ln_storage: Array
    u_ln_loss: Array
    file: str
    sha256: str
    lines: NDArray[np.int64]

    @property
    def n(self) -> int:
        """Number of points."""
        return int(self.omega.size)

    @property
    def storage(self) -> Array:
        """E', Pa."""
        return np.exp(self.ln_storage)

    @property
    def loss(self) -> Array:
        """E'', Pa."""
        return np.exp(self.ln_loss)


def _role(header: str) -> tuple[str | None, str | None]:
    h = header.strip()
    low = h.lower()
    for role, names in _ROLES.items():
        if low in names:
            return role, None
    m = _UNIT.match(h)
    if m:
        name = m.group("name").strip().lower()
        unit = next(u for u in (m.group("u1"), m.group("u2"), m.group("u3")) if u is not None).strip()
        for role, names in _ROLES.items():
            if name in names:
                return role, unit
    return None, None


def load_dma(
    path: str | os.PathLike[str],
    *,
    temperature: str | None = None,
    sheet: str | None = None,
    decimal: Decimal = ".",
    delimiter: str | None = None,
) -> DMASweep:
    """Read a DMA sweep (see the module table for columns and rules).

    Parameters
    ----------
    path : str or path-like
        The table.
    temperature : str, optional
        The sweep's temperature as a quantity (``"23 degC"``) when the table has no
        temperature column.
    sheet, decimal, delimiter
        As for :func:`gvfit.data.load`.

    Returns
    -------
    DMASweep
        Angular frequency (rad/s), temperature (K), ln E' and ln E'' (E in Pa) and their
        uncertainties per row, with the file, its hash and the rows' lines.

    Raises
    ------
    DataError
        Every problem found, each naming file, line, column and rule.
    """
    p = Path(path)
    log = ProblemLog(str(path))
    raw, digest = read_raw(p, ReadOptions(sheet=sheet, decimal=decimal, delimiter=delimiter), log)
    if raw is None or digest is None:
        log.raise_if_any()
        raise AssertionError("unreachable: read_raw returned no table without a problem")
    cols: dict[str, tuple[int, str, float, str]] = {}  # role -> (index, header, factor, unit)
    for i, h in enumerate(raw.header):
        role, unit = _role(h)
        if role is None:
            continue
        if role in cols:
            log.add(raw.header_line, h, f"a second {role} column (first: {cols[role][1]!r})")
            continue
        if role == "tan_delta":
            if unit not in (None, "", "-", "1"):
                log.add(raw.header_line, h, f"tan delta is dimensionless; unit {unit!r} given")
            cols[role] = (i, h, 1.0, "1")
            continue
        if unit is None:
            log.add(raw.header_line, h, f"{role} needs a unit in the header, e.g. '{h} [MPa]' or '{h} [Hz]'")
            continue
        try:
            scale, u = parse_unit(unit)
        except UnitParseError as exc:
            log.add(raw.header_line, h, str(exc))
            continue
        if role in ("frequency", "omega"):
            if has_dimension(u, "1/[time]"):
                angular = "rad" in unit or role == "omega"
                factor = scale * float(quantity_to_si(1.0, str(u), "1/s")) * (1.0 if angular else 2.0 * math.pi)
                cols["omega"] = (i, h, factor, unit)
            else:
                log.add(raw.header_line, h, f"unit {unit!r} is not a frequency (Hz, 1/s, rad/s)")
        elif role == "temperature":
            if not has_dimension(u, "[temperature]"):
                log.add(raw.header_line, h, f"unit {unit!r} is not a temperature (degC, K)")
            else:
                cols[role] = (i, h, math.nan, unit)
        else:
            if not has_dimension(u, "[mass] / [length] / [time] ** 2"):
                log.add(raw.header_line, h, f"unit {unit!r} is not a modulus (Pa, MPa, ...)")
            else:
                cols[role] = (i, h, scale * float(quantity_to_si(1.0, str(u), "Pa")), unit)
    pairs = ("storage" in cols and "loss" in cols, "magnitude" in cols and "tan_delta" in cols)
    where = raw.header_line
    if "omega" not in cols and not any(p.column for p in log.problems):
        log.add(where, None, "no frequency column (f [Hz] or omega [rad/s])")
    if pairs[0] and pairs[1]:
        log.add(where, None, "give either E' and E'' or |E*| and tan delta, not both")
    elif not any(pairs) and not log:
        log.add(where, None, "needs E' and E'' columns, or |E*| and tan delta (headers with units, e.g. \"E' [MPa]\")")
    T_fixed = None
    if "temperature" not in cols:
        if temperature is None:
            log.add(where, None, "no temperature column (T [degC]) and no temperature= given")
        else:
            q = split_quantity(temperature)
            try:
                T_fixed = quantity_to_si(q[0], q[1], "K") if q else None
            except UnitParseError as exc:
                log.add(None, None, f"temperature={temperature!r}: {exc}")
            if q is None or (T_fixed is not None and not T_fixed > 0):
                log.add(None, None, f"temperature={temperature!r} must be a quantity above 0 K, e.g. '23 degC'")
    log.raise_if_any()
    values: dict[str, list[float]] = {r: [] for r in cols}
    lines: list[int] = []
    for row in raw.rows:
        ok = True
        got: dict[str, float] = {}
        for role, (i, h, factor, unit) in cols.items():
            cell = row.cells[i] if i < len(row.cells) else None
            v = parse_number(cell, decimal)
            if isinstance(v, str):
                log.add(row.line, h, v)
                ok = False
                continue
            if role == "temperature":
                try:
                    v = quantity_to_si(v, unit, "K")
                except UnitParseError as exc:
                    log.add(row.line, h, str(exc))
                    ok = False
                    continue
            else:
                v = v * factor
            if not v > 0:
                rule = "must be > 0 K" if role == "temperature" else "must be > 0"
                log.add(row.line, h, f"{cell!r} {rule}")
                ok = False
            got[role] = v
        if ok:
            for r, v in got.items():
                values[r].append(v)
            lines.append(row.line)
    if not raw.rows:
        log.add(where, None, "has no data rows")
    log.raise_if_any()
    a = {r: np.asarray(v, dtype=float) for r, v in values.items()}
    if "storage" in a:
        Es, El = a["storage"], a["loss"]
    else:
        Es = a["magnitude"] / np.sqrt(1.0 + a["tan_delta"] ** 2)
        El = Es * a["tan_delta"]
    T = a["temperature"] if "temperature" in a else np.full(Es.size, T_fixed)
    zeros = np.zeros(Es.size)
    u_s = a["u_storage"] / Es if "u_storage" in a else zeros
    u_l = a["u_loss"] / El if "u_loss" in a else zeros
    return DMASweep(
        omega=a["omega"],
        temperature=T,
        ln_storage=np.log(Es),
        ln_loss=np.log(El),
        u_ln_storage=u_s,
        u_ln_loss=u_l,
        file=str(path),
        sha256=digest,
        lines=np.asarray(lines, dtype=np.int64),
    )
