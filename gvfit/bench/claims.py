"""Figures quoted in the documentation, tied to the committed benchmark JSON.

A figure in a markdown file is written between two HTML comments (invisible when rendered)::

    <!--claim model_speed_accuracy.json ratios.numpy_roots_over_compiled .0f-->4100<!--/claim-->x

* the JSON file, relative to ``reports/benchmarks/``;
* a path into it: dotted keys, list indices (``rows.0``) or a selector
  ``rows[method=compiled]`` (the list element whose ``method`` is ``compiled``); a key with
  spaces or ``>`` is percent-encoded (``map.no%20slow%20branch``, ``exponent_n%3E=1e4``);
* optionally a Python format spec (default ``.3g``; ``s`` prints a string as it is) and a
  scale ``*1e9`` applied first (e.g. seconds to ns); ``pm`` as the format, with a path to a
  pair ``[p, se]`` or to an object with ``value``/``se``, renders ``p ± se``. A path
  ``A/B`` is the ratio of two figures of the same file.

``python -m gvfit.bench.claims --update FILE...`` rewrites every marked figure from the JSON;
``--check`` (and ``tests/bench/test_claims.py``) fails on any figure that differs, names the
file, line and path, and never times anything. To add claims (calibration, fits, ...), write
the JSON with the benchmark and mark the figure: nothing else to register.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from urllib.parse import unquote

ROOT = Path(__file__).resolve().parents[2]
BENCH_DIR = ROOT / "reports" / "benchmarks"

CLAIM = re.compile(r"<!--claim (?P<spec>[^>]*?)-->(?P<text>.*?)<!--/claim-->", re.S)
_SELECT = re.compile(r"^(?P<key>[^\[]+)\[(?P<field>[^=\]]+)=(?P<value>[^\]]+)\]$")


@dataclass(frozen=True)
class Claim:
    """One marked figure: where it is, what it points at, how it is printed.

    Attributes
    ----------
    file : str
        The markdown file (as named to :func:`parse`).
    line : int
        The 1-based line where the claim starts.
    json_file : str
        The benchmark JSON, relative to ``reports/benchmarks/``.
    path : str
        The path into the JSON (see the module notes), or ``A/B`` for a ratio.
    fmt : str
        Python format spec, ``"s"`` (as is) or ``"pm"`` (value ± standard error).
    scale : float
        Factor applied before formatting.
    text : str
        The figure as the file prints it.
    span : tuple of (int, int)
        Character offsets of ``text`` in the file.
    """

    file: str
    line: int
    json_file: str
    path: str
    fmt: str
    scale: float
    text: str
    span: tuple[int, int]


def parse(text: str, name: str = "<text>") -> list[Claim]:
    """Every ``<!--claim ...-->figure<!--/claim-->`` in ``text``.

    Parameters
    ----------
    text : str
        The markdown text.
    name : str
        The file's name, kept in each claim and named in messages.

    Returns
    -------
    list of Claim
        The claims in order of appearance.

    Raises
    ------
    ValueError
        When a claim lacks its file and path (the message names file and line), or its
        scale is not a number.
    """
    out = []
    for mt in CLAIM.finditer(text):
        parts = mt["spec"].split()
        if len(parts) < 2:
            raise ValueError(
                f"{name}:{text.count(chr(10), 0, mt.start()) + 1}: claim needs 'FILE PATH', got {mt['spec']!r}"
            )
        fmt, scale = ".3g", 1.0
        for p in parts[2:]:
            if p.startswith("*"):
                scale = float(p[1:])
            else:
                fmt = p
        out.append(
            Claim(
                name, text.count("\n", 0, mt.start()) + 1, parts[0], parts[1], fmt, scale, mt["text"], mt.span("text")
            )
        )
    return out


def lookup(obj: Any, path: str) -> Any:
    """Follow a dotted path with list indices and ``key[field=value]`` selectors.

    Parameters
    ----------
    obj : object
        The loaded JSON.
    path : str
        Dotted keys, list indices and selectors, each part percent-decoded.

    Returns
    -------
    object
        The value at the path.

    Raises
    ------
    KeyError
        When a key is missing or a selector matches other than one element.
    IndexError
        When a list index is out of range.
    """
    for part in (unquote(p) for p in path.split(".")):
        sel = _SELECT.match(part)
        if sel:
            items = obj[sel["key"]]
            hits = [it for it in items if str(it.get(sel["field"])) == sel["value"]]
            if len(hits) != 1:
                raise KeyError(f"{part}: {len(hits)} elements match")
            obj = hits[0]
        elif isinstance(obj, list):
            obj = obj[int(part)]
        else:
            obj = obj[part]
    return obj


def render(value: Any, fmt: str, scale: float = 1.0) -> str:
    """The figure as the documentation prints it.

    Parameters
    ----------
    value : object
        The JSON value: a number, a string (``fmt="s"``), or for ``fmt="pm"`` a pair
        ``[p, se]`` or an object with ``value`` and ``se``.
    fmt : str
        Python format spec (an integer spec rounds first), ``"s"`` or ``"pm"``.
    scale : float
        Factor applied before formatting (not to strings).

    Returns
    -------
    str
        The figure's text.
    """
    if fmt == "s":
        return str(value)
    if fmt == "pm":
        p, se = (value["value"], value["se"]) if isinstance(value, dict) else value
        return f"{float(p) * scale:.2f} ± {float(se) * scale:.2f}"
    if fmt.endswith("d"):
        return format(int(round(float(value) * scale)), fmt)
    return format(float(value) * scale, fmt)


def expected(claim: Claim, bench_dir: Path = BENCH_DIR) -> str:
    """The figure as the JSON says it should be printed.

    Parameters
    ----------
    claim : Claim
        The marked figure.
    bench_dir : pathlib.Path
        Folder of the benchmark JSON files.

    Returns
    -------
    str
        The figure rendered from the JSON (a ratio for an ``A/B`` path).

    Raises
    ------
    OSError
        When the JSON file cannot be read.
    KeyError
        When the path does not exist in it.
    """
    data = json.loads((bench_dir / claim.json_file).read_text())
    if "/" in claim.path:
        num, den = claim.path.split("/", 1)
        return render(float(lookup(data, num)) / float(lookup(data, den)), claim.fmt, claim.scale)
    return render(lookup(data, claim.path), claim.fmt, claim.scale)


def check(paths: list[Path], bench_dir: Path = BENCH_DIR) -> tuple[int, list[str]]:
    """(number of claims, problems): each problem names file, line, path, printed and JSON figure.

    Parameters
    ----------
    paths : list of pathlib.Path
        Markdown files to check.
    bench_dir : pathlib.Path
        Folder of the benchmark JSON files.

    Returns
    -------
    n : int
        Number of claims found.
    problems : list of str
        One per claim that differs from its JSON or cannot be read.
    """
    n, problems = 0, []
    for path in paths:
        for c in parse(path.read_text(), str(path.relative_to(ROOT) if path.is_relative_to(ROOT) else path)):
            n += 1
            try:
                want = expected(c, bench_dir)
            except (OSError, KeyError, IndexError, ValueError, TypeError) as exc:
                problems.append(f"{c.file}:{c.line}: {c.json_file} {c.path}: cannot be read ({exc})")
                continue
            if c.text != want:
                problems.append(
                    f"{c.file}:{c.line}: {c.json_file} {c.path}: the text says {c.text!r}, the JSON gives {want!r}"
                )
    return n, problems


def update(path: Path, bench_dir: Path = BENCH_DIR) -> int:
    """Rewrite every marked figure of ``path`` from the JSON; returns how many changed.

    Parameters
    ----------
    path : pathlib.Path
        A markdown file (rewritten in place).
    bench_dir : pathlib.Path
        Folder of the benchmark JSON files.

    Returns
    -------
    int
        Number of figures that changed.
    """
    text = path.read_text()
    changed = 0
    for c in reversed(parse(text, str(path))):
        want = expected(c, bench_dir)
        if want != c.text:
            text = text[: c.span[0]] + want + text[c.span[1] :]
            changed += 1
    path.write_text(text)
    return changed


def main(argv: list[str] | None = None) -> int:
    """Command line: ``--check`` or ``--update`` the given markdown files.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        0, or 1 when ``--check`` finds a figure that differs.
    """
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--check", action="store_true", help="fail on any figure that differs from the JSON")
    mode.add_argument("--update", action="store_true", help="rewrite the figures from the JSON")
    ap.add_argument("files", nargs="+", type=Path)
    a = ap.parse_args(argv)
    if a.update:
        for f in a.files:
            print(f"{f}: {update(f)} figure(s) rewritten")
        return 0
    n, problems = check(a.files)
    print("\n".join(problems) or f"{n} claims match the JSON")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
