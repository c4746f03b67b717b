"""Every public function and method that takes arguments documents each of them.

pydocstyle (ruff's D rules, numpy convention, plus D417) checks the layout of every
docstring in the package and that a Parameters section, where present, describes every
argument. These tests add that the section is present:

* every module of the packages in :data:`COVERED` (read as source, not imported) -- each
  public function, and each public method of a public class, with an argument other than
  ``self``/``cls`` has a numpydoc ``Parameters`` section naming every argument
  (``*args``/``**kwargs`` by their names); a public class whose own ``__init__`` takes
  arguments names them in the class's (or ``__init__``'s) Parameters section;
* every public dataclass and ``NamedTuple`` of those modules names each of its own fields
  (class-level annotations other than ``ClassVar``, ``KW_ONLY`` and ``_private`` names), and
  every other public class each public attribute its own ``__init__`` sets on ``self``, in
  an ``Attributes`` or ``Parameters`` section of its class docstring;
* what ``gvfit`` and its subpackages export has a Parameters section wherever there is an
  argument to describe.

Private names are exempt: modules whose file name starts with ``_`` (other than
``__init__.py``), and functions, methods and classes whose name starts with ``_`` -- which
includes dunder methods such as ``__repr__``. Property-like methods (``property``,
``functools.cached_property``, setters and deleters) and ``typing.overload`` stubs are exempt
too: a property has no arguments to describe and an overload's implementation carries the
docstring.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import re
import textwrap
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# packages whose every module is checked; "gvfit" stands for the top-level modules gvfit/*.py
# (its subpackages are listed separately). One item per line.
COVERED = [
    "gvfit",
    "gvfit.model",
    "gvfit.data",
    "gvfit.fitting",
    "gvfit.report",
    "gvfit.batch",
    "gvfit.bench",
    "gvfit.simulate",
    "gvfit.cli",
]

_PROPERTY_LIKE = ("property", "cached_property", "functools.cached_property")
_SECTION = re.compile(r"^(?P<name>[A-Z][A-Za-z ]+)\n-{3,}$", re.M)


def documented_parameters(doc: str, section: str = "Parameters") -> set[str] | None:
    """The names a numpydoc ``section`` (Parameters by default) describes; None without one."""
    heads = list(_SECTION.finditer(doc))
    for i, m in enumerate(heads):
        if m.group("name") != section:
            continue
        end = heads[i + 1].start() if i + 1 < len(heads) else len(doc)
        names: set[str] = set()
        for line in doc[m.end() : end].splitlines():
            if line.strip() and not line[0].isspace():
                names.update(n.strip().lstrip("*") for n in line.split(" : ")[0].split(","))
        return names
    return None


def _arguments(fn: ast.FunctionDef | ast.AsyncFunctionDef) -> list[str]:
    a = fn.args
    names = [x.arg for x in (*a.posonlyargs, *a.args, *a.kwonlyargs)]
    names += [x.arg for x in (a.vararg, a.kwarg) if x is not None]
    return [n for n in names if n not in ("self", "cls")]


def _exempt(fn: ast.FunctionDef | ast.AsyncFunctionDef) -> bool:
    for d in fn.decorator_list:
        text = ast.unparse(d)
        if text in _PROPERTY_LIKE or text.endswith((".setter", ".deleter", ".getter")):
            return True
        if text in ("overload", "typing.overload"):
            return True
    return fn.name.startswith("_")


def _problem(qual: str, args: list[str], *docs: str | None) -> str | None:
    if not args:
        return None
    found = [p for p in (documented_parameters(d) for d in docs if d) if p is not None]
    if not found:
        return f"{qual}: no numpydoc Parameters section"
    missing = [a for a in args if not any(a in p for p in found)]
    return f"{qual}: Parameters section does not describe {', '.join(missing)}" if missing else None


def undocumented(source: str, modname: str) -> list[str]:
    """One line per public function/method of ``source`` whose arguments are not all documented."""
    out: list[str] = []

    def visit(body: list[ast.stmt], prefix: str) -> None:
        for node in body:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and not _exempt(node):
                problem = _problem(f"{prefix}.{node.name}", _arguments(node), ast.get_docstring(node))
                if problem:
                    out.append(problem)
            elif isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                init = next(
                    (n for n in node.body if isinstance(n, ast.FunctionDef) and n.name == "__init__"),
                    None,
                )
                if init is not None:
                    problem = _problem(
                        f"{prefix}.{node.name}", _arguments(init), ast.get_docstring(node), ast.get_docstring(init)
                    )
                    if problem:
                        out.append(problem)
                visit(node.body, f"{prefix}.{node.name}")

    visit(ast.parse(source).body, modname)
    return out


def modules(package: str) -> Iterator[tuple[str, Path]]:
    """The public modules of ``package`` (``"gvfit"``: only the top-level modules)."""
    base = ROOT.joinpath(*package.split("."))
    files = sorted(base.glob("*.py")) if package == "gvfit" else sorted(base.rglob("*.py"))
    for path in files:
        rel = path.relative_to(ROOT).with_suffix("")
        parts = rel.parts
        if any(p.startswith("_") for p in parts if p != "__init__"):
            continue
        yield ".".join(parts[:-1] if parts[-1] == "__init__" else parts), path


@pytest.mark.parametrize("package", COVERED)
def test_every_public_function_documents_its_arguments(package):
    found = list(modules(package))
    assert found, f"{package}: no modules found under {ROOT}"
    problems = [p for modname, path in found for p in undocumented(path.read_text(encoding="utf-8"), modname)]
    assert not problems, f"{len(problems)} undocumented:\n" + "\n".join(problems)


SYNTHETIC = textwrap.dedent(
    '''
    def no_section(x):
        """Summary."""

    def partial(x, *items, **options):
        """Summary.

        Parameters
        ----------
        x : float
            A value, m.
        *items : str
            Items.

        Returns
        -------
        float
            Nothing.
        """

    def complete(a, b, /, *, c=1):
        """Summary.

        Parameters
        ----------
        a, b : float
            Values.
        c : int, optional
            A count.
        """

    def no_arguments():
        """Summary."""

    def _private(x):
        """Summary."""

    class Thing:
        """A thing."""

        def __init__(self, size):
            """Make it."""

        def method(self, y):
            """Summary."""

        @property
        def value(self):
            """Summary."""

        @classmethod
        def make(cls):
            """Summary."""

        def __call__(self, z):
            """Summary."""

    class _Hidden:
        def method(self, y):
            """Summary."""
    '''
)


def test_the_check_names_each_undocumented_function_and_argument():
    assert undocumented(SYNTHETIC, "pkg.mod") == [
        "pkg.mod.no_section: no numpydoc Parameters section",
        "pkg.mod.partial: Parameters section does not describe options",
        "pkg.mod.Thing: no numpydoc Parameters section",
        "pkg.mod.Thing.method: no numpydoc Parameters section",
    ]


def test_the_check_finds_every_covered_module():
    names = {m for package in COVERED for m, _ in modules(package)}
    assert {"gvfit", "gvfit.errors", "gvfit.model.relation", "gvfit.data.loader", "gvfit.fitting.api"} <= names
    assert {
        "gvfit.report.html",
        "gvfit.batch.plan",
        "gvfit.bench.claims",
        "gvfit.simulate.lattice",
        "gvfit.cli",
        "gvfit.cli.options",
    } <= names
    assert not any(part.startswith("_") for m in names for part in m.split("."))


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


def _is_record(node: ast.ClassDef) -> bool:
    """Whether ``node`` is a dataclass (any ``dataclass`` decorator) or a ``NamedTuple``."""
    for d in node.decorator_list:
        target = d.func if isinstance(d, ast.Call) else d
        if ast.unparse(target) in ("dataclass", "dataclasses.dataclass"):
            return True
    return any(ast.unparse(b) in ("NamedTuple", "typing.NamedTuple") for b in node.bases)


def _fields(node: ast.ClassDef) -> list[str]:
    """The public fields a dataclass / NamedTuple body declares (its own, not inherited)."""
    out: list[str] = []
    for stmt in node.body:
        if not (isinstance(stmt, ast.AnnAssign) and isinstance(stmt.target, ast.Name)):
            continue
        annotation = ast.unparse(stmt.annotation).strip("'\"")
        if annotation.split("[")[0].split(".")[-1] in ("ClassVar", "KW_ONLY"):
            continue
        if not stmt.target.id.startswith("_"):
            out.append(stmt.target.id)
    return out


def _init_attributes(node: ast.ClassDef) -> list[str]:
    """The public attributes a plain class's own ``__init__`` sets on ``self``."""
    init = next((n for n in node.body if isinstance(n, ast.FunctionDef) and n.name == "__init__"), None)
    out: list[str] = []
    for n in ast.walk(init) if init is not None else ():
        if (
            isinstance(n, ast.Attribute)
            and isinstance(n.ctx, ast.Store)
            and isinstance(n.value, ast.Name)
            and n.value.id == "self"
            and not n.attr.startswith("_")
            and n.attr not in out
        ):
            out.append(n.attr)
    return out


