"""Finding each column's role and unit from its header (rules from ``table.schema.json``)."""

from __future__ import annotations

from dataclasses import dataclass

from gvfit.data.names import RoleSpec, curve_roles, match, metadata_keys, split_header, table_roles
from gvfit.data.options import ReadOptions
from gvfit.data.problems import ProblemLog
from gvfit.data.raw import RawTable
from gvfit.data.schemas import validator
from gvfit.data.units import (
    UnitParseError,
    dimensionality_text,
    factor_to,
    has_dimension,
    parse_unit,
)
from gvfit.errors import keyword

IGNORE = "ignore"


@dataclass(frozen=True)
class Column:
    """One interpreted column.

    Attributes
    ----------
    index : int
        0-based position in the raw table.
    ref : str
        How an editor names it (``"2"`` or ``"B"``).
    header : str
        Header as written.
    role : str or None
        Table role (``"V"``, ``"G"``, ...) or None.
    metadata_key : str or None
        For a per-formulation metadata column, the metadata key.
    unit : str or None
        Unit text as written (or given by ``units=``).
    si_unit : str or None
        SI unit of the stored values.
    factor : float or None
        Multiplier from the column's unit to SI (numeric roles only).
    """

    index: int
    ref: str
    header: str
    role: str | None
    metadata_key: str | None
    unit: str | None
    si_unit: str | None
    factor: float | None

    @property
    def label(self) -> str:
        """The header, for messages."""
        return self.header


def _roles(section: str) -> dict[str, RoleSpec]:
    return table_roles() if section == "row" else curve_roles()


def _dimension_hint(unit_dim: str, section: str) -> str:
    for spec in _roles(section).values():
        if spec.dimension and spec.dimension != "dimensionless":
            try:
                if has_dimension(parse_unit(spec.si_unit or "")[1], unit_dim):
                    return f" (that is a unit of {spec.title}, role {spec.name!r})"
            except UnitParseError:
                continue
    return ""


def identify_columns(raw: RawTable, section: str, options: ReadOptions, log: ProblemLog) -> list[Column] | None:
    """Interpret every header of ``raw``; None if the table cannot be used at all.

    Parameters
    ----------
    raw : RawTable
        The table as read (headers, cells, file lines).
    section : {"row", "curve_row"}
        A crack-propagation table or a stress-strain curve.
    options : ReadOptions
        The read options; ``options.columns`` overrides the role of a named header.
    log : ProblemLog
        Collects the problems found (each naming file, line, column and rule).

    Returns
    -------
    list of Column or None
        Every column with its role (or metadata key) and unit factor to SI; None when the
        header breaks a rule that makes the rows unreadable (the problems are in ``log``).
    """
    roles = _roles(section)
    meta = metadata_keys() if section == "row" else {}
    cols: list[Column] = []
    failed: set[str] = set()  # roles of columns already reported, not to be called missing
    line = raw.header_line
    for i, header in enumerate(raw.header):
        ref = raw.column_refs[i]
        if not header:
            if any(r.cells[i] is not None for r in raw.rows):
                log.add(line, f"({ref})", f"column {ref} has values but no header; name it")
            continue
        name, unit = split_header(header, section)
        override = options.columns.get(header)
        role: str | None
        if override is not None:
            if override != IGNORE and override not in roles and override not in meta:
                kw = keyword("columns", {header: override})
                log.add(
                    line, header, f"{kw}: unknown role; valid: {', '.join([*roles, *meta, IGNORE])}", keywords=(kw,)
                )
                continue
            role = None if override == IGNORE else override
        else:
            role = match(name, section)
        key = None
        if role in meta and role not in roles:
            key, role = role, None
        elif role is None and override is None and section == "row":
            key = match(name, "metadata")
        if role:
            failed.add(role)
        given = options.units.get(header, options.units.get(role or key or "", None))
        if given is not None and unit is not None and given != unit:
            kw = keyword("units")
            log.add(line, header, f"header states unit {unit!r} but {kw} gives {given!r}", keywords=(kw,))
            continue
        unit = unit if unit is not None else given
        spec = roles.get(role) if role else (meta.get(key) if key else None)
        dim = spec.dimension if spec else None
        if spec is None or dim is None:
            if unit is not None and spec is not None:
                log.add(line, header, f"{spec.title} is not a quantity and takes no unit (found {unit!r})")
                continue
            cols.append(Column(i, ref, header, role, key, unit, None, None))
            continue
        if unit is None and dim != "dimensionless":
            kw = keyword("units", {role or key: "UNIT"})
            log.add(
                line,
                header,
                f"no unit in the header: {spec.title} needs a unit of "
                f"dimension {dim}; write e.g. '{name} [{spec.si_unit}]' or pass {kw}",
                keywords=(kw,),
            )
            continue
        factor = None
        if unit is not None:
            try:
                scale, u = parse_unit(unit)
            except UnitParseError as exc:
                log.add(line, header, str(exc))
                continue
            if not has_dimension(u, dim):
                ud = dimensionality_text(u)
                log.add(
                    line, header, f"unit {unit!r} is {ud}, but {spec.title} needs {dim}" + _dimension_hint(ud, section)
                )
                continue
            if role is not None:
                factor = factor_to(scale, u, spec.si_unit or "1")
        else:
            factor = 1.0
        cols.append(Column(i, ref, header, role, key, unit, spec.si_unit, factor))
    _check_roles(cols, failed, raw, section, log)
    return cols


def _check_roles(cols: list[Column], named: set[str], raw: RawTable, section: str, log: ProblemLog) -> None:
    by_role: dict[str, list[Column]] = {}
    for c in cols:
        name = c.role or c.metadata_key
        if name:
            by_role.setdefault(name, []).append(c)
    for name, cs in by_role.items():
        if len(cs) > 1:
            log.add(
                raw.header_line,
                cs[1].header,
                f"two columns have role {name!r}: {', '.join(repr(c.header) for c in cs)}; keep one or set columns=",
            )
    present = {c.role: c.header for c in cols if c.role}
    present.update({r: "" for r in named if r not in present})
    pointer = "/$defs/table_roles" if section == "row" else "/$defs/curve_roles"
    roles = _roles(section)
    for err in validator("table", pointer).iter_errors(present):
        if err.validator == "required":
            missing = str(err.message).split("'")[1]
            aliases = roles[missing].schema.get("x-aliases", [])
            rule = (
                f"no {roles[missing].title} column ({missing!r}); names recognised: "
                f"{', '.join(repr(a) for a in aliases)}"
            )
        else:
            rule = "needs a column of G, w or strain (fracture energy, energy density or applied strain)"
        log.add(raw.header_line, None, f"{rule}; the header has {', '.join(repr(h) for h in raw.header)}")
