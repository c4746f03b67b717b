"""Property tests: write -> load round trips in every format, and fuzzed malformed files."""

from __future__ import annotations

import json
import uuid
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import gvfit
from gvfit.data import DataError

# (header unit, factor from that unit to SI)
V_UNITS = [("m/s", 1.0), ("mm/s", 1e-3), ("um/s", 1e-6), ("mm s^-1", 1e-3)]
G_UNITS = [("J/m^2", 1.0), ("kJ/m^2", 1e3), ("N/mm", 1e3), ("J m^-2", 1.0), ("kJ m-2", 1e3)]
FORMATS = ["csv", "tsv", "txt", "xlsx", "json"]

positive = st.floats(min_value=1e-9, max_value=1e9, allow_nan=False, allow_infinity=False)
SETTINGS = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


def write_table(path: Path, fmt: str, headers: list[str], rows: list[list[float]]) -> None:
    """Write values with repr (shortest round-tripping form) in one of the formats."""
    if fmt == "xlsx":
        import openpyxl

        wb = openpyxl.Workbook()
        wb.active.append(["# round-trip test"])
        wb.active.append(headers)
        for r in rows:
            wb.active.append(r)
        wb.save(path)
    elif fmt == "json":
        path.write_text(json.dumps({"columns": headers, "rows": rows}, indent=1))
    else:
        sep = {"csv": ",", "tsv": "\t", "txt": "   "}[fmt]
        lines = ["# round-trip test", sep.join(headers)]
        lines += [sep.join(repr(x) for x in r) for r in rows]
        path.write_text("\n".join(lines) + "\n")


@SETTINGS
@given(
    fmt=st.sampled_from(FORMATS),
    vu=st.sampled_from(V_UNITS),
    gu=st.sampled_from(G_UNITS),
    # G rising with V (the loader refuses G falling on every row) over any magnitudes (the
    # plausible ranges are accepted: this tests reading numbers, not their plausibility)
    pairs=st.lists(positive, min_size=1, max_size=30, unique=True).flatmap(
        lambda vs: st.lists(positive, min_size=len(vs), max_size=len(vs), unique=True).map(
            lambda gs: list(zip(sorted(vs), sorted(gs), strict=True))
        )
    ),
)
def test_write_load_round_trip(tmp_path: Path, fmt: str, vu, gu, pairs) -> None:
    path = tmp_path / f"t{uuid.uuid4().hex}.{fmt}"  # tmp_path is shared by the examples
    write_table(path, fmt, [f"V [{vu[0]}]", f"G [{gu[0]}]"], [list(p) for p in pairs])
    m = gvfit.load(path, accept_range={"V", "G"})
    V = np.array([p[0] for p in pairs]) * vu[1]
    G = np.array([p[1] for p in pairs]) * gu[1]
    np.testing.assert_allclose(m.V, V, rtol=1e-15)
    np.testing.assert_allclose(m.G, G, rtol=1e-15)
    # lines point at the rows: header on line 2 (after one comment line) for text and xlsx
    first = {"json": None}.get(fmt, 3)
    if first is not None:
        assert list(m.provenance.lines) == list(range(first, first + len(pairs)))


@SETTINGS
@given(data=st.data(), fmt=st.sampled_from(["csv", "tsv", "txt", "json"]))
def test_fuzzed_files_raise_only_data_error(tmp_path: Path, data, fmt: str) -> None:
    """Random edits of a valid file either load or raise DataError with a message."""
    stem = uuid.uuid4().hex
    good = tmp_path / f"good{stem}.{fmt}"
    write_table(
        good,
        fmt,
        ["V [mm/s]", "G [kJ/m^2]", "exclude"][: 2 if fmt == "txt" else 3],
        [[1.5, 2.5, 0][: 2 if fmt == "txt" else 3], [3.0, 4.0, 1][: 2 if fmt == "txt" else 3]],
    )
    text = good.read_text()
    n_edits = data.draw(st.integers(1, 6))
    for _ in range(n_edits):
        pos = data.draw(st.integers(0, len(text)))
        kind = data.draw(st.sampled_from(["insert", "delete", "replace"]))
        piece = data.draw(
            st.text(
                alphabet=st.sampled_from(list(',;\t "#[]()/\n\r0123456789.e-nNaAxµ{}:') + ["\x00", "é"]),
                min_size=1,
                max_size=4,
            )
        )
        if kind == "insert":
            text = text[:pos] + piece + text[pos:]
        elif kind == "delete":
            text = text[:pos] + text[pos + len(piece) :]
        else:
            text = text[:pos] + piece + text[pos + len(piece) :]
    bad = tmp_path / f"bad{stem}.{fmt}"
    bad.write_bytes(text.encode("utf-8", errors="surrogatepass"))
    try:
        m = gvfit.load(bad)
    except DataError as exc:
        assert exc.problems and str(exc)
        assert all(p.rule for p in exc.problems)
    else:
        assert np.all(m.V > 0) and np.all(m.G > 0) and np.all(np.isfinite(m.G))


@settings(max_examples=30, deadline=None)
@given(blob=st.binary(max_size=300), fmt=st.sampled_from(FORMATS))
def test_random_bytes_raise_only_data_error(tmp_path_factory, blob: bytes, fmt: str) -> None:
    path = tmp_path_factory.mktemp("b") / f"x.{fmt}"
    path.write_bytes(blob)
    with pytest.raises(DataError):
        gvfit.load(path)
