"""Every function and method of the public API that takes arguments documents them.

pydocstyle (ruff's D rules, numpy convention, plus D417) checks the layout of every
docstring in the package and that a Parameters section, where present, describes every
argument; this test adds that the public API -- what ``gvfit`` and its subpackages export --
has a numpydoc Parameters section wherever there is an argument to describe.
"""

from __future__ import annotations

import importlib
import inspect

import pytest

PUBLIC_MODULES = (
    "gvfit",
    "gvfit.model",
    "gvfit.data",
    "gvfit.fitting",
    "gvfit.report",
    "gvfit.simulate",
    "gvfit.batch",
)


def _exported(modname: str) -> list[tuple[str, object]]:
    mod = importlib.import_module(modname)
    names = getattr(mod, "__all__", None) or [n for n in dir(mod) if not n.startswith("_")]
    return [(f"{modname}.{n}", getattr(mod, n)) for n in names if hasattr(mod, n)]


def _callables_with_arguments() -> list[tuple[str, object]]:
    out: dict[int, tuple[str, object]] = {}
    for modname in PUBLIC_MODULES:
        for qual, obj in _exported(modname):
            if inspect.isfunction(obj) and obj.__module__.startswith("gvfit"):
                out.setdefault(id(obj), (qual, obj))
            elif inspect.isclass(obj) and obj.__module__.startswith("gvfit"):
                for name, attr in vars(obj).items():
                    if name.startswith("_"):
                        continue
                    f = attr.__func__ if isinstance(attr, (classmethod, staticmethod)) else attr
                    if inspect.isfunction(f):
                        out.setdefault(id(f), (f"{qual}.{name}", f))
    return [
        (q, f)
        for q, f in out.values()
        if any(p not in ("self", "cls") for p in inspect.signature(f).parameters)  # type: ignore[arg-type]
    ]


CALLABLES = _callables_with_arguments()


def test_the_public_api_is_found():
    names = {q for q, _ in CALLABLES}
    assert {"gvfit.fit", "gvfit.load", "gvfit.model.w_ratio", "gvfit.FitResult.predict"} <= names


@pytest.mark.parametrize("qual,func", CALLABLES, ids=[q for q, _ in CALLABLES])
def test_public_callable_has_a_parameters_section(qual, func):
    doc = inspect.getdoc(func) or ""
    assert "\nParameters\n----------\n" in doc, f"{qual}: no numpydoc Parameters section"
