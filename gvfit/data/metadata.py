"""Measurement metadata from its sources, checked against the metadata schema and merged.

Sources: the sidecar ``<name>.json``, a JSON table's ``metadata`` object, ``# key: value``
header comment lines, keyword arguments / command-line flags, and per-formulation columns of
a long-format table. The same key given two different values by two sources is an error
naming both; equal values (``10 mm`` and ``1 cm``) agree. Dimensional quantities must carry
a unit; each is stored in SI together with the text it was written as.
"""

from __future__ import annotations

import difflib
import json
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from gvfit.data.names import RoleSpec, match, metadata_keys, normalise
from gvfit.data.problems import ProblemLog
from gvfit.data.schemas import rule_text, subschema_validator, validator
from gvfit.data.units import (
    UnitParseError,
    dimensionality_text,
    has_dimension,
    parse_unit,
    quantity_to_si,
    split_quantity,
)
from gvfit.errors import Keyword

MetadataValue = float | int | str | bool | dict[str, Any]


@dataclass(frozen=True)
class Source:
    """Where a metadata value was given: a file and line, and a label for messages.

    Attributes
    ----------
    label : str
        How messages name the place, e.g. ``column 'T', line 4``.
    file : str
        The file as the user named it.
    line : int | None
        1-based line of the value; None where it has no single line.
    """

    label: str
    file: str
    line: int | None = None


@dataclass(frozen=True)
class MetadataEntry:
    """One metadata value.

    Attributes
    ----------
    key : str
        Property name in ``measurement_metadata.schema.json``.
    value : float, int, str, bool or dict
        SI value for quantities (``unit`` says which), else the value itself.
    unit : str or None
        SI unit of a quantity (``"1"`` if dimensionless); None for other values.
    text : str
        The value as it was written (``"10 mm"``).
    source : Source
        Where it was given.
    """

    key: str
    value: MetadataValue
    unit: str | None
    text: str
    source: Source

    def __str__(self) -> str:
        if self.unit is None:
            return f"{self.key} = {self.text}"
        unit = "" if self.unit == "1" else f" {self.unit}"
        shown = f"{self.value:.6g}{unit}" if isinstance(self.value, float) else self.text
        return f"{self.key} = {self.text}" + ("" if shown == self.text else f" ({shown})")


def _is_quantity_spec(spec: RoleSpec) -> bool:
    return spec.schema.get("$ref") == "#/$defs/quantity"


# the unit a lab would write, for "write it with one, e.g. ..." (10 mm, not 10 m)
_EXAMPLE_UNITS = {"m": "mm", "Pa": "MPa", "K": "degC"}


def _quantity(
    spec: RoleSpec, raw: Any, source: Source, log: ProblemLog, numbers_are_si: bool = False
) -> MetadataEntry | None:
    key, dim, si = spec.name, spec.dimension or "dimensionless", spec.si_unit or "1"

    def bad(rule: str) -> MetadataEntry | None:  # None: the problem is in the log
        log.add(source.line, None, f"metadata {key} ({source.label}): {rule}", source.file)
        return None

    if numbers_are_si and not isinstance(raw, (str, dict)):
        # a Python value (number, pint Quantity): the one parser of Python quantities, where a
        # plain number is SI as everywhere else in Python; text keeps the file's rules below
        from gvfit.data.quantity import QuantityError, to_si

        try:
            value = to_si(raw, si, f"metadata {key}")
        except QuantityError as exc:
            return bad(exc.reason)
        text = f"{raw.magnitude} {raw.units:~}" if hasattr(raw, "units") else repr(raw)
        return _checked(spec, value, text, source, bad)
    if hasattr(raw, "magnitude") and hasattr(raw, "units"):  # a pint Quantity
        raw = {"value": float(raw.magnitude), "unit": f"{raw.units:~}"}
    if isinstance(raw, bool):
        return bad(f"{raw!r} is not a quantity")
    if isinstance(raw, (int, float)):
        number, unit_text, text = float(raw), "", repr(raw)
    elif isinstance(raw, dict):
        number, unit_text = float(raw["value"]), str(raw["unit"])
        text = f"{raw['value']} {unit_text}"
    else:
        text = str(raw).strip()
        split = split_quantity(text)
        if split is None:
            return bad(f"{text!r} is not a number followed by a unit (e.g. '10 mm')")
        number, unit_text = split
    if not math.isfinite(number):
        return bad(f"{text!r} is not a finite number")
    if not unit_text.strip() and dim != "dimensionless":
        return bad(
            f"{text!r} has no unit; write it with one, e.g. "
            f"'{text} {_EXAMPLE_UNITS.get(si, si)}' "
            f"(needs a unit of dimension {dim})"
        )
    try:
        _, unit = parse_unit(unit_text)
        if not has_dimension(unit, dim):
            return bad(f"unit {unit_text!r} is {dimensionality_text(unit)}; {key} needs {dim}")
        value = quantity_to_si(number, unit_text, si)
    except UnitParseError as exc:
        return bad(str(exc))
    return _checked(spec, value, text, source, bad)


