"""``gvfit batch``/``compare``: stress-strain curves and sidecars named by a glob are
skipped with a note (not failures); the loader's options reach every fit."""

from __future__ import annotations

import json

from gvfit.cli import main
from gvfit.fitting.synthetic import synthetic_measurement


def test_batch_skips_curve_and_sidecar_files(example_copy, tmp_path, capsys):
    files = [
        example_copy(n) for n in ("sbr_strain.csv", "sbr_strain.json", "sbr_stress_strain.csv", "sbr_unfilled.csv")
    ]
    out = tmp_path / "out"
    rc = main(["batch", *map(str, files), "--out", str(out), "--no-mcmc", "--no-report", "--quiet"])
    text = capsys.readouterr().out
    assert rc == 3, text  # --no-mcmc results are not final
    assert f"{files[2]}: skipped: a stress-strain curve, not a G-V table" in text
    assert f"{files[1]}: skipped: the metadata sidecar of {files[0]}, not a G-V table" in text
    assert "2 fitted" in text and "0 failed, 2 not G-V data" in text
    rows = json.loads((out / "batch_summary.json").read_text())
    assert sorted(r["outcome"] for r in rows) == ["fitted", "fitted", "not-data", "not-data"]


def test_batch_passes_read_options_and_metadata(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    m = synthetic_measurement(seed=3)
    f = tmp_path / "comma.csv"
    f.write_text(
        "# SYNTHETIC data from gvfit.fitting.synthetic\nV;G\n"
        + "".join(f"{v:.10g};{g:.10g}\n".replace(".", ",") for v, g in zip(m.V, m.G, strict=True))
    )
    out = tmp_path / "out"
    rc = main(
        [
            "batch",
            str(f),
            "--out",
            str(out),
            "--no-mcmc",
            "--no-report",
            "--quiet",
            "--decimal-comma",
            "--unit",
            "V=m/s",
            "--unit",
            "G=J/m^2",
            "--sample-height",
            "10 mm",
        ]
    )
    assert rc == 3, capsys.readouterr().out  # --no-mcmc results are not final
    rec = json.loads((out / "comma_csv" / "result.json").read_text())
    assert rec["derived"]["w_c"]["unit"] == "J/m^3"  # the height from the command line
