"""Imports point one way: model <- data <- fitting <- report/batch/simulate/bench <- cli.

Every module of the package is parsed (not imported) and every import in it is checked,
including imports inside functions and under ``TYPE_CHECKING``: a lazy import from a higher
layer is still a dependency on it. The base modules (errors, version, schemas) import no
layer; the package's top-level ``__init__`` is the public facade over all layers.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "gvfit"

LAYERS: dict[str, int] = {
    "model": 1,
    "data": 2,
    "fitting": 3,
    "report": 4,
    "batch": 4,
    "simulate": 4,
    "bench": 4,
    "cli": 5,
}
BASE = 0  # gvfit.errors, gvfit._version, gvfit._schemas, gvfit._types, gvfit._io: importable from every layer
FACADE = 4  # ``import gvfit``: the public API re-exports up to the report layer (compare)
_BASE_NAMES = ("errors", "_version", "_schemas", "_types", "_io", "py")


def module_name(path: Path) -> str:
    """``gvfit/fitting/api.py`` -> ``gvfit.fitting.api`` (a package by its own name)."""
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def layer(module: str) -> int:
    """The layer of a gvfit module (the top-level ``gvfit`` is :data:`FACADE`)."""
    parts = module.split(".")
    if parts[0] != "gvfit":
        raise ValueError(module)
    if len(parts) == 1:
        return FACADE
    top = parts[1]
    if top in LAYERS:
        return LAYERS[top]
    if top in _BASE_NAMES:
        return BASE
    raise AssertionError(f"{module}: not in any layer; add gvfit.{top} to LAYERS in {Path(__file__).name}")


def imports(source: str, module: str, is_package: bool = False) -> list[tuple[int, str]]:
    """(line, absolute module) of every gvfit import in ``source``, relative ones resolved."""
    tree = ast.parse(source)
    package = module if is_package else module.rpartition(".")[0]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            # `from gvfit import data` imports the subpackage gvfit.data; `from gvfit import
            # fit` the facade
            if target == "gvfit":
                found += [
                    (node.lineno, f"gvfit.{a.name}" if a.name in LAYERS or a.name in _BASE_NAMES else "gvfit")
                    for a in node.names
                ]
            else:
                found.append((node.lineno, target))
    return [(line, m) for line, m in found if m == "gvfit" or m.startswith("gvfit.")]


MODULES = sorted(PACKAGE.rglob("*.py"))


def test_every_module_is_in_a_layer():
    assert MODULES
    for path in MODULES:
        layer(module_name(path))


@pytest.mark.parametrize("path", MODULES, ids=[module_name(p) for p in MODULES])
def test_no_import_from_a_higher_layer(path):
    own = layer(module_name(path))
    bad = []
    found = imports(path.read_text(encoding="utf-8"), module_name(path), path.name == "__init__.py")
    for line, target in found:
        other = layer(target)
        if other > own:
            bad.append(f"{path.relative_to(PACKAGE.parent)}:{line}: imports {target} (layer {other}) from layer {own}")
    assert not bad, "\n".join(bad)


def test_the_checker_sees_a_violation():
    """The check is not vacuous: upward imports, lazy, relative and ``from gvfit``, are found."""
    source = (
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from gvfit.fitting import api\n"
        "def f():\n    from ..report import writer\n    import gvfit.cli\n"
        "    from gvfit import data\n    from . import roots\n"
    )
    found = imports(source, "gvfit.model.probe")
    assert sorted(found) == [
        (3, "gvfit.fitting"),
        (5, "gvfit.report"),
        (6, "gvfit.cli"),
        (7, "gvfit.data"),
        (8, "gvfit.model"),
    ]
    assert [layer(m) for _, m in sorted(found)] == [3, 4, 5, 2, 1]
    assert imports("from gvfit import fit, errors\n", "gvfit.model.x") == [(1, "gvfit"), (1, "gvfit.errors")]
    assert layer("gvfit") > layer("gvfit.model.roots")  # the facade is above the model


# report and batch share a layer, but the dependency runs one way: the batch renders each
# fit's report (and the comparison) through these entry points; the report never runs fits
BATCH_MAY_IMPORT_FROM_REPORT = {"gvfit.report.writer", "gvfit.report.points", "gvfit.report.compare_report"}


def _same_layer_crossings(modules: list[Path]) -> list[str]:
    bad = []
    for path in modules:
        name = module_name(path)
        top = name.split(".")[1] if "." in name else ""
        for line, target in imports(path.read_text(encoding="utf-8"), name, path.name == "__init__.py"):
            where = f"{path.relative_to(PACKAGE.parent)}:{line}: imports {target}"
            if top == "report" and (target == "gvfit.batch" or target.startswith("gvfit.batch.")):
                bad.append(f"{where} (the report renders; fitting many datasets is the batch's)")
            if top == "batch" and target.startswith("gvfit.report") and target not in BATCH_MAY_IMPORT_FROM_REPORT:
                bad.append(f"{where} (the batch uses only {sorted(BATCH_MAY_IMPORT_FROM_REPORT)})")
    return bad


def test_report_never_imports_batch_and_batch_only_renders_through_the_report():
    bad = _same_layer_crossings([p for p in MODULES if module_name(p).split(".")[1:2] in (["report"], ["batch"])])
    assert not bad, "\n".join(bad)
