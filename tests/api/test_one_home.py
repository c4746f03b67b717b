"""One home for each fact: the removed duplicates stay removed, and what replaced the hand
re-derivations gives the same numbers."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

PACKAGE = Path(__file__).parents[2] / "gvfit"


def _sources():
    return {p.relative_to(PACKAGE).as_posix(): p.read_text(encoding="utf-8") for p in sorted(PACKAGE.rglob("*.py"))}


@pytest.mark.parametrize(
    ("pattern", "home", "what"),
    [
        (r"^\s*import hashlib|^\s*from hashlib import", {"data/digest.py"}, "the SHA-256 helper"),
        (r"^Array\s*[:=]", {"_types.py"}, "the Array alias"),
        (r"def _finite\(obj", set(), "a second JSON normaliser (use gvfit.fitting.records.plain)"),
        (r"NOT FINAL \(status", set(), "a second not-final headline (use report_text.not_final_headline)"),
    ],
)
def test_a_removed_duplicate_does_not_come_back(pattern, home, what):
    found = sorted(n for n, text in _sources().items() if re.search(pattern, text, re.M))
    assert set(found) <= home, f"{what} belongs in {sorted(home) or 'one place'}; also in {sorted(set(found) - home)}"


def test_the_joint_fit_reads_the_single_fit_parameter_table():
    from gvfit.fitting.joint_parameters import _TABLE
    from gvfit.fitting.joint_record import UNITS
    from gvfit.fitting.parameters import PARAMETER_TABLE

    for p in PARAMETER_TABLE:
        if p.name != "sigma_V":
            assert _TABLE[p.name] == (p.unit, p.transform, p.lower, p.upper, p.description)
        assert UNITS[p.name] == p.unit
    assert UNITS["G_c"] == "J/m^2" and UNITS["V_jump_end"] == "m/s" and UNITS["log10_aT"] == "1"


def test_the_sampled_coordinates_of_the_plots_are_the_data_coordinates(mcmc_fit):
    from gvfit.report.plots_mcmc import _sampled

    chain = np.asarray(mcmc_fit.chain)
    out, labels, keys = _sampled(mcmc_fit, chain)
    if keys[0] != "G_c":
        pytest.skip("this fit was sampled in the native coordinates")
    names = list(mcmc_fit.chain_names)
    x = {n: chain[..., j] for j, n in enumerate(names)}
    lam = 1.0 + 10.0 ** x["lam"]
    G0, V0, Lam = 10.0 ** x["G0"], 10.0 ** x["V0"], 10.0 ** x["Lam"]
    # G_c = lam G0, V1 = sqrt(lam) V0, V2 = sqrt(Lam) V0 (main-text scales), to rounding
    expect = [np.log10(lam * G0), np.log10(np.sqrt(lam) * V0), np.log10(np.sqrt(Lam) * V0), x["lam"]]
    for j, e in enumerate(expect):
        np.testing.assert_allclose(out[..., j], e, rtol=1e-12, atol=1e-12)
    assert labels[:4] == ["log10(G_c)", "log10(V1)", "log10(V2)", "log10(lam-1)"] and keys[:4] == [
        "G_c",
        "V1",
        "V2",
        "lam",
    ]
