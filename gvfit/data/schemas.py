"""The JSON Schemas in ``data_schemas/``: loading them and validating records against them.

The schemas are the single source of truth for what a measurement's metadata, a table and a
fit-result record may contain; loaders read column aliases, dimensions, SI units and value
constraints from them instead of restating the rules. Installed, the files ship as the
package ``gvfit._schemas`` (``pyproject.toml`` maps it to ``data_schemas/``); in a plain
source checkout they are read from ``data_schemas/`` directly.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from functools import cache
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gvfit.data.problems import DataError, Problem

if TYPE_CHECKING:  # jsonschema is imported where records are validated, not to read a schema
    import jsonschema
    from referencing import Registry

SCHEMA_NAMES: tuple[str, ...] = ("measurement_metadata", "table", "fit_result")


def _schema_dir() -> Any:
    try:
        return resources.files("gvfit._schemas")
    except ModuleNotFoundError:
        return Path(__file__).resolve().parents[2] / "data_schemas"


def _normalise(name: str) -> str:
    base = name.removesuffix(".json").removesuffix(".schema")
    if base not in SCHEMA_NAMES:
        raise ValueError(f"unknown schema {name!r}; valid: {', '.join(SCHEMA_NAMES)}")
    return base


@cache
def _load(base: str) -> dict[str, Any]:
    text = (_schema_dir() / f"{base}.schema.json").read_text(encoding="utf-8")
    schema: dict[str, Any] = json.loads(text)
    return schema


def load_schema(name: str) -> dict[str, Any]:
    """Return one schema as a dict (a fresh copy; the cached original stays untouched).

    Parameters
    ----------
    name : {"measurement_metadata", "table", "fit_result"}
        With or without the ``.schema.json`` suffix.

    Returns
    -------
    dict
        The decoded schema.
    """
    return json.loads(json.dumps(_load(_normalise(name))))


@cache
def _registry() -> Registry:
    from referencing import Registry, Resource

    resources_ = [Resource.from_contents(_load(b)) for b in SCHEMA_NAMES]
    return Registry().with_resources((r.contents["$id"], r) for r in resources_)


def validator(name: str, pointer: str = "") -> jsonschema.protocols.Validator:
    """A validator for a schema, or for the sub-schema at a JSON pointer such as ``/$defs/row``.

    References between the schema files resolve; ``format`` (``date``, ``date-time``) is
    checked.

    Parameters
    ----------
    name : str
        The schema, e.g. ``"table"`` or ``"table.schema.json"``.
    pointer : str, optional
        JSON pointer to a sub-schema; ``""``: the whole schema.

    Returns
    -------
    jsonschema.protocols.Validator
        A validator of the schema's draft.
    """
    base = _normalise(name)
    root = _load(base)
    schema: Any = root
    for part in filter(None, pointer.split("/")):
        schema = schema[part]
    if pointer:
        schema = {"$id": root["$id"], "$defs": root.get("$defs", {}), **schema}
    import jsonschema

    cls = jsonschema.validators.validator_for(root)
    return cls(schema, registry=_registry(), format_checker=cls.FORMAT_CHECKER)


def record_problems(name: str, obj: Any, *, label: str = "record") -> list[Problem]:
    """Every way ``obj`` breaks schema ``name``, as problems located by JSON path.

    The same problems as jsonschema's ``iter_errors`` over the whole record, found faster:
    the items of long number arrays (a fit record's points) are screened in Python by
    :func:`quick_check` and only the items that may fail are checked by jsonschema (for its
    own messages); the rest of the record is checked by jsonschema as it is
    (:func:`_split_arrays`).

    Parameters
    ----------
    name : str
        The schema, e.g. ``"result"``.
    obj : object
        The decoded JSON to check.
    label : str, optional
        How the problems name the checked record.

    Returns
    -------
    list of Problem
        One per violation, sorted by JSON path; empty when ``obj`` is valid.
    """
    rest, arrays = _record_plan(_normalise(name))
    found: list[tuple[list[Any], str]] = [(list(err.path), err.message) for err in rest.iter_errors(obj)]
    for path, check, items in arrays:
        values = _at(obj, path)
        if type(values) is list:  # the JSON "array" type: "items" applies to nothing else
            for i, v in enumerate(values):
                if not check(v):
                    found.extend(([*path, i, *err.path], err.message) for err in items.iter_errors(v))
    problems = []
    for where, message in sorted(found, key=lambda f: list(map(str, f[0]))):
        at = "".join(f"[{p!r}]" if isinstance(p, str) else f"[{p}]" for p in where)
        problems.append(Problem(label, None, None, f"{at or '(top level)'}: {message}"))
    return problems


def _at(obj: Any, path: tuple[str, ...]) -> Any:
    """The value at ``path`` through JSON objects (dicts), or None where there is none."""
    for key in path:
        if type(obj) is not dict or key not in obj:
            return None
        obj = obj[key]
    return obj


_ARRAY_KEYS = frozenset({"type", "items", "minItems", "maxItems"})


def _split_arrays(
    schema: dict[str, Any], path: tuple[str, ...] = ()
) -> tuple[dict[str, Any], list[tuple[tuple[str, ...], dict[str, Any]]]]:
    """``schema`` without the ``items`` of plain number arrays reached through ``properties``.

    Returns the stripped schema and, for each array, its path through the instance's
    objects and its item schema. Only arrays whose schema has no keyword but ``type``,
    ``items``, ``minItems``, ``maxItems`` (and annotations), and whose items pass
    :func:`quick_check`'s subset, are split off; everything else stays with jsonschema.
    """
    props = schema.get("properties")
    if not isinstance(props, dict):
        return schema, []
    arrays: list[tuple[tuple[str, ...], dict[str, Any]]] = []
    new_props = {}
    for key, sub in props.items():
        items = sub.get("items") if isinstance(sub, dict) else None
        if isinstance(items, dict) and _only(sub, _ARRAY_KEYS) and quick_check(items) is not None:
            new_props[key] = {k: v for k, v in sub.items() if k != "items"}
            arrays.append(((*path, key), items))
        elif isinstance(sub, dict):
            new_props[key], inner = _split_arrays(sub, (*path, key))
            arrays.extend(inner)
        else:
            new_props[key] = sub
    return {**schema, "properties": new_props}, arrays


@cache
def _record_plan(
    base: str,
) -> tuple[jsonschema.protocols.Validator, list[tuple[tuple[str, ...], Callable[[Any], bool], Any]]]:
    """The validator of the schema without its number arrays' items, and those arrays' checks."""
    import jsonschema

    root = _load(base)
    stripped, arrays = _split_arrays(root)
    cls = jsonschema.validators.validator_for(root)
    rest = cls(stripped, registry=_registry(), format_checker=cls.FORMAT_CHECKER)
    plan = []
    for path, items in arrays:
        check = quick_check(items)
        assert check is not None  # (_split_arrays keeps only these)
        plan.append((path, check, cls(items, format_checker=cls.FORMAT_CHECKER)))
    return rest, plan


_ANNOTATIONS = frozenset(
    {"title", "description", "$comment", "examples", "default", "deprecated", "readOnly", "writeOnly", "$id", "$defs"}
)
_NUMBER_KEYS = frozenset({"type", "minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum"})


def _only(schema: dict[str, Any], keys: frozenset[str]) -> bool:
    return all(k in keys or k in _ANNOTATIONS or k.startswith("x-") for k in schema)


def _bound(x: Any) -> bool:
    return x is None or type(x) is int or (type(x) is float and math.isfinite(x))


def quick_check(schema: Any) -> Callable[[Any], bool] | None:
    """A fast test that passes only instances ``schema`` surely accepts, or None.

    For the subset of JSON Schema that values of a row or a fit record's points use: a
    number (``"type": "number"`` or ``"integer"`` with ``minimum``, ``exclusiveMinimum``,
    ``maximum``, ``exclusiveMaximum``) or an object of such numbers (``properties``). A
    value the test does not pass (of another Python type, NaN or infinite, or out of
    bounds) may still be valid: check it with jsonschema, whose messages are the ones
    reported. The test costs about a microsecond where jsonschema costs ~100.

    Parameters
    ----------
    schema : dict
        A schema (or sub-schema); annotations (``title``, ``description``, ``x-...``) are
        ignored.

    Returns
    -------
    callable or None
        ``check(value) -> bool``; None when ``schema`` uses any other keyword.
    """
    if not isinstance(schema, dict):
        return None
    if schema.get("type") == "object" and _only(schema, frozenset({"type", "properties"})):
        props = schema.get("properties", {})
        if not isinstance(props, dict):
            return None
        checks = {k: c for k, sub in props.items() if (c := quick_check(sub)) is not None}
        others = frozenset(props) - frozenset(checks)

        def check_object(obj: Any) -> bool:
            if type(obj) is not dict:
                return False
            for k, v in obj.items():
                c = checks.get(k)
                if (c is not None and not c(v)) or k in others:
                    return False
            return True

        return check_object
    kind = schema.get("type")
    if kind not in ("number", "integer", ["number"], ["integer"]) or not _only(schema, _NUMBER_KEYS):
        return None
    lo, xlo = schema.get("minimum"), schema.get("exclusiveMinimum")
    hi, xhi = schema.get("maximum"), schema.get("exclusiveMaximum")
    if not all(map(_bound, (lo, xlo, hi, xhi))):
        return None
    types: tuple[type, ...] = (float, int) if kind in ("number", ["number"]) else (int,)
    isfinite = math.isfinite

    def check_number(v: Any) -> bool:
        return (
            type(v) in types
            and (type(v) is int or isfinite(v))
            and (lo is None or v >= lo)
            and (xlo is None or v > xlo)
            and (hi is None or v <= hi)
            and (xhi is None or v < xhi)
        )

    return check_number


def validate_record(name: str, obj: Any, *, label: str = "record") -> None:
    """Check ``obj`` against schema ``name``; raise :class:`DataError` listing every violation.

    Parameters
    ----------
    name : str
        Schema name, see :func:`load_schema`.
    obj : object
        A JSON-compatible object, e.g. a fit-result record before it is written.
    label : str
        Names the record in the error (e.g. the file it will be written to).

    Raises
    ------
    DataError
        Listing every violation, located by JSON path.
    """
    problems = record_problems(name, obj, label=label)
    if problems:
        raise DataError(problems)


def rule_text(err: jsonschema.ValidationError) -> str:
    """A short statement of the rule a validation error broke, e.g. ``must be > 0``.

    Parameters
    ----------
    err : jsonschema.ValidationError
        A validation error.

    Returns
    -------
    str
        The rule for the common validators, else the error's own message.
    """
    v, val = err.validator, err.validator_value
    text = {
        "exclusiveMinimum": f"must be > {val}",
        "minimum": f"must be >= {val}",
        "exclusiveMaximum": f"must be < {val}",
        "maximum": f"must be <= {val}",
        "minLength": "must not be empty" if val == 1 else f"needs at least {val} characters",
        "type": f"must be of type {val}",
        "format": f"must be a valid {val}",
        "enum": f"must be one of {', '.join(map(repr, val))}" if isinstance(val, list) else "",
        "const": f"must be {val!r}",
    }.get(str(v))
    return text or err.message


def subschema_validator(schema: dict[str, Any]) -> jsonschema.protocols.Validator:
    """A validator for a free-standing piece of a schema (such as an ``x-si`` constraint).

    Parameters
    ----------
    schema : dict
        The schema piece (references to other schema files are not resolved).

    Returns
    -------
    jsonschema.protocols.Validator
        A validator of the draft the table schema uses.
    """
    import jsonschema

    cls = jsonschema.validators.validator_for(_load("table"))
    return cls(schema, format_checker=cls.FORMAT_CHECKER)