def _checked(spec: RoleSpec, value: float, text: str, source: Source, bad: Any) -> MetadataEntry | None:
    """The entry of an SI ``value``, or None (logged by ``bad``) if the schema's x-si refuses it."""
    si = spec.si_unit or "1"
    if not math.isfinite(value):
        return bad(f"{text!r} is not a finite number")
    for err in subschema_validator(spec.schema.get("x-si", {})).iter_errors(value):
        return bad(f"{text} = {value:.6g} {si} {rule_text(err)}")
    return MetadataEntry(spec.name, value, si, text, source)


def text_value(key: str, text: str) -> Any:
    """A metadata value written as text (``"true"``, ``"1955"``) in the type the schema wants.

    Text that does not read as that type is returned as it is: the check of the value then
    says what is wrong with it. An unknown key returns the text.

    Parameters
    ----------
    key : str
        The metadata key (canonical name, e.g. ``"sample_height"``).
    text : str
        The value as written in a comment line or cell.

    Returns
    -------
    object
        The value as bool, int, float or str, as the schema types the key; the text itself when
        it does not read as that type or the key is unknown.
    """
    spec = metadata_keys().get(key)
    return text if spec is None else _coerce_text(spec, text)


def _coerce_text(spec: RoleSpec, text: str) -> Any:
    """A header-comment value (always text) in the type the schema wants."""
    kind = spec.schema.get("type")
    if kind == "boolean":
        low = text.strip().lower()
        return {"true": True, "yes": True, "false": False, "no": False}.get(low, text)
    if kind == "integer":
        try:
            return int(text.strip())
        except ValueError:
            return text
    if kind == "object":
        try:
            return json.loads(text)
        except ValueError:
            return text
    return text.strip()


def entries_from_mapping(
    mapping: Mapping[str, Any],
    source: Source,
    log: ProblemLog,
    key_lines: Mapping[str, int] | None = None,
    from_text: bool = False,
    numbers_are_si: bool = False,
) -> dict[str, MetadataEntry]:
    """Check and convert a mapping of metadata (sidecar, inline JSON, keyword arguments).

    Parameters
    ----------
    mapping : mapping of str to object
        Metadata key -> value (None values are skipped); keys are checked against the
        metadata schema, with a suggestion for a misspelt one.
    source : Source
        Where the mapping was given (label, file, line), for messages.
    log : ProblemLog
        Collects the problems found (each naming file, line, column and rule).
    key_lines : mapping of str to int, optional
        The file line of each key, when known (else ``source.line``).
    from_text : bool
        Values are text to be coerced to the schema's types (header comments, CLI flags).
    numbers_are_si : bool
        Python values (keyword arguments): a plain number of a quantity is in its SI unit and
        a pint Quantity is converted, both by :func:`gvfit.data.quantity.to_si`. Otherwise
        (files) a number without a unit is refused unless dimensionless.

    Returns
    -------
    dict of str to MetadataEntry
        The valid entries by canonical key, values in SI units.
    """
    keys = metadata_keys()
    out: dict[str, MetadataEntry] = {}
    for key, raw in mapping.items():
        src = Source(source.label, source.file, (key_lines or {}).get(key, source.line))
        if raw is None:
            continue
        if key not in keys:
            guess = match(key, "metadata") or next(
                iter(difflib.get_close_matches(key, list(keys), n=1, cutoff=0.8)), None
            )
            hint = (
                f"; did you mean {guess!r}?"
                if guess
                else f"; known keys: {', '.join(keys)} (free-form values go in 'extra')"
            )
            log.add(src.line, None, f"unknown metadata key {key!r} ({source.label}){hint}", src.file)
            continue
        spec = keys[key]
        if from_text and isinstance(raw, str):
            raw = _coerce_text(spec, raw)
        is_pint = hasattr(raw, "magnitude") and hasattr(raw, "units")
        if _is_quantity_spec(spec):
            if not is_pint and any(validator("measurement_metadata").iter_errors({key: raw})):
                log.add(
                    src.line,
                    None,
                    f"metadata {key} ({source.label}): {raw!r} is not a "
                    'quantity: write \'10 mm\' or {"value": 10, "unit": "mm"}',
                    src.file,
                )
                continue
            entry = _quantity(spec, raw, src, log, numbers_are_si)
            if entry is not None:
                out[key] = entry
            continue
        if is_pint:
            log.add(
                src.line, None, f"metadata {key} ({source.label}): {raw} is a quantity, but {key} is not one", src.file
            )
            continue
        errs = list(validator("measurement_metadata").iter_errors({key: raw}))
        for err in errs:
            log.add(src.line, None, f"metadata {key} ({source.label}): {raw!r} {rule_text(err)}", src.file)
        if not errs:
            text = raw if isinstance(raw, str) else json.dumps(raw)
            out[key] = MetadataEntry(key, raw, None, text, src)
    return out


