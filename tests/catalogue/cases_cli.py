"""Catalogue cases of the command line itself: output folders, options checked before any
fitting, saved results that cannot be read, and the exit-code rule.

Each case fails on a gvfit that fits first and checks later (a ``FileExistsError`` after the
whole fit, a half-replaced folder, a JSON traceback, ``--no-mcmc`` exiting 0).
"""

from __future__ import annotations

from pathlib import Path

from tests.catalogue.case import Case

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "data" / "sbr_unfilled.csv"
DATA = EXAMPLE.read_text(encoding="utf-8")  # SYNTHETIC data (scripts/make_example_data.py)
FAST = ["--no-mcmc", "--quiet"]
EARLIER = {
    "o/result.json": '{"earlier": true}\n',
    "o/chain.npz": b"earlier chain",
    "o/report/report.html": "earlier report",
}


def _only(folder: Path, *names: str) -> None:
    """Nothing was written: the folder holds exactly the case's own files."""
    got = sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())
    assert got == sorted(names), got


def _earlier_untouched(folder: Path) -> None:
    assert (folder / "o" / "result.json").read_text() == '{"earlier": true}\n'
    assert (folder / "o" / "chain.npz").read_bytes() == b"earlier chain"
    assert (folder / "o" / "report" / "report.html").read_text() == "earlier report"
    _only(folder, "a.csv", "o/result.json", "o/chain.npz", "o/report/report.html")


def _replaced_whole(folder: Path) -> None:
    out = folder / "o"
    assert "earlier" not in (out / "result.json").read_text()
    # --no-mcmc has no chain and no --report was asked: nothing of the earlier run is left
    assert not (out / "chain.npz").exists() and not (out / "report").exists()
    assert sorted(p.name for p in folder.iterdir()) == ["a.csv", "o"]  # no .tmp-*/.old-*


def _no_fit_folder(folder: Path) -> None:
    _only(folder, "a.csv")