def undescribed_fields(source: str, modname: str) -> list[str]:
    """One line per public class of ``source`` whose docstring misses a field or attribute.

    The fields of a dataclass / NamedTuple, and the public attributes a plain class's
    ``__init__`` sets on ``self``, must each be named in the class's Attributes (or
    Parameters) section.
    """
    out: list[str] = []

    def visit(body: list[ast.stmt], prefix: str) -> None:
        for node in body:
            if not isinstance(node, ast.ClassDef) or node.name.startswith("_"):
                continue
            qual = f"{prefix}.{node.name}"
            fields = _fields(node) if _is_record(node) else _init_attributes(node)
            if fields:
                doc = ast.get_docstring(node) or ""
                found = [
                    p for p in (documented_parameters(doc, s) for s in ("Attributes", "Parameters")) if p is not None
                ]
                missing = [f for f in fields if not any(f in p for p in found)]
                if not found:
                    out.append(f"{qual}: no numpydoc Attributes section")
                elif missing:
                    out.append(f"{qual}: Attributes section does not describe {', '.join(missing)}")
            visit(node.body, qual)

    visit(ast.parse(source).body, modname)
    return out


@pytest.mark.parametrize("package", COVERED)
def test_every_public_class_describes_its_fields(package):
    found = list(modules(package))
    assert found, f"{package}: no modules found under {ROOT}"
    problems = [p for modname, path in found for p in undescribed_fields(path.read_text(encoding="utf-8"), modname)]
    assert not problems, f"{len(problems)} with undescribed fields:\n" + "\n".join(problems)