KEYWORD_ARGUMENTS = Keyword("metadata", None, "keyword argument")
"""The label of metadata given as keyword arguments (``load(path, sample_height="10 mm")``)."""


def keyword_entries(metadata: Mapping[str, Any], log: ProblemLog) -> dict[str, MetadataEntry]:
    """Check and convert the metadata given as keyword arguments of :func:`gvfit.load`.

    Their problems name the source as :data:`KEYWORD_ARGUMENTS` (a caller that gives them
    otherwise, as the command line does, says it its own way).

    Parameters
    ----------
    metadata : mapping of str to object
        The metadata keyword arguments: plain numbers in SI units (as in :func:`gvfit.fit`),
        strings with units, or pint quantities.
    log : ProblemLog
        Receives a problem for each unknown key or invalid value.

    Returns
    -------
    dict of str to MetadataEntry
        The valid entries, by canonical key.
    """
    log.names(KEYWORD_ARGUMENTS)
    return entries_from_mapping(dict(metadata), Source(KEYWORD_ARGUMENTS.text, ""), log, numbers_are_si=True)


def entries_from_comments(comments: Iterable[tuple[int, str]], file: str, log: ProblemLog) -> dict[str, MetadataEntry]:
    """``# key: value`` / ``# key = value`` comment lines whose key is a metadata key or alias.

    Other comment lines are free text (kept in the provenance, not interpreted).

    Parameters
    ----------
    comments : iterable of (int, str)
        The file's comment lines: line number and text without the comment mark.
    file : str
        How problems and sources name the file.
    log : ProblemLog
        Receives invalid values and comment lines that disagree on a key.

    Returns
    -------
    dict of str to MetadataEntry
        The entries by canonical key (the first of disagreeing lines kept).
    """
    out: dict[str, MetadataEntry] = {}
    for line, text in comments:
        sep = min((i for i in (text.find(":"), text.find("=")) if i > 0), default=-1)
        if sep < 0:
            continue
        key = match(text[:sep], "metadata")
        if key is None:
            continue
        src = Source(f"header line {line}", file, line)
        got = entries_from_mapping({key: text[sep + 1 :].strip()}, src, log, from_text=True)
        for k, entry in got.items():
            if k in out and not same_value(out[k], entry):
                _conflict(out[k], entry, log)
            else:
                out.setdefault(k, entry)
    return out


def same_value(a: MetadataEntry, b: MetadataEntry) -> bool:
    """Whether two entries say the same (SI values equal to 1e-12 relative).

    Parameters
    ----------
    a, b : MetadataEntry
        The entries to compare.

    Returns
    -------
    bool
        Whether their values agree (floats to 1e-12 relative, others exactly).
    """
    if isinstance(a.value, float) and isinstance(b.value, float):
        return math.isclose(a.value, b.value, rel_tol=1e-12, abs_tol=0.0)
    return a.value == b.value


def _conflict(a: MetadataEntry, b: MetadataEntry, log: ProblemLog) -> None:
    src = b.source if b.source.line is not None or a.source.line is None else a.source
    log.add(
        src.line,
        None,
        f"metadata conflict: {a.key} is {a.text!r} in {a.source.label} but "
        f"{b.text!r} in {b.source.label}; give it once, or make them agree",
        src.file,
    )


def merge(sources: Iterable[Mapping[str, MetadataEntry]], log: ProblemLog) -> dict[str, MetadataEntry]:
    """Merge sources in order; every disagreement is a problem (first value kept).

    Parameters
    ----------
    sources : iterable of mapping of str to MetadataEntry
        Metadata sources, highest precedence first.
    log : ProblemLog
        Receives one problem per key on which two sources disagree.

    Returns
    -------
    dict of str to MetadataEntry
        Every key once, with the first source's entry.
    """
    out: dict[str, MetadataEntry] = {}
    for entries in sources:
        for key, entry in entries.items():
            if key in out:
                if not same_value(out[key], entry):
                    _conflict(out[key], entry, log)
            else:
                out[key] = entry
    return out


def key_for_column(name: str) -> str | None:
    """The metadata key a column name stands for (per-formulation metadata), or None.

    Parameters
    ----------
    name : str
        A column name (header text without its unit).

    Returns
    -------
    str or None
        The canonical metadata key it is an alias of, None if none.
    """
    return match(normalise(name), "metadata")
