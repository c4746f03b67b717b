"""Column headers and metadata keys: splitting off the unit, and matching names to roles.

The names labs use for each column role and metadata key are the ``x-aliases`` of
``table.schema.json`` and ``measurement_metadata.schema.json``; nothing is listed here.
Matching ignores case (except for one-letter names: ``L`` is the sample height, ``l`` is
not), surrounding space, and treats ``_``, ``-`` and runs of spaces alike.
A header is ``name``, ``name [unit]``, ``name (unit)`` or ``name / unit`` (ISO 80000 style,
spaces around the slash: ``tearing energy / J m^-2``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache
from typing import Any

from gvfit.data.schemas import load_schema

_UNIT_FORMS = (
    re.compile(r"^(?P<name>.*?)\s*\[(?P<unit>[^\[\]]*)\]\s*$"),
    re.compile(r"^(?P<name>.*?)\s*\((?P<unit>[^()]*)\)\s*$"),
    re.compile(r"^(?P<name>.*?)\s+/\s+(?P<unit>.+?)\s*$"),
)


def normalise(name: str) -> str:
    """The form in which names are compared.

    Parameters
    ----------
    name : str
        A column name, metadata key or alias.

    Returns
    -------
    str
        Stripped, runs of spaces, ``_`` and ``-`` made one space, lower-cased unless a single
        character (``G`` and ``g`` stay different).
    """
    n = re.sub(r"[\s_\-]+", " ", name.strip())
    return n if len(n) == 1 else n.lower()


@dataclass(frozen=True)
class RoleSpec:
    """What a schema says about one column role or metadata key.

    Attributes
    ----------
    name : str
        The role or metadata key as the schema names it.
    schema : dict[str, Any]
        The schema's entry for it (with its ``x-dimension`` and ``x-si-unit`` extensions).
    """

    name: str
    schema: dict[str, Any]

    @property
    def dimension(self) -> str | None:
        """The pint dimensionality its unit must have; None for non-numeric entries."""
        return self.schema.get("x-dimension")

    @property
    def si_unit(self) -> str | None:
        """SI unit values are stored in."""
        return self.schema.get("x-si-unit")

    @property
    def title(self) -> str:
        """Human-readable name."""
        return str(self.schema.get("title", self.name))


def _alias_table(props: dict[str, Any]) -> dict[str, str]:
    table: dict[str, str] = {}
    for key, spec in props.items():
        for alias in [key, *spec.get("x-aliases", [])]:
            table.setdefault(normalise(alias), key)
    return table


@cache
def _roles(section: str) -> tuple[dict[str, RoleSpec], dict[str, str]]:
    if section == "metadata":
        props = load_schema("measurement_metadata")["properties"]
    else:
        props = load_schema("table")["$defs"][section]["properties"]
    return {k: RoleSpec(k, v) for k, v in props.items()}, _alias_table(props)


def table_roles() -> dict[str, RoleSpec]:
    """Column roles of a crack-propagation table (``$defs/row`` of the table schema)."""
    return _roles("row")[0]


def curve_roles() -> dict[str, RoleSpec]:
    """Column roles of a stress-strain curve (``$defs/curve_row``)."""
    return _roles("curve_row")[0]


def metadata_keys() -> dict[str, RoleSpec]:
    """Metadata keys (properties of the metadata schema)."""
    return _roles("metadata")[0]


def match(name: str, section: str) -> str | None:
    """The role/key that ``name`` is an alias of in ``section``, or None.

    ``section`` is "row", "curve_row" or "metadata".

    Parameters
    ----------
    name : str
        A column name or metadata key as written.
    section : {"row", "curve_row", "metadata"}
        Which table of roles/keys to look in.

    Returns
    -------
    str or None
        The canonical role or key, None if ``name`` is not one of its aliases.
    """
    return _roles(section)[1].get(normalise(name))


def split_header(header: str, section: str) -> tuple[str, str | None]:
    """Split a header into name and unit text (None when it states no unit).

    A header that is itself a known name (``u(G)``, ``<M>``) is not split.

    Parameters
    ----------
    header : str
        A column header such as ``"V [mm/s]"``, ``"G (J/m^2)"`` or ``"G"``.
    section : {"row", "curve_row", "metadata"}
        The table of names that decides whether the whole header is itself a name.

    Returns
    -------
    name : str
        The name part, stripped.
    unit : str or None
        The unit text, None when the header states no unit.
    """
    h = header.strip()
    if match(h, section) is not None or match(h, "metadata") is not None:
        return h, None
    for form in _UNIT_FORMS:
        m = form.match(h)
        if m and m.group("name").strip():
            return m.group("name").strip(), m.group("unit").strip()
    return h, None
