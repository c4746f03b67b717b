"""Command-line options: one loader option set for every command, checked fit options.

Regression tests of a newcomer review: ``fit``/``batch``/``compare`` lacked ``validate``'s
read options, ``--formulation`` errors were a KeyError or silent, ``--seed -1`` and
``--max-steps 10`` reached numpy/emcee, ``--fix`` refused units.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from gvfit.cli import build_parser, main
from gvfit.cli.fit import fixed_values
from gvfit.cli.options import MIN_MAX_STEPS
from gvfit.fitting.synthetic import synthetic_measurement

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "data"

LOAD_ARGS = [
    "--sheet",
    "S1",
    "--decimal-comma",
    "--delimiter",
    ";",
    "--unit",
    "V=mm/s",
    "--column",
    "v_crack=V",
    "--sample-height",
    "10 mm",
    "--temperature",
    "23 degC",
    "--stress-strain-curve",
    "curve.csv",
    "--data-seed",
    "7",
]


@pytest.mark.parametrize(
    "argv",
    [
        ["validate", "a.csv"],
        ["fit", "a.csv"],
        ["batch", "a.csv", "--out", "o"],
        ["compare", "a.csv", "--out", "o"],
        ["report", "dir", "--data", "a.csv"],
    ],
)
def test_every_command_takes_the_loader_options(argv):
    args = build_parser(argv[0]).parse_args([*argv, *LOAD_ARGS, "--E0", "1 MPa"])
    assert args.sheet == "S1" and args.decimal_comma and args.unit == ["V=mm/s"]
    assert args.meta_sample_height == "10 mm" and args.meta_seed == "7"
    assert args.meta_stress_strain_curve == "curve.csv"


def test_random_seed_and_data_seed_do_not_collide():
    args = build_parser("fit").parse_args(["fit", "a.csv", "--seed", "3", "--data-seed", "1955"])
    assert args.seed == 3 and args.meta_seed == "1955"
    args = build_parser("validate").parse_args(["validate", "a.csv", "--data-seed", "1955"])
    assert args.meta_seed == "1955"


def _semicolon_csv(path: Path) -> Path:
    """A table with decimal commas and no units in the header: needs the read options."""
    m = synthetic_measurement(seed=3)
    rows = "".join(f"{v:.10g};{g:.10g}\n".replace(".", ",") for v, g in zip(m.V, m.G, strict=True))
    path.write_text("# SYNTHETIC data from gvfit.fitting.synthetic\nV;G\n" + rows)
    return path


def test_fit_reads_what_validate_reads(tmp_path, capsys):
    f = _semicolon_csv(tmp_path / "comma.csv")
    opts = ["--decimal-comma", "--unit", "V=m/s", "--unit", "G=J/m^2"]
    assert main(["validate", str(f), *opts]) == 0
    rc = main(
        [
            "fit",
            str(f),
            *opts,
            "--no-mcmc",
            "--quiet",
            "--out",
            str(tmp_path / "o"),
            "--sample-height",
            "10 mm",
            "--temperature",
            "23 degC",
        ]
    )
    assert rc == 3  # least squares only: written, not final
    rec = json.loads((tmp_path / "o" / "result.json").read_text())
    assert rec["data"]["file"].endswith("comma.csv")
    capsys.readouterr()
    assert main(["fit", str(f), *opts[1:], "--no-mcmc", "--quiet", "--out", str(tmp_path / "p")]) == 2
    err = capsys.readouterr().err
    assert "--decimal-comma" in err  # the hint names the flag fit now has


def test_hints_name_the_command_line_flag(tmp_path, capsys):
    f = tmp_path / "w.csv"
    f.write_text("V [m/s],w [J/m^3]\n" + "".join(f"1e-{i},{i}000\n" for i in range(1, 7)))
    g = tmp_path / "nounit.csv"
    g.write_text("V,G [J/m^2]\n1,2\n")
    assert main(["validate", str(f), str(g)]) == 2
    err = capsys.readouterr().err
    assert "or pass --sample-height '10 mm'" in err and "or pass --unit V=UNIT" in err
    assert "sample_height=" not in err and "units=" not in err


def test_fit_unknown_formulation_lists_the_valid_ones(capsys):
    rc = main(["fit", str(EXAMPLES / "sbr_crosslink_series.csv"), "--formulation", "SBR M6"])
    err = capsys.readouterr().err
    assert rc == 2 and "Traceback" not in err
    assert "'SBR-M3', 'SBR-M6', 'SBR-M12'" in err and "did you mean 'SBR-M6'?" in err


def test_fit_formulation_for_a_file_without_formulation_column(capsys):
    rc = main(["fit", str(EXAMPLES / "sbr_unfilled.csv"), "--formulation", "foo"])
    assert rc == 2 and "no formulation column" in capsys.readouterr().err


def test_report_data_unknown_formulation(tmp_path, capsys):
    assert (
        main(["fit", str(EXAMPLES / "sbr_unfilled.csv"), "--no-mcmc", "--quiet", "--out", str(tmp_path / "fit")]) == 3
    )
    rc = main(
        ["report", str(tmp_path / "fit"), "--data", str(EXAMPLES / "sbr_crosslink_series.csv"), "--formulation", "NOPE"]
    )
    assert rc == 2 and "'SBR-M12'" in capsys.readouterr().err


@pytest.mark.parametrize("command", ["fit", "batch"])
@pytest.mark.parametrize(
    ("option", "value", "rule"),
    [("--seed", "-1", "must be >= 0"), ("--max-steps", "10", f"must be >= {MIN_MAX_STEPS}")],
)
def test_seed_and_max_steps_checked_up_front(command, option, value, rule, capsys):
    with pytest.raises(SystemExit) as exc:
        main([command, "a.csv", "--out", "o", option, value])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert rule in err and f"usage: gvfit {command}" in err


def test_fix_accepts_units_and_converts_to_si():
    got = fixed_values(["G0=3 kJ/m^2", "V0=3 um/s", "lam=1000", "Lam=1e9"])
    assert got == pytest.approx({"G0": 3000.0, "V0": 3e-6, "lam": 1000.0, "Lam": 1e9})
    assert fixed_values(["G0=3000"]) == {"G0": 3000.0}


@pytest.mark.parametrize(
    ("item", "rule"),
    [("G0=3 kg", r"G0 is in J/m\^2"), ("lam=big", "must be a number"), ("nope=1", "unknown parameter 'nope'")],
)
def test_fix_errors_name_value_and_rule(item, rule):
    from gvfit.errors import GvfitError

    with pytest.raises(GvfitError, match=rule):
        fixed_values([item])


def test_fit_help_explains_model_and_noise(capsys):
    with pytest.raises(SystemExit):
        main(["fit", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "gvfit data docs" not in out
    assert "the BIC prefers" in out and "one outlier does not drag" in out
    assert "--sheet" in out and "--data-seed" in out


def test_fit_report_takes_the_guidance_options(tmp_path):
    """gvfit fit --report passes --target-Gc/--service-G to the report; without --report
    they are an error, not silently ignored."""
    from gvfit.cli import main

    data = str(Path(__file__).parent.parent / "examples" / "data" / "sbr_unfilled.csv")
    assert main(["fit", data, "--out", str(tmp_path / "a"), "--quiet", "--no-mcmc", "--service-G", "2.5 kJ/m^2"]) == 2
    assert (
        main(
            ["fit", data, "--out", str(tmp_path / "b"), "--quiet", "--no-mcmc", "--report", "--service-G", "2.5 kJ/m^2"]
        )
        == 3
    )  # written; least squares only is not final
    html = (tmp_path / "b" / "report" / "report.html").read_text()
    assert "P(service G = 2500 J/m^2" in html


def test_one_default_cap_on_sampler_steps_for_python_the_batch_and_the_cli():
    """The same data must not end final from the command line and not final from Python
    because of a different default cap (``gvfit.fit`` once capped at 20 000, the CLI at 30 000)."""
    import inspect

    from gvfit.batch.settings import FitSettings
    from gvfit.cli import _command_parser, build_parser
    from gvfit.fitting.api import fit
    from gvfit.fitting.joint import fit_joint
    from gvfit.fitting.sampling import MAX_STEPS

    assert inspect.signature(fit).parameters["max_steps"].default == MAX_STEPS
    assert inspect.signature(fit_joint).parameters["max_steps"].default == MAX_STEPS
    assert FitSettings().max_steps == MAX_STEPS
    for command in ("fit", "batch"):
        assert _command_parser(build_parser(command), command).get_default("max_steps") == MAX_STEPS