RECORDS = textwrap.dedent(
    '''
    from dataclasses import KW_ONLY, dataclass, field
    from typing import ClassVar, NamedTuple

    @dataclass(frozen=True)
    class Missing:
        """A record.

        Attributes
        ----------
        length : float
            A length, m.
        """

        length: float
        width: float
        depth: float = 0.0

    @dataclass
    class Undocumented:
        """A record without sections."""

        size: int

    @dataclass(frozen=True)
    class Complete:
        """A record.

        Attributes
        ----------
        a, b : float
            Two values, Pa.
        c : int
            A count.
        """

        a: float
        b: float
        _: KW_ONLY
        c: int = 1
        kind: ClassVar[str] = "complete"
        _cache: dict = field(default_factory=dict)

    class Pair(NamedTuple):
        """A pair.

        Parameters
        ----------
        left : float
            Left.
        """

        left: float
        right: float

    class Plain:
        """Not a record: its annotations are not checked."""

        value: float

    class Holder:
        """Sets attributes in ``__init__``.

        Parameters
        ----------
        size : int
            A size.
        """

        def __init__(self, size):
            self.size = size
            self.items = []
            self._cache = {}

        def grow(self):
            """Not ``__init__``: not checked."""
            self.later = 1

    @dataclass
    class _Hidden:
        value: float

    class Outer:
        """Holds a nested record."""

        @dataclass
        class Inner:
            """Nested, without the field."""

            value: float
    '''
)


def test_the_record_check_names_each_undescribed_field():
    assert undescribed_fields(RECORDS, "pkg.mod") == [
        "pkg.mod.Missing: Attributes section does not describe width, depth",
        "pkg.mod.Undocumented: no numpydoc Attributes section",
        "pkg.mod.Pair: Attributes section does not describe right",
        "pkg.mod.Holder: Attributes section does not describe items",
        "pkg.mod.Outer.Inner: no numpydoc Attributes section",
    ]