CASES: list[Case] = [
    # output folders (checked before reading or fitting)
    Case(
        "fit-out-names-an-existing-file",
        {"a.csv": DATA, "taken": "x"},
        ["fit", "a.csv", "--out", "taken", *FAST],
        2,
        stderr=(r"--out taken: taken is an existing file, not a folder",),
        check=lambda d: _only(d, "a.csv", "taken"),
    ),
    Case(
        "fit-out-parent-is-a-file",
        {"a.csv": DATA, "taken": "x"},
        ["fit", "a.csv", "--out", "taken/sub", *FAST],
        2,
        stderr=(r"taken is an existing file",),
        check=lambda d: _only(d, "a.csv", "taken"),
    ),
    Case(
        "fit-into-earlier-fit-refused",
        {"a.csv": DATA, **EARLIER},
        ["fit", "a.csv", "--out", "o", *FAST],
        2,
        stderr=(r"--out o holds an earlier fit \(result\.json\): add --overwrite",),
        check=_earlier_untouched,
    ),
    Case(
        "fit-into-earlier-fit-overwrite-replaces-all",
        {"a.csv": DATA, **EARLIER},
        ["fit", "a.csv", "--out", "o", "--overwrite", *FAST],
        3,
        stdout=(r"wrote o/result\.json",),
        check=_replaced_whole,
    ),
    Case(
        "fit-into-folder-of-other-files-refused",
        {"a.csv": DATA, "o/notes.txt": "mine"},
        ["fit", "a.csv", "--out", "o", "--overwrite", *FAST],
        2,
        stderr=(r"holds files that are not a gvfit fit \(notes\.txt\)",),
        check=lambda d: _only(d, "a.csv", "o/notes.txt"),
    ),
    Case(
        "fit-into-folder-with-a-hidden-file-refused",
        {"a.csv": DATA, "o/.keep": ""},
        ["fit", "a.csv", "--out", "o", *FAST],
        2,
        stderr=(r"not a gvfit fit \(\.keep\)",),
    ),
    # options checked before fitting: nothing written
    Case(
        "fit-report-target-Gc-bad-unit-before-fit",
        {"a.csv": DATA},
        ["fit", "a.csv", "--report", "--target-Gc", "5 kg", *FAST],
        2,
        stderr=(r"--target-Gc '5 kg'",),
        check=_no_fit_folder,
    ),
    Case(
        "fit-report-service-strain-not-a-number",
        {"a.csv": DATA},
        ["fit", "a.csv", "--report", "--service-strain", "lots", *FAST],
        2,
        stderr=(r"--service-strain 'lots' must be a number",),
        check=_no_fit_folder,
    ),
    Case(
        "fit-guidance-without-report",
        {"a.csv": DATA},
        ["fit", "a.csv", "--target-Gc", "5 kJ/m^2", *FAST],
        2,
        stderr=(r"--target-Gc set the report's guidance: add --report",),
        check=_no_fit_folder,
    ),
    Case(
        "fit-fix-given-twice",
        {"a.csv": DATA},
        ["fit", "a.csv", "--fix", "lam=100", "--fix", "lam=1000", *FAST],
        2,
        stderr=(r"--fix lam is given twice \(lam=100 and lam=1000\)",),
        check=_no_fit_folder,
    ),
    Case(
        "fit-fix-given-twice-in-two-spellings",
        {"a.csv": DATA},
        ["fit", "a.csv", "--fix", "G0=3000", "--fix", " G0 = 3 kJ/m^2", *FAST],
        2,
        stderr=(r"--fix G0 is given twice",),
        check=_no_fit_folder,
    ),
    Case(
        "fit-prior-given-twice",
        {"a.csv": DATA},
        ["fit", "a.csv", "--prior", "lam=800,0.2", "--prior", "lam=900,0.1", *FAST],
        2,
        stderr=(r"--prior lam is given twice",),
        check=_no_fit_folder,
    ),
    Case(
        "fit-prior-unknown-parameter",
        {"a.csv": DATA},
        ["fit", "a.csv", "--prior", "lamda=800,0.2", *FAST],
        2,
        stderr=(r"--prior lamda=800,0.2: unknown parameter 'lamda'; valid: .*lam",),
        check=_no_fit_folder,
    ),
    Case(
        "fit-prior-not-median-sigma",
        {"a.csv": DATA},
        ["fit", "a.csv", "--prior", "lam=800", *FAST],
        2,
        stderr=(r"must be MEDIAN,SIGMA_LN",),
        check=_no_fit_folder,
    ),
    Case(
        "fit-cutoff-length-without-unit",
        {"a.csv": DATA},
        ["fit", "a.csv", "--cutoff-length", "10", *FAST],
        2,
        stderr=(r"--cutoff-length '10' needs a unit \(in m\)",),
        check=_no_fit_folder,
    ),
    Case(
        "fit-mu-wrong-dimension",
        {"a.csv": DATA},
        ["fit", "a.csv", "--mu", "3 m", *FAST],
        2,
        stderr=(r"--mu '3 m'",),
        check=_no_fit_folder,
    ),
    Case(
        "fit-unknown-option-is-usage",
        {"a.csv": DATA},
        ["fit", "a.csv", "--fixx", "lam=1"],
        2,
        stderr=(r"usage: gvfit fit", r"unrecognized arguments: --fixx"),
        check=_no_fit_folder,
    ),
    # saved results that cannot be read
    Case(
        "report-truncated-result-json",
        {"o/result.json": '{"status": "fin'},
        ["report", "o"],
        2,
        stderr=(
            r"o/result\.json(:1:\d+: not a readable fit record|: not a fit record \(line 1, "
            r"column \d+)",
            r"damaged",
            r"refit with gvfit fit --overwrite",
        ),
        check=lambda d: _only(d, "o/result.json"),
    ),
    Case(
        "report-result-json-not-an-object",
        {"o/result.json": "[1, 2]\n"},
        ["report", "o"],
        2,
        stderr=(r"o/result\.json: ", r"not a (readable )?fit record"),
        check=lambda d: _only(d, "o/result.json"),
    ),
    Case(
        "report-result-json-lacks-fields",
        {"o/result.json": '{"status": "final"}\n'},
        ["report", "o"],
        2,
        stderr=(r"o/result\.json: ", r"not a (readable )?fit record"),
    ),
    Case(
        "report-binary-result-json",
        {"o/result.json": b"\x89PNG\r\n\x1a\n\x00\x00"},
        ["report", "o"],
        2,
        stderr=(r"o/result\.json", r"not a (readable )?fit record"),
    ),
    Case(
        "report-folder-without-result",
        {"o/notes.txt": "x"},
        ["report", "o"],
        2,
        stderr=(r"o/result\.json: no saved fit result",),
    ),
    # the exit-code rule
    Case(
        "fit-no-mcmc-is-not-final-exit-3",
        {"a.csv": DATA},
        ["fit", "a.csv", *FAST],
        3,
        stdout=(r"LEAST SQUARES ONLY", r"status=least-squares-only"),
    ),
    Case(
        "batch-no-mcmc-is-not-final-exit-3",
        {"a.csv": DATA},
        ["batch", "a.csv", "--out", "b", "--no-report", *FAST],
        3,
        stdout=(r"1 fitted",),
    ),
    Case(
        "help-documents-exit-codes",
        {},
        ["--help"],
        0,
        stdout=(
            r"exit codes \(every command\)",
            r"\b3\s+done, but a result is not final",
            r"\b130\s+interrupted",
            r"\b2\s+bad input or usage",
        ),
    ),
    Case("no-command-is-usage", {}, [], 2, stdout=(r"usage: gvfit",)),
    Case("curve-points-too-few", {}, ["curve", "--points", "1"], 2, stderr=(r"--points must be >= 2",)),
]
