"""``gvfit fit FILE``: fit one measurement file, write DIR/result.json + DIR/chain.npz.

Exit status: 0 when the result is final (or least-squares-only with --no-mcmc), 3 when it
did not converge (the record is still written, marked "not-converged"), 2 on bad input.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path
from typing import Any

from gvfit.fitting.errors import FitError

EXIT_NOT_CONVERGED = 3
MIN_MAX_STEPS = 100
"""Smallest ``--max-steps`` accepted: below it no chain can pass the convergence gate."""

MODEL_HELP = ("zener: the exact Zener model (default); kelvin-voigt: its limit lam = "
              "E_inf/E0 -> inf, no w_c plateau and no jump; auto: fit both, keep the one "
              "the BIC prefers (both are compared in the result either way)")
NOISE_HELP = ("lognormal: multiplicative scatter of G at the measured V, with the file's "
              "dG when given (default); errors-in-variables: V is noisy too (uses dV); "
              "student-t: heavy-tailed residuals, one outlier does not drag the curve")
# metadata flags that fit gives another meaning: --formulation chooses one of a
# long-format file (it does not label the file)
FIT_SKIPS_METADATA = ("formulation",)


def seed_arg(text: str) -> int:
    """argparse type of ``--seed``: an integer >= 0 (numpy's generators refuse others)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"{value} must be >= 0 (a random seed)")
    return value


def max_steps_arg(text: str) -> int:
    """argparse type of ``--max-steps``: an integer >= :data:`MIN_MAX_STEPS`."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < MIN_MAX_STEPS:
        raise argparse.ArgumentTypeError(
            f"{value} must be >= {MIN_MAX_STEPS} (steps per walker; a shorter chain cannot "
            "show convergence; use --no-mcmc for a quick look)")
    return value


def _quantity(text: str, si_unit: str, what: str) -> float:
    from gvfit.data.units import quantity_to_si, split_quantity

    parts = split_quantity(text.strip())
    if parts is None:
        raise FitError(f"{what} {text!r} must be a number with a unit, e.g. '10 mm'")
    value, unit = parts
    if not unit:
        if si_unit == "1":
            return value
        raise FitError(f"{what} {text!r} needs a unit (in {si_unit})")
    try:
        return quantity_to_si(value, unit, si_unit)
    except Exception as exc:
        raise FitError(f"{what} {text!r}: {exc}") from exc


def _pairs(items: list[str], what: str) -> dict[str, str]:
    out = {}
    for item in items:
        if "=" not in item:
            raise FitError(f"{what} {item!r} must be NAME=VALUE, e.g. lam=1000")
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()
    return out


def fixed_values(items: list[str]) -> dict[str, float]:
    """``--fix`` values in the parameters' SI units: ``G0='3 kJ/m^2'`` -> 3000.0.

    A bare number is taken as SI (J/m^2 for G0, m/s for V0, dimensionless lam and Lam).
    """
    from gvfit.data.units import quantity_to_si, split_quantity
    from gvfit.fitting.parameters import UNITS

    fix = {}
    for k, v in _pairs(items, "--fix").items():
        if k not in UNITS:
            raise FitError(f"--fix {k}={v}: unknown parameter {k!r}; valid: "
                           f"{', '.join(UNITS)}")
        si = UNITS[k]
        try:
            fix[k] = float(v)
            continue
        except ValueError:
            pass
        parts = split_quantity(v)
        if parts is None:
            raise FitError(f"--fix {k}={v!r}: the value must be a number, in SI ({si}) or "
                           "with a unit, e.g. --fix G0='3 kJ/m^2'")
        try:
            fix[k] = quantity_to_si(parts[0], parts[1], si)
        except Exception as exc:
            raise FitError(f"--fix {k}={v!r}: {exc} ({k} is in {si})") from exc
    return fix


def add_parser(subparsers: Any) -> None:
    from gvfit.data.cli_options import add_load_options

    p = subparsers.add_parser(
        "fit", help="fit the velocity-jump model to one G-V file",
        description="Fit G(V) = G0 w_ratio(V/V0; lam, Lam) (Zener) or its Kelvin-Voigt limit: "
        "least squares from data-driven starts, then emcee to a convergence gate. Writes "
        "DIR/result.json (schema data_schemas/fit_result.schema.json) and DIR/chain.npz. "
        "The file is read as 'gvfit validate' reads it, with the same options.")
    p.add_argument("file", nargs="+", help="data file(s) (.csv .tsv .txt .xlsx .json); check them first with "
                   "'gvfit validate FILE'; formats: data_schemas/table.schema.json. Several files make one "
                   "joint fit (see the joint options)")
    p.add_argument("--out", help="output directory (default: fit-<file stem>)")
    p.add_argument("--seed", type=seed_arg, default=0,
                   help="random seed, >= 0 (default 0); the data's own seed is --data-seed")
    p.add_argument("--no-mcmc", action="store_true", help="least squares + Laplace only")
    p.add_argument("--fix", action="append", default=[], metavar="NAME=VALUE",
                   help="fix a parameter, with a unit or in SI (G0 J/m^2, V0 m/s, lam, Lam "
                   "dimensionless), e.g. --fix G0='3 kJ/m^2' --fix lam=1000; repeatable")
    p.add_argument("--prior", action="append", default=[], metavar="NAME=MEDIAN,SIGMA_LN",
                   help="log-normal prior, e.g. lam=800,0.2 (lam from DMA, 20 %% scatter)")
    p.add_argument("--cutoff-length", help="known cutoff l with unit (fixes Lam = L/l)")
    for name, unit in (("eps-c", "1"), ("mu", "Pa"), ("eta", "Pa*s")):
        p.add_argument(f"--{name}", help=f"known {name} with unit ({unit}) for the physical "
                       "parameters")
    p.add_argument("--model", choices=["zener", "kelvin-voigt", "auto"], default="zener",
                   help=MODEL_HELP)
    p.add_argument("--noise", choices=["lognormal", "errors-in-variables", "student-t"],
                   default="lognormal", help=NOISE_HELP)
    p.add_argument("--formulation", help="which formulation of a long-format file to fit")
    p.add_argument("--max-steps", type=max_steps_arg, default=30000,
                   help=f"cap on MCMC steps per walker, >= {MIN_MAX_STEPS} (default 30000)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--report", action="store_true",
                   help="also write DIR/report/ (self-contained HTML, PNG/SVG figures, summary.md/.json)")
    # --E0/--E-inf are metadata flags: recorded with the data and used for the physical
    # parameters
    add_load_options(p, skip=FIT_SKIPS_METADATA)
    # the report's design-guidance options (used with --report); --E0 is the metadata flag above
    from gvfit.report.options import add_guidance_options

    add_guidance_options(p, E0=False)
    from gvfit.fitting.joint_cli import add_joint_options

    add_joint_options(p)


def run(args: argparse.Namespace) -> int:
    import gvfit.data
    from gvfit.fitting.joint_cli import joint_fix_priors, wants_joint

    if wants_joint(args):
        from gvfit.fitting.joint_cli import run as run_joint

        return run_joint(args, *joint_fix_priors(args.fix, args.prior))
    args.file = args.file[0]

    given = [f for f, v in (("--target-Gc", args.target_Gc), ("--service-G", args.service_G),
                            ("--service-strain", args.service_strain)) if v is not None]
    if given and not args.report:
        raise FitError(f"{', '.join(given)} set the report's guidance: add --report "
                       "(or run gvfit report DIR with them after the fit)")
    from gvfit.data.cli_options import load_kwargs, select_formulation
    from gvfit.fitting.api import fit
    from gvfit.fitting.derived import KnownPhysical
    from gvfit.fitting.priors import LogNormal

    kwargs = load_kwargs(args)
    m = select_formulation(gvfit.data.load(args.file, **kwargs), args.formulation, args.file)
    fix = fixed_values(args.fix)
    priors = {}
    for k, v in _pairs(args.prior, "--prior").items():
        try:
            med, sig = (float(x) for x in v.split(","))
        except ValueError:
            raise FitError(f"--prior {k}={v!r} must be MEDIAN,SIGMA_LN e.g. lam=800,0.2") from None
        priors[k] = LogNormal(med, sig)
    known_kw = {}
    for attr in ("E0", "E_inf"):  # checked and converted to Pa by the loader
        entry = m.metadata.get(attr)
        if attr in kwargs and entry is not None:
            known_kw[attr] = float(entry.value)
    for attr, unit in (("eps_c", "1"), ("mu", "Pa"), ("eta", "Pa*s")):
        text = getattr(args, attr)
        if text is not None:
            known_kw[attr] = _quantity(text, unit, f"--{attr.replace('_', '-')}")
    cutoff = None if args.cutoff_length is None else _quantity(args.cutoff_length, "m",
                                                                "--cutoff-length")
    command = "gvfit " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    result = fit(m, model=args.model, noise=args.noise, fix=fix, priors=priors,
                 cutoff_length=cutoff, known=KnownPhysical(**known_kw) if known_kw else None,
                 mcmc=not args.no_mcmc, seed=args.seed, max_steps=args.max_steps,
                 progress=not args.quiet, command=command)
    out = Path(args.out) if args.out else Path(f"fit-{Path(args.file).stem}")
    from gvfit.data.schemas import validate_record

    # the record must satisfy the published schema before anything is written
    validate_record("fit_result", result.to_json(), label=str(out / "result.json"))
    path = result.save(out)
    print(result.summary())
    print(f"wrote {path}" + (f" and {out / 'chain.npz'}" if result.chain is not None else ""))
    if args.report:
        from gvfit.report import write_report
        from gvfit.report.options import guidance_kwargs

        print(f"wrote {write_report(out, m, **guidance_kwargs(args))}")
    return EXIT_NOT_CONVERGED if result.status == "not-converged" else 0
