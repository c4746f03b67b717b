"""The JSON Schemas in ``data_schemas/``: loading them and validating records against them.

The schemas are the single source of truth for what a measurement's metadata, a table and a
fit-result record may contain; loaders read column aliases, dimensions, SI units and value
constraints from them instead of restating the rules. Installed, the files ship as the
package ``gvfit._schemas`` (``pyproject.toml`` maps it to ``data_schemas/``); in a plain
source checkout they are read from ``data_schemas/`` directly.
"""

from __future__ import annotations

import json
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
    problems = []
    for err in sorted(validator(name).iter_errors(obj), key=lambda e: list(map(str, e.path))):
        path = "".join(f"[{p!r}]" if isinstance(p, str) else f"[{p}]" for p in err.path)
        problems.append(Problem(label, None, None, f"{path or '(top level)'}: {err.message}"))
    return problems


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
